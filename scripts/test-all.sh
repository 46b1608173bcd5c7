#!/usr/bin/env bash
# Every check of the workspace, in the order CI runs them. Installs what it needs on a fresh
# machine that has only rustup: the toolchain rust-toolchain.toml names, lavapipe, Xvfb. Ends
# with cargo's own test summaries.
set -euo pipefail
cd "$(dirname "$0")/.."

step() { printf '\n==> %s\n' "$*"; }

step "toolchain: the one rust-toolchain.toml names, with its components and targets"
# Explicitly: rustup does not install it on first use where RUSTUP_AUTO_INSTALL=0.
rustup toolchain install
rustup component add clippy rustfmt >/dev/null 2>&1 || true
rustup target add thumbv7em-none-eabihf
rustc --version

step "system packages: lavapipe (Mesa's software Vulkan) and Xvfb for the viewer"
need=()
ls /usr/share/vulkan/icd.d/lvp_icd.*.json >/dev/null 2>&1 || need+=(mesa-vulkan-drivers)
command -v xvfb-run >/dev/null 2>&1 || need+=(xvfb xauth)
if [ ${#need[@]} -gt 0 ]; then
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${need[@]}" >/dev/null
fi
echo "lavapipe: $(ls /usr/share/vulkan/icd.d/lvp_icd.*.json); xvfb-run: $(command -v xvfb-run)"

step "shared assets"
if [ ! -d ../shared/assets ]; then
  echo "error: ../shared/assets is missing (the real characters and mocap the tests load)" >&2
  exit 1
fi

step "format"
cargo fmt --all -- --check

step "no_std core on thumbv7em-none-eabihf (libm, then libm + serde)"
cargo build -p predict-core --no-default-features --features libm --target thumbv7em-none-eabihf
cargo build -p predict-core --no-default-features --features libm,serde --target thumbv7em-none-eabihf

step "clippy, warnings denied"
cargo clippy --workspace --all-targets -- -D warnings

step "docs: every public item documented, no rustdoc warnings"
RUSTDOCFLAGS="-D warnings" cargo doc -p predict-core -p curve-bake -p predict-bevy --no-deps \
  --features predict-bevy/avian,predict-bevy/gizmos

step "core without obvhs (the no_std BVH builder), on the host"
cargo test -p predict-core --no-default-features --features std

step "benchmarks compile"
# The viewer has no benchmarks, and the Bevy plugin's is run by hand (BENCHMARKS.md): leaving
# them out saves release builds of wgpu, egui and Bevy.
cargo bench --workspace --exclude viewer --exclude predict-bevy --no-run

step "a new project's view: predict-core and curve-bake packaged, depended on from outside"
# Fresh resolutions (the newest versions, then the lowest our manifests allow) in a temporary
# directory without our Cargo.lock; see the script.
bash scripts/downstream.sh

step "build every test (one feature set for the whole workspace)"
cargo test --workspace --no-run

step "viewer: the windowed app under Xvfb for a few seconds (smoke test)"
# The binary the build above made for the viewer's CLI tests; it closes itself after
# --quit-after seconds and fails if the window, the wgpu surface or a frame fails.
timeout 120 xvfb-run -a -s "-screen 0 1280x800x24" target/debug/viewer --quit-after 4

step "the predict-core example (built with the tests above)"
target/debug/examples/walk | tail -n 3

step "tests"
# Last, so the closing lines are cargo's own test summaries.
cargo test --workspace
