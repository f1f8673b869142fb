//! The plan: pure data, no GPU. Which passes run in which order, which are culled and why,
//! and when each texture is first and last used.
//!
//! It works on [`PassNode`]s that only say what each pass reads and writes, so that it can be
//! tested and measured without shaders, scenes or devices.

mod lifetimes;
mod lists;
mod memory;
mod name_order;
mod ready;
mod schedule;

use smallvec::SmallVec;

pub use lifetimes::Lifetime;
pub use memory::{peak, plan_memory, CompatKey, FormatClass, MemoryNode, MemoryPlan};
pub use name_order::NameOrder;
pub use schedule::{schedule, Dependencies};

/// How long a texture's contents live, as far as ordering is concerned.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Residency {
    /// Contents live within one frame.
    Transient,
    /// Contents carry over to the next frame.
    Persistent,
    /// Contents are defined when its lifetime starts (a buffer's initial contents) and do
    /// not outlive the frame: loads need no clearing pass, and nothing keeps its writers.
    Initialized,
    /// Loaded from a file; never written.
    Image,
    /// Written every frame and read the next (two copies): its writers are kept like the
    /// output's, and it is never reported unread.
    History,
    /// A history buffer: as `History`, but its contents are defined when the frame starts
    /// (what its copy held), so a read-write pass needs no clearing pass first.
    HistoryBuffer,
}

/// A texture as the scheduler sees it. Names stay in the description: the plan speaks of
/// indices only, and callers put names in messages.
#[derive(Clone, Copy, Debug)]
pub struct TextureNode {
    /// Its residency.
    pub residency: Residency,
}

/// How a pass writes a texture.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WriteMode {
    /// Defines the whole contents (a cleared attachment, a storage write over all of it).
    Clear,
    /// Writes some of the contents and leaves the rest as it was (a storage write whose
    /// dispatch may not reach every texel): ordered as a load, but needing no earlier clear.
    Partial,
    /// Adds to the contents an earlier pass wrote (a loaded attachment, a `read_write`
    /// storage texture).
    Load,
}

impl WriteMode {
    /// Whether what was there before survives the write, so that it is ordered after the
    /// clear and among the other such writes.
    pub fn keeps(self) -> bool {
        self != WriteMode::Clear
    }
}

/// A part of a texture: mip levels and layers, each as (first, count). Ordering works on
/// these: uses of disjoint parts of one texture do not order each other.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct Sub {
    /// First mip level and how many.
    pub mips: (u16, u16),
    /// First layer and how many.
    pub layers: (u16, u16),
}

impl Sub {
    /// Every mip level and layer.
    pub const ALL: Sub = Sub { mips: (0, u16::MAX), layers: (0, u16::MAX) };

    /// Mip levels and layers as (first, count), clamped to what a `Sub` holds (a count of
    /// `u32::MAX` is "to the end").
    pub fn new(mips: (u32, u32), layers: (u32, u32)) -> Sub {
        let c = |v: u32| v.min(u32::from(u16::MAX)) as u16;
        Sub { mips: (c(mips.0), c(mips.1)), layers: (c(layers.0), c(layers.1)) }
    }

    /// Whether this part holds every mip level and layer of `other` (a count of `u16::MAX`
    /// reaches the end).
    pub fn contains(&self, other: &Sub) -> bool {
        let end = |(first, count): (u16, u16)| u32::from(first) + u32::from(count);
        let holds =
            |a: (u16, u16), b: (u16, u16)| a.0 <= b.0 && (a.1 == u16::MAX || end(a) >= end(b) && b.1 != u16::MAX);
        holds(self.mips, other.mips) && holds(self.layers, other.layers)
    }

    /// Whether two parts share a mip level of a layer.
    pub fn overlaps(&self, other: &Sub) -> bool {
        let meet = |a: (u16, u16), b: (u16, u16)| {
            u32::from(a.0) < u32::from(b.0) + u32::from(b.1) && u32::from(b.0) < u32::from(a.0) + u32::from(a.1)
        };
        meet(self.mips, other.mips) && meet(self.layers, other.layers)
    }
}

/// A pass's use of (part of) a texture.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Use {
    /// The texture.
    pub texture: usize,
    /// The part used.
    pub sub: Sub,
}

impl From<usize> for Use {
    /// The whole texture.
    fn from(texture: usize) -> Use {
        Use { texture, sub: Sub::ALL }
    }
}

/// A pass as the scheduler sees it. Ids are indices into the texture and pass lists; the
/// lists are inline up to a typical pass's size, so building a graph allocates nothing per
/// pass.
#[derive(Clone, Debug, Default)]
pub struct PassNode {
    /// What it samples.
    pub reads: SmallVec<[Use; 4]>,
    /// What it writes, and how.
    pub writes: SmallVec<[(Use, WriteMode); 3]>,
    /// Passes it must follow.
    pub after: SmallVec<[usize; 2]>,
}

/// The result of scheduling.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    /// Passes that run, in order.
    pub order: Vec<usize>,
    /// Passes that do not: nothing they write reaches the output.
    pub culled: Vec<usize>,
    /// Per texture: first and last position in `order` that uses it, if any.
    pub lifetimes: Vec<Option<Lifetime>>,
    /// Textures written and never read (warnings).
    pub unread: Vec<usize>,
    /// Per buffer: first and last position in `order` that uses it (buffers are scheduled
    /// as resources after the textures; see `validate/buffers.rs`).
    pub buffer_lifetimes: Vec<Option<Lifetime>>,
}

/// A scheduling error. Ids are indices into the lists given to [`schedule`].
#[derive(Clone, Debug, PartialEq)]
pub enum PlanError {
    /// Passes that depend on each other in a cycle; the first is repeated at the end.
    Cycle(Vec<usize>),
    /// A pass reads a texture no pass writes.
    ReadBeforeWrite {
        /// The texture.
        texture: usize,
        /// The reader.
        pass: usize,
    },
    /// A pass loads a transient texture no pass clears.
    LoadWithoutClear {
        /// The texture.
        texture: usize,
        /// The loader.
        pass: usize,
    },
    /// Two passes clear the same texture.
    TwoClears {
        /// The texture.
        texture: usize,
        /// The two passes.
        passes: (usize, usize),
    },
    /// Two passes load the same texture and nothing orders them.
    AmbiguousLoads {
        /// The texture.
        texture: usize,
        /// The two passes.
        passes: (usize, usize),
    },
    /// A pass writes an image texture.
    WritesImage {
        /// The texture.
        texture: usize,
        /// The writer.
        pass: usize,
    },
    /// A pass reads and writes the same part of a texture.
    ReadsOwnWrite {
        /// The texture.
        texture: usize,
        /// The pass.
        pass: usize,
    },
    /// No pass writes the output.
    OutputNotWritten,
}
