//! Mesh primitives to [`MeshData`]: attributes read and checked (`KHR_mesh_quantization`'s
//! integer types too), strips and fans as lists, lines and points kept as such, flat normals
//! where the file has none (the glTF rule), MikkTSpace tangents where it has none, morph
//! targets with the mesh's default weights applied, and skin joints and weights.

use glam::Vec3;
use gltf::accessor::{DataType as T, Dimensions as D};
use gltf::mesh::Mode;
use gltf::Semantic as S;

use super::accessors::{read_floats, read_floats_with, read_indices};
use super::Fault;
use crate::desc::Semantic;
use crate::diag::Code;
use crate::scene::{MeshData, MorphTarget, Primitives, Vertex};

/// One primitive as read: its mesh, its material, and for points and lines the warning to
/// give where no pass draws them.
pub struct Primitive {
    pub mesh: MeshData,
    pub material: Option<usize>,
    pub undrawn: Option<Fault>,
}

/// Per glTF mesh, its primitives (those without positions are left out, with a warning).
pub type Meshes = Vec<Vec<Primitive>>;

/// Every mesh's primitives; warnings for what is left out go to `warnings`.
pub fn meshes(doc: &gltf::Document, buffers: &[Vec<u8>], warnings: &mut Vec<Fault>) -> Result<Meshes, Fault> {
    let mut out = Vec::new();
    for mesh in doc.meshes() {
        let mut prims = Vec::new();
        for prim in mesh.primitives() {
            let at = format!("meshes[{}].primitives[{}]", mesh.index(), prim.index());
            let name =
                format!("{}/{}", mesh.name().map_or_else(|| mesh.index().to_string(), str::to_owned), prim.index());
            if prim.get(&S::Positions).is_none() {
                warnings.push(Fault::new(
                    Code::GltfSkipped,
                    &format!("{at}.attributes"),
                    format!("primitive `{name}` has no POSITION and is not drawn"),
                ));
                continue;
            }
            let m = primitive(doc, buffers, &prim, &at, name, mesh.weights().unwrap_or(&[]))?;
            let undrawn = (m.primitives != Primitives::Triangles).then(|| not_drawn(&prim, &at, &m.name));
            prims.push(Primitive { mesh: m, material: prim.material().index(), undrawn });
        }
        out.push(prims);
    }
    Ok(out)
}

/// The warning for points or lines that no pass draws.
fn not_drawn(prim: &gltf::Primitive, at: &str, name: &str) -> Fault {
    let (what, topology) = match prim.mode() {
        Mode::Points => ("POINTS", "PointList"),
        m => (
            match m {
                Mode::LineLoop => "LINE_LOOP",
                Mode::LineStrip => "LINE_STRIP",
                _ => "LINES",
            },
            "LineList",
        ),
    };
    Fault::new(
        Code::GltfNotDrawn,
        &format!("{at}.mode"),
        format!("primitive `{name}` is {what}, drawn only by passes whose pipeline has `topology: {topology}`"),
    )
}

/// Floats of any of `types`, integers normalized; with `plain`, unnormalized integers too.
type Kinds = (&'static [D], &'static [T], bool);
const POSITION: Kinds = (&[D::Vec3], &[T::F32, T::I8, T::U8, T::I16, T::U16], true);
const NORMAL: Kinds = (&[D::Vec3], &[T::F32, T::I8, T::I16], false);
const TANGENT: Kinds = (&[D::Vec4], &[T::F32, T::I8, T::I16], false);
const TEXCOORD: Kinds = (&[D::Vec2], &[T::F32, T::I8, T::U8, T::I16, T::U16], true);
const COLOR: Kinds = (&[D::Vec3, D::Vec4], &[T::F32, T::U8, T::U16], false);
const JOINTS: Kinds = (&[D::Vec4], &[T::U8, T::U16], true);
const WEIGHTS: Kinds = (&[D::Vec4], &[T::F32, T::U8, T::U16], false);

/// The attribute `s` of `prim`, where it has one, checked to have `n` values.
fn attribute<const N: usize>(
    doc: &gltf::Document,
    buffers: &[Vec<u8>],
    prim: &gltf::Primitive,
    at: &str,
    s: S,
    kinds: Kinds,
    n: Option<usize>,
) -> Result<Option<Vec<[f32; N]>>, Fault> {
    let Some(a) = prim.get(&s) else { return Ok(None) };
    let name = s.to_string();
    let path = format!("{at}.attributes.{name}");
    let values = read_floats_with(doc, buffers, a.index(), &path, kinds.0, kinds.1, kinds.2)?;
    match n {
        Some(n) if values.len() != n => Err(Fault::new(
            Code::GltfInvalid,
            &path,
            format!("{name} has {} values but POSITION has {n}", values.len()),
        )),
        _ => Ok(Some(values)),
    }
}

fn primitive(
    doc: &gltf::Document,
    buffers: &[Vec<u8>],
    prim: &gltf::Primitive,
    at: &str,
    name: String,
    weights: &[f32],
) -> Result<MeshData, Fault> {
    let mode = prim.mode();
    let read = |s: S, k: Kinds, n: Option<usize>| attribute::<3>(doc, buffers, prim, at, s, k, n);
    let positions = read(S::Positions, POSITION, None)?.unwrap_or_default();
    let n = Some(positions.len());
    let normals = read(S::Normals, NORMAL, n)?;
    let tangents = attribute::<4>(doc, buffers, prim, at, S::Tangents, TANGENT, n)?;
    let uv0 = attribute::<2>(doc, buffers, prim, at, S::TexCoords(0), TEXCOORD, n)?;
    let uv1 = attribute::<2>(doc, buffers, prim, at, S::TexCoords(1), TEXCOORD, n)?;
    let colors = attribute::<4>(doc, buffers, prim, at, S::Colors(0), COLOR, n)?;
    let joints = attribute::<4>(doc, buffers, prim, at, S::Joints(0), JOINTS, n)?;
    let joint_weights = attribute::<4>(doc, buffers, prim, at, S::Weights(0), WEIGHTS, n)?;
    let indices = match prim.indices() {
        Some(a) => read_indices(doc, buffers, a.index(), &format!("{at}.indices"), positions.len())?.0,
        None => (0..positions.len() as u32).collect(),
    };
    let (primitives, indices) = assemble(mode, &indices);
    let mut m = MeshData { name, has_uv0: uv0.is_some(), primitives, indices, ..Default::default() };
    m.vertices = (0..positions.len())
        .map(|i| Vertex {
            position: positions[i],
            normal: normals.as_ref().map_or([0.0, 1.0, 0.0], |v| unit_or_up(v[i])),
            uv: uv0.as_ref().map_or([0.0; 2], |v| v[i]),
        })
        .collect();
    m.uv1 = uv1.unwrap_or_default();
    m.colors = colors.unwrap_or_default();
    if let (Some(j), Some(w)) = (joints, joint_weights) {
        m.joints = j.iter().map(|j| j.map(|x| x as u32)).collect();
        m.joint_weights = w;
    }
    m.targets = targets(doc, buffers, prim, at, positions.len())?;
    // The mesh's default weights, before normals and tangents are derived from the shape.
    m.set_weights(weights);
    if let Some(t) = tangents.filter(|_| normals.is_some()) {
        m.tangents = t;
    }
    if normals.is_none() && primitives == Primitives::Triangles {
        flat_normals(&mut m);
    }
    m.finish();
    Ok(m)
}

/// A primitive's morph targets (positions and normals; tangent displacements are left out),
/// each checked to have one value per vertex.
fn targets(
    doc: &gltf::Document,
    buffers: &[Vec<u8>],
    prim: &gltf::Primitive,
    at: &str,
    n: usize,
) -> Result<Vec<MorphTarget>, Fault> {
    let mut out = Vec::new();
    for (t, target) in prim.morph_targets().enumerate() {
        let read = |a: Option<gltf::Accessor>, what: &str| -> Result<Vec<[f32; 3]>, Fault> {
            let Some(a) = a else { return Ok(Vec::new()) };
            let path = format!("{at}.targets[{t}].{what}");
            let types = [T::F32, T::I8, T::I16];
            let v = read_floats::<3>(doc, buffers, a.index(), &path, &[D::Vec3], &types)?;
            if v.len() != n {
                return Err(Fault::new(
                    Code::GltfInvalid,
                    &path,
                    format!("{what} has {} values but POSITION has {n}", v.len()),
                ));
            }
            Ok(v)
        };
        let positions = read(target.positions(), "POSITION")?;
        let normals = read(target.normals(), "NORMAL")?;
        out.push(MorphTarget { positions, normals });
    }
    Ok(out)
}

fn unit_or_up(n: [f32; 3]) -> [f32; 3] {
    let v = Vec3::from(n);
    if v.is_finite() && v.length_squared() > 1e-12 {
        v.normalize().into()
    } else {
        [0.0, 1.0, 0.0]
    }
}

/// Strips and fans as triangle lists (a trailing partial triangle dropped), line strips and
/// loops as segments, points as they are.
fn assemble(mode: Mode, idx: &[u32]) -> (Primitives, Vec<u32>) {
    match mode {
        Mode::TriangleStrip => (
            Primitives::Triangles,
            (2..idx.len())
                .flat_map(
                    |i| if i % 2 == 0 { [idx[i - 2], idx[i - 1], idx[i]] } else { [idx[i - 1], idx[i - 2], idx[i]] },
                )
                .collect(),
        ),
        Mode::TriangleFan => {
            (Primitives::Triangles, (2..idx.len()).flat_map(|i| [idx[0], idx[i - 1], idx[i]]).collect())
        }
        Mode::Triangles => (Primitives::Triangles, idx[..idx.len() / 3 * 3].to_vec()),
        Mode::Lines => (Primitives::Lines, idx[..idx.len() / 2 * 2].to_vec()),
        Mode::LineStrip => (Primitives::Lines, idx.windows(2).flatten().copied().collect()),
        Mode::LineLoop => {
            let mut out: Vec<u32> = idx.windows(2).flatten().copied().collect();
            if let (Some(&last), Some(&first), true) = (idx.last(), idx.first(), idx.len() > 2) {
                out.extend_from_slice(&[last, first]);
            }
            (Primitives::Lines, out)
        }
        Mode::Points => (Primitives::Points, idx.to_vec()),
    }
}

/// One vertex per triangle corner, each with its face's normal: the glTF rule for primitives
/// without normals. Tangents, if any, are dropped (they belonged to other normals).
fn flat_normals(m: &mut MeshData) {
    let corners = std::mem::take(&mut m.indices);
    m.reorder_vertices(&corners);
    for t in m.vertices.chunks_exact_mut(3) {
        let [a, b, c] = [0, 1, 2].map(|k| Vec3::from(t[k].position));
        let normal = (b - a).cross(c - a).normalize_or(Vec3::Y);
        for v in t {
            v.normal = normal.into();
        }
    }
    m.indices = (0..m.vertices.len() as u32).collect();
    m.tangents.clear();
    m.generated.push(Semantic::Normal);
}
