#!/usr/bin/env bash
# Runs every fuzz target (fuzz/README.md) for SECONDS each, JOBS at a time (one core each), on
# nightly with cargo-fuzz: new inputs go to WORK/<target>, seeded from fuzz/corpus/<target>;
# crashes, timeouts (over 2 s) and out-of-memory inputs (over 2 GiB) to WORK/artifacts/<target>
# (the run goes on past them). Prints one line per target: executions, coverage, corpus and
# what was found.
#
#   bash scripts/fuzz.sh [SECONDS (600)] [JOBS (2)] [TARGET...]
#
# WORK is $FUZZ_WORK or /tmp/predict-fuzz. Needs `cargo install cargo-fuzz`.
set -euo pipefail
cd "$(dirname "$0")/../fuzz"
secs="${1:-600}"
jobs="${2:-2}"
shift $(($# > 2 ? 2 : $#))
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(gltf_terrain gltf_animation bvh clip_json clip_binary mapping solver)
work="${FUZZ_WORK:-/tmp/predict-fuzz}"
mkdir -p "$work"
cargo +nightly fuzz build >/dev/null 2>&1 || cargo +nightly fuzz build

run_one() {
  local t="$1" dict=""
  case "$t" in
  clip_json | mapping) dict="-dict=dict/json.dict" ;;
  gltf_*) dict="-dict=dict/gltf.dict" ;;
  esac
  mkdir -p "$work/$t" "$work/artifacts/$t"
  cargo +nightly fuzz run "$t" "$work/$t" "corpus/$t" -- -max_total_time="$secs" -timeout=2 \
    -rss_limit_mb=2048 $dict -fork=1 -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1 \
    -artifact_prefix="$work/artifacts/$t/" >"$work/$t.log" 2>&1 || true
  # The last progress line: "#runs: cov: C ft: F corp: N ... oom/timeout/crash: a/b/c time: Ts".
  local last
  last="$(grep -E '^#[0-9]+: cov:' "$work/$t.log" | tail -n 1)"
  printf '%-15s %s; artifacts: %s\n' "$t" "$last" "$(ls "$work/artifacts/$t" | wc -l)"
}
export -f run_one
export work secs
printf '%s\n' "${targets[@]}" | xargs -P "$jobs" -I{} bash -c 'run_one {}'
