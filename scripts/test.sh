#!/usr/bin/env bash
# The whole test suite, as the README gives it. Installs what the tests need on a
# fresh Debian machine (run as root there), then runs every test.
set -euo pipefail
cd "$(dirname "$0")/.."
# The simulation core needs no system packages: the Rust toolchain is enough.
if ! command -v cargo >/dev/null 2>&1; then
    echo "scripts/test.sh: cargo not found; install Rust (https://rustup.rs)" >&2
    exit 1
fi
cargo test --locked "$@"
