#!/usr/bin/env python3
"""Monte Carlo efficiency of snell against Mitsuba 3, on the same scene, cores and run.

    tools/peer_bench.py [SCENE.json ...] [--roughness 0.05 0.1 0.3 0.5] [--spp 16 64 256]
                        [--width 256] [--threads 2] [--ref-spp 4096] [--out DIR]

For each scene (default: scenes/frosted_plate.json and scenes/frosted_sphere.json) and
each roughness given (it replaces the roughness of every rough_glass material), the
script builds the equivalent Mitsuba scene from the snell JSON (the subset these scenes
use: perspective camera, physical model, emissive / Lambertian / glass / rough glass
materials, meshes, spheres, boxes, quads, point lights, a constant background), renders
both at each spp and a reference at --ref-spp with each renderer, and prints per spp:

    time    seconds of rendering only (snell: its summary line, i.e. without process
            start-up, scene load and BVH build; Mitsuba: a second, warm call of
            mi.render, i.e. without scene load and kernel compilation)
    RMSE    against the renderer's own reference, corrected for the reference's own
            noise: measured MSE = s^2 (1/N + 1/N_ref) under the 1/N law, so the noise of
            the N-spp image alone is the measured MSE times N_ref / (N_ref + N)
    ratio   efficiency of snell over Mitsuba: (RMSE_m^2 t_m) / (RMSE_s^2 t_s), since
            RMSE^2 t is constant for an unbiased estimator; 2 means snell reaches the same
            error in half the time (the goal of issue 13)

and, per scene, the difference between the two references (mean ratio per channel and
the RMSE between them relative to their mean, beside what the two references' own noise
alone would give): a difference beyond that noise is bias, not noise.

Both renderers run pinned to the same cores (os.sched_setaffinity: the first --threads
cores) with the same thread count. Mitsuba and Dr.Jit come from the Python package
registry, in a venv this script makes (~/.cache/snell-peer-bench/venv, or --venv DIR).
Dr.Jit's LLVM backend crashes with Debian 12's libLLVM 15, so the script needs
libLLVM 19 (`apt-get install libllvm19`) and sets DRJIT_LIBLLVM_PATH to it. Not part of
CI: it downloads ~100 MB and runs for many minutes.
"""
import argparse
import json
import math
import os
import re
import subprocess
import sys
import tempfile
import time

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
LLVM = "/usr/lib/x86_64-linux-gnu/libLLVM.so.19.1"
MITSUBA = "mitsuba==3.9.1"


def ensure_venv(venv):
    """Re-runs this script inside a venv that has mitsuba, drjit and numpy."""
    python = os.path.join(venv, "bin", "python")
    if os.path.realpath(sys.prefix) == os.path.realpath(venv):
        return
    if not os.path.exists(python):
        print(f"peer_bench: making a venv with {MITSUBA} in {venv}", file=sys.stderr)
        subprocess.run([sys.executable, "-m", "venv", venv], check=True)
        subprocess.run([python, "-m", "pip", "install", "-q", MITSUBA, "numpy"], check=True)
    if not os.path.exists(LLVM):
        sys.exit(f"peer_bench: {LLVM} is missing: apt-get install libllvm19 (Dr.Jit's LLVM "
                 "backend crashes with Debian 12's libLLVM 15)")
    env = dict(os.environ, DRJIT_LIBLLVM_PATH=LLVM)
    os.execve(python, [python] + sys.argv, env)


# --- the snell JSON subset, as Mitsuba dictionaries --------------------------------------

def rotation(axis, degrees):
    import numpy as np
    c, s = math.cos(math.radians(degrees)), math.sin(math.radians(degrees))
    i, j = {0: (1, 2), 1: (2, 0), 2: (0, 1)}[axis]
    m = np.eye(4)
    m[i, i], m[i, j], m[j, i], m[j, j] = c, -s, s, c
    return m


def world_from_object(transform):
    """snell: world = translate . Rz . Ry . Rx . scale . object (docs/scene-format.md)."""
    import numpy as np
    transform = transform or {}
    t = np.eye(4)
    t[:3, 3] = transform.get("translate", [0, 0, 0])
    rx, ry, rz = transform.get("rotate", [0, 0, 0])
    scale = transform.get("scale", 1)
    s = np.diag(list(scale if isinstance(scale, list) else [scale] * 3) + [1])
    return t @ rotation(2, rz) @ rotation(1, ry) @ rotation(0, rx) @ s


def color(value):
    return list(value) if isinstance(value, list) else [float(value)] * 3


def mitsuba_bsdf(material, outside_ior):
    kind = material.get("type", "opaque")
    if kind in ("glass", "rough_glass"):
        bsdf = {"int_ior": float(material.get("ior", 1.5)), "ext_ior": outside_ior,
                "specular_transmittance": {"type": "rgb",
                                           "value": color(material.get("transmittance", 1))}}
        if kind == "glass":
            return dict(bsdf, type="dielectric")
        alpha = float(material.get("roughness", 0.3)) ** 2  # docs/bsdfs.md: alpha = r^2
        return dict(bsdf, type="roughdielectric", distribution="ggx", alpha=alpha,
                    sample_visible=True)
    if kind != "opaque":
        sys.exit(f"peer_bench: material type {kind} has no Mitsuba equivalent here")
    if float(material.get("ks", 0)) > 0 or "kr" in material:
        sys.exit("peer_bench: specular opaque materials (ks, kr) are not converted")
    return {"type": "diffuse", "reflectance": {"type": "rgb", "value": color(material.get("kd", 0.7))}}


def write_obj(path, positions, normals, indices):
    with open(path, "w") as f:
        for p in positions:
            f.write("v %.9g %.9g %.9g\n" % tuple(p))
        for n in normals:
            f.write("vn %.9g %.9g %.9g\n" % tuple(n))
        for a, b, c in zip(indices[0::3], indices[1::3], indices[2::3]):
            if normals:
                f.write(f"f {a+1}//{a+1} {b+1}//{b+1} {c+1}//{c+1}\n")
            else:
                f.write(f"f {a+1} {b+1} {c+1}\n")


def mitsuba_shape(index, obj, materials, outside_ior, folder):
    import mitsuba as mi
    import numpy as np
    material = materials[obj.get("material", "default")]
    world = world_from_object(obj.get("transform"))
    kind = obj["type"]
    if kind == "sphere":
        center = world @ np.array(list(obj.get("center", [0, 0, 0])) + [1])
        scale = np.linalg.norm(world[:3, 0])
        shape = {"type": "sphere", "center": list(center[:3]),
                 "radius": float(obj.get("radius", 1.0)) * scale}
    elif kind == "box":
        local = np.eye(4)
        local[:3, 3] = obj.get("center", [0, 0, 0])
        size = np.diag([0.5 * s for s in obj.get("size", [1, 1, 1])] + [1])
        shape = {"type": "cube", "to_world": mi.ScalarTransform4f((world @ local @ size).tolist())}
    elif kind == "quad":
        w, d = obj.get("size", [1, 1])
        # Mitsuba's rectangle spans [-1, 1]^2 in xy with normal +z; snell's quad lies in xz
        # with normal +y: rotate -90 degrees about x (maps +z to +y) after scaling.
        size = np.diag([0.5 * w, 0.5 * d, 1, 1])
        shape = {"type": "rectangle",
                 "to_world": mi.ScalarTransform4f((world @ rotation(0, -90) @ size).tolist())}
    elif kind == "mesh":
        if "generate" in obj:
            sys.exit("peer_bench: generated meshes are not converted")
        positions = [list((world @ np.array(list(p) + [1]))[:3]) for p in obj["positions"]]
        normal_matrix = np.linalg.inv(world[:3, :3]).T
        normals = [list(normal_matrix @ np.array(n)) for n in obj.get("normals", [])]
        indices = obj.get("indices", list(range(len(positions))))
        path = os.path.join(folder, f"mesh{index}.obj")
        write_obj(path, positions, normals, indices)
        shape = {"type": "obj", "filename": path, "face_normals": not normals}
    else:
        sys.exit(f"peer_bench: object type {kind} is not converted")
    shape["bsdf"] = mitsuba_bsdf(material, outside_ior)
    emission = color(material.get("emission", 0))
    if max(emission) > 0:
        # Mitsuba's area emitters emit on the front side only; snell's emission is
        # two-sided. The scenes compared here see their emitters from the front only.
        shape["emitter"] = {"type": "area", "radiance": {"type": "rgb", "value": emission}}
    return shape


def mitsuba_scene(scene, width, height, folder, sampler):
    import mitsuba as mi
    if scene.get("reflection_model", "lecture") != "physical":
        sys.exit("peer_bench: only reflection_model physical has a Mitsuba equivalent")
    camera = scene.get("camera", {})
    outside_ior = float(scene.get("outside_ior", 1.0))
    materials = dict(scene.get("materials", {}))
    materials.setdefault("default", {})
    result = {
        "type": "scene",
        # snell MC: at most 64 interface events, Russian roulette from the 3rd bounce
        # (docs/progressive.md); Mitsuba counts path vertices, so 64 bounces = depth 65.
        "integrator": {"type": "path", "max_depth": 65, "rr_depth": 3},
        "sensor": {
            "type": "perspective", "fov_axis": "y", "fov": float(camera.get("fov", 40)),
            "to_world": mi.ScalarTransform4f().look_at(
                origin=camera.get("position", [0, 1, 6]), target=camera.get("target", [0, 1, 0]),
                up=camera.get("up", [0, 1, 0])),
            "film": {"type": "hdrfilm", "width": width, "height": height,
                     "rfilter": {"type": "box"}, "pixel_format": "rgb", "sample_border": False},
            "sampler": {"type": sampler},
        },
    }
    for i, obj in enumerate(scene.get("objects", [])):
        result[f"shape{i}"] = mitsuba_shape(i, obj, materials, outside_ior, folder)
    for i, light in enumerate(scene.get("lights", [])):
        if light["type"] != "point" or light.get("attenuation", "inverse_square") != "inverse_square":
            sys.exit("peer_bench: only inverse-square point lights are converted")
        intensity = [a * b for a, b in zip(color(light.get("intensity", 1)), color(light.get("color", 1)))]
        result[f"light{i}"] = {"type": "point", "position": light.get("position", [0, 5, 0]),
                               "intensity": {"type": "rgb", "value": intensity}}
    background = color(scene.get("background", 0))
    if max(background) > 0:
        result["background"] = {"type": "constant", "radiance": {"type": "rgb", "value": background}}
    return result


# --- rendering ---------------------------------------------------------------------------

def render_snell(snell, scene_path, out, width, spp, threads, seed):
    command = [snell, "render", scene_path, "--mode", "mc", "--width", str(width), "--height",
               str(width), "--spp", str(spp), "--threads", str(threads), "--seed", str(seed),
               "-o", out]
    run = subprocess.run(command, capture_output=True, text=True)
    if run.returncode != 0:
        sys.exit(f"peer_bench: {' '.join(command)} failed:\n{run.stderr}")
    # The summary line's stream differs between snell versions: read both.
    match = re.search(r"^summary: [0-9.]+ spp, ([0-9.]+) s", run.stdout + run.stderr, re.MULTILINE)
    if not match:
        sys.exit(f"peer_bench: no summary line from snell:\n{run.stderr}")
    return float(match.group(1))


def read_rgb(path):
    import mitsuba as mi
    import numpy as np
    bitmap = mi.Bitmap(path)
    channels = [bitmap.struct_()[i].name for i in range(bitmap.channel_count())]
    image = np.array(bitmap, dtype=np.float64)
    return image[:, :, [channels.index(c) for c in ("R", "G", "B")]]


def render_mitsuba(scene, spp, seed):
    """Returns (image, seconds of a warm render): the first call compiles the kernels."""
    import mitsuba as mi
    import numpy as np
    mi.render(scene, spp=spp, seed=seed + 1000003)
    start = time.perf_counter()
    image = mi.render(scene, spp=spp, seed=seed)
    image = np.array(image, dtype=np.float64)  # forces evaluation
    return image, time.perf_counter() - start


def rmse(a, b):
    import numpy as np
    return float(np.sqrt(np.mean((a - b) ** 2)))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("scenes", nargs="*", default=[os.path.join(REPO, "scenes", s) for s in
                                                      ("frosted_plate.json", "frosted_sphere.json")])
    parser.add_argument("--roughness", type=float, nargs="*", default=[0.05, 0.1, 0.3, 0.5])
    parser.add_argument("--spp", type=int, nargs="+", default=[16, 64, 256])
    parser.add_argument("--ref-spp", type=int, default=4096)
    parser.add_argument("--width", type=int, default=256, help="width = height, pixels")
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--sampler", default="independent",
                        help="Mitsuba sampler (snell uses its scene's, Sobol by default)")
    parser.add_argument("--snell", default=os.path.join(REPO, "build", "release", "snell"))
    parser.add_argument("--out", default=os.path.join(REPO, "build", "peer_bench"),
                        help="images and cached references")
    parser.add_argument("--venv", default=os.path.expanduser("~/.cache/snell-peer-bench/venv"))
    args = parser.parse_args()
    ensure_venv(args.venv)

    import drjit as dr
    import mitsuba as mi
    import numpy as np
    mi.set_variant("llvm_ad_rgb")
    dr.set_thread_count(args.threads)
    os.sched_setaffinity(0, set(sorted(os.sched_getaffinity(0))[:args.threads]))
    os.makedirs(args.out, exist_ok=True)
    print(f"snell {args.snell} vs Mitsuba {mi.__version__} (llvm_ad_rgb, {args.sampler} sampler), "
          f"{args.threads} threads pinned to cores {sorted(os.sched_getaffinity(0))}, "
          f"{args.width}x{args.width}, references at {args.ref_spp} spp")
    print("scene,roughness,spp,snell_s,snell_rmse,mitsuba_s,mitsuba_rmse,efficiency_ratio")
    for scene_path in args.scenes:
        with open(scene_path) as f:
            original = json.load(f)
        for roughness in args.roughness or [None]:
            scene = json.loads(json.dumps(original))
            for material in scene.get("materials", {}).values():
                if roughness is not None and material.get("type") == "rough_glass":
                    material["roughness"] = roughness
            name = os.path.splitext(os.path.basename(scene_path))[0]
            tag = f"{name}_r{roughness}"
            folder = tempfile.mkdtemp(prefix="peer_bench_")
            # snell resolves relative paths against the scene's folder: keep it there.
            variant = os.path.join(os.path.dirname(os.path.abspath(scene_path)), f".{tag}.json")
            with open(variant, "w") as f:
                json.dump(scene, f)
            try:
                mts = mi.load_dict(mitsuba_scene(scene, args.width, args.width, folder, args.sampler))
                ref_s_path = os.path.join(args.out, f"{tag}_snell_ref{args.ref_spp}.exr")
                if not os.path.exists(ref_s_path):
                    render_snell(args.snell, variant, ref_s_path, args.width, args.ref_spp,
                                 args.threads, 7)
                ref_s = read_rgb(ref_s_path)
                ref_m_path = os.path.join(args.out, f"{tag}_mitsuba_ref{args.ref_spp}.exr")
                if not os.path.exists(ref_m_path):
                    image, _ = render_mitsuba(mts, args.ref_spp, 7)
                    mi.Bitmap(image.astype(np.float32)).write(ref_m_path)
                ref_m = read_rgb(ref_m_path)
                correction = lambda n: args.ref_spp / (args.ref_spp + n)
                for spp in args.spp:
                    out = os.path.join(args.out, f"{tag}_snell_{spp}.exr")
                    t_s = render_snell(args.snell, variant, out, args.width, spp, args.threads, 1)
                    e_s = rmse(read_rgb(out), ref_s) * math.sqrt(correction(spp))
                    image, t_m = render_mitsuba(mts, spp, 1)
                    e_m = rmse(image, ref_m) * math.sqrt(correction(spp))
                    ratio = (e_m ** 2 * t_m) / (e_s ** 2 * t_s)
                    print(f"{name},{roughness},{spp},{t_s:.3f},{e_s:.5f},{t_m:.3f},{e_m:.5f},"
                          f"{ratio:.2f}", flush=True)
                means = ref_s.mean(axis=(0, 1)) / ref_m.mean(axis=(0, 1))
                relative = rmse(ref_s, ref_m) / float(ref_m.mean())
                print(f"# {tag}: reference means snell/mitsuba = "
                      f"{', '.join(f'{m:.4f}' for m in means)}; RMSE between references "
                      f"{100 * relative:.2f}% of the mean (noise of both references alone: "
                      f"~{100 * math.sqrt(2.0 / args.ref_spp) * e_s * math.sqrt(args.spp[-1]) / float(ref_m.mean()):.2f}%)",
                      flush=True)
            finally:
                os.remove(variant)


if __name__ == "__main__":
    main()
