#!/usr/bin/env bash
# Where the time of a farm render goes (docs/scale-out.md, "Measured"): submits the same
# Monte Carlo render as 1, 2 and 4 parts to the local Slurm (tools/slurm_local.sh start),
# waits for each merge, and prints every part's `--timings` line, the wall time from
# submission to the merged image, and the merge's own time and peak memory.
#   tools/farm_timings.sh [SCENE] [WIDTH] [HEIGHT] [SPP]
set -euo pipefail
cd "$(dirname "$0")/.."
snell=$PWD/build/release/snell
scene=${1:-$PWD/scenes/frosted_sphere.json}
width=${2:-256}
height=${3:-256}
spp=${4:-64}
cpus=$(nproc)
work=$(mktemp -d /tmp/snell-farm-timings-XXXXXX)
echo "scene $scene, ${width}x${height}, $spp spp, $cpus CPUs; start-up (snell --version):"
for _ in 1 2 3; do /usr/bin/time -f "  %e s" "$snell" --version >/dev/null; done
for parts in 1 2 4; do
    # One part uses every CPU; more parts get one CPU each and Slurm runs $cpus at a time.
    per_task=$((parts == 1 ? cpus : 1))
    out=$work/p$parts.exr
    start=$(date +%s.%N)
    "$snell" farm slurm "$scene" --mode mc --width "$width" --height "$height" --spp "$spp" \
        --parts "$parts" --cpus-per-task "$per_task" -o "$out" >/dev/null
    while [ ! -f "$out" ]; do sleep 0.1; done
    end=$(date +%s.%N)
    echo "$parts parts ($per_task CPUs each): submission to merged image $(echo "$end - $start" | bc) s"
    for log in "$work/p$parts.farm/logs"/part-*.log; do
        echo "  $(basename "$log"): $(grep '^timings:' "$log")"
    done
    parts_list=("$work/p$parts.farm/parts"/part-*.exr)
    /usr/bin/time -f "  merge (again, by hand): %e s, peak memory %M KB" \
        "$snell" merge "${parts_list[@]}" -o "$work/remerge$parts.exr" >/dev/null 2>"$work/merge$parts.time" || true
    tail -n 1 "$work/merge$parts.time"
    echo "  part file size: $(stat -c %s "${parts_list[0]}") bytes"
done
rm -rf "$work"
