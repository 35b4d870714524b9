#!/usr/bin/env python3
"""Regenerates tests/data/reference_summaries.json: every built-in scenario with
both presets, run by the release binary (wall time and real-time factor left
out), and the FNV-1a 64 of each trace at 10 rows a second. Run it only after a deliberate change of the model's answers, and say in
the commit why the figures moved.
Usage: scripts/reference_summaries.py [NOTE [PROGRAM]] (PROGRAM: a built
gangway-sim to run instead of building this checkout's release binary)"""
import json, subprocess, sys, tempfile, pathlib

root = pathlib.Path(__file__).resolve().parent.parent
path = root / "tests/data/reference_summaries.json"
old = json.loads(path.read_text())
note = sys.argv[1] if len(sys.argv) > 1 else old["note"]
if len(sys.argv) <= 2:
    subprocess.run(["cargo", "build", "--release", "--quiet"], cwd=root, check=True)
exe = pathlib.Path(sys.argv[2]) if len(sys.argv) > 2 else root / "target/release/gangway-sim"


def fnv64(data: bytes) -> str:
    h = 0xCBF29CE484222325
    for b in data:
        h = ((h ^ b) * 0x100000001B3) & 0xFFFFFFFFFFFFFFFF
    return f"{h:016x}"


runs = []
for r in old["runs"]:
    with tempfile.TemporaryDirectory() as out:
        cmd = [str(exe), "run", r["scenario"], "--controller", r["preset"], "--out", out, "--no-plots", "--sample-hz", "10"]
        if r.get("duration_s") is not None:
            cmd += ["--duration", str(r["duration_s"])]
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
        s = json.loads((pathlib.Path(out) / "summary.json").read_text())
        trace = fnv64((pathlib.Path(out) / "trace.csv").read_bytes())
    for k in ("wall_time_s", "real_time_factor"):
        s.pop(k, None)
    runs.append({**r, "summary": s, "trace_fnv64": trace})
    print(r["scenario"], r["preset"], s.get("unconverged_steps"), file=sys.stderr)
path.write_text(json.dumps({"note": note, "runs": runs}, indent=1) + "\n")
