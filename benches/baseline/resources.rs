//! Textures, meshes and samplers on the device, and reading the picture back.

use std::collections::HashMap;

use wgpu::util::DeviceExt;

use super::mesh::Mesh;
use super::scene::Png;

pub struct Target {
    pub texture: wgpu::Texture,
    pub view: wgpu::TextureView,
}

/// A render target, sampled by a later pass where `sampled`.
pub fn target(device: &wgpu::Device, size: (u32, u32), format: wgpu::TextureFormat, sampled: bool) -> Target {
    let mut usage = wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC;
    if sampled {
        usage |= wgpu::TextureUsages::TEXTURE_BINDING;
    }
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: None,
        size: wgpu::Extent3d { width: size.0, height: size.1, depth_or_array_layers: 1 },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage,
        view_formats: &[],
    });
    let view = texture.create_view(&Default::default());
    Target { texture, view }
}

/// The PNGs, decoded and uploaded once per format they are sampled as.
#[derive(Default)]
pub struct Images {
    uploaded: HashMap<(Png, wgpu::TextureFormat), wgpu::TextureView>,
}

impl Images {
    pub fn view(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        png: Png,
        format: wgpu::TextureFormat,
    ) -> Result<wgpu::TextureView, String> {
        if let Some(v) = self.uploaded.get(&(png, format)) {
            return Ok(v.clone());
        }
        let image = image::load_from_memory_with_format(png.bytes(), image::ImageFormat::Png)
            .map_err(|e| format!("decoding the baseline's {png:?} image: {e}"))?
            .to_rgba8();
        let texture = device.create_texture_with_data(
            queue,
            &wgpu::TextureDescriptor {
                label: None,
                size: wgpu::Extent3d { width: image.width(), height: image.height(), depth_or_array_layers: 1 },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage: wgpu::TextureUsages::TEXTURE_BINDING,
                view_formats: &[],
            },
            wgpu::util::TextureDataOrder::LayerMajor,
            image.as_raw(),
        );
        let view = texture.create_view(&Default::default());
        self.uploaded.insert((png, format), view.clone());
        Ok(view)
    }
}

/// A mesh's buffers; cheap to clone (wgpu handles are shared).
#[derive(Clone)]
pub struct GpuMesh {
    pub vertices: wgpu::Buffer,
    pub indices: wgpu::Buffer,
    pub count: u32,
}

pub fn upload_mesh(device: &wgpu::Device, mesh: &Mesh) -> GpuMesh {
    let buffer = |contents: &[u8], usage| {
        device.create_buffer_init(&wgpu::util::BufferInitDescriptor { label: None, contents, usage })
    };
    GpuMesh {
        vertices: buffer(bytemuck::cast_slice(&mesh.vertices), wgpu::BufferUsages::VERTEX),
        indices: buffer(bytemuck::cast_slice(&mesh.indices), wgpu::BufferUsages::INDEX),
        count: mesh.indices.len() as u32,
    }
}

/// A linear-filtered sampler, repeating or clamped to the edge.
pub fn sampler(device: &wgpu::Device, address: wgpu::AddressMode) -> wgpu::Sampler {
    device.create_sampler(&wgpu::SamplerDescriptor {
        address_mode_u: address,
        address_mode_v: address,
        address_mode_w: address,
        mag_filter: wgpu::FilterMode::Linear,
        min_filter: wgpu::FilterMode::Linear,
        ..Default::default()
    })
}

/// The texels of an 8-bit RGBA texture, rows packed, as stored (sRGB stays encoded).
pub fn read_rgba8(device: &wgpu::Device, queue: &wgpu::Queue, texture: &wgpu::Texture) -> Result<Vec<u8>, String> {
    let (w, h) = (texture.width(), texture.height());
    let packed_row = 4 * w;
    let row = packed_row.div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
    let buffer = device.create_buffer(&wgpu::BufferDescriptor {
        label: None,
        size: u64::from(row) * u64::from(h),
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let mut encoder = device.create_command_encoder(&Default::default());
    encoder.copy_texture_to_buffer(
        texture.as_image_copy(),
        wgpu::TexelCopyBufferInfo {
            buffer: &buffer,
            layout: wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(row), rows_per_image: None },
        },
        texture.size(),
    );
    queue.submit([encoder.finish()]);
    let (send, receive) = std::sync::mpsc::channel();
    buffer.slice(..).map_async(wgpu::MapMode::Read, move |r| {
        let _ = send.send(r);
    });
    device.poll(wgpu::PollType::wait_indefinitely()).map_err(|e| format!("waiting for the readback: {e}"))?;
    receive
        .recv()
        .map_err(|e| format!("mapping the readback: {e}"))?
        .map_err(|e| format!("mapping the readback: {e}"))?;
    let data = buffer.slice(..).get_mapped_range().map_err(|e| format!("reading the readback: {e}"))?;
    let pixels = data.chunks(row as usize).flat_map(|r| r.iter().take(packed_row as usize)).copied().collect();
    drop(data);
    buffer.unmap();
    Ok(pixels)
}
