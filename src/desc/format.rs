//! Texture formats as spelled in graph files.

use serde::Deserialize;

/// A texture format. Names follow `wgpu::TextureFormat`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Deserialize)]
#[allow(missing_docs)]
pub enum Format {
    R8Unorm,
    Rg8Unorm,
    Rgba8Unorm,
    Rgba8UnormSrgb,
    Bgra8Unorm,
    Bgra8UnormSrgb,
    R16Float,
    Rg16Float,
    Rgba16Float,
    R32Float,
    Rgba32Float,
    R32Uint,
    Rg32Uint,
    Rgba32Uint,
    R32Sint,
    Rgba16Uint,
    Rg11b10Ufloat,
    Rgb10a2Unorm,
    Depth16Unorm,
    Depth24Plus,
    Depth32Float,
    Depth24PlusStencil8,
}

/// What sampling a format returns, as the WGSL texture type must declare it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SampleType {
    /// `texture_2d<f32>`, and filtering samplers may sample it.
    Filterable,
    /// `texture_2d<f32>`, read with `textureLoad` or a `Nearest` sampler only.
    Unfilterable,
    /// `texture_2d<u32>`.
    Uint,
    /// `texture_2d<i32>`.
    Sint,
    /// `texture_depth_2d`.
    Depth,
}

impl Format {
    /// The wgpu format.
    pub fn to_wgpu(self) -> wgpu::TextureFormat {
        use wgpu::TextureFormat as T;
        match self {
            Format::R8Unorm => T::R8Unorm,
            Format::Rg8Unorm => T::Rg8Unorm,
            Format::Rgba8Unorm => T::Rgba8Unorm,
            Format::Rgba8UnormSrgb => T::Rgba8UnormSrgb,
            Format::Bgra8Unorm => T::Bgra8Unorm,
            Format::Bgra8UnormSrgb => T::Bgra8UnormSrgb,
            Format::R16Float => T::R16Float,
            Format::Rg16Float => T::Rg16Float,
            Format::Rgba16Float => T::Rgba16Float,
            Format::R32Float => T::R32Float,
            Format::Rgba32Float => T::Rgba32Float,
            Format::R32Uint => T::R32Uint,
            Format::Rg32Uint => T::Rg32Uint,
            Format::Rgba32Uint => T::Rgba32Uint,
            Format::R32Sint => T::R32Sint,
            Format::Rgba16Uint => T::Rgba16Uint,
            Format::Rg11b10Ufloat => T::Rg11b10Ufloat,
            Format::Rgb10a2Unorm => T::Rgb10a2Unorm,
            Format::Depth16Unorm => T::Depth16Unorm,
            Format::Depth24Plus => T::Depth24Plus,
            Format::Depth32Float => T::Depth32Float,
            Format::Depth24PlusStencil8 => T::Depth24PlusStencil8,
        }
    }

    /// What every WebGPU device can do with it (no optional features): usages, sample counts,
    /// blending, filtering.
    pub fn guaranteed(self) -> wgpu::TextureFormatFeatures {
        self.to_wgpu().guaranteed_format_features(wgpu::Features::empty())
    }

    /// What sampling it returns.
    pub fn sample_type(self) -> SampleType {
        match self {
            Format::R32Uint | Format::Rg32Uint | Format::Rgba32Uint | Format::Rgba16Uint => SampleType::Uint,
            Format::R32Sint => SampleType::Sint,
            f if f.is_depth() => SampleType::Depth,
            Format::R32Float | Format::Rgba32Float => SampleType::Unfilterable,
            _ => SampleType::Filterable,
        }
    }

    /// Whether it holds integers (no filtering, no blending).
    pub fn is_integer(self) -> bool {
        matches!(self.sample_type(), SampleType::Uint | SampleType::Sint)
    }

    /// Whether this is a depth format.
    pub fn is_depth(self) -> bool {
        matches!(self, Format::Depth16Unorm | Format::Depth24Plus | Format::Depth32Float | Format::Depth24PlusStencil8)
    }

    /// Bytes per texel (depth formats count their nominal size).
    pub fn bytes_per_texel(self) -> u64 {
        match self {
            Format::R8Unorm => 1,
            Format::Rg8Unorm | Format::R16Float | Format::Depth16Unorm => 2,
            Format::Rgba8Unorm
            | Format::Rgba8UnormSrgb
            | Format::Bgra8Unorm
            | Format::Bgra8UnormSrgb
            | Format::Rg16Float
            | Format::R32Float
            | Format::Depth24Plus
            | Format::Depth32Float
            | Format::R32Uint
            | Format::R32Sint
            | Format::Rg11b10Ufloat
            | Format::Rgb10a2Unorm
            | Format::Depth24PlusStencil8 => 4,
            Format::Rgba16Float | Format::Rg32Uint | Format::Rgba16Uint => 8,
            Format::Rgba32Float | Format::Rgba32Uint => 16,
        }
    }

    /// Whether an image file can be uploaded as a texture of this format: the colour formats
    /// `image_texels` converts to (not the integer formats, not Rg11b10Ufloat, not depth).
    pub fn holds_images(self) -> bool {
        !self.is_depth() && !self.is_integer() && self != Format::Rg11b10Ufloat
    }

    /// Whether shaders may sample it with filtering.
    pub fn is_filterable(self) -> bool {
        self.sample_type() == SampleType::Filterable
    }

    /// The naga storage format a compute shader must declare to write it, if it can be a
    /// storage texture at all.
    pub fn storage_format(self) -> Option<naga::StorageFormat> {
        use naga::StorageFormat as S;
        Some(match self {
            Format::Rgba8Unorm => S::Rgba8Unorm,
            Format::Rgba16Float => S::Rgba16Float,
            Format::R32Float => S::R32Float,
            Format::Rgba32Float => S::Rgba32Float,
            Format::R32Uint => S::R32Uint,
            Format::Rg32Uint => S::Rg32Uint,
            Format::Rgba32Uint => S::Rgba32Uint,
            Format::R32Sint => S::R32Sint,
            Format::Rgba16Uint => S::Rgba16Uint,
            _ => return None,
        })
    }
}
