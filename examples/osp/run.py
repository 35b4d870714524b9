"""Runs examples/osp/OspSystemStructure.xml in OSP's libcosim (libcosimpy):
the vessel FMU drives the gangway FMU, and the gangway's compensation
ratios are computed as gangway-sim's summary computes them (after the first
3 s: 1 - tip range / vessel range, in x and z).

    python run.py [--duration 120] [--json results.json]

The two FMUs must lie beside the XML file:

    gangway-sim fmu --out gangway.fmu
    gangway-sim fmu --model vessel --out vessel.fmu
"""

import argparse
import json
import math
import pathlib
import sys

from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimObserver import CosimObserver

SETTLE_S = 3.0
STEP_S = 0.01


def references(execution, slave, names):
    by_name = {v.name.decode(): v.reference for v in execution.slave_variables(slave)}
    missing = [n for n in names if n not in by_name]
    if missing:
        sys.exit(f"run.py: the FMU has no variables {missing}")
    return [by_name[n] for n in names]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=120.0, help="simulated time, s")
    ap.add_argument("--json", type=pathlib.Path, help="write the figures to this file")
    args = ap.parse_args()
    here = pathlib.Path(__file__).resolve().parent
    structure = here / "OspSystemStructure.xml"
    for fmu in ("gangway.fmu", "vessel.fmu"):
        if not (here / fmu).is_file():
            sys.exit(f"run.py: {here / fmu} is missing: make it with gangway-sim fmu (see this script's help)")
    execution = CosimExecution.from_osp_config_file(str(structure))
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer)
    gangway = execution.slave_index_from_instance_name("gangway")
    names = ["session.t", "tip.x", "tip.z", "ship.surge", "ship.heave"]
    refs = references(execution, gangway, names)
    steps = round(args.duration / STEP_S)
    ranges = {n: [math.inf, -math.inf] for n in names[1:]}
    failed_steps = 0
    for _ in range(steps):
        if not execution.step(1):
            failed_steps += 1
            break
        values = dict(zip(names, observer.last_real_values(gangway, refs)))
        if values["session.t"] >= SETTLE_S - 1e-9:
            for n in ranges:
                lo, hi = ranges[n]
                ranges[n] = [min(lo, values[n]), max(hi, values[n])]
    span = {n: hi - lo for n, (lo, hi) in ranges.items()}
    result = {
        "simulated_s": values["session.t"],
        "failed_steps": failed_steps,
        "compensation_x": 1.0 - span["tip.x"] / span["ship.surge"],
        "compensation_z": 1.0 - span["tip.z"] / span["ship.heave"],
        "residual_tip_range_x_m": span["tip.x"],
        "residual_tip_range_z_m": span["tip.z"],
        "vessel_range_x_m": span["ship.surge"],
        "vessel_range_z_m": span["ship.heave"],
    }
    print(json.dumps(result, indent=2))
    if args.json:
        args.json.write_text(json.dumps(result, indent=2))
    return 0 if failed_steps == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
