//! The test set for glTF as the reference viewers render it, written by `make_models` into
//! `tests/gltf/content/`: each file isolates one rule, and its test computes the pixels it
//! expects from how the file is built here.
//!
//! - `tangents_{file,generated,inverted}.glb`: a normal-mapped sphere whose map tilts every
//!   normal towards the image's top, with the file's own (analytic) tangents, with none
//!   (generated), and with tangents whose bitangent is turned the wrong way;
//! - `mirrored_uv.glb`: a quad whose left half mirrors its right half's texture coordinates;
//! - `mirror_twin.gltf`, `mirror_scaled.gltf`: an asymmetric model and its x-mirrored twin
//!   (a node scaled by -1 along x), seen from a camera and lit by a sun on the mirror plane;
//! - `morph.gltf`: one mesh with a morph target, drawn at its default weight and at a
//!   node's own weight;
//! - `morph_animated.gltf`: the same quad, its weight animated from 0 to 1 over a second;
//! - `modes.gltf`: triangles, a line loop and points;
//! - `unlit.gltf`: `KHR_materials_unlit`;
//! - `quantized.gltf` and `quantized_twin.gltf`: a cube in `KHR_mesh_quantization`'s integer
//!   types and the same cube in floats;
//! - `skinned.gltf`: a bar of two bones, the upper one turned by an animation (the mesh's
//!   node is moved away, which skinning ignores, as glTF says);
//! - `metal_sphere.gltf`: a white mirror-smooth metal sphere, no lights (a scene's default sun
//!   lights it), for image-based lighting;
//! - under `tests/bad/`, `gltf_draco.gltf`: a Draco-compressed primitive, whose accessors
//!   have no buffer views (as Draco's never do).

use std::f32::consts::{PI, TAU};
use std::path::Path;

use serde_json::{json, Value};

use super::gltf_writer::{base64, glb, png, Buffers};

/// The root object with `b`'s views and accessors and its buffer, embedded.
fn finish(b: &Buffers, mut root: Value) -> Value {
    root["asset"] = json!({"version": "2.0", "generator": "tidegraph make_models (content)"});
    root["bufferViews"] = json!(b.views);
    root["accessors"] = json!(b.accessors);
    let uri = format!("data:application/octet-stream;base64,{}", base64(&b.bin));
    root["buffers"] = json!([{"byteLength": b.bin.len(), "uri": uri}]);
    root
}

/// As [`finish`], for a `.glb` with its buffer in the binary chunk.
fn finish_glb(b: &Buffers, mut root: Value) -> Vec<u8> {
    root["asset"] = json!({"version": "2.0", "generator": "tidegraph make_models (content)"});
    root["bufferViews"] = json!(b.views);
    root["accessors"] = json!(b.accessors);
    root["buffers"] = json!([{"byteLength": b.bin.len()}]);
    glb(&root, &b.bin)
}

/// A camera node at `eye` looking down -z, pitched `pitch` degrees (negative: down).
fn camera_node(eye: [f32; 3], pitch: f32) -> Value {
    let (s, c) = ((pitch.to_radians() * 0.5).sin(), (pitch.to_radians() * 0.5).cos());
    json!({"name": "camera", "translation": eye, "rotation": [s, 0.0, 0.0, c], "camera": 0})
}

/// A sun node whose light travels along `dir` (a directional light shines down its -z).
fn sun_node(dir: [f32; 3], light: usize) -> Value {
    let q = glam::Quat::from_rotation_arc(glam::Vec3::NEG_Z, glam::Vec3::from(dir).normalize());
    json!({"name": "sun", "rotation": q.to_array(), "extensions": {"KHR_lights_punctual": {"light": light}}})
}

fn perspective(yfov: f32) -> Value {
    json!([{"type": "perspective", "perspective": {"yfov": yfov, "znear": 0.1, "zfar": 50.0}}])
}

/// One white sun of intensity `i`.
fn suns(i: f32) -> Value {
    json!({"KHR_lights_punctual": {"lights": [{"type": "directional", "color": [1.0, 1.0, 1.0], "intensity": i}]}})
}

/// The normal map's one normal, in tangent space: tilted 35 degrees towards the image's top
/// (+y, green).
pub const UP_TILT: [f32; 3] = [0.0, 0.573_576_4, 0.819_152];

/// A normal map holding one normal.
fn flat_normal_map(n: [f32; 3]) -> Vec<u8> {
    let enc = |x: f32| ((x * 0.5 + 0.5) * 255.0).round() as u8;
    png(4, 4, |_, _| [enc(n[0]), enc(n[1]), enc(n[2]), 255])
}

/// A sphere's positions, texture coordinates, tangents and indices.
type Sphere = (Vec<[f32; 3]>, Vec<[f32; 2]>, Vec<[f32; 4]>, Vec<u32>);

/// A UV sphere of radius 1 with glTF's texture coordinates (v = 0 at the north pole) and
/// its analytic tangents: along increasing u, with w such that cross(n, t) * w points north,
/// towards the image's top, as glTF's bitangent must.
fn sphere(segments: u32, rings: u32, w: f32) -> Sphere {
    let (mut p, mut uv, mut t, mut idx) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for r in 0..=rings {
        let theta = PI * r as f32 / rings as f32;
        for s in 0..=segments {
            let phi = TAU * s as f32 / segments as f32;
            p.push([theta.sin() * phi.cos(), theta.cos(), -theta.sin() * phi.sin()]);
            uv.push([s as f32 / segments as f32, r as f32 / rings as f32]);
            // d/dphi of the position, normalised.
            t.push([-phi.sin(), 0.0, -phi.cos(), w]);
        }
    }
    let row = segments + 1;
    for r in 0..rings {
        for s in 0..segments {
            let a = r * row + s;
            idx.extend_from_slice(&[a, a + row, a + 1, a + 1, a + row, a + row + 1]);
        }
    }
    (p, uv, t, idx)
}

/// The normal-mapped sphere: `w` the file's tangent sign, or no tangents.
fn tangent_sphere(w: Option<f32>) -> Vec<u8> {
    let mut b = Buffers::default();
    let (p, uv, t, idx) = sphere(48, 24, w.unwrap_or(1.0));
    let mut attributes =
        json!({"POSITION": b.floats(&p, true), "NORMAL": b.floats(&p, false), "TEXCOORD_0": b.floats(&uv, false)});
    if w.is_some() {
        attributes["TANGENT"] = json!(b.floats(&t, false));
    }
    let indices = b.indices_u16(&idx);
    let map = b.view(&flat_normal_map(UP_TILT));
    let root = json!({
        "scenes": [{"nodes": [0, 1, 2]}],
        "nodes": [{"name": "ball", "mesh": 0}, camera_node([0.0, 0.0, 3.2], 0.0), sun_node([-0.3, -1.0, -0.6], 0)],
        "meshes": [{"primitives": [{"attributes": attributes, "indices": indices, "material": 0}]}],
        "materials": [{"name": "bumped", "normalTexture": {"index": 0},
            "pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.8, 0.8, 1.0], "metallicFactor": 0.0, "roughnessFactor": 0.9}}],
        "samplers": [{"magFilter": 9728, "minFilter": 9728}],
        "textures": [{"source": 0, "sampler": 0}],
        "images": [{"bufferView": map, "mimeType": "image/png"}],
        "cameras": perspective(0.8),
        "extensionsUsed": ["KHR_lights_punctual"],
        "extensions": suns(3.0)
    });
    finish_glb(&b, root)
}

/// The normal map of `mirrored_uv.glb`: tilted 30 degrees towards +u.
pub const U_TILT: [f32; 3] = [0.5, 0.0, 0.866_025_4];

/// A 2x1 quad in xz facing +y, split at x = 0: u = |x| (the left half mirrors the right),
/// v = z + 0.5, the seam's two vertices shared; a normal map tilted towards +u; no tangents.
fn mirrored_uv() -> Vec<u8> {
    let mut b = Buffers::default();
    let xz = [(0.0, -0.5), (0.0, 0.5), (1.0, -0.5), (1.0, 0.5), (-1.0, -0.5), (-1.0, 0.5)];
    let p: Vec<[f32; 3]> = xz.iter().map(|&(x, z)| [x, 0.0, z]).collect();
    let uv: Vec<[f32; 2]> = xz.iter().map(|&(x, z): &(f32, f32)| [x.abs(), z + 0.5]).collect();
    let n = vec![[0.0, 1.0, 0.0]; p.len()];
    let attributes =
        json!({"POSITION": b.floats(&p, true), "NORMAL": b.floats(&n, false), "TEXCOORD_0": b.floats(&uv, false)});
    let indices = b.indices_u16(&[0, 1, 3, 0, 3, 2, 0, 4, 5, 0, 5, 1]);
    let base = b.view(&png(4, 4, |_, _| [200, 200, 200, 255]));
    let map = b.view(&flat_normal_map(U_TILT));
    let root = json!({
        "scenes": [{"nodes": [0]}],
        "nodes": [{"name": "quad", "mesh": 0}],
        "meshes": [{"primitives": [{"attributes": attributes, "indices": indices, "material": 0}]}],
        "materials": [{"name": "mirrored", "normalTexture": {"index": 1},
            "pbrMetallicRoughness": {"baseColorTexture": {"index": 0}, "metallicFactor": 0.0, "roughnessFactor": 1.0}}],
        "samplers": [{"magFilter": 9728, "minFilter": 9728}],
        "textures": [{"source": 0, "sampler": 0}, {"source": 1, "sampler": 0}],
        "images": [{"bufferView": base, "mimeType": "image/png"}, {"bufferView": map, "mimeType": "image/png"}]
    });
    finish_glb(&b, root)
}

/// A box from `lo` to `hi`, 24 vertices, counter-clockwise from outside.
fn boxed(lo: [f32; 3], hi: [f32; 3]) -> (Vec<[f32; 3]>, Vec<[f32; 3]>, Vec<u32>) {
    let (mut p, mut n, mut idx) = (Vec::new(), Vec::new(), Vec::new());
    let faces: [([f32; 3], [f32; 3], [f32; 3]); 6] = [
        ([1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]),
        ([-1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0]),
        ([0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]),
        ([0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]),
        ([0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]),
        ([0.0, 0.0, -1.0], [-1.0, 0.0, 0.0], [0.0, 1.0, 0.0]),
    ];
    for (f, u, v) in faces {
        let base = p.len() as u32;
        for (su, sv) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
            let unit: [f32; 3] = [0, 1, 2].map(|k| (f[k] + u[k] * su + v[k] * sv) * 0.5 + 0.5);
            p.push([0, 1, 2].map(|k| lo[k] + (hi[k] - lo[k]) * unit[k]));
            n.push(f);
        }
        idx.extend_from_slice(&[base, base + 1, base + 2, base, base + 2, base + 3]);
    }
    (p, n, idx)
}

/// An L of two boxes (a post and, to its right, a low block), turned 25 degrees about y,
/// under a node `mirror` scaled by (`scale_x`, 1, 1): -1 mirrors the world across x = 0. The
/// camera and the sun lie in that plane, so the mirrored model's picture is its twin's
/// picture mirrored left to right.
fn mirror_model(scale_x: f32) -> Value {
    let mut b = Buffers::default();
    let mut prims = Vec::new();
    for (k, (lo, hi)) in
        [([-0.6, -0.6, -0.3], [-0.1, 0.7, 0.3]), ([-0.1, -0.6, -0.3], [0.7, -0.1, 0.3])].into_iter().enumerate()
    {
        let (p, n, idx) = boxed(lo, hi);
        let attributes = json!({"POSITION": b.floats(&p, true), "NORMAL": b.floats(&n, false)});
        prims.push(json!({"attributes": attributes, "indices": b.indices_u16(&idx), "material": k}));
    }
    let q = glam::Quat::from_rotation_y(25f32.to_radians());
    let root = json!({
        "scenes": [{"nodes": [0, 2, 3]}],
        "nodes": [
            {"name": "mirror", "scale": [scale_x, 1.0, 1.0], "children": [1]},
            {"name": "ell", "mesh": 0, "rotation": q.to_array()},
            camera_node([0.0, 1.0, 3.5], -15.0),
            sun_node([0.0, -1.0, -0.8], 0)
        ],
        "meshes": [{"primitives": prims}],
        "materials": [
            {"name": "post", "pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.2, 0.1, 1.0], "metallicFactor": 0.0, "roughnessFactor": 0.8}},
            {"name": "block", "pbrMetallicRoughness": {"baseColorFactor": [0.1, 0.3, 0.8, 1.0], "metallicFactor": 0.0, "roughnessFactor": 0.8}}
        ],
        "cameras": perspective(0.9),
        "extensionsUsed": ["KHR_lights_punctual"],
        "extensions": suns(3.0)
    });
    finish(&b, root)
}

/// A unit quad in xy (facing +z, from (-0.5, 0) to (0.5, 1)) with one morph target that
/// raises its top edge by 1. The mesh's default weight is 1 (two units tall); node `short`
/// gives its own weight 0 (one unit tall). An orthographic camera (half extents 2).
fn morph() -> Value {
    let mut b = Buffers::default();
    let p = [[-0.5, 0.0, 0.0], [0.5, 0.0, 0.0], [0.5, 1.0, 0.0], [-0.5, 1.0, 0.0]];
    let d = [[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 1.0, 0.0]];
    let attributes = json!({"POSITION": b.floats(&p, true), "NORMAL": b.floats(&[[0.0, 0.0, 1.0]; 4], false)});
    let target = json!({"POSITION": b.floats(&d, true)});
    let indices = b.indices_u16(&[0, 1, 2, 0, 2, 3]);
    let root = json!({
        "scenes": [{"nodes": [0, 1, 2]}],
        "nodes": [
            {"name": "tall", "mesh": 0, "translation": [-1.0, -1.0, 0.0]},
            {"name": "short", "mesh": 0, "translation": [1.0, -1.0, 0.0], "weights": [0.0]},
            {"name": "eye", "translation": [0.0, 0.0, 5.0], "camera": 0}
        ],
        "meshes": [{"primitives": [{"attributes": attributes, "indices": indices, "material": 0, "targets": [target]}], "weights": [1.0]}],
        "materials": [{"name": "white", "pbrMetallicRoughness": {"baseColorFactor": [1.0, 1.0, 1.0, 1.0], "metallicFactor": 0.0}}],
        "cameras": [{"type": "orthographic", "orthographic": {"xmag": 2.0, "ymag": 2.0, "znear": 0.1, "zfar": 20.0}}]
    });
    finish(&b, root)
}

/// `morph()`'s quad alone, its weight animated from 0 at 0 s to 1 at 1 s (linear): one unit
/// tall at first, two at the end.
fn morph_animated() -> Value {
    let mut v = morph();
    v["scenes"] = json!([{"nodes": [0, 2]}]);
    v["nodes"][0]["translation"] = json!([0.0, -1.0, 0.0]);
    let mut b = Buffers::default();
    // Append the keys to the buffer: decode, extend, encode.
    let uri = v["buffers"][0]["uri"].as_str().unwrap().to_owned();
    b.bin = decode64(uri.split(',').nth(1).unwrap());
    b.views = v["bufferViews"].as_array().unwrap().clone();
    b.accessors = v["accessors"].as_array().unwrap().clone();
    let times = b.floats(&[[0.0], [1.0]], true);
    let weights = b.floats(&[[0.0], [1.0]], false);
    v["animations"] = json!([{"samplers": [{"input": times, "output": weights}], "channels": [{"sampler": 0, "target": {"node": 0, "path": "weights"}}]}]);
    finish(&b, v)
}

/// Standard base64 back to bytes (what `base64` writes).
fn decode64(text: &str) -> Vec<u8> {
    const T: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let value = |c: u8| T.iter().position(|&t| t == c).unwrap_or(0) as u32;
    let mut out = Vec::new();
    for chunk in text.as_bytes().chunks(4) {
        let n =
            chunk.iter().enumerate().fold(0u32, |n, (i, &c)| n | if c == b'=' { 0 } else { value(c) << (18 - 6 * i) });
        let bytes = [(n >> 16) as u8, (n >> 8) as u8, n as u8];
        let real = chunk.iter().filter(|&&c| c != b'=').count() - 1;
        out.extend_from_slice(&bytes[..real]);
    }
    out
}

/// One mesh of three primitives in the z = 0 plane: a triangle (left), a square line loop
/// (middle, corners at x 0 +- 0.5, y +- 0.5) and four points (right, at x 1.5 +- 0.25, y
/// +- 0.25). An orthographic camera (half extents 2).
fn modes() -> Value {
    let mut b = Buffers::default();
    let tri = b.floats(&[[-2.0, -0.5, 0.0], [-1.0, -0.5, 0.0], [-1.5, 0.5, 0.0]], true);
    let loop_ = b.floats(&[[-0.5, -0.5, 0.0], [0.5, -0.5, 0.0], [0.5, 0.5, 0.0], [-0.5, 0.5, 0.0]], true);
    let points = b.floats(&[[1.25, -0.25, 0.0], [1.75, -0.25, 0.0], [1.75, 0.25, 0.0], [1.25, 0.25, 0.0]], true);
    let root = json!({
        "scenes": [{"nodes": [0, 1]}],
        "nodes": [{"name": "shapes", "mesh": 0}, {"name": "eye", "translation": [0.0, 0.0, 5.0], "camera": 0}],
        "meshes": [{"name": "shapes", "primitives": [
            {"attributes": {"POSITION": tri}, "material": 0},
            {"attributes": {"POSITION": loop_}, "mode": 2, "material": 0},
            {"attributes": {"POSITION": points}, "mode": 0, "material": 0}
        ]}],
        "materials": [{"name": "white", "doubleSided": true, "pbrMetallicRoughness": {"baseColorFactor": [1.0, 1.0, 1.0, 1.0], "metallicFactor": 0.0}}],
        "cameras": [{"type": "orthographic", "orthographic": {"xmag": 2.0, "ymag": 2.0, "znear": 0.1, "zfar": 20.0}}]
    });
    finish(&b, root)
}

/// A quad facing the camera, unlit in base colour (0.2, 0.6, 0.9) under a bright sun.
fn unlit() -> Value {
    let mut b = Buffers::default();
    let p = [[-1.0, -1.0, 0.0], [1.0, -1.0, 0.0], [1.0, 1.0, 0.0], [-1.0, 1.0, 0.0]];
    let attributes = json!({"POSITION": b.floats(&p, true), "NORMAL": b.floats(&[[0.0, 0.0, 1.0]; 4], false)});
    let indices = b.indices_u16(&[0, 1, 2, 0, 2, 3]);
    let root = json!({
        "scenes": [{"nodes": [0, 1, 2]}],
        "nodes": [{"name": "sign", "mesh": 0}, camera_node([0.0, 0.0, 3.0], 0.0), sun_node([0.3, -0.4, -1.0], 0)],
        "meshes": [{"primitives": [{"attributes": attributes, "indices": indices, "material": 0}]}],
        "materials": [{"name": "flat", "extensions": {"KHR_materials_unlit": {}},
            "pbrMetallicRoughness": {"baseColorFactor": [0.2, 0.6, 0.9, 1.0], "metallicFactor": 0.0, "roughnessFactor": 1.0}}],
        "cameras": perspective(0.9),
        "extensionsUsed": ["KHR_lights_punctual", "KHR_materials_unlit"],
        "extensions": suns(8.0)
    });
    finish(&b, root)
}

/// Normalized i16 triples as one buffer view's contents.
fn i16s(v: &[[f32; 3]]) -> Vec<u8> {
    // Each triple padded to 8 bytes: vertex attributes are 4-byte aligned per element.
    v.iter()
        .flat_map(|p| [p[0], p[1], p[2], 0.0].map(|c| ((c * 32767.0).round() as i16).to_le_bytes()))
        .flatten()
        .collect()
}

/// A 24-vertex cube of edge 1 in `KHR_mesh_quantization`'s types (`quantized`): positions as
/// normalized i16 of twice their size (the node scales them by 0.5), normals as normalized i8,
/// texture coordinates as unnormalized u8 (the texture transform would rescale them; here
/// they are 0 and 1); or the same in floats (`quantized_twin`). Lit by a sun from the upper
/// left, seen from a camera above and to the right.
fn quantized(quantize: bool) -> Value {
    let mut b = Buffers::default();
    let (p, n, idx) = boxed([-0.5; 3], [0.5; 3]);
    let uv: Vec<[f32; 2]> = (0..p.len()).map(|i| [[0.0, 1.0, 1.0, 0.0][i % 4], [1.0, 1.0, 0.0, 0.0][i % 4]]).collect();
    let attributes = if quantize {
        let doubled: Vec<[f32; 3]> = p.iter().map(|v| v.map(|c| c * 2.0)).collect();
        let pos = b.view(&i16s(&doubled));
        b.views[pos]["byteStride"] = json!(8);
        let np: Vec<u8> =
            n.iter().flat_map(|v| [v[0], v[1], v[2], 0.0].map(|c| (c * 127.0).round() as i8 as u8)).collect();
        let nrm = b.view(&np);
        b.views[nrm]["byteStride"] = json!(4);
        let tex: Vec<u8> = uv.iter().flat_map(|t| [t[0] as u8, t[1] as u8, 0, 0]).collect();
        let tv = b.view(&tex);
        b.views[tv]["byteStride"] = json!(4);
        let count = p.len();
        b.accessors.push(json!({"bufferView": pos, "componentType": 5122, "normalized": true, "count": count, "type": "VEC3", "min": [-32767, -32767, -32767], "max": [32767, 32767, 32767]}));
        b.accessors.push(
            json!({"bufferView": nrm, "componentType": 5120, "normalized": true, "count": count, "type": "VEC3"}),
        );
        b.accessors.push(json!({"bufferView": tv, "componentType": 5121, "count": count, "type": "VEC2"}));
        let k = b.accessors.len();
        json!({"POSITION": k - 3, "NORMAL": k - 2, "TEXCOORD_0": k - 1})
    } else {
        json!({"POSITION": b.floats(&p, true), "NORMAL": b.floats(&n, false), "TEXCOORD_0": b.floats(&uv, false)})
    };
    let indices = b.indices_u16(&idx);
    // The quantized positions are twice the edge: the node halves them back.
    let scale = if quantize { 0.5 } else { 1.0 };
    let mut root = json!({
        "scenes": [{"nodes": [0, 1, 2]}],
        "nodes": [{"name": "cube", "mesh": 0, "scale": [scale, scale, scale]}, camera_node([0.0, 1.2, 3.0], -20.0), sun_node([0.5, -1.0, -0.4], 0)],
        "meshes": [{"primitives": [{"attributes": attributes, "indices": indices, "material": 0}]}],
        "materials": [{"name": "clay", "pbrMetallicRoughness": {"baseColorFactor": [0.7, 0.5, 0.3, 1.0], "metallicFactor": 0.0, "roughnessFactor": 0.7}}],
        "cameras": perspective(0.9),
        "extensionsUsed": ["KHR_lights_punctual"],
        "extensions": suns(3.0)
    });
    if quantize {
        root["extensionsUsed"] = json!(["KHR_lights_punctual", "KHR_mesh_quantization"]);
        root["extensionsRequired"] = json!(["KHR_mesh_quantization"]);
    }
    finish(&b, root)
}

/// A Draco-compressed primitive: its accessors have counts and no buffer views, the
/// extension holds the compressed data's view. The file requires the extension.
fn draco() -> Value {
    let mut b = Buffers::default();
    let data = b.view(&[0u8; 16]);
    b.accessors.push(json!({"componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]}));
    b.accessors.push(json!({"componentType": 5126, "count": 3, "type": "VEC3"}));
    b.accessors.push(json!({"componentType": 5123, "count": 3, "type": "SCALAR"}));
    let root = json!({
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1}, "indices": 2,
            "extensions": {"KHR_draco_mesh_compression": {"bufferView": data, "attributes": {"POSITION": 0, "NORMAL": 1}}}}]}],
        "extensionsUsed": ["KHR_draco_mesh_compression"],
        "extensionsRequired": ["KHR_draco_mesh_compression"]
    });
    finish(&b, root)
}

/// A unit sphere of white metal, roughness 0, seen from a camera on +z 3.2 away; no lights.
fn metal_sphere() -> Value {
    let mut b = Buffers::default();
    let (p, uv, _, idx) = sphere(64, 32, 1.0);
    let attributes =
        json!({"POSITION": b.floats(&p, true), "NORMAL": b.floats(&p, false), "TEXCOORD_0": b.floats(&uv, false)});
    let indices = b.indices_u16(&idx);
    let root = json!({
        "scenes": [{"nodes": [0, 1]}],
        "nodes": [{"name": "ball", "mesh": 0}, camera_node([0.0, 0.0, 3.2], 0.0)],
        "meshes": [{"primitives": [{"attributes": attributes, "indices": indices, "material": 0}]}],
        "materials": [{"name": "mirror", "pbrMetallicRoughness": {"baseColorFactor": [1.0, 1.0, 1.0, 1.0], "metallicFactor": 1.0, "roughnessFactor": 0.0}}],
        "cameras": perspective(0.8)
    });
    finish(&b, root)
}

/// Writes the set: `write(path, bytes)` for each file.
pub fn write_all(root: &Path, write: &dyn Fn(&Path, &[u8]), pretty: &dyn Fn(&Value) -> Vec<u8>) {
    let dir = root.join("tests/gltf/content");
    write(&dir.join("tangents_file.glb"), &tangent_sphere(Some(1.0)));
    write(&dir.join("tangents_generated.glb"), &tangent_sphere(None));
    write(&dir.join("tangents_inverted.glb"), &tangent_sphere(Some(-1.0)));
    write(&dir.join("mirrored_uv.glb"), &mirrored_uv());
    write(&dir.join("mirror_twin.gltf"), &pretty(&mirror_model(1.0)));
    write(&dir.join("mirror_scaled.gltf"), &pretty(&mirror_model(-1.0)));
    write(&dir.join("morph.gltf"), &pretty(&morph()));
    write(&dir.join("modes.gltf"), &pretty(&modes()));
    write(&dir.join("unlit.gltf"), &pretty(&unlit()));
    write(&dir.join("quantized.gltf"), &pretty(&quantized(true)));
    write(&dir.join("quantized_twin.gltf"), &pretty(&quantized(false)));
    write(&dir.join("metal_sphere.gltf"), &pretty(&metal_sphere()));
    write(&dir.join("skinned.gltf"), &pretty(&skinned()));
    write(&dir.join("morph_animated.gltf"), &pretty(&morph_animated()));
    write(&root.join("tests/bad/gltf_draco.gltf"), &pretty(&draco()));
}

/// A bar of two bones standing on the origin, 0.4 wide and 2 tall, its vertices in rows at
/// y = 0, 0.5, 0.9, 1.1, 1.5 and 2: the lower rows follow joint `lower` (at the origin), the
/// upper rows joint `upper` (at y = 1, a child of `lower`), the two middle rows half each.
/// An animation turns `upper` about z from 0 to 90 degrees over 1 second (linear), so at 1 s
/// the bar's top points along -x. An orthographic camera (half extents 2.5) on +z.
pub fn skinned() -> Value {
    let mut b = Buffers::default();
    let rows = [0.0f32, 0.5, 0.9, 1.1, 1.5, 2.0];
    let mut p = Vec::new();
    let (mut joints, mut weights) = (Vec::new(), Vec::new());
    for &y in &rows {
        for x in [-0.2f32, 0.2] {
            p.push([x, y, 0.0]);
            joints.push([0u16, 1, 0, 0]);
            // The weight of `lower`.
            let w = if y < 0.7 {
                1.0
            } else if y < 1.3 {
                0.5
            } else {
                0.0
            };
            weights.push([w, 1.0 - w, 0.0, 0.0]);
        }
    }
    let mut idx = Vec::new();
    for r in 0..rows.len() as u32 - 1 {
        let a = r * 2;
        idx.extend_from_slice(&[a, a + 1, a + 3, a, a + 3, a + 2]);
    }
    let n = vec![[0.0, 0.0, 1.0]; p.len()];
    let joint_bytes: Vec<u8> = joints.iter().flatten().flat_map(|j| j.to_le_bytes()).collect();
    let jv = b.view(&joint_bytes);
    b.accessors.push(json!({"bufferView": jv, "componentType": 5123, "count": p.len(), "type": "VEC4"}));
    let joint_acc = b.accessors.len() - 1;
    // Inverse bind matrices: the joints' rest world transforms inverted (column-major).
    let ibm = [glam::Mat4::IDENTITY, glam::Mat4::from_translation(glam::Vec3::new(0.0, -1.0, 0.0))];
    let ibm_bytes: Vec<u8> = ibm.iter().flat_map(|m| m.to_cols_array()).flat_map(|f| f.to_le_bytes()).collect();
    let iv = b.view(&ibm_bytes);
    b.accessors.push(json!({"bufferView": iv, "componentType": 5126, "count": 2, "type": "MAT4"}));
    let ibm_acc = b.accessors.len() - 1;
    let attributes = json!({
        "POSITION": b.floats(&p, true), "NORMAL": b.floats(&n, false),
        "JOINTS_0": joint_acc, "WEIGHTS_0": b.floats(&weights, false)
    });
    let indices = b.indices_u16(&idx);
    let times = b.floats(&[[0.0], [1.0]], true);
    let turn = glam::Quat::from_rotation_z(std::f32::consts::FRAC_PI_2);
    let rotations = b.floats(&[[0.0, 0.0, 0.0, 1.0], turn.to_array()], false);
    let root = json!({
        "scenes": [{"nodes": [0, 2, 3]}],
        "nodes": [
            {"name": "lower", "children": [1]},
            {"name": "upper", "translation": [0.0, 1.0, 0.0]},
            {"name": "bar", "mesh": 0, "skin": 0, "translation": [5.0, 0.0, 0.0]},
            {"name": "eye", "translation": [0.0, 1.0, 5.0], "camera": 0}
        ],
        "skins": [{"joints": [0, 1], "inverseBindMatrices": ibm_acc, "skeleton": 0}],
        "meshes": [{"primitives": [{"attributes": attributes, "indices": indices, "material": 0}]}],
        "materials": [{"name": "white", "doubleSided": true, "pbrMetallicRoughness": {"baseColorFactor": [1.0, 1.0, 1.0, 1.0], "metallicFactor": 0.0}}],
        "animations": [{"samplers": [{"input": times, "output": rotations}], "channels": [{"sampler": 0, "target": {"node": 1, "path": "rotation"}}]}],
        "cameras": [{"type": "orthographic", "orthographic": {"xmag": 2.5, "ymag": 2.5, "znear": 0.1, "zfar": 20.0}}]
    });
    finish(&b, root)
}
