#!/usr/bin/env bash
# Every check of the workspace, in the order CI runs them. Installs what it needs on a fresh
# machine that has only rustup's stable toolchain. Ends with cargo's own test summaries.
set -euo pipefail
cd "$(dirname "$0")/.."

step() { printf '\n==> %s\n' "$*"; }

step "toolchain components"
rustup component add clippy rustfmt >/dev/null 2>&1 || true
rustup target add thumbv7em-none-eabihf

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
RUSTDOCFLAGS="-D warnings" cargo doc -p predict-core --no-deps

step "core without obvhs (the no_std BVH builder), on the host"
cargo test -p predict-core --no-default-features --features std

step "benchmarks compile"
cargo bench --workspace --no-run

step "tests"
cargo test --workspace --exclude predict-tests
# The end-to-end suites last (without doc tests: that crate has none), so the closing summary
# lines are theirs.
cargo test -p predict-tests --tests
