//! The 3-D view (feature `gui`): meshes from the URDF, cameras, the per-frame draw
//! list, the wgpu renderer and offscreen rendering. It reads the model and
//! snapshots; nothing in the core depends on it.

pub mod builtin_meshes;
pub mod camera;
pub(crate) mod convert;
pub mod frame;
pub mod gpu;
pub mod health;
pub mod lighting;
pub mod mesh;
pub mod meshgen;
pub mod offscreen;
pub mod view;
pub mod wind_sock;

pub use camera::{Camera, CameraPreset, CameraRig, OrbitCamera};
pub use frame::{
    traffic_light_in_world, traffic_light_rgba, DrawItem, SceneGeometry, SeaGrid, TRAFFIC_LIGHT_IN_PEDESTAL_M,
};
pub use gpu::{FrameInput, Renderer, UiPaint};
pub use health::DeviceHealth;
pub use mesh::{Mesh, MeshError};
pub use offscreen::{Offscreen, RenderError};
pub use view::{FrameData, SceneView};
