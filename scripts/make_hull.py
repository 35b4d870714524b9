#!/usr/bin/env python3
"""Writes assets/vessel/hull.gdf: the wetted surface of the service operation
vessel, a WAMIT GDF file (ship axes: x forward, y to port, z up, origin on the
still waterline at midships; ISY = 1, so the file holds the port half and the
starboard half is its mirror image).

The lines, in metres:
  * waterline length 76 m (transom at x = -38, stem at x = +38), beam 18 m,
    draft 5 m;
  * a parallel midbody from x = -14 to x = +8;
  * forward, the waterline half-breadth closes as 9 (1 - f^2)^0.6 towards the
    stem (f = (x - 8) / 30), and the keel rises in a rounded forefoot from
    x = +28 (draft 5 (1 - ((x - 28) / 10)^2)^0.5);
  * aft, the waterline narrows to 7.92 m a side at the transom and the buttocks
    rise from x = -22 to an immersed transom 1.25 m deep;
  * each section is a superellipse |y / b|^n + |z / d|^n = 1: n = 5 amidships
    (a flat bottom and a round bilge), falling to 2.2 at the stem (a V bow) and
    to 4 at the transom.
Panels: 44 stations (closer towards the ends) by 16 girth panels evenly
spaced round each section, and the immersed transom. Their vertices run anticlockwise seen from
the water, so the normal points out of the hull, as WAMIT and Capytaine expect.

Plain Python (no numpy): python3 scripts/make_hull.py
"""
import math
import pathlib

HALF_BEAM = 9.0
DRAFT = 5.0
X_TRANSOM, X_STEM = -38.0, 38.0
GIRTH = 16


def half_breadth(x):
    if x > 2.0:
        f = min(1.0, (x - 2.0) / (X_STEM - 2.0))
        return HALF_BEAM * max(0.0, 1.0 - f**1.7) ** 0.9
    if x < -10.0:
        g = (-10.0 - x) / (-10.0 - X_TRANSOM)
        return HALF_BEAM * (1.0 - 0.12 * g * g)
    return HALF_BEAM


def keel_depth(x):
    if x > 28.0:
        return DRAFT * max(0.0, 1.0 - ((x - 28.0) / 10.0) ** 2) ** 0.5
    if x < -22.0:
        h = (-22.0 - x) / (-22.0 - X_TRANSOM)
        return DRAFT * (1.0 - 0.75 * h**1.6)
    return DRAFT


def exponent(x):
    if x > 2.0:
        return 4.0 - 1.8 * ((x - 2.0) / (X_STEM - 2.0)) ** 1.5
    if x < -10.0:
        return 4.0 - 0.5 * (-10.0 - x) / (-10.0 - X_TRANSOM)
    return 4.0


def section(x):
    """Port half of the section at x, waterline to keel: GIRTH + 1 points,
    evenly spaced along the girth."""
    b, d, n = half_breadth(x), keel_depth(x), exponent(x)
    dense = []
    for i in range(2001):
        t = 0.5 * math.pi * i / 2000
        c, s = math.cos(t), math.sin(t)
        y = b * (c ** (2.0 / n) if c > 0 else 0.0)
        z = -d * (s ** (2.0 / n) if s > 0 else 0.0)
        dense.append((y, z))
    arc = [0.0]
    for (y0, z0), (y1, z1) in zip(dense, dense[1:]):
        arc.append(arc[-1] + math.hypot(y1 - y0, z1 - z0))
    pts, j = [], 0
    for i in range(GIRTH + 1):
        target = arc[-1] * i / GIRTH
        while j < len(arc) - 2 and arc[j + 1] < target:
            j += 1
        f = 0.0 if arc[j + 1] == arc[j] else min(1.0, max(0.0, (target - arc[j]) / (arc[j + 1] - arc[j])))
        y = dense[j][0] + f * (dense[j + 1][0] - dense[j][0])
        z = dense[j][1] + f * (dense[j + 1][1] - dense[j][1])
        pts.append((x, y, z))
    pts[0] = (x, b, 0.0)
    pts[-1] = (x, 0.0, -d)
    return pts


def stations():
    """Station x: closer at the ends, where the lines turn."""
    n = 44
    xs = []
    for i in range(n):
        u = i / (n - 1)  # 0 .. 1
        v = 0.5 - 0.5 * math.cos(math.pi * u)  # cosine spacing
        xs.append(X_TRANSOM + (X_STEM - 0.1 - X_TRANSOM) * (0.4 * u + 0.6 * v))
    return xs


def stem_line(last):
    """The stem: the centreline points of the bow profile at the last
    station's heights."""
    out = []
    for (_, _, z) in last:
        u = min(1.0, (z / DRAFT) ** 2)
        out.append((28.0 + 10.0 * math.sqrt(1.0 - u), 0.0, z))
    return out


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def outward(quad, centre_hint):
    """The quad, reordered if need be so that its normal points away from
    `centre_hint` (a point inside the hull)."""
    n = cross(sub(quad[2], quad[0]), sub(quad[3], quad[1]))
    c = tuple(sum(p[k] for p in quad) / 4.0 for k in range(3))
    if sum(n[k] * (c[k] - centre_hint[k]) for k in range(3)) < 0.0:
        return [quad[0], quad[3], quad[2], quad[1]]
    return quad


def panels():
    secs = [section(x) for x in stations()]
    secs.append(stem_line(secs[-1]))
    out = []
    for a, b in zip(secs, secs[1:]):
        for i in range(GIRTH):
            q = [a[i], b[i], b[i + 1], a[i + 1]]
            # inside: on the centreline at half the section's depth
            xc = 0.5 * (a[i][0] + b[i][0])
            hint = (xc, 0.0, -0.5 * keel_depth(xc))
            out.append(outward(q, hint))
    # the immersed transom: horizontal strips from the section to the
    # centreline, each cut in six across
    tr = secs[0]
    for i in range(GIRTH):
        p, q = tr[i], tr[i + 1]
        for k in range(6):
            f0, f1 = 1.0 - k / 6.0, 1.0 - (k + 1) / 6.0
            quad = [
                (p[0], f0 * p[1], p[2]),
                (q[0], f0 * q[1], q[2]),
                (q[0], f1 * q[1], q[2]),
                (p[0], f1 * p[1], p[2]),
            ]
            out.append(outward(quad, (p[0] + 1.0, 0.5 * (f0 + f1) * p[1], 0.5 * (p[2] + q[2]))))
    return [q for q in out if area(q) > 1e-6]


def area(q):
    n = cross(sub(q[2], q[0]), sub(q[3], q[1]))
    return 0.5 * math.sqrt(sum(v * v for v in n))


def main():
    quads = panels()
    lines = [
        "gangway-sim SOV hull, wetted surface, port half (scripts/make_hull.py)",
        " 1.0  9.81    ULEN GRAV",
        " 0  1         ISX ISY",
        f" {len(quads)}",
    ]
    for q in quads:
        for p in q:
            lines.append(" ".join(f"{v + 0.0:13.6f}" for v in p))
    path = pathlib.Path(__file__).resolve().parent.parent / "assets" / "vessel" / "hull.gdf"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(lines) + "\n")
    print(f"wrote {path}: {len(quads)} panels a side")


if __name__ == "__main__":
    main()
