#!/usr/bin/env bash
# Compares predict-core at a base revision with the working tree's, both built into one harness
# (scripts/ab/main.rs) and timed in alternation in one process: on a noisy host this shows a
# few per cent that separate benchmark runs cannot. The harness is built twice, the second time
# with the two crates' slots swapped (a crate's place in the binary alone moves its speed by a
# few per cent); both ratios and their geometric mean are printed.
#
#   bash scripts/ab-bench.sh REV [MODE ROUNDS]...
#
# MODE is crowd, crowdstep, flock (CrowdUpdate's frame), seq, lift, cold, flat, stairs or frame (see scripts/ab/main.rs); by default
# "crowd 150 crowdstep 150 seq 80 lift 150". Work goes to ${AB_DIR:-/tmp/predict-ab}.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ $# -lt 1 ]; then
  sed -n '2,12p' "$0" >&2
  exit 2
fi
rev="$1"
shift
git rev-parse --verify -q "$rev^{commit}" >/dev/null || {
  echo "error: $rev is not a commit" >&2
  exit 2
}
[ $# -gt 0 ] || set -- crowd 150 crowdstep 150 seq 80 lift 150
if [ $(($# % 2)) -ne 0 ]; then
  echo "error: modes come in pairs: MODE ROUNDS" >&2
  exit 2
fi
root="$(pwd)"
dir="${AB_DIR:-/tmp/predict-ab}"
rm -rf "$dir"
mkdir -p "$dir/base" "$dir/tree" "$dir/h/src"

# A standalone copy of the crate (no workspace inheritance) named $2, from source tree $1.
manifest() {
  local dep
  {
    printf '[package]\nname = "%s"\nversion = "0.1.0"\nedition = "2024"\n\n' "$2"
    printf '[features]\ndefault = ["std", "obvhs"]\nstd = ["glam/std"]\n'
    printf 'libm = ["dep:libm", "glam/libm"]\nobvhs = ["std", "dep:obvhs"]\n'
    printf 'serde = []\ngltf = []\ninternals = []\n\n[dependencies]\n'
    for dep in glam libm obvhs; do
      line="$(grep -E "^$dep = " "$root/Cargo.toml")"
      spec="${line#*= }"
      case "$spec" in
      \{*) spec="${spec%\}}" ;;
      *) spec="{ version = $spec " ;;
      esac
      if [ "$dep" = glam ]; then
        printf '%s = %s}\n' "$dep" "$spec"
      else
        printf '%s = %s, optional = true }\n' "$dep" "${spec% }"
      fi
    done
  } >"$1/Cargo.toml"
}
git archive "$rev" crates/predict-core/src | tar -x -C "$dir/base" --strip-components=2
cp -r crates/predict-core/src "$dir/tree/src"
cp scripts/ab/main.rs "$dir/h/src/main.rs"
cp crates/predict-core/benches/common/workload.rs "$dir/h/src/workload.rs"
cp Cargo.lock "$dir/h/Cargo.lock"

build() { # slot a's source, slot b's source, output binary
  manifest "$dir/$1" predict-core-a
  manifest "$dir/$2" predict-core-b
  cat >"$dir/h/Cargo.toml" <<EOF
[package]
name = "predict-ab"
version = "0.1.0"
edition = "2024"

[dependencies]
glam = { version = "0.33", features = ["std"] }
a = { package = "predict-core-a", path = "../$1" }
b = { package = "predict-core-b", path = "../$2" }

[workspace]
EOF
  echo "building: a = $1, b = $2" >&2
  (cd "$dir/h" && CARGO_TARGET_DIR="$dir/target" cargo build --release -q)
  cp "$dir/target/release/predict-ab" "$3"
}
build base tree "$dir/base-tree"
build tree base "$dir/tree-base"

echo "b/a below is tree/base (the working tree against $rev); under 1: the tree is faster"
while [ $# -gt 0 ]; do
  mode="$1" rounds="$2"
  shift 2
  one="$("$dir/base-tree" "$mode" "$rounds")"
  two="$("$dir/tree-base" "$mode" "$rounds")"
  echo "  tree in slot b: $one"
  echo "  tree in slot a: $two"
  r1="$(grep -oE 'b/a [0-9.]+' <<<"$one" | cut -d' ' -f2)"
  r2="$(grep -oE 'b/a [0-9.]+' <<<"$two" | cut -d' ' -f2)"
  awk -v m="$mode" -v a="$r1" -v b="$r2" \
    'BEGIN { printf "%s: tree/base %.3f and %.3f, geometric mean %.3f\n", m, a, 1 / b, sqrt(a / b) }'
done
