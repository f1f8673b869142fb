//! Buffers: storage, uniform and indirect-argument memory that passes read and write.

use serde::Deserialize;

/// A buffer.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(rename = "Buffer")]
pub struct BufferDesc {
    /// Its name, unique among buffers (textures and buffers may share names).
    pub name: String,
    /// How many bytes.
    pub size: BufferSize,
    /// Its lifetime.
    #[serde(default)]
    pub kind: BufferKind,
    /// What it holds before any pass writes it.
    #[serde(default)]
    pub init: BufferInit,
}

/// A buffer's size.
#[derive(Clone, Debug, PartialEq, Deserialize)]
pub enum BufferSize {
    /// Exactly this many bytes.
    Bytes(u64),
    /// `count` elements of a struct a shader of the graph declares (its WGSL stride).
    Struct(String, u64),
    /// One element of the struct per scene object.
    PerObject(String),
    /// One element of the struct per scene light.
    PerLight(String),
}

impl BufferSize {
    /// The struct it counts, if any.
    pub fn struct_name(&self) -> Option<&str> {
        match self {
            BufferSize::Bytes(_) => None,
            BufferSize::Struct(s, _) | BufferSize::PerObject(s) | BufferSize::PerLight(s) => Some(s),
        }
    }
}

/// How long a buffer's contents live.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize)]
pub enum BufferKind {
    /// Its `init` contents at the start of every frame; may share memory with other
    /// transient buffers whose lifetimes do not overlap.
    #[default]
    Transient,
    /// Its `init` contents once, then whatever passes leave in it, frame after frame.
    Persistent,
    /// Two copies swapped every frame: passes write this frame's, `PreviousBuffer` reads
    /// last frame's; where there is no last frame both hold its `init` contents.
    History,
}

/// A buffer's initial contents.
#[derive(Clone, Debug, Default, PartialEq, Eq, Deserialize)]
pub enum BufferInit {
    /// Zero bytes.
    #[default]
    Zero,
    /// The bytes of a file (relative to the graph file), zero-padded to the buffer's size.
    File(String),
}
