#!/usr/bin/env bash
# coldgas as a whole process (issue 7, section 4): what a user waits for, start to exit.
#   bench/process_bench.sh [BUILD_DIR] [RUNS]      (default build/, 30 runs)
# Measures with hyperfine (Debian package hyperfine), each command after warm-up runs:
#   --version                    the floor: loading the shared libraries, nothing else
#   simulate default             the sizing and the replay of the default mission (1000 corrections)
#   simulate default -o          the same writing the result file        goal: within 20 ms
#   simulate 10^5 corrections    without and with -o: the cost per correction with the file
#                                written ("the ledger")                  goal: within 3 us per correction
# and, per command, page faults (perf stat, where there is perf), the shared libraries loaded and
# the dynamic loader's own time (LD_DEBUG=statistics). Prints the mean and the minimum of the wall
# time and the mean CPU time (user + system): on a busy machine the minimum and the CPU time are
# the better estimates of the cost itself.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
runs=${2:-30}
coldgas="$build/tools/coldgas"
scenario=scenarios/default.toml
[[ -x "$coldgas" ]] || { echo "process_bench: no $coldgas; build it first" >&2; exit 2; }
command -v hyperfine >/dev/null || { echo "process_bench: needs hyperfine (apt-get install hyperfine)" >&2; exit 2; }

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
corrections=100000
long="--set mission.corrections=$corrections --set mission.duration_days=36525"

# name | command (run from $work)
commands=(
  "version|$coldgas --version"
  "simulate|$coldgas simulate $scenario -q"
  "simulate -o|$coldgas simulate $scenario -o $work/run.h5 -q"
  "1e5 simulate|$coldgas simulate $scenario $long -q"
  "1e5 simulate -o|$coldgas simulate $scenario $long -o $work/long.h5 -q"
)

declare -A mean min cpu
for entry in "${commands[@]}"; do
  name=${entry%%|*}
  cmd=${entry#*|}
  count=$runs
  [[ $name == 1e5* ]] && count=$(( runs < 5 ? runs : 5 ))
  hyperfine -N --warmup 2 --runs "$count" --export-json "$work/h.json" "$cmd" >/dev/null 2>&1
  read -r m n c < <(/usr/bin/python3 -c "import json; r=json.load(open('$work/h.json'))['results'][0]; print(r['mean']*1e3, r['min']*1e3, (r['user']+r['system'])*1e3)")
  mean[$name]=$m
  min[$name]=$n
  cpu[$name]=$c
done

faults() {
  if command -v perf >/dev/null && perf stat -e page-faults true >/dev/null 2>&1; then
    perf stat -x, -e page-faults "$@" 2>&1 >/dev/null | awk -F, '/page-faults/ {print $1}'
  else
    echo "?"
  fi
}

echo "coldgas as a process: $coldgas, $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
printf '  %-18s %10s %10s %13s %12s\n' "command" "mean ms" "min ms" "CPU ms (mean)" "page faults"
for entry in "${commands[@]}"; do
  name=${entry%%|*}
  cmd=${entry#*|}
  # shellcheck disable=SC2086  # the command is words
  printf '  %-18s %10.1f %10.1f %13.1f %12s\n' "$name" "${mean[$name]}" "${min[$name]}" "${cpu[$name]}" "$(faults $cmd)"
done
per_correction() { /usr/bin/python3 -c "print('%.2f' % (($1) * 1e3 / $corrections))"; }
echo "  per correction at 1e5 with -o: $(per_correction "${mean['1e5 simulate -o']}") us mean," \
     "$(per_correction "${min['1e5 simulate -o']}") us min (goal 3 us); the replay alone" \
     "$(per_correction "${min['1e5 simulate']}") us min"
printf '  default simulate -o: %.1f ms mean, %.1f ms min (goal 20 ms)\n' "${mean['simulate -o']}" "${min['simulate -o']}"
libraries=$(ldd "$coldgas" | grep -c '=>' || true)
loader=$(LD_DEBUG=statistics "$coldgas" --version 2>&1 >/dev/null | awk '/total startup time in dynamic loader/ {print $(NF-1)}' | head -1)
echo "  shared libraries loaded: $libraries; dynamic loader: $loader cycles before main"
