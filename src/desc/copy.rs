//! Copy passes: one resource's part into another's, with no shader. The two ends are
//! resource references: parts of textures, or byte ranges of buffers (see `buffer_copy.rs`).

use serde::Deserialize;

use super::ViewDesc;

/// A copy from one resource's part into another's.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(rename = "CopyPass")]
pub struct CopyPassDesc {
    /// Its name, unique among passes.
    pub name: String,
    /// What is read.
    pub from: CopyEnd,
    /// What is written.
    pub to: CopyEnd,
    /// The region's width and height in texels; by default the source part's extent from its
    /// origin to its edge. The layers copied are the source view's.
    #[serde(default)]
    pub size: Option<(u32, u32)>,
    /// Bytes copied between two buffers; by default the source's from its offset to its end.
    #[serde(default)]
    pub bytes: Option<u64>,
    /// Passes that must run before this one.
    #[serde(default)]
    pub after: Vec<String>,
    /// An expression over the graph's options; the pass exists only where it is true.
    #[serde(default)]
    pub enabled: Option<String>,
    /// Every frame, or only when what it makes is out of date ([`Run`]).
    #[serde(default)]
    pub run: super::Run,
}

/// One end of a copy.
#[derive(Clone, Debug, PartialEq, Deserialize)]
pub enum CopyEnd {
    /// A part of a texture: one mip level, one layer or a range of layers.
    Texture {
        /// The texture's name.
        texture: String,
        /// The mip level and layers (one mip level; layer 0 of a 2D texture by default).
        #[serde(default)]
        view: ViewDesc,
        /// The region's corner, in texels of that mip level.
        #[serde(default)]
        origin: (u32, u32),
    },
    /// Bytes of a buffer from `offset`; against a texture, rows of texels `bytes_per_row`
    /// apart (a multiple of 256; by default a row's bytes rounded up to one), layer after
    /// layer.
    Buffer {
        /// The buffer's name.
        buffer: String,
        /// Where the bytes start.
        #[serde(default)]
        offset: u64,
        /// The distance between rows of texels, where the other end is a texture.
        #[serde(default)]
        bytes_per_row: Option<u32>,
    },
}

/// The default view of a buffer end, which has none.
static NO_VIEW: ViewDesc = ViewDesc { mip: None, mips: None, layer: None, layers: None, face: None, dimension: None };

impl CopyEnd {
    /// The texture it names, if it is a texture end.
    pub fn texture(&self) -> Option<&str> {
        match self {
            CopyEnd::Texture { texture, .. } => Some(texture),
            CopyEnd::Buffer { .. } => None,
        }
    }

    /// The buffer it names, if it is a buffer end.
    pub fn buffer(&self) -> Option<&str> {
        match self {
            CopyEnd::Buffer { buffer, .. } => Some(buffer),
            CopyEnd::Texture { .. } => None,
        }
    }

    /// The resource it names, for messages.
    pub fn name(&self) -> &str {
        match self {
            CopyEnd::Texture { texture: n, .. } | CopyEnd::Buffer { buffer: n, .. } => n,
        }
    }

    /// The region's corner at this end ((0, 0) for a buffer).
    pub fn origin(&self) -> (u32, u32) {
        match self {
            CopyEnd::Texture { origin, .. } => *origin,
            CopyEnd::Buffer { .. } => (0, 0),
        }
    }

    /// The view it names (the default for a buffer).
    pub fn view(&self) -> &ViewDesc {
        match self {
            CopyEnd::Texture { view, .. } => view,
            CopyEnd::Buffer { .. } => &NO_VIEW,
        }
    }
}

/// A copy's region, resolved: corners at both ends, the extent in texels and the layers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CopyRegion {
    /// The source's corner.
    pub from: (u32, u32),
    /// The destination's corner.
    pub to: (u32, u32),
    /// Width and height.
    pub extent: (u32, u32),
}

/// Why a copy's region does not fit: the field at fault and words.
#[derive(Clone, Debug, PartialEq)]
pub struct CopyError {
    /// `size`, `from.origin` or `to.origin`.
    pub field: &'static str,
    /// What is wrong.
    pub message: String,
}

impl CopyPassDesc {
    /// The region at both ends' extents (each end's texture at its mip level): it must lie
    /// inside both; a copy without `size` takes the source's extent from its corner, which
    /// must then fit the destination exactly when neither end has an origin (a whole copy).
    /// `depth` says whether the format is a depth one, which copies whole levels only.
    pub fn region(&self, from: (u32, u32), to: (u32, u32), depth: bool) -> Result<CopyRegion, CopyError> {
        let (a, b) = (&self.from.origin(), &self.to.origin());
        let err = |field, message| Err(CopyError { field, message });
        if a.0 > from.0 || a.1 > from.1 {
            return err(
                "from.origin",
                format!("the origin {a:?} lies outside the source's {}x{} texels", from.0, from.1),
            );
        }
        let extent = self.size.unwrap_or((from.0 - a.0, from.1 - a.1));
        if extent.0 == 0 || extent.1 == 0 {
            return err("size", format!("the copy's size {}x{} is empty", extent.0, extent.1));
        }
        let fits = |o: (u32, u32), e: (u32, u32)| {
            u64::from(o.0) + u64::from(extent.0) <= u64::from(e.0)
                && u64::from(o.1) + u64::from(extent.1) <= u64::from(e.1)
        };
        let field = if self.size.is_some() { "size" } else { "from.origin" };
        if !fits(*a, from) {
            return err(
                field,
                format!("{}x{} texels from {a:?} reach past the source's {}x{}", extent.0, extent.1, from.0, from.1),
            );
        }
        let whole_copy = self.size.is_none() && *a == (0, 0) && *b == (0, 0);
        if whole_copy && from != to {
            return err(
                "to.texture",
                format!(
                    "the source is {}x{} texels and the destination {}x{}; give `size` to copy a region",
                    from.0, from.1, to.0, to.1
                ),
            );
        }
        if !fits(*b, to) {
            let field = if *b != (0, 0) { "to.origin" } else { "to.texture" };
            return err(
                field,
                format!("{}x{} texels at {b:?} reach past the destination's {}x{}", extent.0, extent.1, to.0, to.1),
            );
        }
        if depth && (*a != (0, 0) || *b != (0, 0) || extent != from || extent != to) {
            return err("size", "a depth texture is copied whole: every texel of one mip level, at origin (0, 0), into a level of the same size".into());
        }
        Ok(CopyRegion { from: *a, to: *b, extent })
    }

    /// Whether the copy defines every texel of its destination part (no region, no corners),
    /// so that the part needs no earlier contents.
    pub fn writes_whole(&self) -> bool {
        self.size.is_none() && self.from.origin() == (0, 0) && self.to.origin() == (0, 0)
    }
}
