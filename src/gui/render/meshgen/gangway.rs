//! The gangway: the pedestal with its stair and landing, the slewing ring and
//! king with the luffing-pin cheeks and the operator's console, the luffing boom
//! as a walkway (box-girder sides, handrail truss, root floor) and the telescopic
//! section that slides inside it with its grating and rails.
//!
//! Sized from the envelopes `pedestal/pedestal` (cylinder), `luff_boom/boom` and
//! `tele_boom/boom` (boxes) and the joints `luff` (pin height) and `telescope`
//! (where the section starts on the boom).

use super::{push, Dims, GeneratedMesh, MeshBuilder, MeshGenError};
use glam::Vec3;

/// Handrail height above the walking surface, m (EN ISO 14122-3: 1.1 m).
const RAIL_M: f32 = 1.1;
/// Stair rise and going per step, m.
const RISE_M: f32 = 0.2;
const GOING_M: f32 = 0.25;

/// The walking surface of the telescopic section in its own frame (z), m: the
/// top of its envelope.
pub(super) fn walk_z(tele_hi_z: f32) -> f32 {
    tele_hi_z + 0.01
}

/// Where the operator's eye is at the console, in the king's frame, m: 1.65 m
/// above the operator's platform (level with the walkway, `walkway_z_m` in the
/// king's frame), beside the root.
pub(super) fn console_eye(walkway_z_m: f32) -> Vec3 {
    Vec3::new(-0.45, -1.05, walkway_z_m + 1.65)
}

pub(super) fn generate(d: &Dims, out: &mut Vec<GeneratedMesh>) -> Result<(), MeshGenError> {
    let ped = d.cylinder("pedestal", "pedestal", "pedestal")?;
    let luff = d.boxed("luff_boom", "boom", "luffing boom")?;
    let tele = d.boxed("tele_boom", "boom", "telescopic section")?;
    let pin = d.joint_offset("luff_boom")?;
    let tele_start = d.joint_offset("tele_boom")?;
    let walk = walk_z(tele.hi.z);
    let land_z = pin.z + walk;

    // pedestal: a flanged column; the stair up to the landing behind the king
    let mut b = MeshBuilder::new();
    b.cylinder_z(ped.centre.x, ped.centre.y, ped.radius, ped.z0, ped.z0 + 0.12, 24);
    b.cylinder_z(ped.centre.x, ped.centre.y, 0.9 * ped.radius, ped.z0 + 0.12, ped.z1, 24);
    push(out, "pedestal", "pedestal", b);

    let mut s = MeshBuilder::new();
    let back = ped.centre.x - ped.radius - 0.1;
    let land_x = back - 1.1;
    s.aabb(Vec3::new(land_x, -0.7, land_z - 0.08), Vec3::new(back, 0.7, land_z));
    for (x, y) in [(land_x, -0.65), (land_x, 0.65), (back, -0.65), (back, 0.65)] {
        s.beam(
            Vec3::new(x, y, ped.z0),
            Vec3::new(x, y, land_z - 0.08),
            0.1,
            0.1,
            Vec3::X,
        );
    }
    let steps = (land_z / RISE_M).ceil() as usize;
    let rise = land_z / steps as f32;
    let foot_x = land_x - GOING_M * (steps - 1) as f32;
    for k in 1..steps {
        let x = land_x - GOING_M * k as f32;
        let z = land_z - rise * k as f32;
        s.aabb(Vec3::new(x, -0.45, z - 0.04), Vec3::new(x + GOING_M, 0.45, z));
    }
    for y in [-0.5f32, 0.5] {
        let (top, bottom) = (Vec3::new(land_x, y, land_z), Vec3::new(foot_x, y, ped.z0));
        s.beam(bottom, top, 0.05, 0.25, Vec3::Z);
        let up = Vec3::Z * RAIL_M;
        s.tube(bottom + up, top + up, 0.025, 6);
        s.tube(top + up, Vec3::new(back, y, land_z) + up, 0.025, 6);
        for p in [bottom, top, Vec3::new(back, y, land_z)] {
            s.tube(p, p + up, 0.02, 6);
        }
    }
    push(out, "pedestal_stair", "pedestal", s);

    // king: the slewing ring on the pedestal, the column, the cheeks that carry the luffing pin
    let mut r = MeshBuilder::new();
    r.cylinder_z(0.0, 0.0, 0.95 * ped.radius, ped.z1, ped.z1 + 0.15, 24);
    for k in 0..12 {
        let a = std::f32::consts::TAU * k as f32 / 12.0;
        let p = Vec3::new(a.cos(), a.sin(), 0.0) * (0.95 * ped.radius + 0.01);
        r.aabb(
            p - Vec3::new(0.03, 0.03, 0.0) + Vec3::Z * ped.z1,
            p + Vec3::new(0.03, 0.03, 0.2) + Vec3::Z * ped.z1,
        );
    }
    push(out, "slew_ring", "king", r);

    let mut k = MeshBuilder::new();
    let half_w = 0.5 * luff.size().y;
    k.cylinder_z(0.0, 0.0, 0.7 * ped.radius, ped.z1 + 0.15, pin.z - 0.35, 24);
    k.aabb(
        Vec3::new(-0.6, -half_w - 0.1, pin.z - 0.45),
        Vec3::new(0.6, half_w + 0.1, pin.z - 0.3),
    );
    for y in [-half_w - 0.1, half_w + 0.02] {
        k.aabb(
            Vec3::new(-0.35, y, pin.z - 0.35),
            Vec3::new(0.35, y + 0.08, pin.z + 0.3),
        );
    }
    // the operator's platform beside the root, and its console
    let eye = console_eye(land_z);
    k.aabb(
        Vec3::new(-1.0, -1.55, land_z - 0.08),
        Vec3::new(0.2, -half_w - 0.12, land_z),
    );
    push(out, "king", "king", k);
    let mut c = MeshBuilder::new();
    c.aabb(
        Vec3::new(eye.x + 0.35, eye.y - 0.3, land_z),
        Vec3::new(eye.x + 0.6, eye.y + 0.3, land_z + 0.9),
    );
    c.quad(
        Vec3::new(eye.x + 0.35, eye.y - 0.3, land_z + 0.9),
        Vec3::new(eye.x + 0.35, eye.y + 0.3, land_z + 0.9),
        Vec3::new(eye.x + 0.6, eye.y + 0.3, land_z + 1.0),
        Vec3::new(eye.x + 0.6, eye.y - 0.3, land_z + 1.0),
    );
    push(out, "console", "king", c);

    // luffing boom: box-girder sides to a kick plate above the walkway, a handrail
    // truss above, bottom chords the telescopic section runs on, a root floor
    let mut g = MeshBuilder::new();
    let (x0, x1) = (luff.lo.x, luff.hi.x);
    let kick = walk + 0.15;
    for y in [luff.lo.y, luff.hi.y - 0.02] {
        g.aabb(Vec3::new(x0, y, luff.lo.z), Vec3::new(x1, y + 0.02, kick));
    }
    for y in [luff.lo.y + 0.02, luff.hi.y - 0.14] {
        g.aabb(Vec3::new(x0, y, luff.lo.z), Vec3::new(x1, y + 0.12, luff.lo.z + 0.12));
    }
    let bays = ((x1 - x0) / 1.0).round().max(1.0) as usize;
    let bay = (x1 - x0) / bays as f32;
    for i in 0..=bays {
        let x = (x0 + bay * i as f32).clamp(x0 + 0.04, x1 - 0.04);
        g.aabb(
            Vec3::new(x - 0.04, luff.lo.y, luff.lo.z),
            Vec3::new(x + 0.04, luff.hi.y, luff.lo.z + 0.08),
        );
    }
    // the portal at the boom's end, over the walkway
    g.aabb(
        Vec3::new(x1 - 0.1, luff.lo.y, luff.hi.z - 0.1),
        Vec3::new(x1, luff.hi.y, luff.hi.z),
    );
    push(out, "luff_boom", "luff_boom", g);

    let mut h = MeshBuilder::new();
    for y in [luff.lo.y + 0.03, luff.hi.y - 0.03] {
        let at = |x: f32, z: f32| Vec3::new(x, y, z);
        h.tube(at(x0, luff.hi.z - 0.03), at(x1, luff.hi.z - 0.03), 0.035, 6);
        h.tube(
            at(x0, 0.5 * (kick + luff.hi.z)),
            at(x1, 0.5 * (kick + luff.hi.z)),
            0.02,
            8,
        );
        for i in 0..=bays {
            let x = x0 + bay * i as f32;
            h.tube(at(x, kick), at(x, luff.hi.z), 0.025, 6);
            if i < bays {
                let (a, b) = if i % 2 == 0 { (x, x + bay) } else { (x + bay, x) };
                h.tube(at(a, kick), at(b, luff.hi.z - 0.03), 0.018, 6);
            }
        }
    }
    push(out, "luff_handrails", "luff_boom", h);

    let mut f = MeshBuilder::new();
    f.aabb(
        Vec3::new(x0, luff.lo.y + 0.05, walk - 0.03),
        Vec3::new(tele_start.x, luff.hi.y - 0.05, walk),
    );
    push(out, "luff_floor", "luff_boom", f);

    // telescopic section: a closed box, its grating on top, its own rails
    let mut t = MeshBuilder::new();
    t.aabb(tele.lo, tele.hi);
    // the tip frame that carries the bumper
    t.aabb(
        Vec3::new(tele.hi.x - 0.12, tele.lo.y - 0.05, tele.lo.z - 0.1),
        Vec3::new(tele.hi.x, tele.hi.y + 0.05, tele.hi.z),
    );
    push(out, "tele_boom", "tele_boom", t);
    let mut gr = MeshBuilder::new();
    let gw = 0.5 * tele.size().y - 0.05;
    gr.aabb(
        Vec3::new(tele.lo.x, -gw, tele.hi.z),
        Vec3::new(tele.hi.x - 0.12, gw, walk + 0.01),
    );
    // grating bars across the walkway, every 0.3 m
    let n = ((tele.size().x - 0.12) / 0.3).floor() as usize;
    for i in 0..n {
        let x = tele.lo.x + 0.15 + 0.3 * i as f32;
        gr.aabb(Vec3::new(x, -gw, walk + 0.01), Vec3::new(x + 0.04, gw, walk + 0.025));
    }
    push(out, "tele_grating", "tele_boom", gr);
    let mut tr = MeshBuilder::new();
    let posts = ((tele.size().x) / 1.3).round().max(1.0) as usize;
    for y in [-gw, gw] {
        let at = |x: f32, z: f32| Vec3::new(x, y, z);
        let top = walk + RAIL_M - 0.05;
        tr.tube(at(tele.lo.x, top), at(tele.hi.x - 0.06, top), 0.03, 6);
        tr.tube(at(tele.lo.x, walk + 0.5), at(tele.hi.x - 0.06, walk + 0.5), 0.018, 6);
        for i in 0..=posts {
            let x = tele.lo.x + (tele.size().x - 0.06) * i as f32 / posts as f32;
            tr.tube(at(x, walk), at(x, top), 0.022, 6);
        }
    }
    push(out, "tele_handrails", "tele_boom", tr);
    Ok(())
}
