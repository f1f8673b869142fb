//! Textures and samplers.

use serde::Deserialize;

use super::defaults::*;
use super::*;

/// A texture.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(rename = "Texture")]
pub struct TextureDesc {
    /// Its name, unique among textures.
    pub name: String,
    /// Its format.
    pub format: Format,
    /// Its size; the output's size by default.
    #[serde(default)]
    pub size: SizeDesc,
    /// MSAA sample count: 1 or 4.
    #[serde(default = "one")]
    pub samples: u32,
    /// Its lifetime.
    #[serde(default)]
    pub kind: TextureKind,
}

/// The size of a texture.
#[derive(Clone, Copy, Debug, Default, PartialEq, Deserialize)]
pub enum SizeDesc {
    /// The output's size.
    #[default]
    Output,
    /// The output's size times a factor (0.5 is half size), rounded up, at least 1.
    Scale(f32),
    /// A fixed size in texels.
    Fixed(u32, u32),
}

impl SizeDesc {
    /// The size in texels for an output of `output` texels.
    pub fn resolve(&self, output: (u32, u32)) -> (u32, u32) {
        match *self {
            SizeDesc::Output => output,
            SizeDesc::Scale(s) => {
                (((output.0 as f32 * s).ceil() as u32).max(1), ((output.1 as f32 * s).ceil() as u32).max(1))
            }
            SizeDesc::Fixed(w, h) => (w, h),
        }
    }
}

/// How long a texture's contents live.
#[derive(Clone, Debug, Default, PartialEq, Deserialize)]
pub enum TextureKind {
    /// Lives within one frame; may share memory with other transient textures.
    #[default]
    Transient,
    /// Keeps its contents from one frame to the next; never shared.
    Persistent,
    /// An image file loaded once (path relative to the graph file); never written by passes.
    Image(String),
}

/// A sampler.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(rename = "Sampler")]
pub struct SamplerDesc {
    /// Its name, unique among samplers.
    pub name: String,
    /// Minification and magnification filter.
    #[serde(default)]
    pub filter: Filter,
    /// Address mode in u, v and w.
    #[serde(default)]
    pub address: Address,
    /// Makes it a comparison sampler (for shadow maps).
    #[serde(default)]
    pub compare: Option<Compare>,
}

/// A texture filter.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Deserialize)]
#[allow(missing_docs)]
pub enum Filter {
    #[default]
    Linear,
    Nearest,
}

/// A texture address mode.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Deserialize)]
#[allow(missing_docs)]
pub enum Address {
    #[default]
    ClampToEdge,
    Repeat,
    MirrorRepeat,
}

/// A depth comparison.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Deserialize)]
#[allow(missing_docs)]
pub enum Compare {
    Never,
    Less,
    LessEqual,
    Equal,
    Greater,
    GreaterEqual,
    NotEqual,
    Always,
}
