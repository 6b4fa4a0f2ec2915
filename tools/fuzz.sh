#!/usr/bin/env bash
# Builds snell's libFuzzer targets (the `fuzz` CMake preset: clang, AddressSanitizer and
# UndefinedBehaviorSanitizer over the whole library) and runs each on its corpus
# (docs/fuzzing.md).
#
#   tools/fuzz.sh [--time SECONDS | --runs N] [--shared] [TARGET...]
#
# TARGET is scene, gltf or film (default: all three). Each target runs for --time seconds
# (default 60) or, with --runs, for N executions. --shared adds the shared glTF sample
# assets (../shared/assets/gltf, made self-contained by tools/fuzz_corpus.py) to the gltf
# seeds. The committed seeds in tests/fuzz/corpus/<target> are only read; inputs libFuzzer
# finds interesting go to build/fuzz/corpus/<target>. A crash, sanitizer report, leak,
# timeout or out-of-memory is written to build/fuzz/findings/<target>/ and makes the
# script exit non-zero after the remaining targets have run.
set -euo pipefail
cd "$(dirname "$0")/.."

time=60
runs=""
shared=0
targets=()
while [ $# -gt 0 ]; do
    case "$1" in
        --time) time="$2"; shift 2 ;;
        --runs) runs="$2"; shift 2 ;;
        --shared) shared=1; shift ;;
        scene|gltf|film) targets+=("$1"); shift ;;
        *) echo "usage: tools/fuzz.sh [--time SECONDS | --runs N] [--shared] [scene|gltf|film...]" >&2
           exit 2 ;;
    esac
done
[ ${#targets[@]} -gt 0 ] || targets=(scene gltf film)

cmake --preset fuzz >/dev/null
cmake --build --preset fuzz -j "${FUZZ_BUILD_JOBS:-2}"

# Each input is held to 10 s and 2 GiB (a bigger single allocation counts as a finding);
# UBSan stops at the first report; leaks are findings too (libFuzzer's default).
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
failed=()
for target in "${targets[@]}"; do
    work="build/fuzz/corpus/$target"
    findings="build/fuzz/findings/$target"
    mkdir -p "$work" "$findings"
    seeds=("tests/fuzz/corpus/$target")
    [ -d "tests/fuzz/regressions/$target" ] && seeds+=("tests/fuzz/regressions/$target")
    if [ "$target" = gltf ] && [ "$shared" = 1 ]; then
        python3 tools/fuzz_corpus.py shared ../shared/assets/gltf build/fuzz/shared-gltf
        seeds+=(build/fuzz/shared-gltf)
    fi
    if [ -n "$runs" ]; then stop=(-runs="$runs"); else stop=(-max_total_time="$time"); fi
    log="build/fuzz/$target.log"
    echo "fuzz: $target (${stop[*]}), log $log"
    set +e
    "./build/fuzz/fuzz_$target" "${stop[@]}" -timeout=10 -rss_limit_mb=2048 \
        -malloc_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$findings/" \
        "$work" "${seeds[@]}" >"$log" 2>&1
    status=$?
    set -e
    executions=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
    seeded=$(sed -n 's/^#[0-9]*[[:space:]]*INITED.* corp: \([0-9]*\).*/\1/p' "$log" | tail -1)
    corpus=$(sed -n 's/^#[0-9]*[[:space:]]*DONE.* corp: \([0-9]*\).*/\1/p' "$log" | tail -1)
    if [ "$status" -ne 0 ]; then
        echo "fuzz: $target FAILED (exit $status) after ${executions:-?} executions:" >&2
        grep -E 'ERROR|SUMMARY|Test unit written|==[0-9]+==' "$log" | head -20 >&2
        failed+=("$target")
    else
        echo "fuzz: $target ok: ${executions:-?} executions, corpus ${seeded:-?} -> ${corpus:-?}" \
            "inputs, no finding"
    fi
done
if [ ${#failed[@]} -gt 0 ]; then
    echo "fuzz: findings in ${failed[*]} (see build/fuzz/findings/)" >&2
    exit 1
fi
