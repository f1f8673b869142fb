//! Mesh primitives to [`MeshData`]: attributes read and checked, strips and fans as lists,
//! flat normals where the file has none (the glTF rule), MikkTSpace tangents where it has
//! none.

use glam::Vec3;
use gltf::accessor::{DataType as T, Dimensions as D};
use gltf::mesh::Mode;
use gltf::Semantic as S;

use super::accessors::{read_floats, read_indices};
use super::Fault;
use crate::desc::Semantic;
use crate::diag::Code;
use crate::scene::{MeshData, Vertex};

/// Per glTF mesh, its triangle primitives with their material index (points and lines are
/// left out: nothing draws them).
pub type Meshes = Vec<Vec<(MeshData, Option<usize>)>>;

/// Every mesh's primitives.
pub fn meshes(doc: &gltf::Document, buffers: &[Vec<u8>]) -> Result<Meshes, Fault> {
    let mut out = Vec::new();
    for mesh in doc.meshes() {
        let mut prims = Vec::new();
        for prim in mesh.primitives() {
            let at = format!("meshes[{}].primitives[{}]", mesh.index(), prim.index());
            let name =
                format!("{}/{}", mesh.name().map_or_else(|| mesh.index().to_string(), str::to_owned), prim.index());
            if let Some(m) = primitive(doc, buffers, &prim, &at, name)? {
                prims.push((m, prim.material().index()));
            }
        }
        out.push(prims);
    }
    Ok(out)
}

fn primitive(
    doc: &gltf::Document,
    buffers: &[Vec<u8>],
    prim: &gltf::Primitive,
    at: &str,
    name: String,
) -> Result<Option<MeshData>, Fault> {
    let mode = prim.mode();
    if !matches!(mode, Mode::Triangles | Mode::TriangleStrip | Mode::TriangleFan) {
        return Ok(None);
    }
    let attr = |s: S| prim.get(&s).map(|a| a.index());
    let apath = |name: &str| format!("{at}.attributes.{name}");
    let Some(pos) = attr(S::Positions) else {
        return Err(Fault::new(Code::GltfInvalid, &format!("{at}.attributes"), "a primitive needs POSITION"));
    };
    let positions: Vec<[f32; 3]> = read_floats(doc, buffers, pos, &apath("POSITION"), &[D::Vec3], &[T::F32])?;
    let n = positions.len();
    let same_count = |len: usize, what: &str| {
        if len == n {
            Ok(())
        } else {
            Err(Fault::new(Code::GltfInvalid, &apath(what), format!("{what} has {len} values but POSITION has {n}")))
        }
    };
    let normals: Option<Vec<[f32; 3]>> = match attr(S::Normals) {
        Some(a) => Some(read_floats(doc, buffers, a, &apath("NORMAL"), &[D::Vec3], &[T::F32])?),
        None => None,
    };
    let tangents: Option<Vec<[f32; 4]>> = match attr(S::Tangents) {
        Some(a) => Some(read_floats(doc, buffers, a, &apath("TANGENT"), &[D::Vec4], &[T::F32])?),
        None => None,
    };
    let uv_types = [T::F32, T::U8, T::U16];
    let mut uvs: [Option<Vec<[f32; 2]>>; 2] = [None, None];
    for (set, uv) in uvs.iter_mut().enumerate() {
        if let Some(a) = attr(S::TexCoords(set as u32)) {
            *uv = Some(read_floats(doc, buffers, a, &apath(&format!("TEXCOORD_{set}")), &[D::Vec2], &uv_types)?);
        }
    }
    let colors: Option<Vec<[f32; 4]>> = match attr(S::Colors(0)) {
        Some(a) => Some(read_floats(doc, buffers, a, &apath("COLOR_0"), &[D::Vec3, D::Vec4], &uv_types)?),
        None => None,
    };
    for (len, what) in [
        (normals.as_ref().map(Vec::len), "NORMAL"),
        (tangents.as_ref().map(Vec::len), "TANGENT"),
        (uvs[0].as_ref().map(Vec::len), "TEXCOORD_0"),
        (uvs[1].as_ref().map(Vec::len), "TEXCOORD_1"),
        (colors.as_ref().map(Vec::len), "COLOR_0"),
    ] {
        if let Some(len) = len {
            same_count(len, what)?;
        }
    }
    let indices = match prim.indices() {
        Some(a) => read_indices(doc, buffers, a.index(), &format!("{at}.indices"), n)?.0,
        None => (0..n as u32).collect(),
    };
    let indices = triangle_list(mode, &indices);

    let mut m = MeshData { name, has_uv0: uvs[0].is_some(), ..Default::default() };
    m.vertices = (0..n)
        .map(|i| Vertex {
            position: positions[i],
            normal: normals.as_ref().map_or([0.0, 1.0, 0.0], |v| unit_or_up(v[i])),
            uv: uvs[0].as_ref().map_or([0.0; 2], |v| v[i]),
        })
        .collect();
    m.indices = indices;
    m.uv1 = uvs[1].take().unwrap_or_default();
    m.colors = colors.unwrap_or_default();
    if let Some(t) = tangents.filter(|_| normals.is_some()) {
        m.tangents = t;
    }
    if normals.is_none() {
        flat_normals(&mut m);
    }
    m.finish();
    Ok(Some(m))
}

fn unit_or_up(n: [f32; 3]) -> [f32; 3] {
    let v = Vec3::from(n);
    if v.is_finite() && v.length_squared() > 1e-12 {
        v.normalize().into()
    } else {
        [0.0, 1.0, 0.0]
    }
}

/// Strips and fans as triangle lists (a trailing partial triangle dropped).
fn triangle_list(mode: Mode, idx: &[u32]) -> Vec<u32> {
    match mode {
        Mode::TriangleStrip => (2..idx.len())
            .flat_map(|i| if i % 2 == 0 { [idx[i - 2], idx[i - 1], idx[i]] } else { [idx[i - 1], idx[i - 2], idx[i]] })
            .collect(),
        Mode::TriangleFan => (2..idx.len()).flat_map(|i| [idx[0], idx[i - 1], idx[i]]).collect(),
        _ => idx[..idx.len() / 3 * 3].to_vec(),
    }
}

/// One vertex per triangle corner, each with its face's normal: the glTF rule for primitives
/// without normals. Tangents, if any, are dropped (they belonged to other normals).
fn flat_normals(m: &mut MeshData) {
    let old = std::mem::take(&mut m.vertices);
    let (uv1, colors) = (std::mem::take(&mut m.uv1), std::mem::take(&mut m.colors));
    let mut vertices = Vec::with_capacity(m.indices.len());
    for t in m.indices.chunks_exact(3) {
        let [a, b, c] = [t[0], t[1], t[2]].map(|i| Vec3::from(old[i as usize].position));
        let normal = (b - a).cross(c - a).normalize_or(Vec3::Y);
        for &i in t {
            vertices.push(Vertex { normal: normal.into(), ..old[i as usize] });
            if !uv1.is_empty() {
                m.uv1.push(uv1[i as usize]);
            }
            if !colors.is_empty() {
                m.colors.push(colors[i as usize]);
            }
        }
    }
    m.vertices = vertices;
    m.indices = (0..m.vertices.len() as u32).collect();
    m.tangents.clear();
    m.generated.push(Semantic::Normal);
}
