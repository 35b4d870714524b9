//! From a snapshot to the renderer's input: the draw list at the snapshot's
//! joints and vessel pose, the sea at its time, and the camera.

use super::camera::{Camera, CameraRig};
use super::frame::{DrawItem, SceneGeometry, SeaGrid};
use super::gpu::FrameInput;
use super::lighting::{floodlights, Conditions, Floodlight, Lighting};
use super::mesh::MeshError;
use crate::model::Model;
use crate::plant::sim::Sample;
use crate::plant::vessel::{VesselMotion, VesselState};
use nalgebra::Isometry3;

/// The scene's meshes and the sea grid, made once.
pub struct SceneView {
    pub geometry: SceneGeometry,
    pub sea: SeaGrid,
    pub floodlights: Vec<Floodlight>,
    /// The console camera's eye in the king's frame (from the URDF, made once).
    pub console_eye_in_king: nalgebra::Point3<f64>,
}

/// One frame's data (owned; [`FrameData::input`] borrows it for the renderer).
pub struct FrameData {
    pub items: Vec<DrawItem>,
    pub sea_positions: Vec<[f32; 3]>,
    pub sea_normals: Vec<[f32; 3]>,
    pub camera: Camera,
    pub world_from_vessel: Isometry3<f64>,
    /// Where in the image the 3-D view goes (pixels; `None`: everywhere).
    pub viewport: Option<[u32; 4]>,
    pub lighting: Lighting,
    pub sea_centre: [f32; 2],
    /// The cameras' rig at this instant (for an inset's camera).
    pub rig: CameraRig,
    /// The CCTV inset: its camera and its image's size (pixels).
    pub inset: Option<(Camera, (u32, u32))>,
}

impl FrameData {
    /// Draws the CCTV inset this frame into an image of `size` pixels (`None`: not this frame).
    pub fn set_inset(&mut self, size: Option<(u32, u32)>) {
        self.inset = size.map(|s| (super::CameraPreset::Cctv.camera(&self.rig), s));
    }

    pub fn input(&self) -> FrameInput<'_> {
        FrameInput {
            items: &self.items,
            sea_positions: &self.sea_positions,
            sea_normals: &self.sea_normals,
            camera: self.camera,
            shadow_centre: glam::Vec3::new(5.0, 0.0, 0.0),
            viewport: self.viewport,
            lighting: &self.lighting,
            sea_centre: self.sea_centre,
            inset: self.inset,
        }
    }
}

impl SceneView {
    /// Sea: a 96 × 96 grid over 600 m (6.3 m spacing: 16 points per 100 m wave).
    pub fn new(model: &Model) -> Result<Self, MeshError> {
        Ok(Self {
            geometry: SceneGeometry::new(model)?,
            sea: SeaGrid::new(96, 600.0),
            floodlights: floodlights(model),
            console_eye_in_king: super::meshgen::console_eye_in_king(model),
        })
    }

    /// The vessel pose of a sample (from its six DOFs).
    pub fn world_from_vessel(sample: &Sample) -> Isometry3<f64> {
        VesselState::from_dofs(sample.vessel.dofs(), [0.0; 6], [0.0; 6]).world_from_vessel
    }

    /// The frame for `sample` in `conditions`; `camera` gets the rig (vessel, king, tip).
    pub fn frame(
        &self,
        model: &Model,
        motion: &dyn VesselMotion,
        sample: &Sample,
        conditions: &Conditions,
        camera: impl FnOnce(&CameraRig) -> Camera,
    ) -> FrameData {
        let pose = Self::world_from_vessel(sample);
        let target = sample.control.target_in_world;
        let poses = crate::model::kinematics::link_poses_in_world(model, &pose, &sample.joints.position);
        let mut items = self.geometry.draw_items_at(
            model,
            &poses,
            target.as_ref(),
            Some(super::frame::lamp_rgba(
                sample.control.safety.state.light(),
                sample.control.safety.horn,
                sample.t_s,
            )),
        );
        if let Some(wind) = &sample.wind {
            items.extend(super::wind_sock::wind_sock_items(
                &poses[model.vessel_link],
                super::wind_sock::ON_VESSEL_M,
                wind,
            ));
            if let Some(platform) = model.link_index("platform") {
                items.extend(super::wind_sock::wind_sock_items(
                    &poses[platform],
                    super::wind_sock::ON_PLATFORM_M,
                    wind,
                ));
            }
        }
        let sea = self
            .sea
            .surface(motion, sample.t_s, pose.translation.x, pose.translation.y);
        let rig = CameraRig::from_poses(model, &pose, &poses, self.console_eye_in_king);
        FrameData {
            items,
            lighting: Lighting::new(conditions, &self.floodlights, &rig, sea.swell_dir, sample.t_s),
            sea_positions: sea.positions,
            sea_normals: sea.normals,
            sea_centre: sea.centre,
            camera: camera(&rig),
            rig,
            world_from_vessel: pose,
            viewport: None,
            inset: None,
        }
    }
}
