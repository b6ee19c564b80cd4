#!/usr/bin/env bash
# coldgas montecarlo as a whole process (issue 11): runs per second, per core, and the scaling from
# 1 to 2 threads and from 1 to 2 MPI processes, on the default mission (1000 corrections a run)
# with the dispersions of scenarios/montecarlo.toml; summary and /runs/ written (-o).
#   bench/montecarlo_bench.sh [BUILD_DIR] [RUNS]       (default build/, 10000 runs)
# Goal (issue 11): 10^4 runs within 20 s on the 2-core CI machine. Each configuration runs once
# (a Monte Carlo of 10^4 runs is its own average); wall time from the command's own report, CPU
# time (user + system of the process tree) from bash's `times`.
#
# Issue 24 (goal: 2000 runs/s of scenarios/montecarlo.toml on 2 threads), 4000 runs, the machine
# at a load of ~8 (the 2 threads got ~1 core: wall time no measure): CPU 8.05 s on main (bc420c7,
# 2.0 ms a run, ~990 runs/s on 2 free cores), 2.95 s on this branch (0.74 ms a run, ~2700 runs/s
# on 2 free cores): the one-step phase of sim/ode_integrator (9.0 k instructions a correction,
# was 22.4 k); a run's set-up (draw, scenario copy, recorder) is 0.4 % of its instructions
# (callgrind: RunOne 993.8 M, its replay 989.9 M for 100 runs).
#
# Issue 24, the pessimistic physics (goal: 100 runs/s on 2 threads): add
#   --set gas.model=reference --set feed_line.regulator=isenthalpic --set simulation.mass_flow=stagnation
#   --set tank.heat_transfer=wall [--set gas.reference_evaluation=tabulated]
# Callgrind (--runs 4 --threads 1, RunOne inclusive / 4): main d2d8335 598 M instructions a run
# (76 % in the isenthalpic outlet's 2-D Newton, 2.3 Helmholtz evaluations a right-hand side, plus
# the tank's 0.8; ~49 right-hand sides a correction; the film 3 %, the rests' closed forms 3 %).
# Bit for bit (compare_builds): the Newton's state without the entropy's logarithms 575 M; the
# residual sums two at a time in SSE2 lanes 548 M. gas.reference_evaluation = "tabulated": 150 M
# (4.0x fewer than main; the table's set-up 4.2 M of it). 300 runs on 1 thread at a load of ~9 on
# the 2 cores: CPU 12.5 s direct, 4.6 s tabulated (15 ms a run: ~130 runs/s on 2 free cores; wall
# time no measure at that load). The statistics of those 300 runs: corrections_supported
# identical (mean 973.90, p05 950, 17 supported), end pressure, residual gas and correction error
# within 1.4e-8 relative. On 2 threads at a load of ~4.2 (others' jobs on the 2 cores): direct 26
# runs/s (100 runs), tabulated 70 runs/s (1000 runs in 14.3 s wall, 14.35 s CPU: 14 ms of CPU a
# run, ~140 runs/s if the 2 cores were free).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
runs=${2:-10000}
coldgas="$build/tools/coldgas"
[[ -x "$coldgas" ]] || { echo "montecarlo_bench: no $coldgas; build it first" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# name | processes | threads
configs=("1 process x 1 thread|1|1" "1 process x 2 threads|1|2")
if command -v mpirun >/dev/null && "$coldgas" --help 2>&1 | grep -q montecarlo; then
  configs+=("2 processes x 1 thread|2|1")
fi

printf '%-24s %10s %10s %12s %16s\n' configuration wall_s cpu_s runs_per_s runs_per_s_core
declare -A wall
for entry in "${configs[@]}"; do
  IFS='|' read -r name processes threads <<<"$entry"
  command=("$coldgas" montecarlo scenarios/montecarlo.toml --runs "$runs" --seed 1 --threads "$threads"
           --no-progress --json -o "$work/mc.h5")
  if (( processes > 1 )); then
    command=(mpirun --allow-run-as-root --oversubscribe -n "$processes" "${command[@]}")
  fi
  before=$(awk '{print $14 + $15 + $16 + $17}' /proc/$$/stat)
  "${command[@]}" >"$work/out.json" 2>"$work/err.txt" || { cat "$work/err.txt" >&2; exit 1; }
  after=$(awk '{print $14 + $15 + $16 + $17}' /proc/$$/stat)
  ticks=$(getconf CLK_TCK)
  cpu=$(awk -v a="$before" -v b="$after" -v t="$ticks" 'BEGIN {printf "%.2f", (b - a) / t}')
  w=$(/usr/bin/python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["wall_time_s"])' "$work/out.json")
  wall[$name]=$w
  cores=$(( processes * threads ))
  awk -v n="$name" -v w="$w" -v c="$cpu" -v r="$runs" -v k="$cores" \
    'BEGIN {printf "%-24s %10.2f %10s %12.0f %16.0f\n", n, w, c, r / w, r / w / k}'
done
base=${wall["1 process x 1 thread"]}
for name in "1 process x 2 threads" "2 processes x 1 thread"; do
  [[ -n "${wall[$name]:-}" ]] || continue
  awk -v n="$name" -v b="$base" -v w="${wall[$name]}" 'BEGIN {printf "scaling, %s: %.2fx the runs/s of 1 x 1\n", n, b / w}'
done
