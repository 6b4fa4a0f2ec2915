#!/usr/bin/python3
"""Plot the error of a progressive Monte Carlo render against its run time, log-log.

    snell render scenes/frosted_plate.json --time-limit 60 --log plate.csv [--reference ref.exr]
    tools/plot_error.py plate.csv [more.csv ...] -o plate-error.png

Reads the per-pass CSV of `snell render --log` (columns pass, seconds, spp, est_rmse,
est_rel_rmse, median_pixel_rel_error and, with --reference, true_rmse, rel_mse, mae)
and draws the estimated RMSE and, when present, the true RMSE against elapsed seconds,
with a line of slope -1/2 (error ~ 1/sqrt(t), the rate of an unbiased estimator)
through the last point for comparison. A curve flatter than it means bias; jumps mean
fireflies (docs/numerics.md, "Convergence and its failures"). Several CSVs (e.g. uniform
and --adaptive) go on one plot, labelled by file name.

Needs Debian's python3-matplotlib (tools/setup.sh installs it), hence /usr/bin/python3 in the
first line rather than whichever python3 comes first on PATH.
"""
import argparse
import csv
import math
import os
import sys


def read_log(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"{path}: no passes in the log")
    if "seconds" not in rows[0] or "est_rmse" not in rows[0]:
        sys.exit(f"{path}: not a `snell render --log` CSV (no seconds/est_rmse columns)")
    out = {"seconds": [], "est": [], "true": [], "spp": []}
    for r in rows:
        t, e = float(r["seconds"]), float(r["est_rmse"])
        if not (t > 0 and math.isfinite(e) and e > 0):
            continue  # the first pass has no variance estimate yet
        out["seconds"].append(t)
        out["est"].append(e)
        out["spp"].append(float(r["spp"]))
        out["true"].append(float(r["true_rmse"]) if r.get("true_rmse") else float("nan"))
    if not out["seconds"]:
        sys.exit(f"{path}: no pass with an error estimate")
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("csv", nargs="+", help="CSV written by snell render --log")
    parser.add_argument("-o", "--output", default="error.png", help="output image (.png, .svg, .pdf)")
    parser.add_argument("--title", default="Monte Carlo error against run time")
    parser.add_argument("--relative", action="store_true", help="plot est_rel_rmse instead of est_rmse")
    args = parser.parse_args()
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        sys.exit("plot_error.py needs matplotlib: run tools/setup.sh (Debian python3-matplotlib)")

    fig, ax = plt.subplots(figsize=(7, 5))
    for path in args.csv:
        log = read_log(path)
        name = os.path.splitext(os.path.basename(path))[0]
        if args.relative:
            with open(path, newline="") as f:
                rel = [float(r["est_rel_rmse"]) for r in csv.DictReader(f)]
            log["est"] = [v for v in rel if math.isfinite(v) and v > 0][-len(log["seconds"]):]
        (line,) = ax.loglog(log["seconds"], log["est"], "o-", ms=3, label=f"{name}: estimated")
        if any(math.isfinite(v) for v in log["true"]) and not args.relative:
            ax.loglog(log["seconds"], log["true"], "s--", ms=3, color=line.get_color(), label=f"{name}: true (vs reference)")
        # The 1/sqrt(t) slope through the last point.
        t1, e1 = log["seconds"][-1], log["est"][-1]
        t0 = log["seconds"][0]
        ax.loglog([t0, t1], [e1 * math.sqrt(t1 / t0), e1], ":", color="grey")
    ax.plot([], [], ":", color="grey", label=r"slope $-1/2$ ($\propto 1/\sqrt{t}$)")
    ax.set_xlabel("elapsed time (s)")
    ax.set_ylabel("relative RMSE of the image" if args.relative else "RMSE of the image")
    ax.set_title(args.title)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(args.output, dpi=120)
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
