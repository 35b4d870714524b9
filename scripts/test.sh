#!/usr/bin/env bash
# The whole test suite, as the README gives it. Installs what the tests need on a
# fresh Debian/Ubuntu machine (as root, or with sudo), then runs every test.
set -euo pipefail
cd "$(dirname "$0")/.."
if ! command -v cargo >/dev/null 2>&1; then
    echo "scripts/test.sh: cargo not found; install Rust (https://rustup.rs)" >&2
    exit 1
fi
# The screenshot tests render on Mesa's software Vulkan (lavapipe): no GPU and
# no display needed, only the driver.
if ! ls /usr/share/vulkan/icd.d/lvp_icd*.json >/dev/null 2>&1; then
    pkgs="mesa-vulkan-drivers libvulkan1 libegl1 libgl1-mesa-dri"
    sudo=""
    if [ "$(id -u)" != 0 ]; then
        if command -v sudo >/dev/null 2>&1; then sudo="sudo"; else
            echo "scripts/test.sh: Mesa's lavapipe is missing; install as root: apt-get install $pkgs" >&2
            exit 1
        fi
    fi
    echo "scripts/test.sh: installing Mesa's software Vulkan ($pkgs)" >&2
    export DEBIAN_FRONTEND=noninteractive
    $sudo apt-get update -qq || true
    $sudo apt-get install -y -qq --no-install-recommends $pkgs >/dev/null
fi
# Best-effort installs for tests that skip (and say so) without their tools:
# best_effort WHAT "COMMANDS" PACKAGES...
best_effort() {
    local what="$1" cmds="$2"
    shift 2
    local missing=0 c
    for c in $cmds; do command -v "$c" >/dev/null 2>&1 || missing=1; done
    # no commands named: the caller has found the package missing
    [ -z "$cmds" ] || [ "$missing" = 1 ] || return 0
    local sudo=""
    if [ "$(id -u)" != 0 ] && command -v sudo >/dev/null 2>&1; then sudo="sudo"; fi
    if [ "$(id -u)" = 0 ] || [ -n "$sudo" ]; then
        echo "scripts/test.sh: installing $* for the $what" >&2
        export DEBIAN_FRONTEND=noninteractive
        $sudo apt-get install -y -qq --no-install-recommends "$@" >/dev/null 2>&1 \
            || { $sudo apt-get update -qq && $sudo apt-get install -y -qq --no-install-recommends "$@" >/dev/null 2>&1; } \
            || echo "scripts/test.sh: $* could not be installed; the $what will be skipped" >&2
    fi
}
# The sweep's Slurm test runs a real one-node Slurm (tests/slurm.rs).
best_effort "job-array test" "sbatch munged" slurm-wlm munge
# The window test (tests/window_xvfb.rs) runs the real window under Xvfb and
# resizes, unmaps and maps it with xdotool.
best_effort "window tests" "Xvfb xdotool import" xvfb xdotool imagemagick
# The debrief report and the instructor console are opened in a real headless
# browser (tests/report.rs, tests/console_browser.rs).
best_effort "report browser test" "chromium" chromium
# The video tests (tests/video.rs) open the MP4 that ffmpeg writes, and the
# built-in animated PNG, with ffprobe: a decoder this project does not write with.
best_effort "video tests" "ffmpeg ffprobe" ffmpeg
# The FMU tests (tests/fmu.rs) load the FMI library into FMPy and OSP's
# libcosim (libcosimpy), both from the Python package index, in a venv.
cargo build --locked -p gangway-fmu
fmu_venv=target/fmu-venv
if ! "$fmu_venv/bin/python" -c "import fmpy, libcosimpy" >/dev/null 2>&1; then
    if command -v python3 >/dev/null 2>&1 && ! python3 -c "import ensurepip" >/dev/null 2>&1; then
        best_effort "FMU tests' venv" "" python3-venv
    fi
    echo "scripts/test.sh: making $fmu_venv with fmpy and libcosimpy for the FMU tests" >&2
    rm -rf "$fmu_venv"
    { python3 -m venv "$fmu_venv" && "$fmu_venv/bin/pip" install -q --disable-pip-version-check fmpy==0.3.32 libcosimpy==0.0.6; } \
        || { rm -rf "$fmu_venv"; echo "scripts/test.sh: the FMU tests' venv could not be made; they will be skipped" >&2; }
fi
# The training record's xAPI statements are judged by the Learning Locker
# project's validator, the npm package xapi-validation (tests/records.rs).
best_effort "xAPI validation test" "node npm" nodejs npm
xapi_node=target/xapi-node
if command -v npm >/dev/null 2>&1 && [ ! -d "$xapi_node/node_modules/xapi-validation" ]; then
    echo "scripts/test.sh: installing the npm package xapi-validation into $xapi_node" >&2
    mkdir -p "$xapi_node"
    [ -f "$xapi_node/package.json" ] || echo '{"name": "xapi-check", "private": true}' >"$xapi_node/package.json"
    (cd "$xapi_node" && npm install --no-audit --no-fund --silent xapi-validation@2.1.4) \
        || echo "scripts/test.sh: xapi-validation could not be installed; its test will fail in CI, and be skipped elsewhere" >&2
fi
# winit and Mesa warn without a runtime directory; give them a private one
if [ -z "${XDG_RUNTIME_DIR:-}" ]; then
    XDG_RUNTIME_DIR="$(mktemp -d)"
    chmod 700 "$XDG_RUNTIME_DIR"
    export XDG_RUNTIME_DIR
fi
cargo test --locked "$@"
# the FMI library's own tests (its entry points called as a master calls them)
if [ "$#" = 0 ]; then cargo test --locked -p gangway-fmu; fi
# The tests that need a tool are #[ignore]d in a plain `cargo test` (it says
# so, with the reason); here they run where the tool is. In CI (CI set) a
# missing tool fails the run; elsewhere it is reported as skipped.
# tool_tests WHAT "COMMANDS" CARGO-TEST-ARGS...
tool_tests() {
    local what="$1" cmds="$2" missing="" c
    shift 2
    for c in $cmds; do
        if [ "$c" = root ]; then
            [ "$(id -u)" = 0 ] || missing="$missing root"
        else
            command -v "$c" >/dev/null 2>&1 || missing="$missing $c"
        fi
    done
    if [ -n "$missing" ]; then
        if [ -n "${CI:-}" ]; then
            echo "scripts/test.sh: the $what needs$missing, which CI must have" >&2
            return 1
        fi
        echo "scripts/test.sh: SKIPPED the $what (missing:$missing)" >&2
        return 0
    fi
    cargo test --locked "$@" -- --ignored
}
# with arguments (a filter, one test file) only what was asked for runs
if [ "$#" = 0 ]; then
    tool_tests "job-array test" "sbatch slurmctld slurmd munged sinfo root" --test slurm
    tool_tests "window tests" "Xvfb xdotool import" --test window_xvfb
    tool_tests "report browser test" "chromium" --test report
    tool_tests "console browser test" "chromium" --test console_browser
    tool_tests "video tests (ffmpeg, ffprobe)" "ffmpeg ffprobe" --test video
    if [ -d "$xapi_node/node_modules/xapi-validation" ] || [ -n "${CI:-}" ]; then
        tool_tests "xAPI validation test" "node" --test records
    else
        echo "scripts/test.sh: SKIPPED the xAPI validation test (xapi-validation is not in $xapi_node)" >&2
    fi
    # a virtual joystick made with uinput: only where the kernel offers it
    # (reported skipped elsewhere, CI included: a CI machine may have none)
    if [ -w /dev/uinput ]; then
        cargo test --locked --test joystick_uinput -- --ignored
    else
        echo "scripts/test.sh: SKIPPED the uinput joystick test (no writable /dev/uinput on this machine)" >&2
    fi
    tool_tests "FMU tests (FMPy, OSP libcosim)" "$fmu_venv/bin/python $fmu_venv/bin/fmpy" --test fmu
    # The x86-64-v3 build (AVX2, the book's faster build): every built-in
    # scenario's trace and summary, bit for bit, as the portable build's
    # (tests/baseline.rs). Only on a CPU that runs it; reported skipped elsewhere.
    v3_flags="avx avx2 bmi1 bmi2 f16c fma abm movbe xsave"
    v3_missing=""
    for f in $v3_flags; do grep -qw "$f" /proc/cpuinfo 2>/dev/null || v3_missing="$v3_missing $f"; done
    # The search for the limits against the whole grid on the two built-in
    # sweeps (tests/sweep_search.rs: minutes of closed-loop runs, so a release
    # build of the core; the v3 build's where it runs, which gives the same
    # bits, so that one build serves both).
    if [ "$(uname -m)" != x86_64 ]; then
        echo "scripts/test.sh: SKIPPED the x86-64-v3 build's baseline test (not an x86-64 machine)" >&2
        cargo test --locked --release --no-default-features --test sweep_search -- --ignored
    elif [ -n "$v3_missing" ]; then
        echo "scripts/test.sh: SKIPPED the x86-64-v3 build's baseline test (this CPU lacks:$v3_missing)" >&2
        cargo test --locked --release --no-default-features --test sweep_search -- --ignored
    else
        RUSTFLAGS="-C target-cpu=x86-64-v3" CARGO_TARGET_DIR=target/x86-64-v3 \
            cargo test --locked --release --no-default-features --test baseline
        RUSTFLAGS="-C target-cpu=x86-64-v3" CARGO_TARGET_DIR=target/x86-64-v3 \
            cargo test --locked --release --no-default-features --test sweep_search -- --ignored
    fi
    # a timing test: alone on the machine, after the suite
    tool_tests "console load test" "" --test serve
fi
