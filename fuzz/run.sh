#!/usr/bin/env bash
# Runs every libFuzzer harness of fuzz/ side by side, and fails on any finding: a crash, an
# uncaught exception, a leak, a sanitizer report, an input slower than 30 s.
#   fuzz/run.sh BUILD_DIR [SECONDS]       explore: random seeds, SECONDS each (default 60)
#   fuzz/run.sh BUILD_DIR --reproducible  CI: seed 1 and a fixed number of executions each
#                                          (below), so that a run gives the same inputs every time:
#                                          a CI failure is caused by the commit and reproduces with
#                                          the same command. Capped at 180 s each.
#   fuzz/run.sh BUILD_DIR --grow          after an exploring run: the inputs of BUILD_DIR's corpora
#                                          that reach coverage the committed seeds do not, added to
#                                          fuzz/grown/ (libFuzzer's -merge=1), for the next commit.
# BUILD_DIR is a COLDGAS_FUZZ=ON build (fuzz/README.md). The corpora grow in BUILD_DIR/fuzz/corpus/,
# seeded from the scenarios and fuzz/corpus/; a failing input is saved in BUILD_DIR/fuzz/artifacts/
# and its report printed. One line per harness: executions, coverage (edges, features), corpus.
# A reproducible run starts from the committed seeds alone (its BUILD_DIR corpus is emptied first).
set -uo pipefail
cd "$(dirname "$0")/.."
build=${1:?usage: fuzz/run.sh BUILD_DIR [SECONDS | --reproducible]}
mode=${2:-60}
work="$build/fuzz"
# The new executions of each harness in a reproducible run, after it has run every seed once: the
# committed seeds of fuzz/corpus/ and what earlier runs grew, fuzz/grown/, so a run starts at the
# coverage those reached and spends its executions beyond it (fuzz/README.md has what it costs
# and reaches against the 25000, 5000, 16000, 8000 and 3000 executions from the hand-written seeds
# alone that CI ran before: 93 s of CPU, ending below the coverage the grown seeds give at once).
declare -A new_executions=([scenario_fuzzer]=2500 [set_fuzzer]=600 [vary_fuzzer]=500 [blowdown_fuzzer]=1000
                           [free_fuzzer]=400)
declare -A reproducible_runs
if [[ "$mode" == --reproducible || "$mode" == --grow ]]; then
  seconds=180
else
  seconds=$mode
  [[ "$seconds" =~ ^[0-9]+$ ]] || { echo "fuzz: SECONDS must be a whole number, or --reproducible: $mode" >&2; exit 2; }
fi

# harness and its seed directories (read-only; new inputs go to the harness's own corpus)
declare -A seeds=(
  [scenario_fuzzer]="scenarios fuzz/corpus/scenario"
  [set_fuzzer]="fuzz/corpus/set"
  [vary_fuzzer]="fuzz/corpus/vary"
  [blowdown_fuzzer]="scenarios/validation fuzz/corpus/blowdown"
  [free_fuzzer]="fuzz/corpus/free"
)
declare -A dictionary=(
  [scenario_fuzzer]=fuzz/toml.dict
  [set_fuzzer]=fuzz/keys.dict
  [vary_fuzzer]=fuzz/keys.dict
  [blowdown_fuzzer]=fuzz/toml.dict
  [free_fuzzer]=fuzz/keys.dict
)
harnesses=(scenario_fuzzer set_fuzzer vary_fuzzer blowdown_fuzzer free_fuzzer)
# The inputs earlier runs found that reach coverage the hand-written seeds do not (fuzz/run.sh --grow),
# seeds too, read-only like them.
for name in "${harnesses[@]}"; do
  seeds[$name]+=" fuzz/grown/$name"
done

if [[ "$mode" == --grow ]]; then
  # libFuzzer's -merge=1 into a folder that holds copies of every seed: what it adds there is what
  # reaches coverage the seeds do not; that goes into fuzz/grown/ under libFuzzer's own names (the
  # input's SHA-1).
  for name in "${harnesses[@]}"; do
    [[ -d "$work/corpus/$name" ]] || { echo "fuzz: no corpus $work/corpus/$name: run fuzz/run.sh $build SECONDS first" >&2; exit 2; }
    merged=$(mktemp -d)
    # shellcheck disable=SC2086  # the seed list is words
    find ${seeds[$name]} -type f 2>/dev/null | while read -r file; do cp "$file" "$merged/seed_${file//\//_}"; done
    before=$(find "$merged" -type f | wc -l)
    "$work/$name" -merge=1 -timeout=30 -rss_limit_mb=2048 "$merged" "$work/corpus/$name" >"$work/$name.merge.log" 2>&1 \
      || { echo "fuzz: merging $name failed: $work/$name.merge.log" >&2; rm -rf "$merged"; exit 1; }
    mkdir -p "fuzz/grown/$name"
    find "$merged" -type f ! -name 'seed_*' -exec cp {} "fuzz/grown/$name/" \;
    echo "fuzz $name: $(( $(find "$merged" -type f | wc -l) - before )) inputs added to fuzz/grown/$name"
    rm -rf "$merged"
  done
  exit 0
fi

declare -A pid
for name in "${harnesses[@]}"; do
  binary="$work/$name"
  if [[ ! -x "$binary" ]]; then
    echo "fuzz: $binary is missing; build it with: cmake --build $build --target fuzzers" >&2
    exit 2
  fi
  bounds=(-max_total_time="$seconds")
  launcher=()
  if [[ "$mode" == --reproducible ]]; then
    rm -rf "${work:?}/corpus/$name"
    # shellcheck disable=SC2086  # the seed list is words
    reproducible_runs[$name]=$(( $(find ${seeds[$name]} -type f | wc -l) + new_executions[$name] ))
    # -reload=0: no re-reading of the corpus on a timer. Address-space randomisation changes the
    # values the comparison tracing feeds back (pointers), so it is switched off where the machine
    # allows it (setarch -R); measured: with it two runs end on the same corpus, without it not.
    bounds+=(-seed=1 -runs="${reproducible_runs[$name]}" -reload=0)
    if setarch "$(uname -m)" -R true 2>/dev/null; then launcher=(setarch "$(uname -m)" -R); fi
  fi
  mkdir -p "$work/corpus/$name" "$work/artifacts"
  # shellcheck disable=SC2086  # the seed list is words
  "${launcher[@]}" "$binary" "${bounds[@]}" -timeout=30 -rss_limit_mb=2048 -print_final_stats=1 \
    -dict="${dictionary[$name]}" -artifact_prefix="$work/artifacts/$name-" \
    "$work/corpus/$name" ${seeds[$name]} >"$work/$name.log" 2>&1 &
  pid[$name]=$!
done

failed=0
capped=0
for name in "${harnesses[@]}"; do
  wait "${pid[$name]}"
  status=$?
  log="$work/$name.log"
  runs=$(grep -oE '^stat::number_of_executed_units: [0-9]+' "$log" | grep -oE '[0-9]+$' || echo '?')
  last=$(grep -E '^#[0-9]+' "$log" | tail -1)
  cov=$(grep -oE 'cov: [0-9]+' <<<"$last" | grep -oE '[0-9]+' || echo '?')
  ft=$(grep -oE 'ft: [0-9]+' <<<"$last" | grep -oE '[0-9]+' || echo '?')
  corp=$(grep -oE 'corp: [0-9]+' <<<"$last" | grep -oE '[0-9]+' || echo '?')
  took=$seconds  # libFuzzer's own "Done N runs in S second(s)" when it stopped at -runs
  done_line=$(grep -oE '^Done [0-9]+ runs in [0-9]+ second' "$log" | grep -oE '[0-9]+ second' | grep -oE '[0-9]+' || true)
  [[ -n "$done_line" ]] && took=$(( done_line > 0 ? done_line : 1 ))
  rate='?'
  [[ "$runs" =~ ^[0-9]+$ ]] && rate=$(( runs / took ))
  verdict=OK
  if (( status != 0 )); then
    verdict="FAILED (exit $status)"
    failed=$(( failed + 1 ))
  elif [[ "$mode" == --reproducible && "$runs" =~ ^[0-9]+$ ]] && (( runs < ${reproducible_runs[$name]} )); then
    # The 180 s cap ended it before its fixed executions (a loaded machine): no finding, but not the
    # reproducible run either; said, not failed (the commit is not at fault).
    verdict="OK, but capped at ${seconds} s: $runs of ${reproducible_runs[$name]} executions (not the reproducible run)"
    capped=$(( capped + 1 ))
  fi
  echo "fuzz $name: ${took} s, $runs executions ($rate/s), coverage $cov edges, $ft features, corpus $corp: $verdict"
  if (( status != 0 )); then
    echo "---- $log (the end; the failing input is in $work/artifacts/)"
    grep -vE '^#[0-9]+' "$log" | tail -60
    echo "----"
  fi
done
seed_note=""
if [[ "$mode" == --reproducible ]]; then
  seed_note=" (reproducible: seed 1, fixed executions"
  if setarch "$(uname -m)" -R true 2>/dev/null; then seed_note+=", no address randomisation)"
  else seed_note+="; this machine refuses setarch -R, so not bit for bit)"; fi
fi
(( capped > 0 )) && seed_note+="; $capped stopped at the time cap before their executions"
echo "fuzz: ${#harnesses[@]} harnesses, $failed failed$seed_note"
exit $(( failed > 0 ))
