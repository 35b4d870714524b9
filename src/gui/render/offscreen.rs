//! Headless rendering: a wgpu device without a window, a texture to draw into,
//! and the readback to an image (rows padded to 256 bytes, as wgpu requires).

use super::frame::{SceneGeometry, SeaGrid};
use super::gpu::{FrameInput, Renderer, UiPaint};
use thiserror::Error;

#[derive(Debug, Error)]
pub enum RenderError {
    #[error(
        "no graphics adapter found ({0}). Install a Vulkan driver — on Debian/Ubuntu the software one: \
         `sudo apt-get install mesa-vulkan-drivers libvulkan1` — or use the headless commands \
         (`gangway-sim run SCENARIO`), which need no GPU"
    )]
    NoAdapter(String),
    #[error("the graphics device could not be created: {0}")]
    Device(String),
    #[error("reading the image back failed: {0}")]
    Readback(String),
}

/// The texture format of offscreen images (sRGB-encoded RGBA8).
pub const OFFSCREEN_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;

/// A wgpu instance from the environment (`WGPU_BACKEND` etc. respected).
pub fn instance() -> wgpu::Instance {
    wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env())
}

/// An adapter (optionally one that can draw to `surface`) and its device.
pub fn device(
    instance: &wgpu::Instance,
    surface: Option<&wgpu::Surface<'_>>,
) -> Result<(wgpu::Adapter, wgpu::Device, wgpu::Queue), RenderError> {
    let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
        power_preference: wgpu::PowerPreference::HighPerformance,
        force_fallback_adapter: false,
        compatible_surface: surface,
        ..Default::default()
    }))
    .map_err(|e| RenderError::NoAdapter(e.to_string()))?;
    let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
        label: Some("gangway-sim"),
        required_limits: wgpu::Limits::downlevel_defaults().using_resolution(adapter.limits()),
        ..Default::default()
    }))
    .map_err(|e| RenderError::Device(e.to_string()))?;
    Ok((adapter, device, queue))
}

/// A renderer that draws into an image.
pub struct Offscreen {
    pub renderer: Renderer,
    pub adapter_name: String,
    texture: wgpu::Texture,
    size: (u32, u32),
}

impl Offscreen {
    /// An offscreen renderer of `size` pixels with `msaa` samples (1 or 4).
    pub fn new(geometry: &SceneGeometry, sea: &SeaGrid, size: (u32, u32), msaa: u32) -> Result<Self, RenderError> {
        let inst = instance();
        let (adapter, device, queue) = device(&inst, None)?;
        let info = adapter.get_info();
        let texture = make_texture(&device, size);
        Ok(Self {
            renderer: Renderer::new(device, queue, OFFSCREEN_FORMAT, geometry, sea, msaa),
            adapter_name: format!("{} ({:?}, {:?})", info.name, info.device_type, info.backend),
            texture,
            size,
        })
    }

    pub fn size(&self) -> (u32, u32) {
        self.size
    }

    /// Renders one frame (and the panels) and returns the image.
    pub fn render(&mut self, frame: &FrameInput, ui: Option<UiPaint>) -> Result<image::RgbaImage, RenderError> {
        let view = self.texture.create_view(&Default::default());
        self.renderer.render(&view, self.size, frame, ui);
        self.read_back()
    }

    fn read_back(&self) -> Result<image::RgbaImage, RenderError> {
        let (w, h) = self.size;
        let row = w * 4;
        let padded = row.div_ceil(256) * 256;
        let r = &self.renderer;
        let buffer = r.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("readback"),
            size: (padded * h) as u64,
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        let mut encoder = r.device.create_command_encoder(&Default::default());
        encoder.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo {
                texture: &self.texture,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyBufferInfo {
                buffer: &buffer,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(padded),
                    rows_per_image: Some(h),
                },
            },
            wgpu::Extent3d {
                width: w,
                height: h,
                depth_or_array_layers: 1,
            },
        );
        r.queue.submit([encoder.finish()]);
        let slice = buffer.slice(..);
        let (tx, rx) = std::sync::mpsc::channel();
        slice.map_async(wgpu::MapMode::Read, move |res| {
            let _ = tx.send(res);
        });
        r.device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|e| RenderError::Readback(e.to_string()))?;
        rx.recv()
            .map_err(|e| RenderError::Readback(e.to_string()))?
            .map_err(|e| RenderError::Readback(e.to_string()))?;
        let data = slice
            .get_mapped_range()
            .map_err(|e| RenderError::Readback(e.to_string()))?;
        let mut pixels = Vec::with_capacity((row * h) as usize);
        for y in 0..h as usize {
            let start = y * padded as usize;
            pixels.extend_from_slice(&data[start..start + row as usize]);
        }
        drop(data);
        buffer.unmap();
        image::RgbaImage::from_raw(w, h, pixels).ok_or_else(|| RenderError::Readback("image size".into()))
    }
}

fn make_texture(device: &wgpu::Device, size: (u32, u32)) -> wgpu::Texture {
    device.create_texture(&wgpu::TextureDescriptor {
        label: Some("offscreen"),
        size: wgpu::Extent3d {
            width: size.0.max(1),
            height: size.1.max(1),
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: OFFSCREEN_FORMAT,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    })
}
