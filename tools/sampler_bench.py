#!/usr/bin/env python3
"""RMSE at equal spp of the Monte Carlo samplers (`snell render --sampler independent|sobol`).

    tools/sampler_bench.py [SCENE.json ...] [--roughness 0.05 0.3 0.5] [--spp 16 64 256]
                           [--ref-spp 4096] [--width 96] [--seeds 1 2] [--threads 2]

For each scene (default: scenes/frosted_plate.json and scenes/frosted_sphere.json) and each
roughness (it replaces the roughness of every rough_glass material), renders two references
at --ref-spp with the Sobol sampler and different seeds, then each sampler to the largest
--spp with `--reference` (the true RMSE of every pass is in the log, docs/progressive.md), and
prints per spp the MSE of each sampler, averaged over --seeds, and their ratio:

    MSE     measured MSE against reference A minus the reference's own MSE, which is half the
            MSE between the two references (their errors are independent). The correction
            needs no 1/N law, which the Sobol sampler does not follow.
    ratio   MSE independent / MSE sobol at equal spp, and its standard error from the
            spread over the seeds (first-order propagation). The frosted scenes' point
            light, seen through narrow GGX lobes, gives rare samples ~100 times the image
            mean: the MSE of one render is heavy-tailed, hence many seeds.
    s/Msample  render seconds per million samples of each sampler, from the logs.

Images and logs go to --dir; references and test renders whose log is there are reused (clear
--dir after changing snell). Not part of CI.
"""
import argparse
import csv
import json
import math
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run(cmd):
    result = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if result.returncode != 0:
        sys.exit(f"failed: {' '.join(cmd)}\n{result.stdout}")


def read_log(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("scenes", nargs="*", default=[
        os.path.join(ROOT, "scenes", "frosted_plate.json"),
        os.path.join(ROOT, "scenes", "frosted_sphere.json")])
    parser.add_argument("--roughness", type=float, nargs="*", default=[0.05, 0.3, 0.5])
    parser.add_argument("--spp", type=int, nargs="*", default=[16, 64, 256])
    parser.add_argument("--ref-spp", type=int, default=4096)
    parser.add_argument("--width", type=int, default=96, help="square images of this side")
    parser.add_argument("--seeds", type=int, nargs="*", default=[1, 2])
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--snell", default=os.path.join(ROOT, "build", "release", "snell"))
    parser.add_argument("--dir", default="/tmp/sampler_bench")
    args = parser.parse_args()
    os.makedirs(args.dir, exist_ok=True)
    samplers = ["independent", "sobol"]

    def render(scene, out, spp, sampler, seed, extra=()):
        run([args.snell, "render", scene, "--mode", "mc", "--width", str(args.width),
             "--height", str(args.width), "--threads", str(args.threads), "--spp", str(spp),
             "--sampler", sampler, "--seed", str(seed), "-o", out, *extra])

    print(f"# {args.width}x{args.width}, references at {args.ref_spp} spp (sobol), "
          f"test seeds {args.seeds}")
    print("scene,roughness,spp,mse_independent,mse_sobol,ratio,ratio_stderr,ref_mse,"
          "s_per_Msample_independent,s_per_Msample_sobol")
    for scene_path in args.scenes:
        with open(scene_path) as f:
            scene = json.load(f)
        name = os.path.splitext(os.path.basename(scene_path))[0]
        for roughness in args.roughness:
            for material in scene.get("materials", {}).values():
                if material.get("type") == "rough_glass":
                    material["roughness"] = roughness
            tag = f"{name}_r{roughness}"
            variant = os.path.join(args.dir, tag + ".json")
            with open(variant, "w") as f:
                json.dump(scene, f)
            ref_a = os.path.join(args.dir, f"{tag}_ref_a_{args.width}_{args.ref_spp}.exr")
            ref_b = os.path.join(args.dir, f"{tag}_ref_b_{args.width}_{args.ref_spp}.exr")
            ref_log = ref_b + ".csv"
            if not os.path.exists(ref_a):
                render(variant, ref_a, args.ref_spp, "sobol", 1001)
            if not os.path.exists(ref_log):
                render(variant, ref_b, args.ref_spp, "sobol", 1002,
                       ("--reference", ref_a, "--log", ref_log))
            ref_mse = float(read_log(ref_log)[-1]["true_rmse"]) ** 2 / 2.0
            mse = {s: {n: [] for n in args.spp} for s in samplers}
            speed = {s: 0.0 for s in samplers}
            for sampler in samplers:
                for seed in args.seeds:
                    out = os.path.join(args.dir, f"{tag}_{sampler}_{seed}.exr")
                    log = out + ".csv"
                    if not os.path.exists(log):
                        render(variant, out, max(args.spp), sampler, seed,
                               ("--reference", ref_a, "--log", log))
                    rows = read_log(log)
                    for row in rows:
                        n = round(float(row["spp"]))
                        if n in mse[sampler]:
                            mse[sampler][n].append(float(row["true_rmse"]) ** 2 - ref_mse)
                    samples = float(rows[-1]["spp"]) * args.width * args.width
                    speed[sampler] += float(rows[-1]["seconds"]) / samples * 1e6 / len(args.seeds)
            def mean_and_error(values):
                m = sum(values) / len(values)
                if len(values) < 2:
                    return m, float("nan")
                var = sum((v - m) ** 2 for v in values) / (len(values) - 1)
                return m, math.sqrt(var / len(values))

            for n in args.spp:
                a, ea = mean_and_error(mse["independent"][n])
                b, eb = mean_and_error(mse["sobol"][n])
                ratio = a / b
                error = ratio * math.sqrt((ea / a) ** 2 + (eb / b) ** 2)
                print(f"{name},{roughness},{n},{a:.4g},{b:.4g},{ratio:.3f},{error:.3f},{ref_mse:.3g},"
                      f"{speed['independent']:.3f},{speed['sobol']:.3f}", flush=True)


if __name__ == "__main__":
    main()
