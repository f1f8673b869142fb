//! Accessor data read with every range checked: the `gltf` crate's own reader slices its
//! buffers without checks, so a short or lying file would panic there.

use gltf::accessor::{DataType, Dimensions};

use super::Fault;
use crate::diag::Code;

/// Accessors without a buffer view are zeros; this many values at most (an absurd `count`
/// must not allocate the machine away).
const MAX_VIEWLESS: usize = 1 << 24;

/// How many components a `Dimensions` has.
fn components(d: Dimensions) -> usize {
    match d {
        Dimensions::Scalar => 1,
        Dimensions::Vec2 => 2,
        Dimensions::Vec3 => 3,
        Dimensions::Vec4 | Dimensions::Mat2 => 4,
        Dimensions::Mat3 => 9,
        Dimensions::Mat4 => 16,
    }
}

fn component_size(t: DataType) -> usize {
    match t {
        DataType::I8 | DataType::U8 => 1,
        DataType::I16 | DataType::U16 => 2,
        DataType::U32 | DataType::F32 => 4,
    }
}

/// One component as f32: floats as they are, normalized integers to 0..1 (or -1..1), other
/// integers as their value.
fn component(t: DataType, normalized: bool, b: &[u8]) -> f32 {
    match (t, normalized) {
        (DataType::F32, _) => f32::from_le_bytes([b[0], b[1], b[2], b[3]]),
        (DataType::U8, true) => f32::from(b[0]) / 255.0,
        (DataType::U16, true) => f32::from(u16::from_le_bytes([b[0], b[1]])) / 65535.0,
        (DataType::I8, true) => (f32::from(b[0] as i8) / 127.0).max(-1.0),
        (DataType::I16, true) => (f32::from(i16::from_le_bytes([b[0], b[1]])) / 32767.0).max(-1.0),
        (DataType::U8, false) => f32::from(b[0]),
        (DataType::U16, false) => f32::from(u16::from_le_bytes([b[0], b[1]])),
        (DataType::I8, false) => f32::from(b[0] as i8),
        (DataType::I16, false) => f32::from(i16::from_le_bytes([b[0], b[1]])),
        (DataType::U32, _) => u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as f32,
    }
}

fn integer(t: DataType, b: &[u8]) -> u32 {
    match t {
        DataType::U8 | DataType::I8 => u32::from(b[0]),
        DataType::U16 | DataType::I16 => u32::from(u16::from_le_bytes([b[0], b[1]])),
        DataType::U32 | DataType::F32 => u32::from_le_bytes([b[0], b[1], b[2], b[3]]),
    }
}

/// `count` elements of `elem` bytes, `stride` apart, all known to lie inside `bytes`.
struct Elements<'b> {
    bytes: &'b [u8],
    offset: usize,
    stride: usize,
    elem: usize,
    count: usize,
}

impl<'b> Elements<'b> {
    fn iter(&self) -> impl Iterator<Item = &'b [u8]> + '_ {
        let bytes = self.bytes;
        (0..self.count).map(move |i| {
            let at = self.offset + i * self.stride;
            &bytes[at..at + self.elem]
        })
    }
}

/// The `count` elements of `elem` bytes at `offset` into a buffer view, with the view's
/// stride, all checked against the view and its buffer.
fn elements<'b>(
    doc: &gltf::Document,
    buffers: &'b [Vec<u8>],
    view: usize,
    offset: usize,
    count: usize,
    elem: usize,
    path: &str,
) -> Result<Elements<'b>, Fault> {
    let v = doc.views().nth(view).ok_or_else(|| Fault::new(Code::GltfInvalid, path, "no such buffer view"))?;
    let vpath = format!("bufferViews[{view}]");
    let data = &buffers[v.buffer().index()];
    let (vstart, vlen) = (v.offset(), v.length());
    let vend = vstart.checked_add(vlen).filter(|&e| e <= data.len()).ok_or_else(|| {
        Fault::new(
            Code::GltfShortBuffer,
            &vpath,
            format!(
                "buffer view {view} covers bytes {vstart}..{} of buffer {}, which has {} bytes",
                vstart.saturating_add(vlen),
                v.buffer().index(),
                data.len()
            ),
        )
    })?;
    let bytes = &data[vstart..vend];
    let stride = v.stride().unwrap_or(elem);
    if stride < elem {
        return Err(Fault::new(
            Code::GltfInvalid,
            &format!("{vpath}.byteStride"),
            format!("a stride of {stride} bytes is less than one element ({elem} bytes)"),
        ));
    }
    let need = count
        .checked_sub(1)
        .and_then(|c| c.checked_mul(stride))
        .and_then(|x| x.checked_add(elem))
        .and_then(|x| x.checked_add(offset));
    match need {
        Some(n) if n <= bytes.len() => {}
        _ => {
            return Err(Fault::new(
                Code::GltfShortBuffer,
                path,
                format!(
                    "{count} elements of {elem} bytes (stride {stride}) from byte {offset} need more than the {} bytes of buffer view {view}",
                    bytes.len()
                ),
            ))
        }
    }
    Ok(Elements { bytes, offset, stride, elem, count })
}

/// Reads accessor `index` as `n`-component float vectors. `path` is where the accessor is
/// referenced (for messages); `dims` and `types` the shapes this use allows, integer types
/// normalized only.
pub fn read_floats<const N: usize>(
    doc: &gltf::Document,
    buffers: &[Vec<u8>],
    index: usize,
    path: &str,
    dims: &[Dimensions],
    types: &[DataType],
) -> Result<Vec<[f32; N]>, Fault> {
    read_floats_with(doc, buffers, index, path, dims, types, false)
}

/// [`read_floats`], integers also unnormalized where `plain_ints` (`KHR_mesh_quantization`'s
/// positions and texture coordinates, joint indices), read as their values.
pub fn read_floats_with<const N: usize>(
    doc: &gltf::Document,
    buffers: &[Vec<u8>],
    index: usize,
    path: &str,
    dims: &[Dimensions],
    types: &[DataType],
    plain_ints: bool,
) -> Result<Vec<[f32; N]>, Fault> {
    let acc = doc.accessors().nth(index).ok_or_else(|| Fault::new(Code::GltfInvalid, path, "no such accessor"))?;
    let (dt, dim) = (acc.data_type(), acc.dimensions());
    if !dims.contains(&dim) || !types.contains(&dt) || (dt != DataType::F32 && !acc.normalized() && !plain_ints) {
        return Err(Fault::new(
            Code::GltfInvalid,
            path,
            format!(
                "accessor {index} is {dim:?} of {dt:?}{}, which this attribute cannot be",
                if acc.normalized() { " (normalized)" } else { "" }
            ),
        ));
    }
    let shape = FloatShape { dt, normalized: acc.normalized(), n: components(dim), size: component_size(dt) };
    let mut out = read_dense(doc, buffers, &acc, index, path, &shape)?;
    if let Some(sparse) = acc.sparse() {
        apply_sparse(doc, buffers, &sparse, index, &shape, &mut out)?;
    }
    Ok(out)
}

/// How an accessor's float vectors are stored: component type, normalization, components
/// per element and bytes per component.
struct FloatShape {
    dt: DataType,
    normalized: bool,
    n: usize,
    size: usize,
}

impl FloatShape {
    /// One element as an `N`-vector; a missing fourth component (RGB colours) is opaque.
    fn decode<const N: usize>(&self, bytes: &[u8]) -> [f32; N] {
        let mut v = [0.0; N];
        for (c, slot) in v.iter_mut().enumerate().take(self.n.min(N)) {
            *slot = component(self.dt, self.normalized, &bytes[c * self.size..]);
        }
        if N == 4 && self.n == 3 {
            v[3] = 1.0;
        }
        v
    }
}

/// The accessor's values before sparse substitution: from its buffer view, or zeros where
/// it has none (up to [`MAX_VIEWLESS`] of them).
fn read_dense<const N: usize>(
    doc: &gltf::Document,
    buffers: &[Vec<u8>],
    acc: &gltf::Accessor,
    index: usize,
    path: &str,
    shape: &FloatShape,
) -> Result<Vec<[f32; N]>, Fault> {
    let count = acc.count();
    let Some(view) = acc.view() else {
        if count > MAX_VIEWLESS {
            return Err(Fault::new(
                Code::GltfInvalid,
                path,
                format!("accessor {index} has {count} values and no data"),
            ));
        }
        return Ok(vec![[0.0; N]; count]);
    };
    let elems = elements(doc, buffers, view.index(), acc.offset(), count, shape.n * shape.size, path)?;
    let mut out = Vec::with_capacity(count);
    if shape.dt == DataType::F32 && shape.n == N {
        // Plain floats, the usual case: no per-component dispatch.
        for e in elems.iter() {
            let mut v = [0.0f32; N];
            for (c, slot) in v.iter_mut().enumerate() {
                *slot = f32::from_le_bytes([e[4 * c], e[4 * c + 1], e[4 * c + 2], e[4 * c + 3]]);
            }
            out.push(v);
        }
    } else {
        for e in elems.iter() {
            out.push(shape.decode(e));
        }
    }
    Ok(out)
}

/// Replaces the values a sparse accessor names, each index checked against the values.
fn apply_sparse<const N: usize>(
    doc: &gltf::Document,
    buffers: &[Vec<u8>],
    sparse: &gltf::accessor::sparse::Sparse,
    index: usize,
    shape: &FloatShape,
    out: &mut [[f32; N]],
) -> Result<(), Fault> {
    let idx = sparse.indices();
    let vals = sparse.values();
    let spath = format!("accessors[{index}].sparse");
    let it = match idx.index_type() {
        gltf::accessor::sparse::IndexType::U8 => DataType::U8,
        gltf::accessor::sparse::IndexType::U16 => DataType::U16,
        gltf::accessor::sparse::IndexType::U32 => DataType::U32,
    };
    let is = elements(doc, buffers, idx.view().index(), idx.offset(), sparse.count(), component_size(it), &spath)?;
    let vs = elements(doc, buffers, vals.view().index(), vals.offset(), sparse.count(), shape.n * shape.size, &spath)?;
    for (i, v) in is.iter().zip(vs.iter()) {
        let at = integer(it, i) as usize;
        if at >= out.len() {
            return Err(Fault::new(
                Code::GltfInvalid,
                &spath,
                format!("sparse index {at} is past the accessor's {} values", out.len()),
            ));
        }
        out[at] = shape.decode(v);
    }
    Ok(())
}

/// Reads an index accessor (unsigned byte, short or int scalars), each index checked
/// against the vertex count.
pub fn read_indices(
    doc: &gltf::Document,
    buffers: &[Vec<u8>],
    index: usize,
    path: &str,
    vertices: usize,
) -> Result<(Vec<u32>, DataType), Fault> {
    let acc = doc.accessors().nth(index).ok_or_else(|| Fault::new(Code::GltfInvalid, path, "no such accessor"))?;
    let dt = acc.data_type();
    if acc.dimensions() != Dimensions::Scalar || !matches!(dt, DataType::U8 | DataType::U16 | DataType::U32) {
        return Err(Fault::new(
            Code::GltfInvalid,
            path,
            format!(
                "indices must be unsigned byte, short or int scalars; accessor {index} is {:?} of {dt:?}",
                acc.dimensions()
            ),
        ));
    }
    if acc.sparse().is_some() {
        return Err(Fault::new(Code::GltfUnsupported, path, "sparse index accessors are not supported"));
    }
    let Some(view) = acc.view() else {
        return Err(Fault::new(Code::GltfInvalid, path, format!("index accessor {index} has no buffer view")));
    };
    let elems = elements(doc, buffers, view.index(), acc.offset(), acc.count(), component_size(dt), path)?;
    let mut out = Vec::with_capacity(elems.count);
    for e in elems.iter() {
        let i = integer(dt, e);
        if i as usize >= vertices {
            return Err(Fault::new(
                Code::GltfInvalid,
                path,
                format!("index {i} is past the primitive's {vertices} vertices"),
            ));
        }
        out.push(i);
    }
    Ok((out, dt))
}
