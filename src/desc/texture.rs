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
    /// 2D, 2D array, cube, cube array or 3D.
    #[serde(default)]
    pub dimension: Dimension,
    /// Array layers (a multiple of 6 for cube arrays), or the depth of a 3D texture; 1 for
    /// 2D and 6 for cubes by default.
    #[serde(default)]
    pub layers: Option<u32>,
    /// Mip levels: a count, or the full chain down to 1x1.
    #[serde(default)]
    pub mips: Mips,
}

impl TextureDesc {
    /// Array layers, or depth for 3D: the declared count or the dimension's default.
    pub fn layer_count(&self) -> u32 {
        self.layers.unwrap_or(match self.dimension {
            Dimension::Cube | Dimension::CubeArray => 6,
            _ => 1,
        })
    }

    /// Array layers a view of the whole texture sees (1 for 3D, whose depth is not layers).
    pub fn array_layers(&self) -> u32 {
        if self.dimension == Dimension::D3 {
            1
        } else {
            self.layer_count()
        }
    }

    /// Mip levels at a 2D extent: the declared count, or the full chain of the largest edge
    /// (the depth counts for 3D).
    pub fn mip_count(&self, (w, h): (u32, u32)) -> u32 {
        match self.mips {
            Mips::Levels(n) => n.min(MAX_MIPS),
            Mips::Full => full_chain(self.max_edge((w, h))),
        }
    }

    /// The largest edge that mips halve: width, height and, for 3D, depth.
    pub fn max_edge(&self, (w, h): (u32, u32)) -> u32 {
        let d = if self.dimension == Dimension::D3 { self.layer_count() } else { 1 };
        w.max(h).max(d)
    }

    /// The shape that decides whether two textures can share memory.
    pub fn shape(&self, extent: (u32, u32)) -> TextureShape {
        TextureShape { dimension: self.dimension, layers: self.layer_count(), mips: self.mip_count(extent) }
    }

    /// Bytes at a 2D extent: every mip level of every layer (and depth slice), all samples.
    pub fn bytes_at(&self, (w, h): (u32, u32)) -> u64 {
        let texel = self.format.bytes_per_texel() * u64::from(self.samples);
        let is_3d = self.dimension == Dimension::D3;
        let layers = u64::from(if is_3d { 1 } else { self.layer_count() });
        (0..self.mip_count((w, h)))
            .map(|m| {
                let (mw, mh) = mip_extent((w, h), m);
                let md = if is_3d { self.layer_count().checked_shr(m).unwrap_or(0).max(1) } else { 1 };
                u64::from(mw) * u64::from(mh) * u64::from(md)
            })
            .sum::<u64>()
            * layers
            * texel
    }
}

/// The number of levels of a full mip chain for a largest edge.
pub fn full_chain(edge: u32) -> u32 {
    32 - edge.max(1).leading_zeros()
}

/// The extent of mip level `m` (each edge halved, rounded down, at least 1; at level 32 and
/// beyond, which no texture has, 1x1).
pub fn mip_extent((w, h): (u32, u32), m: u32) -> (u32, u32) {
    let halve = |e: u32| e.checked_shr(m).unwrap_or(0).max(1);
    (halve(w), halve(h))
}

/// The most mip levels any texture can have: a full chain of a 2^31 edge. Validation refuses
/// more, so sizes and byte counts never loop over an absurd count.
pub const MAX_MIPS: u32 = 32;

/// A texture's dimension.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord, Deserialize)]
pub enum Dimension {
    /// One 2D image (with its mips).
    #[default]
    D2,
    /// Layers of 2D images.
    D2Array,
    /// Six square faces, as layers +x, -x, +y, -y, +z, -z.
    Cube,
    /// Cubes of six layers each.
    CubeArray,
    /// A volume; `layers` is its depth.
    D3,
}

/// Mip levels.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Deserialize)]
pub enum Mips {
    /// This many levels (1 is no mips).
    Levels(u32),
    /// Every level down to 1x1.
    Full,
}

impl Default for Mips {
    fn default() -> Self {
        Mips::Levels(1)
    }
}

/// What besides size, samples and format two textures must share to share memory.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct TextureShape {
    /// Its dimension.
    pub dimension: Dimension,
    /// Layers, or depth for 3D.
    pub layers: u32,
    /// Mip levels.
    pub mips: u32,
}

impl Default for TextureShape {
    /// One 2D image without mips.
    fn default() -> Self {
        TextureShape { dimension: Dimension::D2, layers: 1, mips: 1 }
    }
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
    /// Two copies, swapped every frame: passes write this frame's and read last frame's
    /// through `Previous` inputs. Never shared.
    History {
        /// What the previous copy holds where there is no previous frame (the first frame,
        /// after a resize or a camera cut): a linear RGBA colour (depth formats take the
        /// first value).
        clear: (f64, f64, f64, f64),
    },
}

impl TextureKind {
    /// Whether it is a history texture.
    pub fn is_history(&self) -> bool {
        matches!(self, TextureKind::History { .. })
    }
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
    /// Between mip levels: the nearest level, or a blend of the two nearest.
    #[serde(default = "nearest")]
    pub mipmap: Filter,
}

fn nearest() -> Filter {
    Filter::Nearest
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

#[cfg(test)]
mod tests {
    use super::*;

    fn tex(dimension: Dimension, layers: Option<u32>, mips: Mips, format: Format) -> TextureDesc {
        TextureDesc {
            name: "t".into(),
            format,
            size: SizeDesc::Output,
            samples: 1,
            kind: TextureKind::Transient,
            dimension,
            layers,
            mips,
        }
    }

    #[test]
    fn full_chains_halve_the_largest_edge_down_to_one() {
        assert_eq!(full_chain(1), 1);
        assert_eq!(full_chain(64), 7);
        assert_eq!(full_chain(65), 7);
        assert_eq!(full_chain(1280), 11);
        assert_eq!(mip_extent((64, 16), 5), (2, 1));
        // Shifts of 32 and more would overflow: such levels are 1x1.
        assert_eq!(mip_extent((1280, 720), 40), (1, 1));
    }

    #[test]
    fn absurd_level_counts_are_bounded() {
        let t = tex(Dimension::D2, None, Mips::Levels(4_000_000_000), Format::R8Unorm);
        assert_eq!(t.mip_count((64, 64)), MAX_MIPS);
        // 64x64 + ... + 1x1 (7 levels), then 25 levels of 1x1: finite, and fast.
        assert_eq!(t.bytes_at((64, 64)), 4096 + 1024 + 256 + 64 + 16 + 4 + 1 + 25);
    }

    #[test]
    fn bytes_count_every_mip_and_layer() {
        // 64x16 Rgba16Float, full chain: 64x16 + 32x8 + 16x4 + 8x2 + 4x1 + 2x1 + 1x1 texels.
        let t = tex(Dimension::D2, None, Mips::Full, Format::Rgba16Float);
        assert_eq!(t.mip_count((64, 16)), 7);
        assert_eq!(t.bytes_at((64, 16)), (1024 + 256 + 64 + 16 + 4 + 2 + 1) * 8);
        // A cube of 32x32 faces, 2 mips, Rgba8: 6 faces of (1024 + 256) texels.
        let c = tex(Dimension::Cube, None, Mips::Levels(2), Format::Rgba8Unorm);
        assert_eq!(c.layer_count(), 6);
        assert_eq!(c.bytes_at((32, 32)), 6 * (1024 + 256) * 4);
        // A 3D texture halves its depth too: 8x8x4, then 4x4x2, then 2x2x1, then 1x1x1.
        let v = tex(Dimension::D3, Some(4), Mips::Full, Format::R8Unorm);
        assert_eq!(v.mip_count((8, 8)), 4);
        assert_eq!(v.bytes_at((8, 8)), 256 + 32 + 4 + 1);
        // The depth of a 3D texture lengthens its chain when it is the largest edge.
        let deep = tex(Dimension::D3, Some(32), Mips::Full, Format::R8Unorm);
        assert_eq!(deep.mip_count((4, 4)), 6);
    }
}
