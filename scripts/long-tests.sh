#!/usr/bin/env bash
# The long tests, in a release build: the 24-hour soaks (tests/soak.rs) and
# every fault for ten minutes (tests/safety.rs). `cargo test` ignores them,
# saying why; `.ci/run` names this script. About ten minutes on two cores.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo test --locked --release --test soak -- --ignored --nocapture
cargo test --locked --release --test safety every_fault_for_ten_minutes -- --ignored --nocapture
