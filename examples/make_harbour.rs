//! Writes the harbour showcase's glTF models (pier, boats, crate, post, quay),
//! `assets/models/harbour/*.glb`:
//! `cargo run --release --example make_harbour`.
//!
//! Each model is built from boxes, cylinders and a lofted hull, with smooth normals from its
//! own triangles, metallic-roughness materials (factors, a small generated wood texture, the
//! shipped crate texture by reference) and vertex colours where paint or weed changes along a
//! surface. Units are metres, y up; a model's origin is where it stands on the water or the
//! quay (y = 0).

use std::f32::consts::{PI, TAU};
use std::path::Path;

use serde_json::{json, Value};

mod gltf_writer;

use gltf_writer::{png, Buffers};

/// One primitive's vertex streams and triangles (counter-clockwise seen from outside).
#[derive(Default, Clone)]
struct Mesh {
    pos: Vec<[f32; 3]>,
    uv: Vec<[f32; 2]>,
    color: Vec<[f32; 4]>,
    idx: Vec<u32>,
}

impl Mesh {
    fn vertex(&mut self, p: [f32; 3], uv: [f32; 2], color: [f32; 4]) -> u32 {
        self.pos.push(p);
        self.uv.push(uv);
        self.color.push(color);
        self.pos.len() as u32 - 1
    }

    fn append(&mut self, other: &Mesh) {
        let base = self.pos.len() as u32;
        self.pos.extend_from_slice(&other.pos);
        self.uv.extend_from_slice(&other.uv);
        self.color.extend_from_slice(&other.color);
        self.idx.extend(other.idx.iter().map(|i| i + base));
    }

    /// Area-weighted vertex normals from the triangles, so the winding decides their side.
    fn normals(&self) -> Vec<[f32; 3]> {
        let mut n = vec![[0.0f32; 3]; self.pos.len()];
        for t in self.idx.chunks(3) {
            let [a, b, c] = [t[0], t[1], t[2]].map(|i| self.pos[i as usize]);
            let (u, v) = (sub(b, a), sub(c, a));
            let f = cross(u, v);
            for &i in t {
                for k in 0..3 {
                    n[i as usize][k] += f[k];
                }
            }
        }
        n.iter().map(|v| normalize(*v)).collect()
    }
}

fn sub(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn cross(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

fn normalize(v: [f32; 3]) -> [f32; 3] {
    let l = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt().max(1e-12);
    [v[0] / l, v[1] / l, v[2] / l]
}

const WHITE: [f32; 4] = [1.0, 1.0, 1.0, 1.0];

/// An axis-aligned box from `lo` to `hi`, each face's own vertices (flat normals), texture
/// coordinates in metres times `tiling`.
fn cuboid(lo: [f32; 3], hi: [f32; 3], tiling: f32, color: [f32; 4]) -> Mesh {
    let mut m = Mesh::default();
    // Each face: the axis it faces along, its sign, and its two in-plane axes (u x v = normal).
    let faces = [(0, 1.0, 2, 1), (0, -1.0, 1, 2), (1, 1.0, 0, 2), (1, -1.0, 2, 0), (2, 1.0, 1, 0), (2, -1.0, 0, 1)];
    for (axis, sign, ua, va) in faces {
        let base = m.pos.len() as u32;
        for (su, sv) in [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)] {
            let mut p = [0.0; 3];
            p[axis] = if sign > 0.0 { hi[axis] } else { lo[axis] };
            p[ua] = lo[ua] + (hi[ua] - lo[ua]) * su;
            p[va] = lo[va] + (hi[va] - lo[va]) * sv;
            m.vertex(p, [p[ua] * tiling, p[va] * tiling], color);
        }
        // u x v points along the face's axis for these axis pairs when the pair is in cyclic
        // order; otherwise reverse the winding.
        let cyclic = (ua + 1) % 3 == va;
        let outward = cyclic == (sign > 0.0);
        if outward {
            m.idx.extend_from_slice(&[base, base + 1, base + 2, base, base + 2, base + 3]);
        } else {
            m.idx.extend_from_slice(&[base, base + 2, base + 1, base, base + 3, base + 2]);
        }
    }
    m
}

/// A vertical cylinder of `radius` about (x, z) from `y0` to `y1`, capped on top, with rings at
/// `ys` between (for colour changes along it); `color(y)` gives each ring's colour.
fn cylinder(center: [f32; 2], radius: f32, ys: &[f32], segments: u32, color: impl Fn(f32) -> [f32; 4]) -> Mesh {
    let mut m = Mesh::default();
    let row = segments + 1;
    for &y in ys {
        for s in 0..=segments {
            let a = TAU * s as f32 / segments as f32;
            let p = [center[0] + radius * a.cos(), y, center[1] - radius * a.sin()];
            m.vertex(p, [s as f32 / segments as f32 * radius * TAU, y], color(y));
        }
    }
    for r in 0..ys.len() as u32 - 1 {
        for s in 0..segments {
            let a = r * row + s;
            m.idx.extend_from_slice(&[a, a + 1, a + row, a + 1, a + row + 1, a + row]);
        }
    }
    // The top cap, its own vertices for a flat normal.
    let top = *ys.last().unwrap();
    let c = m.vertex([center[0], top, center[1]], [0.5, 0.5], color(top));
    let first = m.pos.len() as u32;
    for s in 0..=segments {
        let a = TAU * s as f32 / segments as f32;
        m.vertex([center[0] + radius * a.cos(), top, center[1] - radius * a.sin()], [0.5, 0.5], color(top));
    }
    for s in 0..segments {
        m.idx.extend_from_slice(&[c, first + s, first + s + 1]);
    }
    m
}

/// A boat's hull: cross-sections from the stern (z = -length/2) to the bow, each a half
/// ellipse from one gunwale down to the keel and up to the other; open on top (its material
/// is double-sided), closed at the stern by a transom. `paint` colours by height.
fn hull(length: f32, beam: f32, keel: f32, gunwale: f32, paint: impl Fn(f32, u32, u32) -> [f32; 4]) -> Mesh {
    let (sections, around) = (16u32, 12u32);
    let mut m = Mesh::default();
    let half_width = |t: f32| {
        if t < 0.4 {
            beam * 0.5 * (1.0 - 0.25 * ((0.4 - t) / 0.4).powi(2))
        } else {
            beam * 0.5 * (1.0 - ((t - 0.4) / 0.6).powi(2)).max(0.0).powf(0.6)
        }
    };
    let ring = |t: f32, k: u32| {
        let z = -length * 0.5 + t * length;
        let top = gunwale + 0.12 * t * t;
        let bottom = keel + (gunwale - keel) * 0.6 * ((t - 0.65) / 0.35).max(0.0).powi(2);
        let theta = PI * k as f32 / around as f32;
        [half_width(t) * theta.cos(), top + (bottom - top) * theta.sin(), z]
    };
    for i in 0..=sections {
        let t = i as f32 / sections as f32;
        for k in 0..=around {
            let p = ring(t, k);
            m.vertex(p, [t * length, k as f32 / around as f32 * 2.0], paint(p[1], k, around));
        }
    }
    let row = around + 1;
    for i in 0..sections {
        for k in 0..around {
            let a = i * row + k;
            // From outside, rings run stern to bow (+z) and round from +x down to -x.
            m.idx.extend_from_slice(&[a, a + row, a + 1, a + 1, a + row, a + row + 1]);
        }
    }
    // The transom: a fan over the stern's section, facing -z.
    let centre = m.vertex([0.0, (gunwale + keel) * 0.5, -length * 0.5], [0.0, 0.0], paint(0.0, 1, around));
    let first = m.pos.len() as u32;
    for k in 0..=around {
        let p = ring(0.0, k);
        m.vertex(p, [p[0], p[1]], paint(p[1], k, around));
    }
    for k in 0..around {
        m.idx.extend_from_slice(&[centre, first + k, first + k + 1]);
    }
    m
}

/// A glTF under construction: the shared buffers, and this file's meshes and nodes.
#[derive(Default)]
struct Builder {
    buf: Buffers,
    meshes: Vec<Value>,
    nodes: Vec<Value>,
}

impl Builder {
    /// A node with one mesh of one primitive per `(mesh, material)`.
    fn node(&mut self, name: &str, parts: &[(&Mesh, usize)]) {
        let mut primitives = Vec::new();
        for (m, material) in parts {
            assert!(m.pos.len() < 65536, "{name}: too many vertices for u16 indices");
            let pos = self.buf.floats(&m.pos, true);
            let nrm = self.buf.floats(&m.normals(), false);
            let uv = self.buf.floats(&m.uv, false);
            let col = self.buf.colors(&m.color);
            let idx = self.buf.indices_u16(&m.idx);
            primitives.push(json!({
                "attributes": {"POSITION": pos, "NORMAL": nrm, "TEXCOORD_0": uv, "COLOR_0": col},
                "indices": idx,
                "material": material,
            }));
        }
        self.meshes.push(json!({"name": name, "primitives": primitives}));
        self.nodes.push(json!({"name": name, "mesh": self.meshes.len() - 1}));
    }

    /// The whole file as a `.glb`, with `materials`, `textures` and `images` as given.
    fn glb(self, materials: Value, textures: Value, images: Value) -> Vec<u8> {
        let mut root = json!({
            "asset": {"version": "2.0", "generator": "tidegraph make_harbour"},
            "scenes": [{"nodes": (0..self.nodes.len()).collect::<Vec<_>>()}],
            "scene": 0,
            "nodes": self.nodes,
            "meshes": self.meshes,
            "materials": materials,
            "bufferViews": self.buf.views,
            "accessors": self.buf.accessors,
            "buffers": [{"byteLength": self.buf.bin.len()}],
        });
        if textures.as_array().is_some_and(|t| !t.is_empty()) {
            root["textures"] = textures;
            root["images"] = images;
            root["samplers"] = json!([{"wrapS": 10497, "wrapT": 10497}]);
        }
        let uses_strength = root["materials"].to_string().contains("KHR_materials_emissive_strength");
        if uses_strength {
            root["extensionsUsed"] = json!(["KHR_materials_emissive_strength"]);
        }
        gltf_writer::glb(&root, &self.buf.bin)
    }
}

/// Weathered planks: grain along u, a dark seam every quarter of v. 64x64, tiling.
fn wood_png() -> Vec<u8> {
    let n = 64;
    png(n, n, |x, y| {
        let u = x as f32 / n as f32;
        let v = y as f32 / n as f32;
        let grain = 0.5 + 0.5 * (u * TAU * 3.0 + (v * TAU * 4.0).sin() * 0.8 + (v * 37.0).sin() * 0.3).sin();
        let seam = if (y % 16) < 2 { 0.45 } else { 1.0 };
        let plank = [1.0, 0.86, 0.94, 0.8][(y / 16) as usize];
        let k = (0.75 + 0.25 * grain) * seam * plank;
        [(178.0 * k) as u8, (132.0 * k) as u8, (92.0 * k) as u8, 255]
    })
}

fn pbr(name: &str, color: [f32; 4], metallic: f32, roughness: f32) -> Value {
    json!({"name": name, "pbrMetallicRoughness": {"baseColorFactor": color, "metallicFactor": metallic, "roughnessFactor": roughness}})
}

fn textured(name: &str, texture: usize, color: [f32; 4], roughness: f32) -> Value {
    json!({"name": name, "pbrMetallicRoughness": {"baseColorTexture": {"index": texture}, "baseColorFactor": color, "metallicFactor": 0.0, "roughnessFactor": roughness}})
}

/// Weed and wet darkening below the waterline, on piles and hulls.
fn weathered(y: f32) -> [f32; 4] {
    if y < -0.05 {
        [0.35, 0.45, 0.3, 1.0]
    } else if y < 0.12 {
        [0.55, 0.6, 0.5, 1.0]
    } else {
        WHITE
    }
}

/// The pier: a plank deck 2.4 m wide and 9 m long along +z, its top at y = 0.95, on piles
/// down to the sea floor, with a lantern post at its far end (the lantern glows).
fn pier() -> Vec<u8> {
    let mut b = Builder::default();
    let (wood_tex, wood_view) = (0, wood_png());
    let view = b.buf.view(&wood_view);
    let mut deck = Mesh::default();
    let mut z = 0.0;
    while z < 8.95 {
        deck.append(&cuboid([-1.2, 0.85, z], [1.2, 0.95, z + 0.28], 0.8, WHITE));
        z += 0.3;
    }
    // Stringers under the planks.
    for x in [-1.05, 1.05] {
        deck.append(&cuboid([x - 0.08, 0.65, 0.0], [x + 0.08, 0.85, 9.0], 0.8, [0.7, 0.65, 0.6, 1.0]));
    }
    let mut piles = Mesh::default();
    for i in 0..5 {
        let z = 0.6 + 2.0 * i as f32;
        for x in [-1.1, 1.1] {
            piles.append(&cylinder([x, z], 0.13, &[-3.0, -0.05, 0.12, 0.6, 0.85], 10, weathered));
        }
    }
    // The lantern post, its arm and the lantern hanging from it.
    let mut post = cuboid([0.95, 0.95, 8.6], [1.1, 3.1, 8.75], 1.0, WHITE);
    post.append(&cuboid([0.35, 2.95, 8.62], [1.1, 3.05, 8.73], 1.0, WHITE));
    let iron = cuboid([0.4, 2.7, 8.55], [0.6, 2.74, 8.8], 1.0, WHITE);
    let mut cage = iron.clone();
    cage.append(&cuboid([0.47, 2.74, 8.62], [0.53, 2.95, 8.68], 1.0, WHITE));
    let glass = cuboid([0.42, 2.42, 8.57], [0.58, 2.7, 8.78], 1.0, WHITE);
    let mut base = cuboid([0.4, 2.38, 8.55], [0.6, 2.42, 8.8], 1.0, WHITE);
    base.append(&cage);
    b.node("deck", &[(&deck, 0)]);
    b.node("piles", &[(&piles, 1)]);
    b.node("lantern_post", &[(&post, 1), (&base, 2)]);
    b.node("lantern", &[(&glass, 3)]);
    let materials = json!([
        textured("planks", wood_tex, WHITE, 0.8),
        textured("piles", wood_tex, [0.62, 0.55, 0.5, 1.0], 0.9),
        pbr("iron", [0.08, 0.08, 0.08, 1.0], 1.0, 0.45),
        {"name": "lantern", "emissiveFactor": [1.0, 0.62, 0.28],
         "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": 8.0}},
         "pbrMetallicRoughness": {"baseColorFactor": [1.0, 0.8, 0.5, 1.0], "metallicFactor": 0.0, "roughnessFactor": 0.2}},
    ]);
    b.glb(materials, json!([{"source": 0, "sampler": 0}]), json!([{"bufferView": view, "mimeType": "image/png"}]))
}

/// A boat 4.2 m long (bow at +z), its keel 0.4 m below the water, painted `paint` above a dark
/// antifouling band, white along the gunwale; thwarts inside; `cabin` adds a wheelhouse.
fn boat(paint: [f32; 4], cabin: bool) -> Vec<u8> {
    let mut b = Builder::default();
    let shell = hull(4.2, 1.6, -0.4, 0.45, |y, k, around| {
        if k == 0 || k == around {
            [0.92, 0.9, 0.85, 1.0]
        } else if y < 0.04 {
            [0.25, 0.08, 0.06, 1.0]
        } else {
            paint
        }
    });
    let mut inside = Mesh::default();
    // Floorboards and two thwarts.
    inside.append(&cuboid([-0.45, -0.2, -1.6], [0.45, -0.16, 1.2], 1.0, WHITE));
    for z in [-0.9, 0.5] {
        inside.append(&cuboid([-0.72, 0.22, z], [0.72, 0.27, z + 0.3], 1.0, WHITE));
    }
    b.node("hull", &[(&shell, 0)]);
    b.node("fittings", &[(&inside, 1)]);
    if cabin {
        let mut house = cuboid([-0.55, -0.16, -1.5], [0.55, 1.15, -0.4], 1.0, [0.92, 0.92, 0.9, 1.0]);
        house.append(&cuboid([-0.62, 1.15, -1.58], [0.62, 1.22, -0.32], 1.0, [0.25, 0.25, 0.27, 1.0]));
        // Dark windows, a hair proud of the walls.
        house.append(&cuboid([-0.45, 0.6, -0.395], [0.45, 0.95, -0.385], 1.0, [0.05, 0.07, 0.1, 1.0]));
        for x in [-0.555, 0.545] {
            house.append(&cuboid([x, 0.6, -1.3], [x + 0.01, 0.95, -0.6], 1.0, [0.05, 0.07, 0.1, 1.0]));
        }
        b.node("wheelhouse", &[(&house, 2)]);
    }
    let materials = json!([
        {"name": "paint", "doubleSided": true, "pbrMetallicRoughness": {"baseColorFactor": WHITE, "metallicFactor": 0.0, "roughnessFactor": 0.35}},
        textured("wood", 0, WHITE, 0.75),
        pbr("wheelhouse", WHITE, 0.0, 0.4),
    ]);
    let view = b.buf.view(&wood_png());
    b.glb(materials, json!([{"source": 0, "sampler": 0}]), json!([{"bufferView": view, "mimeType": "image/png"}]))
}

/// A 0.9 m crate standing on y = 0, with the shipped crate texture (by reference).
fn crate_model() -> Vec<u8> {
    let mut b = Builder::default();
    let mut m = cuboid([-0.45, 0.0, -0.45], [0.45, 0.9, 0.45], 1.0, WHITE);
    // The whole texture on each face.
    for (i, uv) in m.uv.iter_mut().enumerate() {
        *uv = [[0.0, 1.0], [1.0, 1.0], [1.0, 0.0], [0.0, 0.0]][i % 4];
    }
    b.node("crate", &[(&m, 0)]);
    let materials = json!([textured("crate", 0, WHITE, 0.7)]);
    b.glb(materials, json!([{"source": 0, "sampler": 0}]), json!([{"uri": "../../textures/crate.png"}]))
}

/// A mooring pile from the sea floor (y = -3) to 1.3 m above the water, with an iron cap.
fn post() -> Vec<u8> {
    let mut b = Builder::default();
    let pile = cylinder([0.0, 0.0], 0.16, &[-3.0, -0.05, 0.12, 0.7, 1.3], 12, weathered);
    let cap = cylinder([0.0, 0.0], 0.19, &[1.25, 1.4], 12, |_| WHITE);
    b.node("pile", &[(&pile, 0)]);
    b.node("cap", &[(&cap, 1)]);
    let materials =
        json!([textured("pile", 0, [0.62, 0.55, 0.5, 1.0], 0.9), pbr("iron", [0.1, 0.1, 0.1, 1.0], 1.0, 0.5)]);
    let view = b.buf.view(&wood_png());
    b.glb(materials, json!([{"source": 0, "sampler": 0}]), json!([{"bufferView": view, "mimeType": "image/png"}]))
}

/// The quay's stone block, 30 m along x and 8 m deep, from the sea floor (y = -2.4) to its
/// top at y = 0.8, its front face at z = 4: the shipped stone texture, one tile per 2 m.
fn quay() -> Vec<u8> {
    let mut b = Builder::default();
    let block = cuboid([-15.0, -2.4, -4.0], [15.0, 0.8, 4.0], 0.5, WHITE);
    // A kerb of darker stone along the front edge.
    let kerb = cuboid([-15.0, 0.8, 3.7], [15.0, 0.9, 4.05], 0.5, [0.6, 0.6, 0.62, 1.0]);
    b.node("block", &[(&block, 0), (&kerb, 0)]);
    let materials = json!([textured("stone", 0, [0.8, 0.8, 0.82, 1.0], 0.85)]);
    b.glb(materials, json!([{"source": 0, "sampler": 0}]), json!([{"uri": "../../textures/stone.png"}]))
}

fn write(dir: &Path, name: &str, bytes: &[u8]) {
    std::fs::create_dir_all(dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, bytes).unwrap();
    println!("wrote {} ({} bytes)", path.display(), bytes.len());
}

fn main() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/models/harbour");
    write(&dir, "pier.glb", &pier());
    write(&dir, "boat_red.glb", &boat([0.62, 0.08, 0.05, 1.0], false));
    write(&dir, "boat_blue.glb", &boat([0.08, 0.22, 0.5, 1.0], true));
    write(&dir, "crate.glb", &crate_model());
    write(&dir, "post.glb", &post());
    write(&dir, "quay.glb", &quay());
}
