#!/usr/bin/env bash
# Performance figures of the firmware-in-the-loop simulator, for CI logs and
# docs/performance.md: never a pass/fail verdict (the exit status is 0 unless the
# benchmark itself cannot run).
#   bench_report.sh BENCH_FIL [simulated seconds, default 3]
#
# 1. bench_fil on one thread and on two: simulated seconds per wall-clock second and per
#    CPU-second (wall-clock figures depend on the machine's load).
# 2. With valgrind: instructions per simulated second of the measured part
#    (bench_measured_run, after the 0.5 s boot), which do not depend on load.
set -uo pipefail
bench=${1:?usage: bench_report.sh BENCH_FIL [seconds]}
seconds=${2:-3}
echo "== bench_fil ${seconds} s, 1 thread"
"$bench" "$seconds" | grep -E 'real_time_factor|sim_s_per_cpu_s'
echo "== bench_fil ${seconds} s, 2 threads"
"$bench" "$seconds" --threads 2 | grep -E 'real_time_factor|sim_s_per_cpu_s|parallel_regions_per_sim_s'
if command -v valgrind >/dev/null 2>&1; then
    out=$(mktemp)
    valgrind --tool=callgrind --collect-atstart=no --toggle-collect='*bench_measured_run*' \
        --callgrind-out-file="$out" "$bench" 1 >/dev/null 2>&1
    ir=$(grep -E '^(summary|totals):' "$out" | head -1 | awk '{print $2}')
    rm -f "$out"
    echo "== instructions per simulated second (callgrind, bench_fil 1, measured part): ${ir:-unknown}"
else
    echo "== instructions: valgrind not installed"
fi
exit 0
