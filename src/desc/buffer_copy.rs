//! Copies with a buffer at one end or both: byte ranges between buffers, and rows of texels
//! between a buffer and a texture. WebGPU's alignments are checked here, once, for validation
//! and the device alike: buffer offsets and sizes in 4-byte words, a texture's rows in a
//! buffer 256 bytes apart and starting at a whole texel.

use super::{CopyEnd, CopyPassDesc, CopyRegion};

/// Buffer offsets and sizes of buffer copies are multiples of this (`COPY_BUFFER_ALIGNMENT`).
pub const COPY_WORD: u64 = wgpu::COPY_BUFFER_ALIGNMENT;
/// Rows of texels in a buffer start this many bytes apart, or a multiple
/// (`COPY_BYTES_PER_ROW_ALIGNMENT`).
pub const ROW_ALIGN: u32 = wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;

/// What kind of copy a pass is, from its two ends.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CopyKind {
    /// Texture into texture.
    Textures,
    /// Buffer into buffer.
    Buffers,
    /// Buffer into texture.
    BufferToTexture,
    /// Texture into buffer.
    TextureToBuffer,
}

/// Why a buffer copy does not fit its ends.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fault {
    /// An offset, size or row pitch off WebGPU's alignment.
    Alignment,
    /// Bytes past a buffer's end, or none.
    Range,
    /// The texture region reaches outside its level (as for texture copies).
    Region,
    /// Fields or ends this copy cannot take.
    Misuse,
}

/// A buffer copy's error: which kind, the field at fault and words.
#[derive(Clone, Debug, PartialEq)]
pub struct BufferCopyError {
    /// Its kind.
    pub fault: Fault,
    /// The field, under the pass (`from.offset`, `bytes`, ...).
    pub field: &'static str,
    /// What is wrong.
    pub message: String,
}

/// A buffer-to-buffer copy, resolved.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ByteRange {
    /// Where it reads.
    pub from: u64,
    /// Where it writes.
    pub to: u64,
    /// How many bytes.
    pub bytes: u64,
}

/// A buffer-texture copy, resolved: the texture's region and the buffer's layout of it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TexelRows {
    /// The texture's corner and the extent (the other corner unused).
    pub region: CopyRegion,
    /// Where the first row starts in the buffer.
    pub offset: u64,
    /// Bytes from one row's start to the next's.
    pub bytes_per_row: u32,
    /// Rows from one layer's start to the next's (the region's height).
    pub rows_per_image: u32,
}

fn fail<T>(fault: Fault, field: &'static str, message: String) -> Result<T, BufferCopyError> {
    Err(BufferCopyError { fault, field, message })
}

impl CopyPassDesc {
    /// Its kind, from its ends.
    pub fn kind(&self) -> CopyKind {
        match (&self.from, &self.to) {
            (CopyEnd::Texture { .. }, CopyEnd::Texture { .. }) => CopyKind::Textures,
            (CopyEnd::Buffer { .. }, CopyEnd::Buffer { .. }) => CopyKind::Buffers,
            (CopyEnd::Buffer { .. }, CopyEnd::Texture { .. }) => CopyKind::BufferToTexture,
            (CopyEnd::Texture { .. }, CopyEnd::Buffer { .. }) => CopyKind::TextureToBuffer,
        }
    }

    /// Fields that its kind of copy does not take: `bytes` is for buffer-to-buffer copies,
    /// `size` and `bytes_per_row` for copies with a texture end.
    pub fn field_misuse(&self) -> Option<BufferCopyError> {
        let kind = self.kind();
        let pitch = |e: &CopyEnd| matches!(e, CopyEnd::Buffer { bytes_per_row: Some(_), .. });
        let misuse =
            |field, message: &str| Some(BufferCopyError { fault: Fault::Misuse, field, message: message.into() });
        if kind != CopyKind::Buffers && self.bytes.is_some() {
            return misuse("bytes", "`bytes` is the length of a copy between two buffers; a copy with a texture end takes the texture's region (`size`, `origin`)");
        }
        if kind == CopyKind::Buffers {
            if self.size.is_some() {
                return misuse("size", "`size` is a texture region; a copy between buffers takes `bytes`");
            }
            if pitch(&self.from) || pitch(&self.to) {
                let field = if pitch(&self.from) { "from.bytes_per_row" } else { "to.bytes_per_row" };
                return misuse(field, "`bytes_per_row` lays out a texture's rows; a copy between buffers has none");
            }
        }
        None
    }

    /// A buffer-to-buffer copy's bytes inside both buffers (`from` and `to` bytes long): the
    /// source's from its offset to its end unless `bytes` says, in whole words.
    pub fn byte_range(&self, from: u64, to: u64) -> Result<ByteRange, BufferCopyError> {
        let (CopyEnd::Buffer { buffer: a, offset: src, .. }, CopyEnd::Buffer { buffer: b, offset: dst, .. }) =
            (&self.from, &self.to)
        else {
            return fail(Fault::Misuse, "to", "a byte range is a copy between two buffers".into());
        };
        if a == b {
            return fail(
                Fault::Misuse,
                "to.buffer",
                format!("the copy reads and writes buffer `{a}`; WebGPU copies between two buffers only: copy through another buffer"),
            );
        }
        for (v, field) in [(*src, "from.offset"), (*dst, "to.offset")] {
            if !v.is_multiple_of(COPY_WORD) {
                return fail(
                    Fault::Alignment,
                    field,
                    format!("buffer copies start at a multiple of {COPY_WORD} bytes, not {v}"),
                );
            }
        }
        if *src > from {
            return fail(
                Fault::Range,
                "from.offset",
                format!("offset {src} lies past the end of `{a}` ({from} bytes)"),
            );
        }
        let bytes = self.bytes.unwrap_or(from - src);
        let field = if self.bytes.is_some() { "bytes" } else { "from.offset" };
        if bytes == 0 {
            return fail(Fault::Range, field, "the copy is empty".into());
        }
        if !bytes.is_multiple_of(COPY_WORD) {
            return fail(
                Fault::Alignment,
                field,
                format!("buffer copies move whole {COPY_WORD}-byte words, not {bytes} bytes"),
            );
        }
        if src.saturating_add(bytes) > from {
            return fail(
                Fault::Range,
                field,
                format!("{bytes} bytes from {src} reach past the end of `{a}` ({from} bytes)"),
            );
        }
        if dst.saturating_add(bytes) > to {
            return fail(
                Fault::Range,
                "to.offset",
                format!("{bytes} bytes at {dst} reach past the end of `{b}` ({to} bytes)"),
            );
        }
        Ok(ByteRange { from: *src, to: *dst, bytes })
    }

    /// A buffer-texture copy's layout: the texture end's region at its level's extent
    /// (`level`), `layers` layers of it, as rows of `block`-byte texels in a buffer of
    /// `buffer_bytes`.
    pub fn texel_rows(
        &self,
        level: (u32, u32),
        block: u32,
        layers: u32,
        buffer_bytes: u64,
    ) -> Result<TexelRows, BufferCopyError> {
        // The fields at fault at each end: (offset, bytes_per_row, buffer), texture origin.
        let (buffer_end, texture_end, fields) = match self.kind() {
            CopyKind::BufferToTexture => {
                (&self.from, &self.to, (("from.offset", "from.bytes_per_row", "from.buffer"), "to.origin"))
            }
            CopyKind::TextureToBuffer => {
                (&self.to, &self.from, (("to.offset", "to.bytes_per_row", "to.buffer"), "from.origin"))
            }
            _ => return fail(Fault::Misuse, "to", "texel rows are a copy between a buffer and a texture".into()),
        };
        let ((at_offset, at_pitch, at_buffer), at_origin) = fields;
        let CopyEnd::Buffer { buffer, offset, bytes_per_row } = buffer_end else {
            return fail(Fault::Misuse, at_buffer, "not a buffer end".into());
        };
        let corner = texture_end.origin();
        let extent = self.texel_region(corner, level, at_origin)?;
        let row = u64::from(extent.0) * u64::from(block);
        let pitch = row_pitch(*bytes_per_row, row, extent.0, at_pitch)?;
        if !offset.is_multiple_of(u64::from(block)) {
            return fail(
                Fault::Alignment,
                at_offset,
                format!("texels in a buffer start at a multiple of the format's {block}-byte texel, not {offset}"),
            );
        }
        let rows = u64::from(extent.1);
        let need = u64::from(layers - 1) * pitch * rows + (rows - 1) * pitch + row;
        if offset.saturating_add(need) > buffer_bytes {
            return fail(
                Fault::Range,
                at_buffer,
                format!(
                    "{layers} layer(s) of {}x{} texels, rows {pitch} bytes apart, take {need} bytes from offset {offset}; buffer `{buffer}` has {buffer_bytes}",
                    extent.0, extent.1
                ),
            );
        }
        let pitch = u32::try_from(pitch).map_err(|_| BufferCopyError {
            fault: Fault::Range,
            field: "size",
            message: "a row of the region is larger than any buffer".into(),
        })?;
        Ok(TexelRows {
            region: CopyRegion { from: corner, to: corner, extent },
            offset: *offset,
            bytes_per_row: pitch,
            rows_per_image: extent.1,
        })
    }

    /// The extent of the texels copied from `corner` (the copy's size, else the rest of the
    /// level): the corner inside the level's `level` texels, and the region not empty and
    /// within them.
    fn texel_region(
        &self,
        corner: (u32, u32),
        level: (u32, u32),
        at_origin: &'static str,
    ) -> Result<(u32, u32), BufferCopyError> {
        if corner.0 >= level.0 || corner.1 >= level.1 {
            return fail(
                Fault::Region,
                at_origin,
                format!("the origin {corner:?} lies outside the texture's {}x{} texels", level.0, level.1),
            );
        }
        let extent = self.size.unwrap_or((level.0 - corner.0, level.1 - corner.1));
        if extent.0 == 0 || extent.1 == 0 {
            return fail(Fault::Region, "size", format!("the copy's size {}x{} is empty", extent.0, extent.1));
        }
        if u64::from(corner.0) + u64::from(extent.0) > u64::from(level.0)
            || u64::from(corner.1) + u64::from(extent.1) > u64::from(level.1)
        {
            return fail(
                Fault::Region,
                "size",
                format!(
                    "{}x{} texels from {corner:?} reach past the texture's {}x{}",
                    extent.0, extent.1, level.0, level.1
                ),
            );
        }
        Ok(extent)
    }
}

/// The bytes from one row of texels to the next in the buffer: `bytes_per_row` where given
/// (aligned, and holding a `row` of `width` texels), else the row aligned.
fn row_pitch(bytes_per_row: Option<u32>, row: u64, width: u32, at_pitch: &'static str) -> Result<u64, BufferCopyError> {
    match bytes_per_row {
        Some(p) if !p.is_multiple_of(ROW_ALIGN) => fail(
            Fault::Alignment,
            at_pitch,
            format!("rows of texels in a buffer start a multiple of {ROW_ALIGN} bytes apart, not {p}"),
        ),
        Some(p) if u64::from(p) < row => fail(
            Fault::Range,
            at_pitch,
            format!("a row of {width} texels takes {row} bytes, more than `bytes_per_row` {p}"),
        ),
        Some(p) => Ok(u64::from(p)),
        None => Ok(row.next_multiple_of(u64::from(ROW_ALIGN))),
    }
}
