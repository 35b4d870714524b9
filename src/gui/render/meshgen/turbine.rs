//! The turbine's access: the boat landing (two fender tubes and the ladder
//! between them, from below the troughs up to the platform), the access platform
//! (grating, edge frame, brackets to the transition piece, railing with the gate
//! where the gangway lands) and the landing-zone marking behind the bumper bar.
//!
//! Sized from the envelopes `tower/monopile` (cylinder) and `platform/deck`
//! (box) and the joint `platform_face` (where the bumper pushes).

use super::{push, Dims, GeneratedMesh, MeshBuilder, MeshGenError};
use crate::gui::render::frame::STILL_WATER_Z_M;
use glam::Vec3;

/// Half-width of the gate in the railing, and of the marked landing zone, m.
pub const LANDING_ZONE_HALF_WIDTH_M: f32 = 0.85;
const RAIL_M: f32 = 1.1;

pub(super) fn generate(d: &Dims, out: &mut Vec<GeneratedMesh>) -> Result<(), MeshGenError> {
    let mp = d.cylinder("tower", "monopile", "boat landing")?;
    let deck = d.boxed("platform", "deck", "access platform")?;
    let platform = d.joint_offset("platform")?;
    let face = d.joint_offset("platform_face")?;

    // boat landing on the transition piece, facing the vessel (−x), in the tower frame
    let mut bl = MeshBuilder::new();
    let x_tube = mp.centre.x - mp.radius - 0.55;
    let (z_low, z_top) = (STILL_WATER_Z_M as f32 - 3.0, platform.z + deck.lo.z);
    for y in [-0.9f32, 0.9] {
        bl.tube(Vec3::new(x_tube, y, z_low), Vec3::new(x_tube, y, z_top), 0.16, 12);
        let mut z = z_low + 0.5;
        while z < z_top {
            bl.beam(
                Vec3::new(x_tube, y, z),
                Vec3::new(mp.centre.x - mp.radius + 0.05, y, z),
                0.12,
                0.2,
                Vec3::Z,
            );
            z += 2.0;
        }
    }
    push(out, "boat_landing", "tower", bl);
    let mut ld = MeshBuilder::new();
    let x_ladder = mp.centre.x - mp.radius - 0.3;
    for y in [-0.25f32, 0.25] {
        ld.beam(
            Vec3::new(x_ladder, y, z_low + 1.0),
            Vec3::new(x_ladder, y, z_top),
            0.05,
            0.08,
            Vec3::X,
        );
    }
    let mut z = z_low + 1.2;
    while z < z_top {
        ld.tube(Vec3::new(x_ladder, -0.25, z), Vec3::new(x_ladder, 0.25, z), 0.015, 6);
        z += 0.3;
    }
    push(out, "ladder", "tower", ld);

    // the access platform, in its own frame
    let mut g = MeshBuilder::new();
    g.aabb(Vec3::new(deck.lo.x, deck.lo.y, deck.hi.z - 0.05), deck.hi);
    let bars = (deck.size().x / 0.25).floor() as usize;
    for i in 0..bars {
        let x = deck.lo.x + 0.1 + 0.25 * i as f32;
        g.aabb(
            Vec3::new(x, deck.lo.y, deck.hi.z),
            Vec3::new(x + 0.03, deck.hi.y, deck.hi.z + 0.012),
        );
    }
    push(out, "platform_grating", "platform", g);

    let mut fr = MeshBuilder::new();
    let (lo, hi) = (deck.lo, deck.hi);
    for (a, b) in [
        (Vec3::new(lo.x, lo.y, lo.z), Vec3::new(lo.x + 0.2, hi.y, hi.z - 0.05)),
        (Vec3::new(hi.x - 0.2, lo.y, lo.z), Vec3::new(hi.x, hi.y, hi.z - 0.05)),
        (Vec3::new(lo.x, lo.y, lo.z), Vec3::new(hi.x, lo.y + 0.2, hi.z - 0.05)),
        (Vec3::new(lo.x, hi.y - 0.2, lo.z), Vec3::new(hi.x, hi.y, hi.z - 0.05)),
    ] {
        fr.aabb(a, b);
    }
    // brackets from under the outer edge down to the transition piece
    let wall_x = deck.hi.x;
    for y in [
        lo.y + 0.5,
        -0.5 * LANDING_ZONE_HALF_WIDTH_M,
        0.5 * LANDING_ZONE_HALF_WIDTH_M,
        hi.y - 0.5,
    ] {
        fr.beam(
            Vec3::new(lo.x + 0.3, y, lo.z),
            Vec3::new(wall_x, y, lo.z - 2.0),
            0.15,
            0.2,
            Vec3::Z,
        );
    }
    // railing on three sides; a gate in the outer one where the gangway lands
    let top = hi.z + RAIL_M;
    let mid = hi.z + 0.5 * RAIL_M;
    let mut rail = |a: Vec3, b: Vec3, posts: usize| {
        for z in [top, mid] {
            fr.tube(Vec3::new(a.x, a.y, z), Vec3::new(b.x, b.y, z), 0.03, 6);
        }
        fr.beam(
            Vec3::new(a.x, a.y, hi.z + 0.075),
            Vec3::new(b.x, b.y, hi.z + 0.075),
            0.01,
            0.15,
            Vec3::Z,
        );
        for i in 0..=posts {
            let p = a + (b - a) * (i as f32 / posts as f32);
            fr.tube(Vec3::new(p.x, p.y, hi.z), Vec3::new(p.x, p.y, top), 0.03, 6);
        }
    };
    let (ex, ey) = (lo.x + 0.03, hi.y - 0.03);
    rail(Vec3::new(ex, ey, 0.0), Vec3::new(hi.x, ey, 0.0), 4);
    rail(Vec3::new(ex, -ey, 0.0), Vec3::new(hi.x, -ey, 0.0), 4);
    let gate = LANDING_ZONE_HALF_WIDTH_M;
    rail(Vec3::new(ex, ey, 0.0), Vec3::new(ex, gate, 0.0), 3);
    rail(Vec3::new(ex, -ey, 0.0), Vec3::new(ex, -gate, 0.0), 3);
    push(out, "platform_frame", "platform", fr);

    // landing zone: a black-and-yellow striped board on the platform's edge
    // behind the bumper bar, and a yellow band on the grating at the gate
    let mut yb = MeshBuilder::new();
    let mut kb = MeshBuilder::new();
    let xb = face.x - 0.02;
    let (zb0, zb1) = (lo.z - 0.35, hi.z - 0.05);
    yb.quad(
        Vec3::new(xb, -gate, zb0),
        Vec3::new(xb, gate, zb0),
        Vec3::new(xb, gate, zb1),
        Vec3::new(xb, -gate, zb1),
    );
    // stripes leaning at 45°, clipped to the board's sides
    let (stripe, h) = (0.2f32, zb1 - zb0);
    let clip = |y: f32| y.clamp(-gate, gate);
    let mut y = -gate - h;
    while y < gate {
        let (a, b) = (y, y + stripe);
        let x = xb - 0.005;
        kb.quad(
            Vec3::new(x, clip(a), zb0),
            Vec3::new(x, clip(b), zb0),
            Vec3::new(x, clip(b + h), zb1),
            Vec3::new(x, clip(a + h), zb1),
        );
        y += 2.0 * stripe;
    }
    let zt = hi.z + 0.015;
    yb.quad(
        Vec3::new(lo.x + 0.05, -gate, zt),
        Vec3::new(lo.x + 0.55, -gate, zt),
        Vec3::new(lo.x + 0.55, gate, zt),
        Vec3::new(lo.x + 0.05, gate, zt),
    );
    // the band's stripes, at 45° like the board's
    let (x0, x1) = (lo.x + 0.05, lo.x + 0.55);
    let depth = x1 - x0;
    let mut y = -gate - depth;
    while y < gate {
        let x = |f: f32| x0 + f * depth;
        kb.quad(
            Vec3::new(x(0.0), clip(y), zt + 0.003),
            Vec3::new(x(0.0), clip(y + stripe), zt + 0.003),
            Vec3::new(x(1.0), clip(y + stripe + depth), zt + 0.003),
            Vec3::new(x(1.0), clip(y + depth), zt + 0.003),
        );
        y += 2.0 * stripe;
    }
    push(out, "landing_zone_yellow", "platform", yb);
    push(out, "landing_zone_black", "platform", kb);
    Ok(())
}
