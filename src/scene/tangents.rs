//! Per-vertex tangents by MikkTSpace, so that normal maps work on any mesh: the same
//! tangent frame the tools that bake normal maps use.

use glam::Vec3;

use super::MeshData;

struct Geometry<'a> {
    mesh: &'a MeshData,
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
            let i = self.mesh.indices[face * 3 + vert] as usize;
            self.out[i] = t.tangent_encoded();
        }
    }
}

impl Geometry<'_> {
    fn vertex(&self, face: usize, vert: usize) -> &super::Vertex {
        &self.mesh.vertices[self.mesh.indices[face * 3 + vert] as usize]
    }
}

/// MikkTSpace tangents of a triangle list (a vertex shared by faces whose frames differ keeps
/// one of them). Where it fails (no texture coordinates, degenerate faces), any unit vector
/// perpendicular to the normal, so shaders never normalise zero.
pub fn generate(mesh: &MeshData) -> Vec<[f32; 4]> {
    let mut g = Geometry { mesh, out: vec![[0.0; 4]; mesh.vertices.len()] };
    let _ = bevy_mikktspace::generate_tangents(&mut g);
    for (t, v) in g.out.iter_mut().zip(&mesh.vertices) {
        if Vec3::from_slice(&t[..3]).length_squared() < 1e-12 || !t.iter().all(|x| x.is_finite()) {
            let n = Vec3::from(v.normal);
            let other = if n.x.abs() < 0.9 { Vec3::X } else { Vec3::Y };
            let p = (other - n * n.dot(other)).normalize_or(Vec3::X);
            *t = [p.x, p.y, p.z, 1.0];
        }
    }
    g.out
}
