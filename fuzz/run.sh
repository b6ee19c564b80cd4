#!/usr/bin/env bash
# Runs every libFuzzer harness of fuzz/ for a while, side by side, and fails on any finding: a
# crash, an uncaught exception, a leak, a sanitizer report, an input slower than 30 s.
#   fuzz/run.sh BUILD_DIR [SECONDS]     (SECONDS: each harness, default 60)
# BUILD_DIR is a COLDGAS_FUZZ=ON build (fuzz/README.md). The corpora grow in BUILD_DIR/fuzz/corpus/,
# seeded from the scenarios and fuzz/corpus/; a failing input is saved in BUILD_DIR/fuzz/artifacts/
# and its report printed. One line per harness: executions, coverage (edges, features), corpus.
set -uo pipefail
cd "$(dirname "$0")/.."
build=${1:?usage: fuzz/run.sh BUILD_DIR [SECONDS]}
seconds=${2:-60}
work="$build/fuzz"

# harness and its seed directories (read-only; new inputs go to the harness's own corpus)
declare -A seeds=(
  [scenario_fuzzer]="scenarios fuzz/corpus/scenario"
  [set_fuzzer]="fuzz/corpus/set"
  [vary_fuzzer]="fuzz/corpus/vary"
)
declare -A dictionary=(
  [scenario_fuzzer]=fuzz/toml.dict
  [set_fuzzer]=fuzz/keys.dict
  [vary_fuzzer]=fuzz/keys.dict
)
harnesses=(scenario_fuzzer set_fuzzer vary_fuzzer)

declare -A pid
for name in "${harnesses[@]}"; do
  binary="$work/$name"
  if [[ ! -x "$binary" ]]; then
    echo "fuzz: $binary is missing; build it with: cmake --build $build --target ${harnesses[*]}" >&2
    exit 2
  fi
  mkdir -p "$work/corpus/$name" "$work/artifacts"
  # shellcheck disable=SC2086  # the seed list is words
  "$binary" -max_total_time="$seconds" -timeout=30 -rss_limit_mb=2048 -print_final_stats=1 \
    -dict="${dictionary[$name]}" -artifact_prefix="$work/artifacts/$name-" \
    "$work/corpus/$name" ${seeds[$name]} >"$work/$name.log" 2>&1 &
  pid[$name]=$!
done

failed=0
for name in "${harnesses[@]}"; do
  wait "${pid[$name]}"
  status=$?
  log="$work/$name.log"
  runs=$(grep -oE '^stat::number_of_executed_units: [0-9]+' "$log" | grep -oE '[0-9]+$' || echo '?')
  last=$(grep -E '^#[0-9]+' "$log" | tail -1)
  cov=$(grep -oE 'cov: [0-9]+' <<<"$last" | grep -oE '[0-9]+' || echo '?')
  ft=$(grep -oE 'ft: [0-9]+' <<<"$last" | grep -oE '[0-9]+' || echo '?')
  corp=$(grep -oE 'corp: [0-9]+' <<<"$last" | grep -oE '[0-9]+' || echo '?')
  rate='?'
  [[ "$runs" =~ ^[0-9]+$ ]] && rate=$(( runs / seconds ))
  verdict=OK
  if (( status != 0 )); then
    verdict="FAILED (exit $status)"
    failed=$(( failed + 1 ))
  fi
  echo "fuzz $name: ${seconds} s, $runs executions ($rate/s), coverage $cov edges, $ft features, corpus $corp: $verdict"
  if (( status != 0 )); then
    echo "---- $log (the end; the failing input is in $work/artifacts/)"
    grep -vE '^#[0-9]+' "$log" | tail -60
    echo "----"
  fi
done
echo "fuzz: ${#harnesses[@]} harnesses, $failed failed"
exit $(( failed > 0 ))
