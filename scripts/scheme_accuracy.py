#!/usr/bin/env python3
"""Judges a numerical scheme against the converged answer.

Every key figure of the step-convergence cases (the compensation ratios, the
residual tip ranges, the force band, the peak chamber pressures and both
extremes of each actuator's speed, over the whole run) is taken three times:
by BASE at the default step, by NEW at the default step, and by BASE at
0.25 ms (the truth). NEW is accepted where every figure is no further from the
truth than the larger of 1.25 x BASE's distance and 0.5 % of the truth;
`bumper`/reference is reported and not judged.

Usage: scripts/scheme_accuracy.py BASE NEW [--markdown]
(BASE, NEW: built gangway-sim programs). Exit status 0 accepted, 2 not.
Two runs at a time; about a minute on two cores."""
import concurrent.futures as cf
import json
import pathlib
import subprocess
import sys
import tempfile

FINE_DT_S = 0.25e-3
# (scenario, preset, duration s): the cases of tests/step_convergence.rs
CASES = [
    ("amc", None, None),
    ("amc-loaded", None, None),
    ("amc-loaded", "enhanced", None),
    ("amc-contact", None, None),
    ("bumper", "reference", None),
    ("bumper", "enhanced", None),
    ("amc-irregular", None, 600),
    ("slew-test", None, None),
    ("luff-test", None, None),
    ("telescope-test", None, None),
]
NOT_JUDGED = {("bumper", "reference")}
KEYS = ["p_luff_a_bar", "p_luff_b_bar", "p_tele_a_bar", "p_tele_b_bar", "p_slew_a_bar", "p_slew_b_bar",
        "luff_cyl_vel_m_s", "tele_cyl_vel_m_s", "motor_speed_rad_s"]


def run(program, case, dt, scratch):
    scenario, preset, duration = case
    out = pathlib.Path(scratch) / f"{pathlib.Path(program).name}-{scenario}-{preset}-{dt}"
    cmd = [program, "run", scenario, "--no-plots", "--sample-hz", "10", "--out", str(out)]
    if preset:
        cmd += ["--controller", preset]
    if duration:
        cmd += ["--duration", str(duration)]
    if dt:
        cmd += ["--dt", str(dt)]
    subprocess.run(cmd, check=True, capture_output=True)
    return json.loads((out / "summary.json").read_text())


def figures(s):
    v = {}
    if s.get("compensation_x") is not None:
        v["compensation x (%)"] = 100 * s["compensation_x"]
        v["compensation z (%)"] = 100 * s["compensation_z"]
        v["residual tip range x (mm)"] = 1e3 * s["residual_tip_range_x_m"]
        v["residual tip range z (mm)"] = 1e3 * s["residual_tip_range_z_m"]
    f = s.get("contact_force_after_settle_n")
    if f and f["max"] > 0:
        v["force min (N)"] = f["min"]
        v["force max (N)"] = f["max"]
    for k in KEYS:
        v[k + " max"] = s[k]["max"]
        if not k.endswith("_bar"):
            v[k + " min"] = s[k]["min"]
    return v


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    markdown = "--markdown" in sys.argv
    if len(args) != 2:
        sys.exit(__doc__)
    base, new = (str(pathlib.Path(a).resolve()) for a in args)
    with tempfile.TemporaryDirectory() as scratch, cf.ThreadPoolExecutor(2) as pool:
        jobs = {(case, who): pool.submit(run, prog, case, dt, scratch)
                for case in CASES
                for who, prog, dt in [("truth", base, FINE_DT_S), ("base", base, None), ("new", new, None)]}
        res = {k: f.result() for k, f in jobs.items()}
    outside = 0
    total = 0
    if markdown:
        print("| case | figure | 2 ms before | 2 ms now | 0.25 ms | distance / allowed |")
        print("|---|---|---|---|---|---|")
    for case in CASES:
        truth, b, n = (figures(res[(case, w)]) for w in ("truth", "base", "new"))
        judged = case[:2] not in NOT_JUDGED
        name = f"{case[0]}/{case[1] or 'default'}" + (f" {case[2]} s" if case[2] else "")
        if not markdown:
            print(f"## {name}{'' if judged else ' (a limit cycle: reported, not judged)'}")
        for k, t in truth.items():
            allowed = max(1.25 * abs(b[k] - t), 0.005 * abs(t))
            d = abs(n[k] - t)
            ok = d <= allowed
            total += 1
            if judged and not ok:
                outside += 1
            ratio = d / allowed if allowed > 0 else 0.0
            mark = "" if ok else (" outside" if judged else " outside (not judged)")
            if markdown:
                print(f"| {name} | {k} | {b[k]:.6g} | {n[k]:.6g} | {t:.6g} | {ratio:.2f}{mark} |")
            else:
                print(f"  {k:28s} {b[k]:12.6g} {n[k]:12.6g} {t:12.6g}  {ratio:5.2f}{mark}")
        if res[(case, "new")]["unconverged_steps"] != 0:
            print(f"{name}: {res[(case, 'new')]['unconverged_steps']} unconverged steps", file=sys.stderr)
            outside += 1
    print(f"\n{total} figures; {outside} judged outside the rule", file=sys.stderr)
    sys.exit(0 if outside == 0 else 2)


if __name__ == "__main__":
    main()
