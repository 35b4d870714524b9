//! The service operation vessel: a hull with a parallel midbody, a flared and
//! raked bow and a transom stern, its bulwark and deck; the accommodation block
//! and the bridge with their windows. Sized from link `vessel`'s envelopes
//! `hull`, `accommodation` and `bridge`.

use super::{push, BoxEnv, Dims, GeneratedMesh, MeshBuilder, MeshGenError};
use glam::Vec3;

/// Bulwark height above the deck, m (SOLAS asks for at least 1 m).
const BULWARK_M: f32 = 1.1;
/// Sections along the bow (the midbody needs only its two ends).
const BOW_SECTIONS: usize = 16;

/// Half-breadths of a hull section at bow fraction `f` (0: midbody, 1: stem):
/// (deck edge, waterline, bilge) in m. The deck narrows slowest, so the bow flares.
fn half_breadths(beam_m: f32, f: f32) -> (f32, f32, f32) {
    let half = 0.5 * beam_m;
    let deck = half * (1.0 - f.powf(2.2)).max(0.0).sqrt();
    let wl = half * (1.0 - f.powf(1.5)).max(0.0).sqrt() * (1.0 - 0.1 * f);
    let bilge = (half - 1.5) * (1.0 - f.powf(1.2)).max(0.0).sqrt();
    (deck.max(0.02), wl.max(0.015), bilge.max(0.01))
}

/// One section, port deck edge round the keel to starboard deck edge, at station
/// `x`; lower points lie aft by the stem rake (`rake_m` at the keel).
fn section(x: f32, keel_z: f32, deck_z: f32, wl_z: f32, hb: (f32, f32, f32), rake_m: f32) -> Vec<Vec3> {
    let (deck, wl, bilge) = hb;
    let depth = deck_z - keel_z;
    let p = |y: f32, z: f32| Vec3::new(x - rake_m * (deck_z - z) / depth, y, z);
    let side = [
        (deck, deck_z),
        (0.5 * (deck + wl), 0.5 * (deck_z + wl_z)),
        (wl, wl_z),
        (bilge + 0.8 * (wl - bilge), keel_z + 1.4),
        (bilge + 0.3 * (wl - bilge), keel_z + 0.3),
        (bilge, keel_z),
    ];
    let mut pts: Vec<Vec3> = side.iter().map(|&(y, z)| p(y, z)).collect();
    pts.push(p(0.0, keel_z));
    pts.extend(side.iter().rev().map(|&(y, z)| p(-y, z)));
    pts
}

pub(super) fn generate(d: &Dims, out: &mut Vec<GeneratedMesh>) -> Result<(), MeshGenError> {
    let hull = d.boxed("vessel", "hull", "vessel hull")?;
    hull_and_deck(&hull, out);
    let accommodation = d.boxed("vessel", "accommodation", "accommodation")?;
    let bridge = d.boxed("vessel", "bridge", "bridge")?;
    superstructure(&accommodation, &bridge, out);
    Ok(())
}

fn hull_and_deck(h: &BoxEnv, out: &mut Vec<GeneratedMesh>) {
    let (stern, bow, beam) = (h.lo.x, h.hi.x, h.size().y);
    let (keel, deck) = (h.lo.z, h.hi.z);
    let wl = keel + 0.55 * (deck - keel);
    let bow_len = (0.3 * (bow - stern)).min(26.0);
    let rake = 0.25 * bow_len;
    let start = bow - bow_len;
    let mut stations = vec![(stern, 0.0f32)];
    for k in 0..=BOW_SECTIONS {
        let f = k as f32 / BOW_SECTIONS as f32;
        // finer towards the stem, where the shape turns fastest
        let f = 1.0 - (1.0 - f) * (1.0 - f);
        stations.push((start + f * bow_len, f));
    }
    let sections: Vec<Vec<Vec3>> = stations
        .iter()
        .map(|&(x, f)| section(x, keel, deck, wl, half_breadths(beam, f), rake * f))
        .collect();
    let mut b = MeshBuilder::new();
    b.loft(&sections);
    // the transom (the stern section is convex)
    b.fan(&sections[0]);
    // the bulwark on the deck edge, its top rail a little inboard
    for sign in [1.0f32, -1.0] {
        let rows: Vec<Vec<Vec3>> = stations
            .iter()
            .map(|&(x, f)| {
                let y = sign * half_breadths(beam, f).0;
                vec![Vec3::new(x, y, deck), Vec3::new(x, y, deck + BULWARK_M)]
            })
            .collect();
        b.loft(&rows);
    }
    let top = |x: f32, y: f32| Vec3::new(x, y, deck + BULWARK_M);
    b.quad(
        top(stern, 0.5 * beam),
        top(stern, -0.5 * beam),
        top(stern, -0.5 * beam) - Vec3::Z * BULWARK_M,
        top(stern, 0.5 * beam) - Vec3::Z * BULWARK_M,
    );
    super::push(out, "vessel_hull", "vessel", b);

    // the deck: the outline at deck level (convex), a little above the hull's edge
    let mut outline: Vec<Vec3> = stations
        .iter()
        .map(|&(x, f)| Vec3::new(x, half_breadths(beam, f).0, deck + 0.02))
        .collect();
    let starboard: Vec<Vec3> = outline.iter().rev().map(|p| Vec3::new(p.x, -p.y, p.z)).collect();
    outline.extend(starboard);
    let mut b = MeshBuilder::new();
    b.fan(&outline);
    push(out, "vessel_deck", "vessel", b);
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
