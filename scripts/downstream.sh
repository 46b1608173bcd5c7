#!/usr/bin/env bash
# Builds and runs small programs that depend on predict-core and curve-bake as a new project
# does: in a temporary directory outside this workspace, without its Cargo.lock, resolved
# fresh. The crates are the ones `cargo package` makes (so a file missing from the package
# fails here too), taken by path. Four programs: predict-core with its default features, with
# `default-features = false, features = ["libm"]`, with `features = ["serde"]`, and curve-bake.
# Then, where rustup has it, the build with the declared rust-version; and the same programs
# after `cargo +nightly update -Z direct-minimal-versions`: the lowest versions our Cargo.toml
# files allow must build too.
#
# Usage: bash scripts/downstream.sh   (from anywhere; needs the nightly toolchain for the
# second resolution). Build products go to target/downstream.
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
cd "$repo"

work="$(mktemp -d "${TMPDIR:-/tmp}/predict-downstream.XXXXXX")"
[ -n "${KEEP_DOWNSTREAM:-}" ] || trap 'rm -rf "$work"' EXIT
export CARGO_TARGET_DIR="$repo/target/downstream"

echo "packaging predict-core and curve-bake"
cargo package -q -p predict-core -p curve-bake --no-verify --allow-dirty
mkdir -p "$work/crates"
version="$(cargo metadata --format-version 1 --no-deps \
  | sed -n 's/.*"name":"predict-core","version":"\([^"]*\)".*/\1/p')"
for crate in predict-core curve-bake; do
  tar -xzf "$CARGO_TARGET_DIR/package/$crate-$version.crate" -C "$work/crates"
  mv "$work/crates/$crate-$version" "$work/crates/$crate"
done
# A .crate keeps no modification times: without these, cargo would take the last run's build
# of the same path as up to date.
find "$work/crates" -type f -exec touch {} +

program() { # name, dependency lines
  mkdir -p "$work/$1/src"
  cp tests/downstream/common.rs "$work/$1/src/common.rs"
  cp "tests/downstream/${1//-/_}.rs" "$work/$1/src/main.rs"
  {
    printf '[package]\nname = "%s"\nversion = "0.0.0"\nedition = "2024"\npublish = false\n\n[dependencies]\n' "$1"
    printf '%s\n' "${@:2}"
  } >"$work/$1/Cargo.toml"
}
core='predict-core = { path = "../crates/predict-core"'
program core-default "$core }"
program core-libm "$core, default-features = false, features = [\"libm\"] }"
program core-serde "$core, features = [\"serde\"] }" 'serde_json = "1.0.140"'
program bake 'curve-bake = { path = "../crates/curve-bake" }' "$core }"
cat >"$work/Cargo.toml" <<TOML
[workspace]
resolver = "3"
members = ["crates/predict-core", "crates/curve-bake", "core-default", "core-libm", "core-serde", "bake"]

# curve-bake's packaged manifest asks for predict-core by version, as on crates.io.
[patch.crates-io]
predict-core = { path = "crates/predict-core" }
TOML

versions() { # the glam and obvhs versions resolved: `obvhs` may bring a glam of its own
  cargo tree -q -p predict-core -e normal --prefix none | grep -E '^(glam|obvhs|gltf) ' | sort -u | sed 's/^/  /'
}

run_all() {
  (
    cd "$work"
    cargo run -q -p core-default -- "$repo/assets/terrain/stairs_up_15cm.glb"
    cargo run -q -p core-libm
    cargo run -q -p core-serde -- "$repo/assets/character/baked/Walk_F.clip.json"
    cargo run -q -p bake -- "$repo/../shared/assets/mocap-bandai/walk_normal_001.bvh"
  )
}

echo "fresh resolution:"
(cd "$work" && cargo generate-lockfile -q && versions)
run_all

msrv="$(sed -n 's/^rust-version = "\(.*\)"/\1/p' Cargo.toml | head -n 1)"
if rustup run "$msrv" cargo --version >/dev/null 2>&1; then
  echo "the declared rust-version, $msrv:"
  (cd "$work" && cargo "+$msrv" build -q -p core-default -p core-libm -p core-serde -p bake)
else
  echo "(toolchain $msrv, the declared rust-version, not installed: not built with it)"
fi

echo "lowest versions our manifests allow (cargo +nightly update -Z direct-minimal-versions):"
(cd "$work" && cargo +nightly update -q -Z direct-minimal-versions && versions)
run_all
echo "downstream: every program built and ran with both resolutions"
