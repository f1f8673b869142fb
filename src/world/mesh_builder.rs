//! A mesh from attribute arrays, as a graph's pipelines name them (`Position`, `Normal`,
//! `Tangent`, `Uv0`, `Uv1`, `Color`), and triangle-list indices. What a shader may read that
//! the arrays leave out is made here as the loaders make it: flat normals, MikkTSpace
//! tangents, white colours; texture coordinates are not made up (a pass that reads them is
//! refused for such a mesh, naming the object).

use super::WorldError;
use crate::desc::Semantic;
use crate::scene::{MeshData, Vertex};

/// The attributes of a mesh being built.
#[derive(Clone, Debug, Default)]
pub struct MeshBuilder {
    name: String,
    positions: Vec<[f32; 3]>,
    normals: Option<Vec<[f32; 3]>>,
    uv0: Option<Vec<[f32; 2]>>,
    uv1: Option<Vec<[f32; 2]>>,
    tangents: Option<Vec<[f32; 4]>>,
    colors: Option<Vec<[f32; 4]>>,
    indices: Option<Vec<u32>>,
}

impl MeshBuilder {
    /// A mesh of these positions.
    pub fn new(name: impl Into<String>, positions: Vec<[f32; 3]>) -> MeshBuilder {
        MeshBuilder { name: name.into(), positions, ..Default::default() }
    }

    /// Unit normals, one per position.
    pub fn normals(mut self, v: Vec<[f32; 3]>) -> Self {
        self.normals = Some(v);
        self
    }
    /// First texture coordinates.
    pub fn uv0(mut self, v: Vec<[f32; 2]>) -> Self {
        self.uv0 = Some(v);
        self
    }
    /// Second texture coordinates.
    pub fn uv1(mut self, v: Vec<[f32; 2]>) -> Self {
        self.uv1 = Some(v);
        self
    }
    /// Tangents, w the bitangent's sign.
    pub fn tangents(mut self, v: Vec<[f32; 4]>) -> Self {
        self.tangents = Some(v);
        self
    }
    /// Linear RGBA colours.
    pub fn colors(mut self, v: Vec<[f32; 4]>) -> Self {
        self.colors = Some(v);
        self
    }
    /// Triangle-list indices (default: every three positions a triangle).
    pub fn indices(mut self, v: Vec<u32>) -> Self {
        self.indices = Some(v);
        self
    }

    /// The mesh, with what was left out made; an error names what does not fit.
    pub fn build(self) -> Result<MeshData, WorldError> {
        let n = self.positions.len();
        let bad = |message: String| WorldError::BadMesh { mesh: self.name.clone(), message };
        let lengths = [
            ("Normal", self.normals.as_ref().map(Vec::len)),
            ("Uv0", self.uv0.as_ref().map(Vec::len)),
            ("Uv1", self.uv1.as_ref().map(Vec::len)),
            ("Tangent", self.tangents.as_ref().map(Vec::len)),
            ("Color", self.colors.as_ref().map(Vec::len)),
        ];
        if let Some((what, Some(len))) = lengths.iter().find(|(_, l)| l.is_some_and(|l| l != n)) {
            return Err(bad(format!("{len} {what} values for {n} positions")));
        }
        let indices = self.indices.clone().unwrap_or_else(|| (0..n as u32).collect());
        if !indices.len().is_multiple_of(3) {
            return Err(bad(format!("{} indices are not whole triangles", indices.len())));
        }
        if let Some(i) = indices.iter().find(|&&i| i as usize >= n) {
            return Err(bad(format!("index {i} is past the last of {n} positions")));
        }
        if self.positions.iter().flatten().any(|c| !c.is_finite()) {
            return Err(bad("a position is not a finite number".into()));
        }
        Ok(self.assemble(indices))
    }

    fn assemble(self, indices: Vec<u32>) -> MeshData {
        let mut generated = Vec::new();
        let normals = self.normals.unwrap_or_else(|| {
            generated.push(Semantic::Normal);
            flat_normals(&self.positions, &indices)
        });
        let has_uv0 = self.uv0.is_some();
        let uv0 = self.uv0.unwrap_or_else(|| vec![[0.0; 2]; self.positions.len()]);
        let vertices = (0..self.positions.len())
            .map(|i| Vertex { position: self.positions[i], normal: normals[i], uv: uv0[i] })
            .collect();
        let mut m = MeshData {
            name: self.name,
            vertices,
            indices,
            tangents: self.tangents.unwrap_or_default(),
            uv1: self.uv1.unwrap_or_default(),
            colors: self.colors.unwrap_or_default(),
            has_uv0,
            generated,
            ..Default::default()
        };
        m.finish();
        m
    }
}

/// Per vertex: the mean of the normals of the triangles that use it (a vertex shared by
/// faces meeting at an edge gets their average, which smooth meshes want).
fn flat_normals(positions: &[[f32; 3]], indices: &[u32]) -> Vec<[f32; 3]> {
    use glam::Vec3;
    let mut sum = vec![Vec3::ZERO; positions.len()];
    for t in indices.chunks_exact(3) {
        let [a, b, c] = [t[0], t[1], t[2]].map(|i| Vec3::from(positions[i as usize]));
        let n = (b - a).cross(c - a);
        for &i in t {
            sum[i as usize] += n;
        }
    }
    sum.iter().map(|n| n.normalize_or(Vec3::Y).to_array()).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_triangle_gets_its_normal_and_tangents_and_a_bad_one_is_refused() {
        let m = MeshBuilder::new("tri", vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
            .uv0(vec![[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]])
            .build()
            .unwrap();
        assert_eq!(m.vertices[1].normal, [0.0, 0.0, 1.0]);
        assert_eq!(m.indices, [0, 1, 2]);
        assert_eq!(m.tangents.len(), 3);
        assert!(m.has(Semantic::Uv0) && !m.has(Semantic::Uv1));
        let e = MeshBuilder::new("bad", vec![[0.0; 3]; 3]).indices(vec![0, 1, 3]).build().unwrap_err();
        assert!(e.to_string().contains("index 3 is past the last of 3 positions"), "{e}");
        let e = MeshBuilder::new("bad", vec![[0.0; 3]; 3]).uv0(vec![[0.0; 2]; 2]).build().unwrap_err();
        assert!(e.to_string().contains("2 Uv0 values for 3 positions"), "{e}");
    }
}
