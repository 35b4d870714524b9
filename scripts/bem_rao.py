#!/usr/bin/env python3
"""Writes assets/vessel/rao.toml: the vessel's response amplitude operators from
Capytaine (linear potential flow BEM), from assets/vessel/hull.gdf and the mass
properties in assets/vessel/vessel.toml.

  python3 -m venv V && V/bin/pip install capytaine==3.0.0
  V/bin/python scripts/bem_rao.py [--out PATH]

Six DOF about the centre of gravity, headings 0..180 deg by 15 (the direction
the waves travel towards, from the bow: 180 = head seas), frequencies 0.1 to
2.0 rad/s by 0.05, deep water. The hull's lid (a panelled waterplane just below
the surface) removes the irregular frequencies. The roll damping of
vessel.toml is added to the radiation damping, linear, at every frequency.

Conventions. Capytaine writes a motion as Re(X e^{-i w t}) for the incoming
wave eta = Re(a e^{i (k (x cos b + y sin b) - w t)}), which is a cos(w t) at the
ship axes' origin. The simulator writes |H| a cos(w t + arg H) against the same
wave, so H = conj(X): the phase is a lead on the wave crest at the origin
(phase_origin_m), in degrees. Rotations are in deg/m in the file.
"""
import argparse
import pathlib
import tomllib

import capytaine as cpt
import numpy as np
import xarray as xr

ROOT = pathlib.Path(__file__).resolve().parent.parent
OMEGAS = [round(0.1 + 0.05 * i, 4) for i in range(39)]  # 0.10 .. 2.00 rad/s
HEADINGS = [15.0 * i for i in range(13)]  # 0 .. 180 deg
G = 9.81
DOFS = ["Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw"]


def body_and_mass(folder):
    spec = tomllib.loads((folder / "vessel.toml").read_text())
    mesh = cpt.load_mesh(str(folder / spec["hull"]), file_format="gdf")
    lid = mesh.generate_lid(z=-0.02, faces_max_radius=1.0)
    cog = tuple(spec["centre_of_gravity_m"])
    rho = spec["water_density_kg_m3"]
    mass = spec["displacement_t"] * 1000.0
    body = cpt.FloatingBody(
        mesh=mesh,
        lid_mesh=lid,
        dofs=cpt.rigid_body_dofs(rotation_center=cog),
        center_of_mass=cog,
        mass=mass,
        name="sov",
    )
    hydro = body.compute_hydrostatics(rho=rho)
    disp_t = hydro["disp_volume"] * rho / 1000.0
    if abs(disp_t - spec["displacement_t"]) > 1e-3 * disp_t:
        raise SystemExit(f"vessel.toml: displacement_t {spec['displacement_t']} is not the hull's {disp_t:.2f} t")
    kx, ky, kz = spec["radii_of_gyration_m"]
    inertia = np.diag([mass, mass, mass, mass * kx**2, mass * ky**2, mass * kz**2])
    body.inertia_matrix = body.add_dofs_labels_to_matrix(inertia)
    body.hydrostatic_stiffness = body.compute_hydrostatic_stiffness(rho=rho)
    # Capytaine's stiffness integrates each panel at its centre; the simulator
    # integrates its triangles exactly. On these panels the two GMs differ by
    # millimetres: the transverse one within 1 cm, the longitudinal within 1 %.
    rho_g_v = rho * G * hydro["disp_volume"]
    for key, dof, tol in [("gm_t_m", "Roll", 0.01), ("gm_l_m", "Pitch", 0.01 * spec["gm_l_m"])]:
        got = float(body.hydrostatic_stiffness.sel(influenced_dof=dof, radiating_dof=dof)) / rho_g_v
        if abs(spec[key] - got) > tol:
            raise SystemExit(f"vessel.toml: {key} {spec[key]} is not Capytaine's {got:.3f} m for this hull")
    return body, spec, rho


def roll_damping(ds, body, fraction):
    """The viscous roll damping, N m s/rad: `fraction` of critical at the roll
    natural frequency (where w^2 (I44 + A44(w)) = C44)."""
    c44 = float(body.hydrostatic_stiffness.sel(influenced_dof="Roll", radiating_dof="Roll"))
    i44 = float(body.inertia_matrix.sel(influenced_dof="Roll", radiating_dof="Roll"))
    a44 = ds["added_mass"].sel(influenced_dof="Roll", radiating_dof="Roll").values
    w = ds["omega"].values
    residual = w**2 * (i44 + a44) - c44
    k = int(np.argmax(residual > 0))
    f = residual[k - 1] / (residual[k - 1] - residual[k])
    wn = w[k - 1] + f * (w[k] - w[k - 1])
    a44n = a44[k - 1] + f * (a44[k] - a44[k - 1])
    b = fraction * 2.0 * np.sqrt(c44 * (i44 + a44n))
    return b, wn


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default=str(ROOT / "assets" / "vessel" / "rao.toml"))
    args = ap.parse_args()
    folder = ROOT / "assets" / "vessel"
    body, spec, rho = body_and_mass(folder)
    tm = xr.Dataset(
        coords={
            "omega": OMEGAS,
            "wave_direction": np.radians(HEADINGS),
            "radiating_dof": list(body.dofs),
            "water_depth": [np.inf],
            "rho": [rho],
            "g": [G],
        }
    )
    ds = cpt.BEMSolver().fill_dataset(tm, body, progress_bar=False)
    b44, wn = roll_damping(ds, body, spec["roll_damping_fraction"])
    dissipation = np.zeros((6, 6))
    dissipation[3, 3] = b44
    dissipation = body.add_dofs_labels_to_matrix(dissipation)
    rao = cpt.post_pro.rao(ds, dissipation=dissipation)  # [omega, wave_direction, radiating_dof]
    cog = spec["centre_of_gravity_m"]
    out = [
        f"# Response amplitude operators of the {spec['name']}, from Capytaine {cpt.__version__}",
        "# (linear potential flow BEM) on hull.gdf with the mass properties of vessel.toml:",
        "# written by scripts/bem_rao.py, do not edit.",
        f"# Roll damping added: {spec['roll_damping_fraction']} of critical at the roll natural",
        f"# frequency {wn:.4f} rad/s (period {2 * np.pi / wn:.2f} s), {b44:.6e} N m s/rad.",
        "# amplitude: m/m for surge, sway, heave (of reference_point_m); deg/m for roll,",
        "# pitch, yaw (about it). phase_deg: lead on the wave crest at phase_origin_m,",
        "# the DOF moving as |H| a cos(w t + phase) for a wave a cos(w t) there.",
        "# Rows: one per heading (heading_deg), columns: one per omega_rad_s.",
        f'vessel = "{spec["name"]}"',
        "reference_point_m = [" + ", ".join(f"{v:.3f}" for v in cog) + "]",
        "phase_origin_m = [0.0, 0.0]",
        "omega_rad_s = [" + ", ".join(f"{w:.2f}" for w in OMEGAS) + "]",
        "heading_deg = [" + ", ".join(f"{h:.1f}" for h in HEADINGS) + "]",
        "",
    ]
    for j, name in enumerate(DOFS):
        scale = 180.0 / np.pi if j >= 3 else 1.0
        amp, ph = [], []
        for beta in np.radians(HEADINGS):
            h = np.conj(rao.sel(wave_direction=beta, radiating_dof=name).values)
            amp.append("  [" + ", ".join(f"{abs(v) * scale:.6f}" for v in h) + "],")
            ph.append("  [" + ", ".join(f"{np.degrees(np.angle(v)) + 0.0:.3f}" for v in h) + "],")
        out += [f"[{name.lower()}]", "amplitude = [", *amp, "]", "phase_deg = [", *ph, "]", ""]
    pathlib.Path(args.out).write_text("\n".join(out))
    print(f"wrote {args.out}: roll natural period {2 * np.pi / wn:.2f} s")


if __name__ == "__main__":
    main()
