//! Per-vertex tangents by MikkTSpace, so that normal maps work on any mesh: the same
//! tangent frame the tools that bake normal maps use, in glTF's convention.
//!
//! MikkTSpace's bitangent points along increasing v, and glTF's texture coordinates start at
//! the image's top: a normal map's +y (up in the image) is decreasing v. So the sign (w) is
//! negated, as the reference viewers do (three.js's `computeMikkTSpaceTangents` with
//! `negateSign`, the Khronos sample viewer), and a generated frame equals the one Blender's
//! exporter writes into files. Tangents are found per triangle corner; a vertex whose
//! corners get different frames (a mirrored UV layout's seam, where one side's frame is
//! left-handed) is split into one vertex per frame.

use glam::Vec3;

use super::MeshData;

struct Geometry<'a> {
    mesh: &'a MeshData,
    /// One tangent per triangle corner.
    out: Vec<[f32; 4]>,
}

impl bevy_mikktspace::Geometry for Geometry<'_> {
    fn num_faces(&self) -> usize {
        self.mesh.indices.len() / 3
    }
    fn num_vertices_of_face(&self, _face: usize) -> usize {
        3
    }
    fn position(&self, face: usize, vert: usize) -> [f32; 3] {
        self.vertex(face, vert).position
    }
    fn normal(&self, face: usize, vert: usize) -> [f32; 3] {
        self.vertex(face, vert).normal
    }
    fn tex_coord(&self, face: usize, vert: usize) -> [f32; 2] {
        self.vertex(face, vert).uv
    }
    fn set_tangent(&mut self, tangent: Option<bevy_mikktspace::TangentSpace>, face: usize, vert: usize) {
        if let Some(t) = tangent {
            let [x, y, z, w] = t.tangent_encoded();
            self.out[face * 3 + vert] = [x, y, z, -w];
        }
    }
}

impl Geometry<'_> {
    fn vertex(&self, face: usize, vert: usize) -> &super::Vertex {
        &self.mesh.vertices[self.mesh.indices[face * 3 + vert] as usize]
    }
}

/// MikkTSpace tangents of a triangle list, one per corner (`mesh.indices`). Where it fails
/// (no texture coordinates, degenerate faces), any unit vector perpendicular to the normal,
/// so shaders never normalise zero.
pub fn per_corner(mesh: &MeshData) -> Vec<[f32; 4]> {
    let corners = mesh.indices.len() / 3 * 3;
    let mut g = Geometry { mesh, out: vec![[0.0; 4]; corners] };
    let _ = bevy_mikktspace::generate_tangents(&mut g);
    for (c, t) in g.out.iter_mut().enumerate() {
        if Vec3::from_slice(&t[..3]).length_squared() < 1e-12 || !t.iter().all(|x| x.is_finite()) {
            *t = perpendicular(mesh.vertices[mesh.indices[c] as usize].normal);
        }
    }
    g.out
}

/// A unit tangent perpendicular to `normal`, for vertices MikkTSpace gives none.
pub fn perpendicular(normal: [f32; 3]) -> [f32; 4] {
    let n = Vec3::from(normal);
    let other = if n.x.abs() < 0.9 { Vec3::X } else { Vec3::Y };
    let p = (other - n * n.dot(other)).normalize_or(Vec3::X);
    [p.x, p.y, p.z, 1.0]
}

/// Whether two corners' frames are one (MikkTSpace gives a vertex's corners of one group the
/// same numbers; a little slack for rounding).
fn same(a: [f32; 4], b: [f32; 4]) -> bool {
    a[3] == b[3] && Vec3::from_slice(&a[..3]).dot(Vec3::from_slice(&b[..3])) > 0.9999
}

/// Gives `mesh` one tangent per vertex: each vertex takes its corners' frame, and a vertex
/// whose corners disagree is split, every other frame going to a copy of the vertex that
/// those corners then index.
pub fn generate_into(mesh: &mut MeshData) {
    let corners = per_corner(mesh);
    let n = mesh.vertices.len();
    let mut tangent: Vec<Option<[f32; 4]>> = vec![None; n];
    // Per original vertex: its copies made so far, with their frames.
    let mut copies: Vec<Vec<(u32, [f32; 4])>> = vec![Vec::new(); n];
    for (c, &t) in corners.iter().enumerate() {
        let v = mesh.indices[c] as usize;
        match tangent[v] {
            None => tangent[v] = Some(t),
            Some(own) if same(own, t) => {}
            Some(_) => {
                let index = match copies[v].iter().find(|(_, f)| same(*f, t)) {
                    Some(&(i, _)) => i,
                    None => {
                        let i = mesh.duplicate_vertex(v);
                        copies[v].push((i, t));
                        i
                    }
                };
                mesh.indices[c] = index;
            }
        }
    }
    let mut out: Vec<[f32; 4]> =
        tangent.iter().zip(&mesh.vertices).map(|(t, v)| t.unwrap_or_else(|| perpendicular(v.normal))).collect();
    out.resize(mesh.vertices.len(), [1.0, 0.0, 0.0, 1.0]);
    for list in &copies {
        for &(i, t) in list {
            out[i as usize] = t;
        }
    }
    mesh.tangents = out;
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::Vertex;

    /// Two quads side by side in xz facing +y, the right one's u running along +x and the
    /// left one's mirrored (u = |x|), sharing the seam's two vertices.
    fn mirrored() -> MeshData {
        let v =
            |x: f32, z: f32| Vertex { position: [x, 0.0, z], normal: [0.0, 1.0, 0.0], uv: [x.abs(), z * 0.5 + 0.5] };
        let mut m = MeshData {
            vertices: vec![v(0.0, -1.0), v(0.0, 1.0), v(1.0, -1.0), v(1.0, 1.0), v(-1.0, -1.0), v(-1.0, 1.0)],
            has_uv0: true,
            ..Default::default()
        };
        // Counter-clockwise seen from +y.
        m.indices = vec![0, 1, 3, 0, 3, 2, 0, 4, 5, 0, 5, 1];
        m
    }

    #[test]
    fn a_quad_in_gltf_orientation_gets_u_as_tangent_and_a_bitangent_towards_the_image_top() {
        // u along +x, v along +z: the image's top (v = 0) lies towards -z, so glTF's
        // bitangent, cross(n, t) * w, must point along -z.
        let v = |x: f32, z: f32| Vertex { position: [x, 0.0, z], normal: [0.0, 1.0, 0.0], uv: [x, z] };
        let mut m = MeshData {
            vertices: vec![v(0.0, 0.0), v(1.0, 0.0), v(1.0, 1.0), v(0.0, 1.0)],
            indices: vec![0, 3, 2, 0, 2, 1],
            ..Default::default()
        };
        generate_into(&mut m);
        for t in &m.tangents {
            let b = Vec3::Y.cross(Vec3::from_slice(&t[..3])) * t[3];
            assert!(Vec3::from_slice(&t[..3]).dot(Vec3::X) > 0.999, "{t:?}");
            assert!(b.dot(Vec3::NEG_Z) > 0.999, "bitangent {b}");
        }
    }

    #[test]
    fn a_mirrored_uv_seam_is_split_so_each_side_keeps_its_frame() {
        let mut m = mirrored();
        generate_into(&mut m);
        assert_eq!(m.vertices.len(), 8, "the two seam vertices are split");
        assert_eq!(m.tangents.len(), m.vertices.len());
        for tri in m.indices.chunks(3) {
            let centre: f32 = tri.iter().map(|&i| m.vertices[i as usize].position[0]).sum::<f32>() / 3.0;
            let side = centre.signum();
            for &i in tri {
                let t = m.tangents[i as usize];
                // The tangent is du along the surface: +x on the right, -x on the left; the
                // bitangent points towards the image top (-z) on both sides.
                assert!(t[0] * side > 0.999, "corner {i} on side {side}: {t:?}");
                let b = Vec3::Y.cross(Vec3::from_slice(&t[..3])) * t[3];
                assert!(b.dot(Vec3::NEG_Z) > 0.999, "corner {i} on side {side}: bitangent {b}");
            }
        }
    }
}
