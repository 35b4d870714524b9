//! Light for the view: the time of day (sun or moon, sky, haze), the visibility
//! (rain or fog), and the floodlights that light the gangway and the deck at
//! dusk and at night.
//!
//! The sums are in lux. Classification rules for offshore access ask for about
//! 220 lx on a walkway in use and 50 lx of emergency lighting (DNV-ST-0358
//! refers to EN 12464-2 for the illuminance), so each floodlight is given the
//! intensity (cd) that puts its share of that on its aim point, and
//! [`illuminance_lux`] — the law the shader uses, E = I cos θ / d² inside the
//! beam — says what falls on any point. A camera exposure per time of day turns
//! lux into display values, as an eye or a camera adapts.

use super::camera::CameraRig;
use glam::Vec3;
use nalgebra::{Isometry3, Point3, Vector3};

/// When the scene is seen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum TimeOfDay {
    #[default]
    Day,
    Dusk,
    Night,
}

impl TimeOfDay {
    pub const ALL: [TimeOfDay; 3] = [TimeOfDay::Day, TimeOfDay::Dusk, TimeOfDay::Night];
    pub fn name(self) -> &'static str {
        match self {
            TimeOfDay::Day => "day",
            TimeOfDay::Dusk => "dusk",
            TimeOfDay::Night => "night",
        }
    }
    pub fn parse(s: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|t| t.name() == s)
    }
}

/// What the floodlights do.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Floodlights {
    /// On after sunset (dusk and night), off by day.
    #[default]
    Auto,
    /// Emergency lighting only: 50 lx on the walkway.
    Emergency,
    Off,
}

impl Floodlights {
    pub const ALL: [Floodlights; 3] = [Floodlights::Auto, Floodlights::Emergency, Floodlights::Off];
    pub fn name(self) -> &'static str {
        match self {
            Floodlights::Auto => "auto",
            Floodlights::Emergency => "emergency",
            Floodlights::Off => "off",
        }
    }
    pub fn parse(s: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|t| t.name() == s)
    }
}

/// Walkway illuminance the floodlights are designed for, lx.
pub const WALKWAY_LUX: f64 = 220.0;
/// Emergency lighting on the walkway, lx.
pub const EMERGENCY_LUX: f64 = 50.0;
/// The visibility by default, m: clear air over the sea with some haze.
pub const CLEAR_VISIBILITY_M: f64 = 1800.0;
/// Meteorological visibility is where contrast falls to 2 % (Koschmieder):
/// extinction σ = −ln 0.02 / V ≈ 3.912 / V.
const KOSCHMIEDER: f64 = 3.912;

/// The view's conditions, set in the panels or on the command line.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Conditions {
    pub time_of_day: TimeOfDay,
    pub floodlights: Floodlights,
    /// Meteorological visibility, m (rain or fog shorten it).
    pub visibility_m: f64,
    /// Wind ripples on the sea (shading only). The window turns them off on a
    /// software renderer, where they cost about a tenth of the frame.
    pub ripples: bool,
}

impl Default for Conditions {
    fn default() -> Self {
        Self {
            time_of_day: TimeOfDay::Day,
            floodlights: Floodlights::Auto,
            visibility_m: CLEAR_VISIBILITY_M,
            ripples: true,
        }
    }
}

impl Conditions {
    /// Visibilities the panels and `--visibility-m` accept, m.
    pub const VISIBILITY_RANGE_M: (f64, f64) = (20.0, 20_000.0);

    /// The illuminance the floodlights put on the walkway, lx (0: off).
    pub fn walkway_lux(&self) -> f64 {
        match (self.floodlights, self.time_of_day) {
            (Floodlights::Off, _) | (Floodlights::Auto, TimeOfDay::Day) => 0.0,
            (Floodlights::Emergency, _) => EMERGENCY_LUX,
            (Floodlights::Auto, _) => WALKWAY_LUX,
        }
    }

    /// Fog extinction, 1/m.
    pub fn fog_density_per_m(&self) -> f64 {
        KOSCHMIEDER
            / self
                .visibility_m
                .clamp(Self::VISIBILITY_RANGE_M.0, Self::VISIBILITY_RANGE_M.1)
    }
}

/// Where a floodlight is fixed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mount {
    Vessel,
    /// The slewing king: it turns with the gangway.
    King,
    /// The gangway tip.
    Tip,
    /// The turbine (the world).
    Turbine,
}

/// A floodlight: where it is, what it lights, and its share of the design
/// illuminance on that point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Floodlight {
    pub name: &'static str,
    pub mount: Mount,
    /// Position and aim point in the mount's frame, m.
    pub at: Point3<f64>,
    pub aim: Point3<f64>,
    /// Half-angle of the beam, rad (a smooth edge over its outer fifth).
    pub half_angle_rad: f64,
    /// Fraction of the design illuminance it puts on its aim point.
    pub share: f64,
}

/// A floodlight placed in the world for one frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lamp {
    pub position: Point3<f64>,
    /// Unit beam axis.
    pub direction: Vector3<f64>,
    /// Luminous intensity on the axis, cd.
    pub intensity_cd: f64,
    pub cos_outer: f64,
    pub cos_inner: f64,
}

/// The floodlights of the built-in scene, placed from the model's joints: two
/// on the king's head lighting the luffing boom's walkway, one on the tip
/// lighting the landing zone, two on the accommodation front lighting the
/// deck and the stair, one on the turbine's platform.
pub fn floodlights(model: &crate::model::Model) -> Vec<Floodlight> {
    let walk_z = super::meshgen::walkway_in_king_z_m(model);
    // the face is fixed in the world: any joint values place it
    let poses = crate::model::kinematics::link_poses_in_world(
        model,
        &Isometry3::identity(),
        &crate::model::kinematics::JointVector::zeros(),
    );
    let face = model
        .platform_face_link
        .map_or_else(|| Vector3::new(9.3, 0.0, 1.8), |i| poses[i].translation.vector);
    let deg = f64::to_radians;
    vec![
        Floodlight {
            name: "boom port",
            mount: Mount::King,
            at: Point3::new(-0.8, 0.75, walk_z + 3.4),
            aim: Point3::new(3.0, 0.0, walk_z),
            half_angle_rad: deg(40.0),
            share: 0.5,
        },
        Floodlight {
            name: "boom starboard",
            mount: Mount::King,
            at: Point3::new(-0.8, -0.75, walk_z + 3.4),
            aim: Point3::new(3.0, 0.0, walk_z),
            half_angle_rad: deg(40.0),
            share: 0.5,
        },
        Floodlight {
            name: "tip",
            mount: Mount::Tip,
            at: Point3::new(-0.6, 0.0, 1.6),
            aim: Point3::new(1.2, 0.0, -0.2),
            half_angle_rad: deg(35.0),
            share: 1.0,
        },
        Floodlight {
            name: "deck port",
            mount: Mount::Vessel,
            at: Point3::new(-10.8, 4.0, 8.0),
            aim: Point3::new(-2.5, 1.0, 0.0),
            half_angle_rad: deg(30.0),
            share: 0.5,
        },
        Floodlight {
            name: "deck starboard",
            mount: Mount::Vessel,
            at: Point3::new(-10.8, -4.0, 8.0),
            aim: Point3::new(-2.5, -1.0, 0.0),
            half_angle_rad: deg(30.0),
            share: 0.5,
        },
        Floodlight {
            name: "platform",
            mount: Mount::Turbine,
            at: Point3::new(face.x + 3.5, 0.0, face.z + 4.5),
            aim: Point3::new(face.x + 0.5, 0.0, face.z),
            half_angle_rad: deg(45.0),
            share: 1.0,
        },
    ]
}

/// Smooth beam edge: 1 inside `cos_inner`, 0 outside `cos_outer`.
fn beam(cos_theta: f64, cos_outer: f64, cos_inner: f64) -> f64 {
    let t = ((cos_theta - cos_outer) / (cos_inner - cos_outer).max(1e-6)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// Places the floodlights on `rig` with intensities for `lux` on their aim
/// points (0: none).
pub fn lamps(lights: &[Floodlight], rig: &CameraRig, lux: f64) -> Vec<Lamp> {
    if lux <= 0.0 {
        return Vec::new();
    }
    lights
        .iter()
        .map(|f| {
            let frame = match f.mount {
                Mount::Vessel => rig.world_from_vessel,
                Mount::King => rig.world_from_king,
                Mount::Tip => rig.world_from_tip,
                Mount::Turbine => Isometry3::identity(),
            };
            let (p, aim) = (frame * f.at, frame * f.aim);
            let d = aim - p;
            let dist = d.norm().max(0.1);
            let dir = d / dist;
            // on the aim point of a horizontal walkway: E = I cos(incidence) / d²
            let incidence = (-dir.z).max(0.2);
            Lamp {
                position: p,
                direction: dir,
                intensity_cd: f.share * lux * dist * dist / incidence,
                cos_outer: f.half_angle_rad.cos(),
                cos_inner: (0.8 * f.half_angle_rad).cos(),
            }
        })
        .collect()
}

/// Illuminance on a surface at `point` with unit `normal` from `lamps`, lx
/// (no shadows: the floodlights cast none in this model).
pub fn illuminance_lux(lamps: &[Lamp], point: &Point3<f64>, normal: &Vector3<f64>) -> f64 {
    lamps
        .iter()
        .map(|l| {
            let to_lamp = l.position - point;
            let d2 = to_lamp.norm_squared().max(1e-4);
            let to_lamp = to_lamp / d2.sqrt();
            let cos_surface = normal.dot(&to_lamp).max(0.0);
            let cos_beam = l.direction.dot(&-to_lamp);
            l.intensity_cd * beam(cos_beam, l.cos_outer, l.cos_inner) * cos_surface / d2
        })
        .sum()
}

/// Sun (or moon), sky and haze for a time of day, in lux and display colours.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sky {
    /// Unit vector towards the sun or moon.
    pub sun_dir: Vec3,
    /// Illuminance from it on a surface facing it, lx, and its colour.
    pub sun_lux: f32,
    pub sun_rgb: Vec3,
    /// Ambient illuminance from the sky above and the sea below, lx (rgb).
    pub sky_ambient_lux: Vec3,
    pub ground_ambient_lux: Vec3,
    /// Display value per lx.
    pub exposure: f32,
    /// Horizon (haze) and zenith colours, display values.
    pub horizon_rgb: Vec3,
    pub zenith_rgb: Vec3,
    /// Brightness of the sun's disc in the sky.
    pub disc: f32,
}

impl Sky {
    pub fn of(t: TimeOfDay) -> Self {
        match t {
            // the look the scene had before (sun 1.7 display units at 100 klx)
            TimeOfDay::Day => Sky {
                sun_dir: Vec3::new(-0.45, -0.55, 0.70).normalize(),
                sun_lux: 100_000.0,
                sun_rgb: Vec3::new(1.0, 0.96, 0.88),
                sky_ambient_lux: Vec3::new(0.32, 0.40, 0.50) / 1.7e-5,
                ground_ambient_lux: Vec3::new(0.10, 0.13, 0.16) / 1.7e-5,
                exposure: 1.7e-5,
                horizon_rgb: Vec3::new(0.62, 0.72, 0.80),
                zenith_rgb: Vec3::new(0.16, 0.34, 0.62),
                disc: 4.0,
            },
            // the sun 4° up in the west-south-west, reddened; the sky does most of the lighting
            TimeOfDay::Dusk => Sky {
                sun_dir: Vec3::new(-0.55, -0.83, 0.07).normalize(),
                sun_lux: 1_500.0,
                sun_rgb: Vec3::new(1.0, 0.55, 0.28),
                sky_ambient_lux: Vec3::new(250.0, 260.0, 330.0),
                ground_ambient_lux: Vec3::new(60.0, 60.0, 80.0),
                exposure: 1.7 / 2_600.0,
                horizon_rgb: Vec3::new(0.80, 0.48, 0.30),
                zenith_rgb: Vec3::new(0.10, 0.14, 0.32),
                disc: 3.0,
            },
            // a half moon (0.1 lx) and starlight; exposure for the floodlit walkway
            TimeOfDay::Night => Sky {
                sun_dir: Vec3::new(0.3, 0.6, 0.5).normalize(),
                sun_lux: 0.1,
                sun_rgb: Vec3::new(0.75, 0.82, 1.0),
                sky_ambient_lux: Vec3::new(0.03, 0.04, 0.07),
                ground_ambient_lux: Vec3::new(0.01, 0.01, 0.02),
                exposure: 1.7 / 500.0,
                horizon_rgb: Vec3::new(0.012, 0.016, 0.028),
                zenith_rgb: Vec3::new(0.002, 0.003, 0.008),
                disc: 0.6,
            },
        }
    }
}

/// Everything the renderer needs to light one frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Lighting {
    pub sky: Sky,
    pub lamps: Vec<Lamp>,
    pub fog_density_per_m: f32,
    /// Unit direction the swell travels in (x, y), when there is one.
    pub swell_dir: Option<[f32; 2]>,
    pub time_s: f32,
}

impl Lighting {
    pub fn new(
        c: &Conditions,
        lights: &[Floodlight],
        rig: &CameraRig,
        swell_dir: Option<[f32; 2]>,
        time_s: f64,
    ) -> Self {
        Self {
            sky: Sky::of(c.time_of_day),
            lamps: lamps(lights, rig, c.walkway_lux()),
            fog_density_per_m: c.fog_density_per_m() as f32,
            swell_dir: swell_dir.filter(|_| c.ripples),
            time_s: time_s as f32,
        }
    }
}

impl Default for Lighting {
    fn default() -> Self {
        Self {
            sky: Sky::of(TimeOfDay::Day),
            lamps: Vec::new(),
            fog_density_per_m: Conditions::default().fog_density_per_m() as f32,
            swell_dir: None,
            time_s: 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::kinematics::JointVector;
    use crate::plant::scene::Scene;
    use crate::plant::vessel::VesselConfig;

    fn rig(q: JointVector) -> (crate::model::Model, CameraRig) {
        let scene = Scene::builtin(&VesselConfig::Still).unwrap();
        let rig = CameraRig::new(&scene.model, &Isometry3::identity(), &q);
        (scene.model, rig)
    }

    /// Points along the luffing boom's walkway, 1 to 5 m from the pin.
    fn walkway(model: &crate::model::Model, q: &JointVector) -> Vec<(Point3<f64>, Vector3<f64>)> {
        let poses = crate::model::kinematics::link_poses_in_world(model, &Isometry3::identity(), q);
        let boom = poses[model.link_index("luff_boom").unwrap()];
        (1..=5)
            .map(|x| (boom * Point3::new(x as f64, 0.0, 0.41), boom * Vector3::z()))
            .collect()
    }

    #[test]
    fn the_walkway_gets_its_design_illuminance_and_the_emergency_lighting_its_50_lux() {
        // level, then slewed and luffed up (the boom lights are on the king: they slew
        // with the boom, but a luffed walkway tilts away from their aim)
        for q in [
            JointVector::new(0.0, 0.0, 1.0),
            JointVector::new(0.6, 0.0, 2.5),
            JointVector::new(0.6, 0.2, 2.5),
        ] {
            let (model, rig) = rig(q);
            let lights = floodlights(&model);
            let mid = walkway(&model, &q);
            let night = Conditions {
                time_of_day: TimeOfDay::Night,
                ..Default::default()
            };
            let emergency = Conditions {
                floodlights: Floodlights::Emergency,
                ..night
            };
            let on = lamps(&lights, &rig, night.walkway_lux());
            let low = lamps(&lights, &rig, emergency.walkway_lux());
            // the two boom lights alone put the design value on their aim point (3 m
            // along), by the shader's law
            let boom = lamps(&lights[..2], &rig, night.walkway_lux());
            let e = illuminance_lux(&boom, &mid[2].0, &mid[2].1);
            if q[1] == 0.0 {
                assert!((e - WALKWAY_LUX).abs() / WALKWAY_LUX < 1e-6, "{e} lx at the aim point");
            }
            // with the others (the tip's and the deck's spill over) no point from 1 to
            // 5 m along falls far below it, and the light is even enough (E_min / E_max
            // at least 0.25, as EN 12464-2 asks of a walkway's uniformity)
            let all: Vec<f64> = mid.iter().map(|(p, n)| illuminance_lux(&on, p, n)).collect();
            let (lo, hi) = all.iter().fold((f64::MAX, 0.0f64), |(l, h), e| (l.min(*e), h.max(*e)));
            assert!(lo > 0.5 * WALKWAY_LUX && lo / hi >= 0.25, "{all:?} lx");
            for (p, n) in &mid {
                let e = illuminance_lux(&on, p, n);
                let e_low = illuminance_lux(&low, p, n);
                assert!((e_low / e - EMERGENCY_LUX / WALKWAY_LUX).abs() < 1e-9);
            }
        }
    }

    #[test]
    fn the_floodlights_are_off_by_day_and_on_at_dusk() {
        let c = |time_of_day, floodlights| Conditions {
            time_of_day,
            floodlights,
            ..Default::default()
        };
        assert_eq!(c(TimeOfDay::Day, Floodlights::Auto).walkway_lux(), 0.0);
        assert_eq!(c(TimeOfDay::Dusk, Floodlights::Auto).walkway_lux(), WALKWAY_LUX);
        assert_eq!(c(TimeOfDay::Day, Floodlights::Emergency).walkway_lux(), EMERGENCY_LUX);
        assert_eq!(c(TimeOfDay::Night, Floodlights::Off).walkway_lux(), 0.0);
    }

    #[test]
    fn visibility_sets_the_fog_by_koschmieder() {
        let fog = Conditions {
            visibility_m: 200.0,
            ..Default::default()
        };
        // at the visibility, 2 % of the contrast is left
        let left = (-fog.fog_density_per_m() * 200.0).exp();
        assert!((left - 0.02).abs() < 1e-3, "{left}");
        for t in TimeOfDay::ALL {
            assert_eq!(TimeOfDay::parse(t.name()), Some(t));
        }
    }
}
