//! The scene's shapes as triangle lists: the same vertices and triangles as the framework's
//! generated meshes (the pixel test compares the two pictures exactly), written separately.
//! Triangles wind counter-clockwise seen from the side their normals face.

use std::f32::consts::{PI, TAU};

use glam::Vec3;

use super::scene::Shape;

/// Position (location 0), normal (1), uv (2): 32 bytes.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct Vertex {
    pub position: [f32; 3],
    pub normal: [f32; 3],
    pub uv: [f32; 2],
}

#[derive(Default)]
pub struct Mesh {
    pub vertices: Vec<Vertex>,
    pub indices: Vec<u32>,
}

pub fn generate(shape: Shape) -> Mesh {
    match shape {
        Shape::Plane { size, subdivisions } => grid(size, subdivisions.max(1), |_, _| 0.0),
        Shape::Cube { size } => cube(size),
        Shape::Sphere { radius, segments, rings } => sphere(radius, segments.max(3), rings.max(2)),
        Shape::Heightfield { size, resolution, depth, flat_radius, roughness } => {
            grid(size, resolution.max(1), |x, z| bowl(x, z, size, depth, flat_radius, roughness))
        }
    }
}

/// Quads `(a, b, c, d)` as two triangles: `a b` along the first axis, `c d` one row on.
fn quads(rows: u32, columns: u32, indices: &mut Vec<u32>) {
    let stride = columns + 1;
    for row in 0..rows {
        for column in 0..columns {
            let a = row * stride + column;
            let (b, c, d) = (a + 1, a + stride, a + stride + 1);
            indices.extend([a, c, b, b, c, d]);
        }
    }
}

/// `n` x `n` quads over a square of edge `size` centred on the origin in xz, at heights
/// `height(x, z)`, normals from central differences half a cell wide.
fn grid(size: f32, n: u32, height: impl Fn(f32, f32) -> f32) -> Mesh {
    let mut mesh = Mesh::default();
    let cell = size / n as f32;
    let half_cell = cell * 0.5;
    for row in 0..=n {
        let z = -size * 0.5 + row as f32 * cell;
        for column in 0..=n {
            let x = -size * 0.5 + column as f32 * cell;
            let dx = height(x - half_cell, z) - height(x + half_cell, z);
            let dz = height(x, z - half_cell) - height(x, z + half_cell);
            mesh.vertices.push(Vertex {
                position: [x, height(x, z), z],
                normal: Vec3::new(dx, 2.0 * half_cell, dz).normalize().into(),
                uv: [column as f32 / n as f32, row as f32 / n as f32],
            });
        }
    }
    quads(n, n, &mut mesh.indices);
    mesh
}

/// The basin's floor: `-depth` inside `flat_radius` (a fraction of the half edge), rising
/// with a smoothstep to 0 at the edge, plus a fixed ripple of amplitude `roughness`.
fn bowl(x: f32, z: f32, size: f32, depth: f32, flat_radius: f32, roughness: f32) -> f32 {
    let radius = (x * x + z * z).sqrt() / (size * 0.5);
    let t = ((radius - flat_radius) / (1.0 - flat_radius).max(1e-3)).clamp(0.0, 1.0);
    let smooth = t * t * (3.0 - 2.0 * t);
    let ripple = (x * 1.7).sin() * (z * 1.3).cos() + 0.5 * (x * 3.1 + z * 2.3).sin() * (z * 2.9 - x).cos();
    -depth * (1.0 - smooth) + roughness * ripple
}

/// Four vertices per face; corners listed counter-clockwise seen from outside.
fn cube(size: f32) -> Mesh {
    let mut mesh = Mesh::default();
    // Per face: its normal, and the axes of its texture's u and v (u x v = normal).
    let faces = [
        (Vec3::X, Vec3::NEG_Z, Vec3::Y),
        (Vec3::NEG_X, Vec3::Z, Vec3::Y),
        (Vec3::Y, Vec3::X, Vec3::NEG_Z),
        (Vec3::NEG_Y, Vec3::X, Vec3::Z),
        (Vec3::Z, Vec3::X, Vec3::Y),
        (Vec3::NEG_Z, Vec3::NEG_X, Vec3::Y),
    ];
    let h = size * 0.5;
    // Corner signs along u and v, with the texture's v pointing down.
    let corners = [(-1.0, -1.0, [0.0, 1.0]), (1.0, -1.0, [1.0, 1.0]), (1.0, 1.0, [1.0, 0.0]), (-1.0, 1.0, [0.0, 0.0])];
    for (normal, u, v) in faces {
        let first = mesh.vertices.len() as u32;
        for (su, sv, uv) in corners {
            mesh.vertices.push(Vertex { position: ((normal + u * su + v * sv) * h).into(), normal: normal.into(), uv });
        }
        mesh.indices.extend([first, first + 1, first + 2, first, first + 2, first + 3]);
    }
    mesh
}

/// A UV sphere: `rings + 1` rows of `segments + 1` vertices from the north pole down; the
/// seam and the poles repeat vertices so that texture coordinates stay continuous.
fn sphere(radius: f32, segments: u32, rings: u32) -> Mesh {
    let mut mesh = Mesh::default();
    for ring in 0..=rings {
        let polar = PI * ring as f32 / rings as f32;
        for segment in 0..=segments {
            let azimuth = TAU * segment as f32 / segments as f32;
            let n = Vec3::new(polar.sin() * azimuth.cos(), polar.cos(), -polar.sin() * azimuth.sin());
            mesh.vertices.push(Vertex {
                position: (n * radius).into(),
                normal: n.into(),
                uv: [segment as f32 / segments as f32, ring as f32 / rings as f32],
            });
        }
    }
    quads(rings, segments, &mut mesh.indices);
    mesh
}
