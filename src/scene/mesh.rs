//! Meshes generated in code: plane, cube, sphere and heightfield. Triangles wind
//! counter-clockwise seen from the side their normals face.

use bytemuck::{Pod, Zeroable};
use glam::{Vec2, Vec3};

use crate::desc::{Semantic, Shape};
use crate::source::{memo_key, Memo};

/// One vertex: position (location 0), normal (1), uv (2).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct Vertex {
    /// Object-space position.
    pub position: [f32; 3],
    /// Object-space unit normal.
    pub normal: [f32; 3],
    /// Texture coordinate.
    pub uv: [f32; 2],
}

/// What a mesh's indices list.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Primitives {
    /// Three indices per triangle.
    #[default]
    Triangles,
    /// Two per line segment (glTF lines, strips and loops as segments).
    Lines,
    /// One per point.
    Points,
}

impl Primitives {
    /// Points 0, lines 1, triangles 2: a pipeline draws the meshes of at least its own rank
    /// (a line pipeline draws a triangle mesh's indices as lines, as it always has; a
    /// triangle pipeline cannot draw lines).
    pub fn rank(self) -> u8 {
        match self {
            Primitives::Points => 0,
            Primitives::Lines => 1,
            Primitives::Triangles => 2,
        }
    }
}

/// One morph target's displacements, per vertex (each list empty where the target does not
/// move that attribute).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MorphTarget {
    /// Position displacements.
    pub positions: Vec<[f32; 3]>,
    /// Normal displacements.
    pub normals: Vec<[f32; 3]>,
}

/// A triangle mesh on the CPU: named attribute streams, one entry per vertex.
#[derive(Clone, Debug, Default)]
pub struct MeshData {
    /// Its name.
    pub name: String,
    /// Position, normal and first texture coordinates, interleaved (the `Mesh` layout).
    pub vertices: Vec<Vertex>,
    /// Triangle list indices.
    pub indices: Vec<u32>,
    /// Tangent xyz and bitangent sign w (MikkTSpace where the source had none).
    pub tangents: Vec<[f32; 4]>,
    /// The second texture coordinate set; empty where the source has none.
    pub uv1: Vec<[f32; 2]>,
    /// Linear RGBA vertex colours; empty means white.
    pub colors: Vec<[f32; 4]>,
    /// Whether `vertices[..].uv` came from the source (otherwise they are zeros).
    pub has_uv0: bool,
    /// The attributes computed here rather than read from the source.
    pub generated: Vec<Semantic>,
    /// Triangles, lines or points.
    pub primitives: Primitives,
    /// Morph targets, whose displacements the vertices already hold times `weights`.
    pub targets: Vec<MorphTarget>,
    /// The morph target weights applied to the vertices.
    pub weights: Vec<f32>,
    /// Skinned meshes: up to four joints per vertex (indices into the skin's joints).
    pub joints: Vec<[u32; 4]>,
    /// Skinned meshes: each joint's weight.
    pub joint_weights: Vec<[f32; 4]>,
    /// A warning to give where no pass draws this mesh (a glTF file's points and lines,
    /// located at their primitive).
    pub undrawn_warning: Option<crate::diag::Diagnostic>,
    /// Its vertices are posed on the GPU every frame (see `scene/deform.rs`): its object's
    /// own, with buffers a compute pass can write.
    pub deforms: bool,
}

impl MeshData {
    /// Generates a shape. Shapes are memoized (a few dozen, by their parameters): the
    /// tangents of a finely divided grid take milliseconds, and validation, reload and the
    /// world make the same shapes again and again.
    pub fn generate(name: &str, shape: &Shape) -> MeshData {
        static MADE: Memo<MeshData> = Memo::new(32);
        let key = memo_key(format!("{shape:?}"));
        let mesh = MADE.get(key).unwrap_or_else(|| MADE.put(key, Self::generate_uncached(shape)));
        MeshData { name: name.to_owned(), ..(*mesh).clone() }
    }

    fn generate_uncached(shape: &Shape) -> MeshData {
        let mut m = MeshData::default();
        match *shape {
            Shape::Plane { size, subdivisions } => {
                m.grid(subdivisions.max(1), size, |_, _| 0.0);
            }
            Shape::Cube { size } => m.cube(size),
            Shape::Sphere { radius, segments, rings } => m.sphere(radius, segments.max(3), rings.max(2)),
            Shape::Heightfield { size, resolution, depth, flat_radius, roughness } => {
                m.grid(resolution.max(1), size, |x, z| bowl(x, z, size, depth, flat_radius, roughness));
            }
        }
        m.has_uv0 = true;
        m.finish();
        m
    }

    /// Fills what the source left out: tangents (MikkTSpace; vertices where a mirrored
    /// texture layout meets itself are split, one per frame). Points and lines have no
    /// surface to follow: any tangent perpendicular to the normal.
    pub fn finish(&mut self) {
        if self.tangents.len() != self.vertices.len() {
            if self.primitives == Primitives::Triangles {
                super::tangents::generate_into(self);
            } else {
                self.tangents = self.vertices.iter().map(|v| super::tangents::perpendicular(v.normal)).collect();
            }
            self.generated.push(Semantic::Tangent);
        }
    }

    /// Appends a copy of vertex `i`, every stream of it, and returns the copy's index.
    pub fn duplicate_vertex(&mut self, i: usize) -> u32 {
        fn copy<T: Copy>(stream: &mut Vec<T>, i: usize) {
            if let Some(&x) = stream.get(i) {
                stream.push(x);
            }
        }
        self.vertices.push(self.vertices[i]);
        copy(&mut self.uv1, i);
        copy(&mut self.colors, i);
        copy(&mut self.tangents, i);
        copy(&mut self.joints, i);
        copy(&mut self.joint_weights, i);
        for t in &mut self.targets {
            copy(&mut t.positions, i);
            copy(&mut t.normals, i);
        }
        (self.vertices.len() - 1) as u32
    }

    /// Every per-vertex stream rebuilt from `order` (new vertex k is old vertex
    /// `order[k]`); indices are left to the caller.
    pub fn reorder_vertices(&mut self, order: &[u32]) {
        fn pick<T: Copy>(stream: &mut Vec<T>, order: &[u32]) {
            if !stream.is_empty() {
                *stream = order.iter().map(|&i| stream[i as usize]).collect();
            }
        }
        pick(&mut self.vertices, order);
        pick(&mut self.uv1, order);
        pick(&mut self.colors, order);
        pick(&mut self.tangents, order);
        pick(&mut self.joints, order);
        pick(&mut self.joint_weights, order);
        for t in &mut self.targets {
            pick(&mut t.positions, order);
            pick(&mut t.normals, order);
        }
    }

    /// Sets the morph target weights: the vertices move from the present weights to these,
    /// linearly (so it can be undone; shaders normalise the normals they interpolate).
    /// Tangents, where they came from the source, are left as they are.
    pub fn set_weights(&mut self, weights: &[f32]) {
        let mut delta = vec![0.0f32; self.targets.len()];
        for (t, d) in delta.iter_mut().enumerate() {
            *d = weights.get(t).copied().unwrap_or(0.0) - self.weights.get(t).copied().unwrap_or(0.0);
        }
        for (t, target) in self.targets.iter().enumerate() {
            let d = delta[t];
            if d == 0.0 {
                continue;
            }
            for (v, p) in self.vertices.iter_mut().zip(&target.positions) {
                v.position = (Vec3::from(v.position) + Vec3::from(*p) * d).into();
            }
            for (v, n) in self.vertices.iter_mut().zip(&target.normals) {
                v.normal = (Vec3::from(v.normal) + Vec3::from(*n) * d).into();
            }
        }
        self.weights = (0..self.targets.len()).map(|t| weights.get(t).copied().unwrap_or(0.0)).collect();
    }

    /// Whether the mesh can feed an attribute: generated ones always can.
    pub fn has(&self, s: Semantic) -> bool {
        match s {
            Semantic::Uv0 => self.has_uv0,
            Semantic::Uv1 => self.uv1.len() == self.vertices.len() && !self.vertices.is_empty(),
            _ => true,
        }
    }

    /// Object-space bounds.
    pub fn bounds(&self) -> (Vec3, Vec3) {
        let mut lo = Vec3::splat(f32::INFINITY);
        let mut hi = Vec3::splat(f32::NEG_INFINITY);
        for v in &self.vertices {
            lo = lo.min(Vec3::from(v.position));
            hi = hi.max(Vec3::from(v.position));
        }
        if self.vertices.is_empty() {
            (Vec3::ZERO, Vec3::ZERO)
        } else {
            (lo, hi)
        }
    }

    /// An `n` x `n` grid in xz of edge `size`, heights from `h`, normals from its slopes.
    fn grid(&mut self, n: u32, size: f32, h: impl Fn(f32, f32) -> f32) {
        let step = size / n as f32;
        let e = step * 0.5;
        for j in 0..=n {
            for i in 0..=n {
                let x = -size * 0.5 + i as f32 * step;
                let z = -size * 0.5 + j as f32 * step;
                let normal = Vec3::new(h(x - e, z) - h(x + e, z), 2.0 * e, h(x, z - e) - h(x, z + e)).normalize();
                self.vertices.push(Vertex {
                    position: [x, h(x, z), z],
                    normal: normal.into(),
                    uv: [i as f32 / n as f32, j as f32 / n as f32],
                });
            }
        }
        let row = n + 1;
        for j in 0..n {
            for i in 0..n {
                let a = j * row + i;
                let (b, c, d) = (a + 1, a + row, a + row + 1);
                self.indices.extend_from_slice(&[a, c, b, b, c, d]);
            }
        }
    }

    fn cube(&mut self, size: f32) {
        let h = size * 0.5;
        // Each face: normal, and two axes spanning it with u x v = normal.
        let faces = [
            (Vec3::X, Vec3::NEG_Z, Vec3::Y),
            (Vec3::NEG_X, Vec3::Z, Vec3::Y),
            (Vec3::Y, Vec3::X, Vec3::NEG_Z),
            (Vec3::NEG_Y, Vec3::X, Vec3::Z),
            (Vec3::Z, Vec3::X, Vec3::Y),
            (Vec3::NEG_Z, Vec3::NEG_X, Vec3::Y),
        ];
        for (n, u, v) in faces {
            let base = self.vertices.len() as u32;
            for (su, sv) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                let p = (n + u * su + v * sv) * h;
                self.vertices.push(Vertex {
                    position: p.into(),
                    normal: n.into(),
                    uv: [(su + 1.0) * 0.5, 1.0 - (sv + 1.0) * 0.5],
                });
            }
            self.indices.extend_from_slice(&[base, base + 1, base + 2, base, base + 2, base + 3]);
        }
    }

    fn sphere(&mut self, radius: f32, segments: u32, rings: u32) {
        for r in 0..=rings {
            let theta = std::f32::consts::PI * r as f32 / rings as f32;
            for s in 0..=segments {
                let phi = std::f32::consts::TAU * s as f32 / segments as f32;
                let n = Vec3::new(theta.sin() * phi.cos(), theta.cos(), -theta.sin() * phi.sin());
                self.vertices.push(Vertex {
                    position: (n * radius).into(),
                    normal: n.into(),
                    uv: Vec2::new(s as f32 / segments as f32, r as f32 / rings as f32).into(),
                });
            }
        }
        let row = segments + 1;
        for r in 0..rings {
            for s in 0..segments {
                let a = r * row + s;
                let (b, c, d) = (a + 1, a + row, a + row + 1);
                self.indices.extend_from_slice(&[a, c, b, b, c, d]);
            }
        }
    }
}

/// A bowl: flat at `-depth` inside `flat_radius`, rising smoothly to 0 at the edge, with a
/// little deterministic noise.
fn bowl(x: f32, z: f32, size: f32, depth: f32, flat_radius: f32, roughness: f32) -> f32 {
    let r = (x * x + z * z).sqrt() / (size * 0.5);
    let t = ((r - flat_radius) / (1.0 - flat_radius).max(1e-3)).clamp(0.0, 1.0);
    let rise = t * t * (3.0 - 2.0 * t);
    let noise = (x * 1.7).sin() * (z * 1.3).cos() + 0.5 * (x * 3.1 + z * 2.3).sin() * (z * 2.9 - x).cos();
    -depth * (1.0 - rise) + roughness * noise
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check_winding(m: &MeshData) {
        for t in m.indices.chunks(3) {
            let [a, b, c] = [t[0], t[1], t[2]].map(|i| m.vertices[i as usize]);
            let (pa, pb, pc) = (Vec3::from(a.position), Vec3::from(b.position), Vec3::from(c.position));
            let face = (pb - pa).cross(pc - pa);
            if face.length() < 1e-6 {
                continue; // degenerate triangles at the sphere's poles
            }
            let n = Vec3::from(a.normal) + Vec3::from(b.normal) + Vec3::from(c.normal);
            assert!(face.dot(n) > 0.0, "{}: triangle winds clockwise", m.name);
        }
    }

    #[test]
    fn all_shapes_wind_counter_clockwise() {
        check_winding(&MeshData::generate("plane", &Shape::Plane { size: 2.0, subdivisions: 3 }));
        check_winding(&MeshData::generate("cube", &Shape::Cube { size: 1.0 }));
        check_winding(&MeshData::generate("sphere", &Shape::Sphere { radius: 1.0, segments: 12, rings: 6 }));
        check_winding(&MeshData::generate(
            "terrain",
            &Shape::Heightfield { size: 10.0, resolution: 16, depth: 2.0, flat_radius: 0.3, roughness: 0.1 },
        ));
    }
}
