//! The service operation vessel: the hull of `assets/vessel/hull.gdf` (the
//! one the RAOs are computed on) with its topsides, bulwark and deck; the
//! accommodation block and the bridge with their windows, sized from link
//! `vessel`'s envelopes `accommodation` and `bridge` (`hull` gives the deck's
//! height).

use super::{push, BoxEnv, Dims, GeneratedMesh, MeshBuilder, MeshGenError};
use glam::Vec3;

/// Bulwark height above the deck, m (SOLAS asks for at least 1 m).
const BULWARK_M: f32 = 1.1;

pub(super) fn generate(d: &Dims, out: &mut Vec<GeneratedMesh>) -> Result<(), MeshGenError> {
    let hull = d.boxed("vessel", "hull", "vessel hull")?;
    hull_and_deck(&hull, out)?;
    let accommodation = d.boxed("vessel", "accommodation", "accommodation")?;
    let bridge = d.boxed("vessel", "bridge", "bridge")?;
    superstructure(&accommodation, &bridge, out);
    Ok(())
}

fn hull_and_deck(h: &BoxEnv, out: &mut Vec<GeneratedMesh>) -> Result<(), MeshGenError> {
    // The hull's lines are the hydrodynamics' own: the wetted panels of
    // `assets/vessel/hull.gdf` below the waterline and, above it, the
    // waterline carried straight up to the deck (the topsides of a wall-sided
    // hull, as the linear hydrostatics takes them), in the base frame {0}.
    let ship = crate::plant::vessel::ship::Ship::builtin();
    let p = ship.spec.pedestal_m;
    let to_base = |v: &[f64; 3]| Vec3::new((v[0] - p[0]) as f32, (v[1] - p[1]) as f32, (v[2] - p[2]) as f32);
    let deck = h.hi.z;
    let mut b = MeshBuilder::new();
    for panel in &ship.hull.panels {
        let [a, bb, c, d] = panel.map(|v| to_base(&v));
        b.quad(a, bb, c, d);
    }
    let waterline = ship.hull.waterline();
    for [a, bb] in &waterline {
        let (a, bb) = (to_base(a), to_base(bb));
        let up = |v: Vec3| Vec3::new(v.x, v.y, deck);
        b.quad(bb, a, up(a), up(bb));
    }
    // the deck's outline: the port waterline points stern to stem, then
    // starboard back (convex, as a ship's waterline is)
    let mut port: Vec<Vec3> = waterline.iter().flatten().map(to_base).filter(|v| v.y >= 0.0).collect();
    // the outermost point at each station (the transom's edge has many)
    port.sort_by(|a, b| a.x.total_cmp(&b.x).then(b.y.total_cmp(&a.y)));
    port.dedup_by(|a, b| (a.x - b.x).abs() < 1e-4);
    if port.len() < 3 {
        return Err(MeshGenError::BadEnvelope {
            link: "vessel".into(),
            envelope: "hull".into(),
            reason: "the hull's waterline has fewer than three points".into(),
        });
    }
    let mut outline: Vec<Vec3> = port.iter().map(|v| Vec3::new(v.x, v.y, deck)).collect();
    outline.extend(port.iter().rev().map(|v| Vec3::new(v.x, -v.y, deck)));
    outline.dedup_by(|a, b| a.distance(*b) < 1e-4);
    // the bulwark on the deck edge
    for w in outline
        .windows(2)
        .chain(std::iter::once([outline[outline.len() - 1], outline[0]].as_slice()))
    {
        let lift = Vec3::Z * BULWARK_M;
        b.quad(w[0], w[1], w[1] + lift, w[0] + lift);
    }
    super::push(out, "vessel_hull", "vessel", b);
    let mut d = MeshBuilder::new();
    d.fan(&outline.iter().map(|v| *v + Vec3::Z * 0.02).collect::<Vec<_>>());
    push(out, "vessel_deck", "vessel", d);
    Ok(())
}

fn superstructure(acc: &BoxEnv, bridge: &BoxEnv, out: &mut Vec<GeneratedMesh>) {
    let mut b = MeshBuilder::new();
    // the accommodation block with a raked front, the bridge with wings over it
    let rake = 0.15 * acc.size().z;
    let (lo, hi) = (acc.lo, acc.hi);
    let front_top = hi.x - rake;
    let c = |x: f32, y: f32, z: f32| Vec3::new(x, y, z);
    let sides = [
        (
            c(lo.x, lo.y, lo.z),
            c(hi.x, lo.y, lo.z),
            c(front_top, lo.y, hi.z),
            c(lo.x, lo.y, hi.z),
        ),
        (
            c(lo.x, hi.y, lo.z),
            c(hi.x, hi.y, lo.z),
            c(front_top, hi.y, hi.z),
            c(lo.x, hi.y, hi.z),
        ),
    ];
    for (a, bb, cc, dd) in sides {
        b.quad(a, bb, cc, dd);
    }
    b.quad(
        c(hi.x, lo.y, lo.z),
        c(hi.x, hi.y, lo.z),
        c(front_top, hi.y, hi.z),
        c(front_top, lo.y, hi.z),
    );
    b.quad(
        c(lo.x, lo.y, lo.z),
        c(lo.x, hi.y, lo.z),
        c(lo.x, hi.y, hi.z),
        c(lo.x, lo.y, hi.z),
    );
    b.quad(
        c(lo.x, lo.y, hi.z),
        c(front_top, lo.y, hi.z),
        c(front_top, hi.y, hi.z),
        c(lo.x, hi.y, hi.z),
    );
    b.aabb(bridge.lo, bridge.hi);
    // the bridge roof overhangs its windows
    b.aabb(
        Vec3::new(bridge.lo.x - 0.3, bridge.lo.y - 0.3, bridge.hi.z),
        Vec3::new(bridge.hi.x + 0.6, bridge.hi.y + 0.3, bridge.hi.z + 0.25),
    );
    push(out, "vessel_superstructure", "vessel", b);

    // windows: a band of panes round the bridge front and sides, rows on the block
    let mut w = MeshBuilder::new();
    let proud = 0.04;
    let (z0, z1) = (bridge.lo.z + 0.9, bridge.hi.z - 0.35);
    let panes = |from: f32, to: f32, pitch: f32| {
        let n = ((to - from) / pitch).floor().max(1.0) as usize;
        let step = (to - from) / n as f32;
        (0..n).map(move |k| (from + k as f32 * step + 0.08, from + (k + 1) as f32 * step - 0.08))
    };
    for (a, bb) in panes(bridge.lo.y + 0.3, bridge.hi.y - 0.3, 1.4) {
        let x = bridge.hi.x + proud;
        w.quad(c(x, a, z0), c(x, bb, z0), c(x, bb, z1), c(x, a, z1));
    }
    for y in [bridge.lo.y - proud, bridge.hi.y + proud] {
        for (a, bb) in panes(bridge.lo.x + 0.3, bridge.hi.x - 0.3, 1.4) {
            w.quad(c(a, y, z0), c(bb, y, z0), c(bb, y, z1), c(a, y, z1));
        }
    }
    // accommodation windows: one row per 2.8 m deck, 1.0 × 0.8 m on a 2.4 m pitch
    let decks = (acc.size().z / 2.8).floor() as usize;
    for k in 0..decks {
        let z = acc.lo.z + 1.2 + 2.8 * k as f32;
        for y in [acc.lo.y - proud, acc.hi.y + proud] {
            for (a, _) in panes(acc.lo.x + 1.0, acc.hi.x - rake - 1.0, 2.4) {
                w.quad(c(a, y, z), c(a + 1.0, y, z), c(a + 1.0, y, z + 0.8), c(a, y, z + 0.8));
            }
        }
    }
    push(out, "vessel_windows", "vessel", w);
}
