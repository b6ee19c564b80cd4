#!/bin/bash
# The Monte Carlo benchmark: runs of the default mission (scenarios/montecarlo.toml, 1000
# corrections each, /runs/ and /summary/ written) on 1 process x 1 thread, 1 x 2 threads and, when
# built with MPI, 2 processes x 1 thread. Prints wall time, CPU time (user + sys of the processes),
# runs per second, runs per CPU-second per core, and the 1 -> 2 scaling. On a shared machine the
# wall time depends on the load (printed): the CPU time does not.
#   tools/bench_montecarlo.sh [BUILD_DIR] [RUNS]     (default: build 2000)
set -euo pipefail
build=${1:-build}
runs=${2:-2000}
coldgas="$build/tools/coldgas"
scenario="$(dirname "$0")/../scenarios/montecarlo.toml"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg), $(nproc) cores, $runs runs"
measure() {  # name command...
  local name=$1; shift
  /usr/bin/time -f "%e %U %S" -o "$out/time" "$@" --runs "$runs" --no-progress -q -o "$out/mc.h5" \
    "$scenario" > /dev/null
  read -r wall user sys < "$out/time"
  awk -v n="$name" -v r="$runs" -v w="$wall" -v u="$user" -v s="$sys" 'BEGIN {
    printf "%-24s wall %7.2f s  cpu %7.2f s  %8.1f runs/s  %8.1f runs per cpu-s\n", n, w, u + s, r / w, r / (u + s) }'
  echo "$wall" > "$out/wall_$name"
}
measure "1 process x 1 thread" "$coldgas" montecarlo --threads 1
measure "1 process x 2 threads" "$coldgas" montecarlo --threads 2
if command -v mpirun > /dev/null && "$coldgas" montecarlo --help > /dev/null; then
  measure "2 processes x 1 thread" mpirun --allow-run-as-root --oversubscribe -n 2 "$coldgas" montecarlo --threads 1
  awk -v a="$(cat "$out/wall_1 process x 1 thread")" -v b="$(cat "$out/wall_2 processes x 1 thread")" \
    'BEGIN { printf "1 -> 2 processes: speed-up %.2f (wall)\n", a / b }'
fi
awk -v a="$(cat "$out/wall_1 process x 1 thread")" -v b="$(cat "$out/wall_1 process x 2 threads")" \
  'BEGIN { printf "1 -> 2 threads: speed-up %.2f (wall)\n", a / b }'
