#!/usr/bin/env python3
"""Draws the book's figures of the vessel: its hull's panels
(docs/src/images/vessel-hull-panels.png) and its RAOs in head and beam seas
(docs/src/images/vessel-raos.png), with another table beside them if given.

  V/bin/python scripts/plot_vessel.py [--other PATH --other-label TEXT]

Needs numpy and matplotlib (Capytaine's environment has numpy).
"""
import argparse
import math
import pathlib
import tomllib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent
OUT = ROOT / "docs" / "src" / "images"


def panels(path):
    lines = path.read_text().splitlines()[4:]
    pts = [list(map(float, l.split())) for l in lines if l.strip()]
    quads = [pts[i : i + 4] for i in range(0, len(pts), 4)]
    return quads + [[[p[0], -p[1], p[2]] for p in q] for q in quads]


def draw_hull():
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    quads = panels(ROOT / "assets" / "vessel" / "hull.gdf")
    fig = plt.figure(figsize=(9, 4))
    ax = fig.add_subplot(projection="3d")
    ax.add_collection3d(Poly3DCollection(quads, facecolor="#c0392b", edgecolor="k", linewidth=0.2, alpha=0.9))
    ax.set_xlim(-40, 40)
    ax.set_ylim(-20, 20)
    ax.set_zlim(-10, 5)
    ax.set_box_aspect((80, 40, 15))
    ax.view_init(elev=-25, azim=-60)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    ax.set_title(f"hull.gdf: {len(quads)} panels on the mean wetted surface")
    fig.tight_layout()
    fig.savefig(OUT / "vessel-hull-panels.png", dpi=110)


def table(path):
    t = tomllib.loads(pathlib.Path(path).read_text())
    w = np.array(t["omega_rad_s"])
    h = list(t["heading_deg"])
    return t, w, h


def draw_raos(other, other_label):
    t, w, h = table(ROOT / "assets" / "vessel" / "rao.toml")
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.6))
    panels_ = [("heave", 180.0, "heave, head seas (m/m)"), ("pitch", 180.0, "pitch, head seas (deg/m)"), ("roll", 90.0, "roll, beam seas (deg/m)")]
    for ax, (dof, beta, title) in zip(axes, panels_):
        period = 2 * math.pi / w
        ax.plot(period, t[dof]["amplitude"][h.index(beta)], label="BEM (Capytaine), about the CoG")
        if other:
            o, wo, ho = table(other)
            ax.plot(2 * math.pi / wo, o[dof]["amplitude"][ho.index(beta)], "--", label=other_label)
        ax.set_xlim(3, 20)
        ax.set_xlabel("wave period (s)")
        ax.set_title(title)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    fig.savefig(OUT / "vessel-raos.png", dpi=110)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--other")
    ap.add_argument("--other-label", default="other table")
    a = ap.parse_args()
    draw_hull()
    draw_raos(a.other, a.other_label)


if __name__ == "__main__":
    main()
