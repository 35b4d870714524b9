#!/usr/bin/env bash
# The BEM pass: the committed RAO table (assets/vessel/rao.toml) is the one
# scripts/bem_rao.py writes with Capytaine from the committed hull and mass
# file. Installs Capytaine (pinned) in a venv under target/, runs the script
# into a temporary file and compares the two: every amplitude within 1e-4 of
# its DOF's largest, every phase within 0.1 deg where the amplitude is over
# 1 % of that largest. In CI (CI set) a Capytaine that cannot be installed
# fails the pass; elsewhere it is reported as skipped.
set -euo pipefail
cd "$(dirname "$0")/.."
venv=target/bem-venv
if ! "$venv/bin/python" -c "import capytaine" >/dev/null 2>&1; then
    echo "scripts/bem-check.sh: installing capytaine==3.0.0 into $venv" >&2
    if ! { python3 -m venv "$venv" && "$venv/bin/pip" install -q capytaine==3.0.0; } >/dev/null 2>&1; then
        if [ -n "${CI:-}" ]; then
            echo "scripts/bem-check.sh: Capytaine could not be installed, which CI must have" >&2
            exit 1
        fi
        echo "scripts/bem-check.sh: SKIPPED the BEM check (Capytaine could not be installed)" >&2
        exit 0
    fi
fi
out=$(mktemp -d)/rao.toml
"$venv/bin/python" scripts/bem_rao.py --out "$out" 2>/dev/null
"$venv/bin/python" - "$out" assets/vessel/rao.toml <<'PY'
import sys, tomllib
fresh, committed = (tomllib.load(open(p, "rb")) for p in sys.argv[1:3])
bad = []
for key in ["omega_rad_s", "heading_deg", "reference_point_m", "phase_origin_m"]:
    if fresh[key] != committed[key]:
        bad.append(f"{key} differs")
for dof in ["surge", "sway", "heave", "roll", "pitch", "yaw"]:
    a, b = fresh[dof], committed[dof]
    peak = max(max(r) for r in b["amplitude"])
    for ih, (ra, rb, pa, pb) in enumerate(zip(a["amplitude"], b["amplitude"], a["phase_deg"], b["phase_deg"])):
        for iw, (x, y, p, q) in enumerate(zip(ra, rb, pa, pb)):
            if abs(x - y) > 1e-4 * peak:
                bad.append(f"{dof} amplitude [{ih}][{iw}]: {x} against the committed {y}")
            d = (p - q + 180.0) % 360.0 - 180.0
            if y > 0.01 * peak and abs(d) > 0.1:
                bad.append(f"{dof} phase [{ih}][{iw}]: {p} against the committed {q}")
if bad:
    print("scripts/bem-check.sh: assets/vessel/rao.toml is not what scripts/bem_rao.py writes:", *bad[:20], sep="\n  ")
    sys.exit(1)
print("scripts/bem-check.sh: assets/vessel/rao.toml is the BEM's table of the committed hull and mass file")
PY
