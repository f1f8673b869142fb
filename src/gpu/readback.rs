//! Reading a texture back to the CPU as 8-bit RGBA, for PNGs and tests.

use super::GpuError;

/// An 8-bit RGBA image read back from a texture.
pub type Image = image::RgbaImage;

/// Copies a single-sampled texture to the CPU and converts it to RGBA8: colour formats keep
/// their stored bytes (sRGB formats stay sRGB-encoded), float formats are clamped and
/// sRGB-encoded, depth becomes greyscale stretched over the depths present (near is dark).
/// Integer formats show each channel stretched over the values present in it (its smallest
/// black, its largest full; one channel as greyscale, two as red and green), alpha opaque.
pub fn read_texture(device: &wgpu::Device, queue: &wgpu::Queue, texture: &wgpu::Texture) -> Result<Image, GpuError> {
    read_texture_at(device, queue, texture, Level::default())
}

/// One mip level of one layer (a cube face, or a depth slice of a 3D texture).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Level {
    /// The mip level.
    pub mip: u32,
    /// The layer, or the depth slice.
    pub layer: u32,
}

/// [`read_texture`] for one mip level of one layer.
pub fn read_texture_at(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    texture: &wgpu::Texture,
    level: Level,
) -> Result<Image, GpuError> {
    let format = texture.format();
    if format.is_depth_stencil_format() {
        let (w, h) = level_size(texture, level.mip);
        let depths = if level == Level::default() {
            read_depth(device, queue, texture)?
        } else {
            depth_values(&read_raw(device, queue, texture, level)?)
        };
        let (lo, hi) =
            depths.iter().filter(|d| **d < 1.0).fold((f32::MAX, f32::MIN), |(a, b), &d| (a.min(d), b.max(d)));
        let mut out = Vec::with_capacity(depths.len() * 4);
        for d in depths {
            let v = match d {
                d if d >= 1.0 => 255,
                _ if hi <= lo => 0,
                d => ((d - lo) / (hi - lo) * 254.0) as u8,
            };
            out.extend_from_slice(&[v, v, v, 255]);
        }
        return Image::from_raw(w, h, out)
            .ok_or_else(|| GpuError::Readback(format!("{format:?}"), "size mismatch".into()));
    }
    colour_image(read_raw(device, queue, texture, level)?)
}

/// [`read_texture`] for a colour texture, awaiting the copy instead of blocking on the device:
/// the browser delivers the mapping only once control is back in its event loop. Natively, the
/// caller polls the device while awaiting.
pub async fn read_colour_texture(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    texture: &wgpu::Texture,
) -> Result<Image, GpuError> {
    let (buffer, shape) = start_copy(device, queue, texture, Level::default())?;
    let (tx, rx) = oneshot();
    buffer.slice(..).map_async(wgpu::MapMode::Read, tx);
    rx.await.map_err(|e| GpuError::Wait { what: "mapping the readback buffer".into(), source: Box::new(e) })?;
    colour_image(unpack(&buffer, &shape)?)
}

/// A one-shot callback and the future of the value it receives.
fn oneshot<T: 'static>() -> (impl FnOnce(T), impl std::future::Future<Output = T>) {
    use std::sync::{Arc, Mutex};
    use std::task::{Poll, Waker};
    type Slot<T> = Arc<Mutex<(Option<T>, Option<Waker>)>>;
    let slot: Slot<T> = Arc::new(Mutex::new((None, None)));
    let sender = slot.clone();
    let send = move |value: T| {
        if let Ok(mut s) = sender.lock() {
            s.0 = Some(value);
            if let Some(w) = s.1.take() {
                w.wake();
            }
        }
    };
    let receive = std::future::poll_fn(move |cx| {
        let mut s = slot.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
        match s.0.take() {
            Some(v) => Poll::Ready(v),
            None => {
                s.1 = Some(cx.waker().clone());
                Poll::Pending
            }
        }
    });
    (send, receive)
}

/// A colour texture's texels as 8-bit RGBA.
fn colour_image(raw: Raw) -> Result<Image, GpuError> {
    use wgpu::TextureFormat as F;
    let (w, h, format) = (raw.width, raw.height, raw.format);
    let name = format!("{format:?}");
    if let Some(pixels) = integer_pixels(&raw) {
        return Image::from_raw(w, h, pixels).ok_or_else(|| GpuError::Readback(name, "size mismatch".into()));
    }
    let texels: Vec<&[u8]> = raw.bytes.chunks_exact(raw.bpp).collect();
    let f32_at = |t: &[u8], i: usize| f32::from_le_bytes([t[4 * i], t[4 * i + 1], t[4 * i + 2], t[4 * i + 3]]);
    let f16_at = |t: &[u8], i: usize| half_to_f32(u16::from_le_bytes([t[2 * i], t[2 * i + 1]]));
    let mut out = Vec::with_capacity((w * h * 4) as usize);
    for t in texels {
        let px: [u8; 4] = match format {
            F::R8Unorm => [t[0], t[0], t[0], 255],
            F::Rg8Unorm => [t[0], t[1], 0, 255],
            F::Rgba8Unorm | F::Rgba8UnormSrgb => [t[0], t[1], t[2], t[3]],
            F::Bgra8Unorm | F::Bgra8UnormSrgb => [t[2], t[1], t[0], t[3]],
            F::R32Float => grey(f32_at(t, 0)),
            F::R16Float => grey(f16_at(t, 0)),
            F::Rg16Float => [srgb(f16_at(t, 0)), srgb(f16_at(t, 1)), 0, 255],
            F::Rgba16Float => [srgb(f16_at(t, 0)), srgb(f16_at(t, 1)), srgb(f16_at(t, 2)), unorm(f16_at(t, 3))],
            F::Rgb10a2Unorm => {
                let p = u32::from_le_bytes([t[0], t[1], t[2], t[3]]);
                let ten = |shift: u32| ((p >> shift & 1023) * 255 + 511) / 1023;
                [ten(0) as u8, ten(10) as u8, ten(20) as u8, ((p >> 30) * 85) as u8]
            }
            F::Rg11b10Ufloat => {
                let p = u32::from_le_bytes([t[0], t[1], t[2], t[3]]);
                [
                    srgb(small_float(p & 0x7ff, 6)),
                    srgb(small_float(p >> 11 & 0x7ff, 6)),
                    srgb(small_float(p >> 22, 5)),
                    255,
                ]
            }
            _ => [srgb(f32_at(t, 0)), srgb(f32_at(t, 1)), srgb(f32_at(t, 2)), unorm(f32_at(t, 3))],
        };
        out.extend_from_slice(&px);
    }
    Image::from_raw(w, h, out).ok_or_else(|| GpuError::Readback(name, "size mismatch".into()))
}

/// The depth values of a depth texture, row by row, in 0..1. `Depth24Plus` cannot be copied
/// out, so it is read through a shader, which needs the texture to have `TEXTURE_BINDING`
/// usage (renderers built with `inspectable` give every single-sampled texture that).
pub fn read_depth(device: &wgpu::Device, queue: &wgpu::Queue, texture: &wgpu::Texture) -> Result<Vec<f32>, GpuError> {
    use wgpu::TextureFormat as F;
    let format = texture.format();
    let name = format!("{format:?}");
    let raw = match format {
        F::Depth32Float | F::Depth16Unorm => read_raw(device, queue, texture, Level::default())?,
        F::Depth24Plus | F::Depth24PlusStencil8 | F::Depth32FloatStencil8 => {
            if !texture.usage().contains(wgpu::TextureUsages::TEXTURE_BINDING) || texture.sample_count() != 1 {
                return Err(GpuError::Readback(
                    name,
                    "this depth format can only be read through a shader, and this texture cannot be sampled".into(),
                ));
            }
            let float = super::scoped(device, "reading depth", || {
                Ok(super::depth_copy::depth_as_float(device, queue, texture))
            })?;
            read_raw(device, queue, &float, Level::default())?
        }
        other => return Err(GpuError::Readback(name, format!("{other:?} is not a depth format"))),
    };
    Ok(depth_values(&raw))
}

/// Depth texels (16-bit unorm or 32-bit float) as numbers in 0..1.
fn depth_values(raw: &Raw) -> Vec<f32> {
    match raw.bpp {
        2 => raw.bytes.chunks_exact(2).map(|b| f32::from(u16::from_le_bytes([b[0], b[1]])) / 65535.0).collect(),
        _ => raw.bytes.chunks_exact(4).map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]])).collect(),
    }
}

/// The size of a texture's mip level.
fn level_size(texture: &wgpu::Texture, mip: u32) -> (u32, u32) {
    ((texture.width() >> mip).max(1), (texture.height() >> mip).max(1))
}

fn read_raw(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    texture: &wgpu::Texture,
    level: Level,
) -> Result<Raw, GpuError> {
    let (buffer, shape) = start_copy(device, queue, texture, level)?;
    let name = format!("{:?}", shape.format);
    let (tx, rx) = std::sync::mpsc::channel();
    buffer.slice(..).map_async(wgpu::MapMode::Read, move |r| {
        let _ = tx.send(r);
    });
    device.poll(wgpu::PollType::wait_indefinitely()).map_err(super::error::wait_failed("waiting for the readback"))?;
    rx.recv()
        .map_err(|e| GpuError::Readback(name.clone(), e.to_string()))?
        .map_err(|e| GpuError::Wait { what: "mapping the readback buffer".into(), source: Box::new(e) })?;
    unpack(&buffer, &shape)
}

/// The size, format and row layout of a copy in a readback buffer.
#[derive(Clone, Copy)]
struct CopyShape {
    width: u32,
    height: u32,
    format: wgpu::TextureFormat,
    bpp: u32,
    row: u32,
}

/// Submits a copy of one level of `texture` into a new mappable buffer.
fn start_copy(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    texture: &wgpu::Texture,
    level: Level,
) -> Result<(wgpu::Buffer, CopyShape), GpuError> {
    use wgpu::TextureFormat as F;
    let layers = match texture.dimension() {
        wgpu::TextureDimension::D3 => (texture.depth_or_array_layers() >> level.mip).max(1),
        _ => texture.depth_or_array_layers(),
    };
    if level.mip >= texture.mip_level_count() || level.layer >= layers {
        return Err(GpuError::Readback(
            format!("{:?}", texture.format()),
            format!("it has no mip {} of layer {}", level.mip, level.layer),
        ));
    }
    let (w, h) = level_size(texture, level.mip);
    let format = texture.format();
    let name = format!("{format:?}");
    if texture.sample_count() != 1 {
        return Err(GpuError::Readback(name, "multisampled textures cannot be copied; read the resolve target".into()));
    }
    let bpp = match format {
        F::R8Unorm => 1,
        F::Rg8Unorm | F::R16Float | F::Depth16Unorm => 2,
        F::Rgba8Unorm
        | F::Rgba8UnormSrgb
        | F::Bgra8Unorm
        | F::Bgra8UnormSrgb
        | F::R32Float
        | F::Rg16Float
        | F::Depth32Float => 4,
        F::R32Uint | F::R32Sint | F::Rg11b10Ufloat | F::Rgb10a2Unorm => 4,
        F::Rgba16Float | F::Rg32Uint | F::Rgba16Uint => 8,
        F::Rgba32Float | F::Rgba32Uint => 16,
        other => return Err(GpuError::Readback(name, format!("{other:?} cannot be copied out"))),
    };
    let row = (w * bpp).div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
    let buffer = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("readback"),
        size: u64::from(row * h),
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let mut encoder = device.create_command_encoder(&Default::default());
    encoder.copy_texture_to_buffer(
        wgpu::TexelCopyTextureInfo {
            texture,
            mip_level: level.mip,
            origin: wgpu::Origin3d { x: 0, y: 0, z: level.layer },
            aspect: if format.is_depth_stencil_format() {
                wgpu::TextureAspect::DepthOnly
            } else {
                wgpu::TextureAspect::All
            },
        },
        wgpu::TexelCopyBufferInfo {
            buffer: &buffer,
            layout: wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(row), rows_per_image: Some(h) },
        },
        wgpu::Extent3d { width: w, height: h, depth_or_array_layers: 1 },
    );
    queue.submit([encoder.finish()]);
    Ok((buffer, CopyShape { width: w, height: h, format, bpp, row }))
}

/// The texels of a mapped readback buffer, rows packed; unmaps it.
fn unpack(buffer: &wgpu::Buffer, shape: &CopyShape) -> Result<Raw, GpuError> {
    let CopyShape { width: w, height: h, format, bpp, row } = *shape;
    let data = buffer
        .slice(..)
        .get_mapped_range()
        .map_err(|e| GpuError::Wait { what: "reading the readback buffer".into(), source: Box::new(e) })?;
    let mut packed = Vec::with_capacity((w * h * bpp) as usize);
    for y in 0..h {
        let start = (y * row) as usize;
        packed.extend_from_slice(&data[start..start + (w * bpp) as usize]);
    }
    drop(data);
    buffer.unmap();
    Ok(Raw { width: w, height: h, format, bpp: bpp as usize, bytes: packed })
}

/// Texel bytes of a texture, rows packed.
struct Raw {
    width: u32,
    height: u32,
    format: wgpu::TextureFormat,
    bpp: usize,
    bytes: Vec<u8>,
}

fn grey(v: f32) -> [u8; 4] {
    let g = srgb(v);
    [g, g, g, 255]
}

fn unorm(v: f32) -> u8 {
    (v.clamp(0.0, 1.0) * 255.0 + 0.5) as u8
}

fn srgb(v: f32) -> u8 {
    let v = v.clamp(0.0, 1.0);
    let s = if v <= 0.003_130_8 { v * 12.92 } else { 1.055 * v.powf(1.0 / 2.4) - 0.055 };
    unorm(s)
}

/// Integer texels as RGBA8, each channel stretched over the values present in it; `None` for
/// other formats.
fn integer_pixels(raw: &Raw) -> Option<Vec<u8>> {
    use wgpu::TextureFormat as F;
    let (channels, width, signed) = match raw.format {
        F::R32Uint => (1, 4, false),
        F::R32Sint => (1, 4, true),
        F::Rg32Uint => (2, 4, false),
        F::Rgba32Uint => (4, 4, false),
        F::Rgba16Uint => (4, 2, false),
        _ => return None,
    };
    let value = |t: &[u8], c: usize| -> i64 {
        let b = &t[c * width..(c + 1) * width];
        match (width, signed) {
            (2, _) => i64::from(u16::from_le_bytes([b[0], b[1]])),
            (_, false) => i64::from(u32::from_le_bytes([b[0], b[1], b[2], b[3]])),
            (_, true) => i64::from(i32::from_le_bytes([b[0], b[1], b[2], b[3]])),
        }
    };
    let texels: Vec<&[u8]> = raw.bytes.chunks_exact(raw.bpp).collect();
    // Alpha of four-channel integers is data like the rest, but a PNG needs it opaque.
    let shown = channels.min(3);
    let mut range = [(i64::MAX, i64::MIN); 3];
    for t in &texels {
        for (c, r) in range.iter_mut().enumerate().take(shown) {
            let v = value(t, c);
            *r = (r.0.min(v), r.1.max(v));
        }
    }
    let stretch = |v: i64, (lo, hi): (i64, i64)| if hi <= lo { 0 } else { ((v - lo) * 255 / (hi - lo)) as u8 };
    let mut out = Vec::with_capacity(texels.len() * 4);
    for t in &texels {
        let px: [u8; 4] = match shown {
            1 => {
                let g = stretch(value(t, 0), range[0]);
                [g, g, g, 255]
            }
            2 => [stretch(value(t, 0), range[0]), stretch(value(t, 1), range[1]), 0, 255],
            _ => [stretch(value(t, 0), range[0]), stretch(value(t, 1), range[1]), stretch(value(t, 2), range[2]), 255],
        };
        out.extend_from_slice(&px);
    }
    Some(out)
}

/// An unsigned float of Rg11b10Ufloat: 5 exponent bits above `mantissa` mantissa bits.
fn small_float(bits: u32, mantissa: u32) -> f32 {
    let exp = bits >> mantissa;
    let frac = (bits & ((1 << mantissa) - 1)) as f32 / (1 << mantissa) as f32;
    match exp {
        0 => frac * 2f32.powi(-14),
        31 => f32::INFINITY,
        e => (1.0 + frac) * 2f32.powi(e as i32 - 15),
    }
}

fn half_to_f32(h: u16) -> f32 {
    let sign = if h & 0x8000 != 0 { -1.0 } else { 1.0 };
    let exp = (h >> 10) & 0x1f;
    let frac = f32::from(h & 0x3ff);
    sign * match exp {
        0 => frac * 2f32.powi(-24),
        31 => f32::INFINITY,
        e => (1.0 + frac / 1024.0) * 2f32.powi(i32::from(e) - 15),
    }
}
