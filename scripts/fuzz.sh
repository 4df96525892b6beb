#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/) with clang, AddressSanitizer and
# UndefinedBehaviorSanitizer in build/fuzz, seeds each from the bundled files
# and runs it. A crash, a sanitizer report, a leak of control (an input slower
# than 10 s: a hang) or an allocation above 2 GB is a finding: the input is kept
# in build/fuzz/findings/<target>/ and the script fails.
#
#   scripts/fuzz.sh [SECONDS_PER_TARGET] [TARGET ...]     (default 30 s, every target)
#   scripts/fuzz.sh --runs N [TARGET ...]                   (N executions each instead)
#   scripts/fuzz.sh --build DIR ...                          (build there, not in build/fuzz)
#
# Two runs at once are safe for different targets: each target has its own seeds,
# corpus and findings. (Start the second after the first has built.)
#
# Prints, per target, the executions, the corpus size and the coverage
# libFuzzer reports. Needs clang (apt: clang) and the main build's thorlx-sim
# (for an LCM log to seed the stream decoder), built first by scripts/test.sh.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
limit=(-max_total_time=30)
build="$root/build/fuzz"
if [[ "${1:-}" == "--build" ]]; then build="$2"; shift 2; fi
if [[ "${1:-}" == "--runs" ]]; then limit=(-runs="$2"); shift 2
elif [[ "${1:-}" =~ ^[0-9]+$ ]]; then limit=(-max_total_time="$1"); shift; fi
targets=("$@")
[[ ${#targets[@]} -eq 0 ]] && targets=(fuzz_model_file fuzz_scenario_file fuzz_channel_files fuzz_lcm_decoder fuzz_c_abi)
command -v clang++ >/dev/null || { echo "fuzz.sh: needs clang++ (apt-get install clang)" >&2; exit 2; }

simbody_prefix="${THORLX_SIMBODY_PREFIX:-$HOME/.cache/thorlx/simbody-release}"
if [[ ! -f "$build/CMakeCache.txt" ]]; then
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
        -DCMAKE_C_COMPILER=clang -DTHORLX_SANITIZE=address,undefined -DTHORLX_FUZZ=ON -DTHORLX_BUILD_TESTS=OFF \
        -DTHORLX_BUILD_APPS=OFF -DTHORLX_SIMBODY=release -DTHORLX_SIMBODY_PREFIX="$simbody_prefix" >/dev/null
fi
cmake --build "$build" -j2 --target "${targets[@]}"

# Seeds: the bundled files each reader reads, each target's in a folder of its own.
seeds="$build/seeds"
sim="$root/build/release/apps/thorlx-sim"
seed() {
  local t="$1" d="$seeds/$1"
  rm -rf "$d" && mkdir -p "$d"
  case "$t" in
    fuzz_model_file) cp "$root"/models/*.urdf "$d/" ;;
    fuzz_scenario_file) cp "$root"/data/scenarios/*.json "$d/" ;;
    fuzz_channel_files)
      cp "$root"/data/channels/*.csv "$d/" 2>/dev/null || true
      for m in "$root"/data/measurements/*/ "$root"/data/measurements/lab/*/; do
        [[ -d "$m/Channel" ]] || continue  # lab/ holds sets, it is none
        local n first
        n="$(basename "$m")"
        first="$(ls "$m/Channel" | head -1)"
        { cat "$m/$n.mme"; printf '\0'; cat "$m/Channel/$first"; } > "$d/$n.mme+channel"
      done
      # The head of a simulated channel file: the whole one (0.7 MB) would make
      # every execution slow, and -max_len cuts longer inputs anyway.
      if [[ -x "$sim" ]]; then
        "$sim" "$root/data/scenarios/heel1.json" --out "$build/seed-run-$t" --quiet >/dev/null 2>&1 || true
        head -c 6000 "$build/seed-run-$t/channels.csv" > "$d/heel1_channels_head.csv" 2>/dev/null || true
      fi ;;
    fuzz_lcm_decoder)
      if [[ -x "$sim" ]]; then
        rm -rf "$build/seed-run-$t"
        "$sim" "$root/data/scenarios/heel1.json" --out "$build/seed-run-$t" --quiet --lcm-every 50 \
               --lcm "file://$d/heel1.lcmlog?mode=w" >/dev/null 2>&1 || true
      fi ;;
    fuzz_c_abi)
      printf '\x05\x06\x00\x00\x00\x00\x00\x00\x50\x3f\x0b' > "$d/init_advance_samples"
      printf '\x01\x00\x00\x00\x00\x00\x88\xc3\x40\x05\x06\x00\x00\x00\x00\x00\x00\x50\x3f\x0c\x0d\x0f\x10' > "$d/rate_init_state" ;;
  esac
}
# Longest input per target: channel files and logs are cut to 16 kB (a
# reader's paths are all reached well within that; longer only costs time).
max_len() { case "$1" in fuzz_channel_files|fuzz_lcm_decoder) echo 16384 ;; *) echo 0 ;; esac; }

export ASAN_OPTIONS=detect_leaks=0:abort_on_error=0:halt_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
status=0
for t in "${targets[@]}"; do
  seed "$t"
  corpus="$build/corpus/$t"
  findings="$build/findings/$t"
  mkdir -p "$corpus" "$findings"
  log="$build/$t.log"
  if "$build/fuzz/$t" "$corpus" "$seeds/$t" "${limit[@]}" -max_len="$(max_len "$t")" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=2048 \
       -artifact_prefix="$findings/" -print_final_stats=1 >"$log" 2>&1; then
    verdict=clean
  else
    verdict="FINDING (see $log, input in $findings/)"
    status=1
  fi
  runs="$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo '?')"
  secs="$(grep -o 'Done [0-9]* runs in [0-9]* second' "$log" | grep -o 'in [0-9]*' | grep -o '[0-9]*' || echo '?')"
  cov="$(grep -o 'cov: [0-9]*' "$log" | tail -1 | grep -o '[0-9]*' || echo '?')"
  files="$(ls "$corpus" | wc -l)"
  printf '%-20s %s: %s executions in %s s, corpus %s files, coverage %s edges\n' "$t" "$verdict" "$runs" "$secs" "$files" "$cov"
done
exit $status
