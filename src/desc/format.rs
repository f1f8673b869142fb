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
    Depth16Unorm,
    Depth24Plus,
    Depth32Float,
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
            Format::Depth16Unorm => T::Depth16Unorm,
            Format::Depth24Plus => T::Depth24Plus,
            Format::Depth32Float => T::Depth32Float,
        }
    }

    /// Whether this is a depth format.
    pub fn is_depth(self) -> bool {
        matches!(self, Format::Depth16Unorm | Format::Depth24Plus | Format::Depth32Float)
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
            | Format::Depth32Float => 4,
            Format::Rgba16Float => 8,
            Format::Rgba32Float => 16,
        }
    }

    /// Whether an image file can be uploaded as a texture of this format: every colour
    /// format can (the file is converted on upload); depth formats cannot.
    pub fn holds_images(self) -> bool {
        !self.is_depth()
    }

    /// Whether shaders may sample it with filtering.
    pub fn is_filterable(self) -> bool {
        !matches!(self, Format::R32Float | Format::Rgba32Float) && !self.is_depth()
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
            _ => return None,
        })
    }
}
