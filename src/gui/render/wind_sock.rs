//! The wind socks: one on the vessel's bridge roof, one on the turbine's
//! landing platform, each a mast with an orange-and-white striped sock that
//! streams downwind and lifts with the wind's speed, gusts included.
//!
//! A sock fills out fully at 15 kn (7.7 m/s), as an aviation wind cone is made
//! to: below that it droops, linearly from hanging straight down in calm air to
//! horizontal at 15 kn. Its five stripes read 3 kn each, as on a helideck.

use super::convert::mat4_from_isometry;
use super::frame::{srgb_to_linear, DrawItem, MESH_CYLINDER};
use crate::plant::station::WindSample;
use glam::{Mat4, Vec3};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};

/// The wind speed at which a sock streams horizontally, m/s (15 kn).
pub const FULL_EXTENSION_M_S: f64 = 7.7;
/// The mast's height above its foot, m.
pub const MAST_HEIGHT_M: f64 = 3.0;
/// The sock's length, m, and its radius at the mouth and the tail, m.
const SOCK_LENGTH_M: f64 = 1.8;
const MOUTH_RADIUS_M: f64 = 0.25;
const TAIL_RADIUS_M: f64 = 0.12;
const STRIPES: usize = 5;

/// Where the vessel's sock stands, in the vessel's frame, m: the bridge
/// roof's starboard wing (the roof is at z = 13 m).
pub const ON_VESSEL_M: [f64; 3] = [-13.0, -7.5, 13.0];
/// Where the platform's sock stands, in the platform's frame, m: its far
/// corner, clear of the landing zone.
pub const ON_PLATFORM_M: [f64; 3] = [1.5, 3.5, 0.2];

/// The angle of a sock below the horizontal in a wind of `speed_m_s`, rad:
/// π/2 in calm air, 0 from [`FULL_EXTENSION_M_S`] up.
pub fn droop_rad(speed_m_s: f64) -> f64 {
    std::f64::consts::FRAC_PI_2 * (1.0 - (speed_m_s / FULL_EXTENSION_M_S).clamp(0.0, 1.0))
}

/// The unit vector along the sock from its mouth to its tail, world frame.
pub fn sock_axis_in_world(wind: &WindSample) -> Vector3<f64> {
    let [tx, ty] = wind.towards_in_world();
    let droop = droop_rad(wind.speed_m_s);
    let (c, s) = (droop.cos(), droop.sin());
    Vector3::new(c * tx, c * ty, -s)
}

/// The draw items of one wind sock whose mast stands on `world_from_base`
/// (its foot at `foot_in_base`, its mast along the base's z): the mast, and
/// the sock from the mast's top along [`sock_axis_in_world`].
pub fn wind_sock_items(world_from_base: &Isometry3<f64>, foot_in_base: [f64; 3], wind: &WindSample) -> Vec<DrawItem> {
    let mast_steel = srgb_to_linear([0.55, 0.57, 0.6, 1.0]);
    let orange = srgb_to_linear([1.0, 0.35, 0.0, 1.0]);
    let white = srgb_to_linear([0.95, 0.95, 0.95, 1.0]);
    let foot = world_from_base * Point3::from(foot_in_base);
    let up = world_from_base.rotation * Vector3::z();
    let along = |from: Point3<f64>, dir: Vector3<f64>, length_m: f64, radius_m: f64| {
        let rot = UnitQuaternion::rotation_between(&Vector3::z(), &dir)
            .unwrap_or_else(|| UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI));
        let centre = from + dir * (0.5 * length_m);
        let iso = Isometry3::from_parts(Translation3::from(centre.coords), rot);
        mat4_from_isometry(&iso) * Mat4::from_scale(Vec3::new(radius_m as f32, radius_m as f32, length_m as f32))
    };
    let mut items = vec![DrawItem {
        mesh: MESH_CYLINDER,
        world_from_mesh: along(foot, up, MAST_HEIGHT_M, 0.04),
        rgba: mast_steel,
        emissive: false,
    }];
    let top = foot + up * MAST_HEIGHT_M;
    let axis = sock_axis_in_world(wind);
    let stripe_m = SOCK_LENGTH_M / STRIPES as f64;
    for k in 0..STRIPES {
        // each stripe a short cylinder, its radius stepping down to the tail
        let f = (k as f64 + 0.5) / STRIPES as f64;
        let radius_m = MOUTH_RADIUS_M + (TAIL_RADIUS_M - MOUTH_RADIUS_M) * f;
        items.push(DrawItem {
            mesh: MESH_CYLINDER,
            world_from_mesh: along(top + axis * (k as f64 * stripe_m), axis, stripe_m, radius_m),
            rgba: if k % 2 == 0 { orange } else { white },
            emissive: false,
        });
    }
    items
}

#[cfg(test)]
mod tests {
    use super::*;

    fn wind(speed_m_s: f64, from_deg: f64) -> WindSample {
        WindSample {
            speed_m_s,
            from_rad: from_deg.to_radians(),
        }
    }

    #[test]
    fn a_sock_hangs_in_calm_air_and_streams_downwind_from_fifteen_knots() {
        let calm = sock_axis_in_world(&wind(0.0, 30.0));
        assert!((calm - Vector3::new(0.0, 0.0, -1.0)).norm() < 1e-12, "{calm}");
        // a wind from the bow (+x) blows towards −x
        for speed in [FULL_EXTENSION_M_S, 20.0] {
            let full = sock_axis_in_world(&wind(speed, 0.0));
            assert!((full - Vector3::new(-1.0, 0.0, 0.0)).norm() < 1e-12, "{full}");
        }
        // from the beam (+y, 90°): towards −y, half raised at half the speed
        let half = sock_axis_in_world(&wind(0.5 * FULL_EXTENSION_M_S, 90.0));
        let s = std::f64::consts::FRAC_1_SQRT_2;
        assert!((half - Vector3::new(0.0, -s, -s)).norm() < 1e-12, "{half}");
    }

    #[test]
    fn the_sock_starts_at_the_mast_top_and_points_along_its_axis() {
        let base = Isometry3::new(Vector3::new(10.0, -2.0, 1.0), Vector3::new(0.0, 0.0, 0.3));
        let w = wind(12.0, 45.0);
        let items = wind_sock_items(&base, [1.0, 2.0, 0.5], &w);
        assert_eq!(items.len(), 1 + STRIPES);
        let top = base * Point3::new(1.0, 2.0, 0.5 + MAST_HEIGHT_M);
        let mouth_centre = items[1].world_from_mesh.transform_point3(Vec3::new(0.0, 0.0, -0.5));
        let tail_centre = items[STRIPES]
            .world_from_mesh
            .transform_point3(Vec3::new(0.0, 0.0, 0.5));
        let top = Vec3::new(top.x as f32, top.y as f32, top.z as f32);
        assert!((mouth_centre - top).length() < 1e-4, "{mouth_centre} vs {top}");
        let a = sock_axis_in_world(&w);
        let want = top + Vec3::new(a.x as f32, a.y as f32, a.z as f32) * SOCK_LENGTH_M as f32;
        assert!((tail_centre - want).length() < 1e-4, "{tail_centre} vs {want}");
    }
}
