//! Cameras: an orbit camera (mouse orbit, pan, zoom) and the presets an
//! operator needs (operator's view from the deck, side view, tip close-up, view
//! from the platform). Matrices are right-handed, z up, with wgpu's depth range
//! 0..1; `project` maps a world point to a pixel, for the semantic screenshot tests.

use super::convert::vec3;
use glam::{Mat4, Vec3};
use nalgebra::{Isometry3, Point3, Vector3};

/// Where the camera is and what it looks at (world frame, m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    pub eye: Vec3,
    pub target: Vec3,
    /// Vertical field of view, rad.
    pub fov_y_rad: f32,
}

impl Camera {
    pub const NEAR_M: f32 = 0.3;
    pub const FAR_M: f32 = 3000.0;

    pub fn view(&self) -> Mat4 {
        Mat4::look_at_rh(self.eye, self.target, Vec3::Z)
    }

    /// Perspective projection with depth 0 at the near plane and 1 at the far one
    /// (glam's `perspective_rh` is wgpu's convention).
    pub fn projection(&self, aspect: f32) -> Mat4 {
        Mat4::perspective_rh(self.fov_y_rad, aspect.max(1e-3), Self::NEAR_M, Self::FAR_M)
    }

    pub fn view_projection(&self, aspect: f32) -> Mat4 {
        self.projection(aspect) * self.view()
    }

    /// The pixel (x right, y down, from the top-left corner) where the world
    /// point `p` appears in an image of `width` × `height`; `None` behind the camera.
    pub fn project(&self, p: &Point3<f64>, width: u32, height: u32) -> Option<(f32, f32)> {
        let vp = self.view_projection(width as f32 / height as f32);
        let c = vp * vec3(p).extend(1.0);
        if c.w <= 1e-6 {
            return None;
        }
        let (x, y) = (c.x / c.w, c.y / c.w);
        Some(((x + 1.0) * 0.5 * width as f32, (1.0 - y) * 0.5 * height as f32))
    }
}

/// A right-handed orthographic matrix (view space looks along −z), depth 0..1.
pub fn orthographic_zo(half_width: f32, half_height: f32, near: f32, far: f32) -> Mat4 {
    Mat4::orthographic_rh(-half_width, half_width, -half_height, half_height, near, far)
}

/// Where the presets' cameras hang: the vessel, the slewing king and the tip,
/// in the world (m), for one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CameraRig {
    pub world_from_vessel: Isometry3<f64>,
    pub world_from_king: Isometry3<f64>,
    pub world_from_tip: Isometry3<f64>,
    /// The bumper point.
    pub tip: Point3<f64>,
    /// The operator's eye at the console, in the king's frame.
    pub console_eye_in_king: Point3<f64>,
}

impl CameraRig {
    /// The rig for joint values `q` with the vessel at `world_from_vessel`.
    pub fn new(
        model: &crate::model::Model,
        world_from_vessel: &Isometry3<f64>,
        q: &crate::model::kinematics::JointVector,
    ) -> Self {
        let poses = crate::model::kinematics::link_poses_in_world(model, world_from_vessel, q);
        Self::from_poses(
            model,
            world_from_vessel,
            &poses,
            super::meshgen::console_eye_in_king(model),
        )
    }

    /// The rig from the link poses in the world (`link_poses_in_world`), with
    /// the console's eye in the king's frame (see `meshgen::console_eye_in_king`).
    pub fn from_poses(
        model: &crate::model::Model,
        world_from_vessel: &Isometry3<f64>,
        poses: &[Isometry3<f64>],
        console_eye_in_king: Point3<f64>,
    ) -> Self {
        // the `tip` link's origin is the bumper point; its axes are the telescope's
        let world_from_tip = poses[model.tip_link];
        Self {
            world_from_vessel: *world_from_vessel,
            world_from_king: poses[model.bodies[crate::model::SLEW].link],
            world_from_tip,
            tip: Point3::from(world_from_tip.translation.vector),
            console_eye_in_king,
        }
    }
}

/// The CCTV camera on the gangway tip, in the tip's frame, m: on the end
/// portal above the walkway, looking ahead and down at the landing zone.
pub const CCTV_EYE_IN_TIP_M: [f64; 3] = [-1.3, 0.0, 1.45];
pub const CCTV_TARGET_IN_TIP_M: [f64; 3] = [1.0, 0.0, -0.3];

/// The camera presets.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum CameraPreset {
    /// The whole scene from astern and above.
    Overview,
    /// The operator's view from the deck, behind the pedestal (moves with the vessel).
    Operator,
    /// From the side, fixed in the world: the vessel moves, the tip should not.
    Side,
    /// Close to the tip and the platform.
    TipCloseUp,
    /// From the turbine's platform, looking back at the gangway.
    Platform,
    /// The operator's eye at the console on the king, looking along the gangway
    /// to its tip (slews with it).
    Console,
    /// The camera on the gangway tip, looking at the landing zone.
    Cctv,
}

impl CameraPreset {
    pub const ALL: [CameraPreset; 7] = [
        CameraPreset::Overview,
        CameraPreset::Operator,
        CameraPreset::Side,
        CameraPreset::TipCloseUp,
        CameraPreset::Platform,
        CameraPreset::Console,
        CameraPreset::Cctv,
    ];
    pub fn name(self) -> &'static str {
        match self {
            CameraPreset::Overview => "overview",
            CameraPreset::Operator => "operator",
            CameraPreset::Side => "side",
            CameraPreset::TipCloseUp => "tip",
            CameraPreset::Platform => "platform",
            CameraPreset::Console => "console",
            CameraPreset::Cctv => "cctv",
        }
    }
    pub fn parse(s: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|p| p.name() == s)
    }

    /// The camera for this preset on `rig`.
    pub fn camera(self, rig: &CameraRig) -> Camera {
        let (world_from_vessel, tip) = (&rig.world_from_vessel, &rig.tip);
        let in_tip = |p: [f64; 3]| rig.world_from_tip * Point3::from(p);
        let (eye, target, fov) = match self {
            CameraPreset::Overview => (Point3::new(-4.0, -34.0, 14.0), Point3::new(7.0, 0.0, 0.0), 50.0f32),
            CameraPreset::Operator => (
                world_from_vessel * Point3::new(-5.0, -2.5, 2.6),
                world_from_vessel * Point3::new(9.0, 0.0, 1.8),
                60.0,
            ),
            CameraPreset::Side => (Point3::new(6.0, -32.0, 4.0), Point3::new(6.0, 0.0, 1.5), 45.0),
            CameraPreset::TipCloseUp => (tip + Vector3::new(-2.0, -4.5, 1.0), *tip, 50.0),
            CameraPreset::Platform => (Point3::new(12.5, 2.5, 3.8), *tip + Vector3::new(-2.0, 0.0, -0.5), 65.0),
            CameraPreset::Console => (rig.world_from_king * rig.console_eye_in_king, *tip, 55.0),
            CameraPreset::Cctv => (in_tip(CCTV_EYE_IN_TIP_M), in_tip(CCTV_TARGET_IN_TIP_M), 60.0),
        };
        Camera {
            eye: vec3(&eye),
            target: vec3(&target),
            fov_y_rad: fov.to_radians(),
        }
    }
}

/// A camera the mouse moves: orbit about a target, pan it, zoom in and out.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrbitCamera {
    pub target: Vec3,
    /// Azimuth of the eye about the target, rad (0: eye on +x).
    pub yaw_rad: f32,
    /// Elevation of the eye, rad.
    pub pitch_rad: f32,
    pub distance_m: f32,
    pub fov_y_rad: f32,
}

impl OrbitCamera {
    /// The orbit camera that sees what `c` sees.
    pub fn from_camera(c: &Camera) -> Self {
        let d = c.eye - c.target;
        let distance_m = d.length().max(0.5);
        Self {
            target: c.target,
            yaw_rad: d.y.atan2(d.x),
            pitch_rad: (d.z / distance_m).clamp(-1.0, 1.0).asin(),
            distance_m,
            fov_y_rad: c.fov_y_rad,
        }
    }

    pub fn camera(&self) -> Camera {
        let (sy, cy) = self.yaw_rad.sin_cos();
        let (sp, cp) = self.pitch_rad.sin_cos();
        let eye = self.target + Vec3::new(cy * cp, sy * cp, sp) * self.distance_m;
        Camera {
            eye,
            target: self.target,
            fov_y_rad: self.fov_y_rad,
        }
    }

    /// Rotates by a mouse drag (rad).
    pub fn orbit(&mut self, d_yaw: f32, d_pitch: f32) {
        self.yaw_rad += d_yaw;
        self.pitch_rad = (self.pitch_rad + d_pitch).clamp(-1.45, 1.45);
    }

    /// Moves the target in the view plane by a drag of (dx, dy) fractions of the view.
    pub fn pan(&mut self, dx: f32, dy: f32) {
        let c = self.camera();
        let forward = (c.target - c.eye).normalize();
        let right = forward.cross(Vec3::Z).normalize();
        let up = right.cross(forward);
        let scale = self.distance_m * (0.5 * self.fov_y_rad).tan() * 2.0;
        self.target += (-right * dx + up * dy) * scale;
    }

    /// Zooms by a factor (< 1 closer).
    pub fn zoom(&mut self, factor: f32) {
        self.distance_m = (self.distance_m * factor).clamp(1.0, 2000.0);
    }
}
