//! What the shaders read: the per-frame globals, one `Object` per draw, and the
//! vertex layout (glam f32, bytemuck for the upload). Objects sit in one
//! uniform buffer at the device's dynamic-offset alignment.

use bytemuck::{Pod, Zeroable};
use glam::{Mat3, Mat4, Vec4};

/// Per frame: cameras, sun, fog and sky (`shaders/globals.wgsl`).
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
pub(super) struct Globals {
    pub view_proj: Mat4,
    pub light_view_proj: Mat4,
    pub inv_view_proj: Mat4,
    pub eye: Vec4,
    /// xyz: towards the sun; w: one shadow-map texel (in uv).
    pub sun_dir: Vec4,
    /// rgb: fog colour; a: density per m.
    pub fog: Vec4,
    pub sky_top: Vec4,
    /// rgb: the sun's (or moon's) display colour on a surface facing it; a: its disc's brightness.
    pub sun_color: Vec4,
    /// Ambient display colours from the sky above and the sea below.
    pub ambient_sky: Vec4,
    pub ambient_ground: Vec4,
    /// xy: unit swell direction (where the waves go); z: time, s (read by the
    /// `RIPPLES` pipeline only, which a frame without a swell does not use).
    pub swell: Vec4,
    /// x: how many of `lights` are in use.
    pub light_count: Vec4,
    pub lights: [Light; MAX_LAMPS],
}

/// The floodlights the shader sums (more are dropped).
pub(super) const MAX_LAMPS: usize = 8;

/// One floodlight (`shaders/globals.wgsl`).
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable, Default)]
pub(super) struct Light {
    /// xyz: position, m.
    pub position: Vec4,
    /// xyz: unit beam axis; w: cos of the beam's outer half-angle.
    pub direction: Vec4,
    /// rgb: intensity × exposure (display value at 1 m, facing); w: cos of the inner half-angle.
    pub color: Vec4,
}

/// Per draw: placement, normal matrix, colour; params.x = 1 for water, params.z = 1 for a lamp (unshaded).
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
pub(super) struct Object {
    pub model: Mat4,
    pub normal_matrix: Mat4,
    pub color: Vec4,
    pub params: Vec4,
}

impl Object {
    pub fn new(model: Mat4, color: [f32; 4], water: bool) -> Self {
        Self::shaded(model, color, water, false)
    }

    /// As [`Self::new`]; `emissive` shows the colour unshaded (a lamp).
    pub fn shaded(model: Mat4, color: [f32; 4], water: bool, emissive: bool) -> Self {
        let upper = Mat3::from_mat4(model);
        // a degenerate placement (zero scale) keeps its normals as they are
        let normal = if upper.determinant().abs() > f32::EPSILON {
            upper.inverse().transpose()
        } else {
            Mat3::IDENTITY
        };
        Self {
            model,
            normal_matrix: Mat4::from_mat3(normal),
            color: Vec4::from_array(color),
            params: Vec4::new(
                if water { 1.0 } else { 0.0 },
                0.0,
                if emissive { 1.0 } else { 0.0 },
                0.0,
            ),
        }
    }
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
pub(super) struct Vertex {
    pub pos: [f32; 3],
    pub normal: [f32; 3],
}

pub(super) fn vertices(positions: &[[f32; 3]], normals: &[[f32; 3]]) -> Vec<Vertex> {
    positions
        .iter()
        .zip(normals)
        .map(|(p, n)| Vertex { pos: *p, normal: *n })
        .collect()
}

/// The distance between two objects in the buffer, bytes: the object's size
/// rounded up to the device's `min_uniform_buffer_offset_alignment`.
pub(super) fn slot_stride(limits: &wgpu::Limits) -> u64 {
    let align = u64::from(limits.min_uniform_buffer_offset_alignment.max(1));
    (std::mem::size_of::<Object>() as u64).div_ceil(align) * align
}

/// The objects' uniform buffer, grown to fit.
pub(super) struct ObjectSlots {
    pub buffer: wgpu::Buffer,
    pub bind_group: wgpu::BindGroup,
    capacity: u64,
    stride: u64,
}

impl ObjectSlots {
    pub fn new(device: &wgpu::Device, layout: &wgpu::BindGroupLayout, capacity: u64) -> Self {
        let stride = slot_stride(&device.limits());
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("objects"),
            size: capacity * stride,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("objects"),
            layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                    buffer: &buffer,
                    offset: 0,
                    size: wgpu::BufferSize::new(std::mem::size_of::<Object>() as u64),
                }),
            }],
        });
        Self {
            buffer,
            bind_group,
            capacity,
            stride,
        }
    }

    /// The dynamic offset of slot `k`.
    pub fn offset(&self, k: usize) -> u32 {
        (k as u64 * self.stride) as u32
    }

    /// Uploads `objects` into slots 0…, growing the buffer when needed.
    pub fn write(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        layout: &wgpu::BindGroupLayout,
        objects: &[Object],
    ) {
        let count = objects.len() as u64;
        if count > self.capacity {
            *self = Self::new(device, layout, count.next_power_of_two());
        }
        let mut data = vec![0u8; (count * self.stride) as usize];
        for (k, o) in objects.iter().enumerate() {
            let at = k * self.stride as usize;
            data[at..at + std::mem::size_of::<Object>()].copy_from_slice(bytemuck::bytes_of(o));
        }
        queue.write_buffer(&self.buffer, 0, &data);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_stride_is_aligned_and_holds_an_object() {
        for align in [64u32, 256, 512] {
            let limits = wgpu::Limits {
                min_uniform_buffer_offset_alignment: align,
                ..wgpu::Limits::downlevel_defaults()
            };
            let s = slot_stride(&limits);
            assert_eq!(s % u64::from(align), 0);
            assert!(s >= std::mem::size_of::<Object>() as u64);
        }
    }

    #[test]
    fn the_normal_matrix_undoes_a_non_uniform_scale() {
        let o = Object::new(Mat4::from_scale(glam::Vec3::new(2.0, 1.0, 1.0)), [1.0; 4], false);
        assert!((o.normal_matrix.x_axis.x - 0.5).abs() < 1e-6);
    }
}
