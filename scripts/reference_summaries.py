#!/usr/bin/env python3
"""Regenerates tests/data/reference_summaries.json: every built-in scenario with
both presets, run by the release binary (wall time and real-time factor left
out). Run it only after a deliberate change of the model's answers, and say in
the commit why the figures moved. Usage: scripts/reference_summaries.py NOTE"""
import json, subprocess, sys, tempfile, pathlib

root = pathlib.Path(__file__).resolve().parent.parent
path = root / "tests/data/reference_summaries.json"
old = json.loads(path.read_text())
note = sys.argv[1] if len(sys.argv) > 1 else old["note"]
subprocess.run(["cargo", "build", "--release", "--quiet"], cwd=root, check=True)
exe = root / "target/release/gangway-sim"
runs = []
for r in old["runs"]:
    with tempfile.TemporaryDirectory() as out:
        cmd = [str(exe), "run", r["scenario"], "--controller", r["preset"], "--out", out, "--no-plots"]
        if r.get("duration_s") is not None:
            cmd += ["--duration", str(r["duration_s"])]
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
        s = json.loads((pathlib.Path(out) / "summary.json").read_text())
    for k in ("wall_time_s", "real_time_factor"):
        s.pop(k, None)
    runs.append({**r, "summary": s})
    print(r["scenario"], r["preset"], s.get("unconverged_steps"), file=sys.stderr)
path.write_text(json.dumps({"note": note, "runs": runs}, indent=1) + "\n")
