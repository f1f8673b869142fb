//! Writes the glTF files the tests and `graphs/pbr.ron` use:
//! `cargo run --release --example make_models`.
//!
//! The JSON is written by hand (serde_json values), independently of the loader it tests:
//! `tests/gltf/` (a hierarchy with non-uniform scale, u16 and u32 indices, a normal-mapped
//! quad, alpha mask and blend, a file without normals or tangents, embedded and `.glb`,
//! node animations with linear, cubic and step channels and an orthographic camera), broken
//! variants under `tests/bad/`, `assets/models/spheres.glb` and `assets/models/buoy.glb`.

use std::f32::consts::{PI, TAU};
use std::path::Path;

use serde_json::{json, Value};

mod content_models;
mod gltf_writer;

use gltf_writer::{base64, glb, png, Buffers};

/// The root object with `b`'s views and accessors, and a buffer of `uri` (or the GLB chunk).
fn finish(b: &Buffers, mut root: Value, uri: Option<String>) -> Value {
    root["asset"] = json!({"version": "2.0", "generator": "tidegraph make_models"});
    root["bufferViews"] = json!(b.views);
    root["accessors"] = json!(b.accessors);
    let mut buffer = json!({"byteLength": b.bin.len()});
    if let Some(uri) = uri {
        buffer["uri"] = json!(uri);
    }
    root["buffers"] = json!([buffer]);
    root
}

type Mesh = (Vec<[f32; 3]>, Vec<[f32; 3]>, Vec<[f32; 2]>, Vec<u32>);

/// A unit cube, 24 vertices, counter-clockwise from outside.
fn cube() -> Mesh {
    let mut m: Mesh = Default::default();
    let faces: [([f32; 3], [f32; 3], [f32; 3]); 6] = [
        ([1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]),
        ([-1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0]),
        ([0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]),
        ([0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]),
        ([0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]),
        ([0.0, 0.0, -1.0], [-1.0, 0.0, 0.0], [0.0, 1.0, 0.0]),
    ];
    for (n, u, v) in faces {
        let base = m.0.len() as u32;
        for (su, sv) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
            m.0.push([0, 1, 2].map(|k| (n[k] + u[k] * su + v[k] * sv) * 0.5));
            m.1.push(n);
            m.2.push([(su + 1.0) * 0.5, 1.0 - (sv + 1.0) * 0.5]);
        }
        m.3.extend_from_slice(&[base, base + 1, base + 2, base, base + 2, base + 3]);
    }
    m
}

/// A UV sphere of radius 1.
fn sphere(segments: u32, rings: u32) -> Mesh {
    let mut m: Mesh = Default::default();
    for r in 0..=rings {
        let theta = PI * r as f32 / rings as f32;
        for s in 0..=segments {
            let phi = TAU * s as f32 / segments as f32;
            let n = [theta.sin() * phi.cos(), theta.cos(), -theta.sin() * phi.sin()];
            m.0.push(n);
            m.1.push(n);
            m.2.push([s as f32 / segments as f32, r as f32 / rings as f32]);
        }
    }
    let row = segments + 1;
    for r in 0..rings {
        for s in 0..segments {
            let a = r * row + s;
            m.3.extend_from_slice(&[a, a + row, a + 1, a + 1, a + row, a + row + 1]);
        }
    }
    m
}

/// A square of edge `size` in xz facing +y; u runs along +x, v along +z.
fn quad(size: f32) -> Mesh {
    let h = size * 0.5;
    (
        vec![[-h, 0.0, -h], [h, 0.0, -h], [h, 0.0, h], [-h, 0.0, h]],
        vec![[0.0, 1.0, 0.0]; 4],
        vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]],
        vec![0, 3, 2, 0, 2, 1],
    )
}

fn primitive(b: &mut Buffers, m: &Mesh, u32_indices: bool, material: usize) -> Value {
    let pos = b.floats(&m.0, true);
    let nrm = b.floats(&m.1, false);
    let uv = b.floats(&m.2, false);
    let idx = if u32_indices { b.indices_u32(&m.3) } else { b.indices_u16(&m.3) };
    json!({"attributes": {"POSITION": pos, "NORMAL": nrm, "TEXCOORD_0": uv}, "indices": idx, "material": material})
}

fn write(path: &Path, bytes: &[u8]) {
    std::fs::create_dir_all(path.parent().unwrap()).unwrap();
    std::fs::write(path, bytes).unwrap();
    println!("wrote {}", path.display());
}

fn pretty(v: &Value) -> Vec<u8> {
    let mut s = serde_json::to_string_pretty(v).unwrap();
    s.push('\n');
    s.into_bytes()
}

/// Two nodes: `base` scaled (2, 1, 0.5), its child `arm` moved 1 along x and turned 90
/// degrees about z, carrying a cube with u16 indices; a camera and a point light. One
/// embedded buffer (`data:` URI).
fn hierarchy() -> Value {
    let mut b = Buffers::default();
    let prim = primitive(&mut b, &cube(), false, 0);
    let s = (PI / 4.0).sin();
    let root = json!({
        "scene": 0,
        "scenes": [{"nodes": [0, 2, 3]}],
        "nodes": [
            {"name": "base", "scale": [2.0, 1.0, 0.5], "children": [1]},
            {"name": "arm", "translation": [1.0, 0.0, 0.0], "rotation": [0.0, 0.0, s, s], "mesh": 0},
            {"name": "eye", "translation": [0.0, 1.0, 6.0], "camera": 0},
            {"name": "lamp", "translation": [0.0, 3.0, 2.0], "extensions": {"KHR_lights_punctual": {"light": 0}}}
        ],
        "meshes": [{"name": "cube", "primitives": [prim]}],
        "materials": [{"name": "red", "pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.1, 0.1, 1.0], "metallicFactor": 0.0, "roughnessFactor": 0.6}}],
        "cameras": [{"type": "perspective", "perspective": {"yfov": 0.8, "znear": 0.1, "zfar": 50.0}}],
        "extensionsUsed": ["KHR_lights_punctual"],
        "extensions": {"KHR_lights_punctual": {"lights": [{"type": "point", "color": [1.0, 0.9, 0.8], "intensity": 20.0, "range": 12.0}]}}
    });
    let uri = format!("data:application/octet-stream;base64,{}", base64(&b.bin));
    finish(&b, root, Some(uri))
}

/// The normal map's one normal, in tangent space: tilted towards +u (tangent) by 30 degrees.
const TILT: [f32; 3] = [0.5, 0.0, 0.866_025_4];

/// A 2x2 quad facing +y with a grey base colour texture and a constant normal map, no
/// tangents (generated), u32 indices; a `.glb` with its images in the binary chunk.
fn normal_quad() -> Vec<u8> {
    let mut b = Buffers::default();
    let prim = primitive(&mut b, &quad(2.0), true, 0);
    let enc = |x: f32| ((x * 0.5 + 0.5) * 255.0).round() as u8;
    let base = b.view(&png(4, 4, |_, _| [200, 200, 200, 255]));
    let normal = b.view(&png(4, 4, |_, _| [enc(TILT[0]), enc(TILT[1]), enc(TILT[2]), 255]));
    let root = json!({
        "scenes": [{"nodes": [0]}],
        "nodes": [{"name": "quad", "mesh": 0}],
        "meshes": [{"primitives": [prim]}],
        "materials": [{
            "name": "bumpy",
            "pbrMetallicRoughness": {"baseColorTexture": {"index": 0}, "metallicFactor": 0.0, "roughnessFactor": 1.0},
            "normalTexture": {"index": 1}
        }],
        "samplers": [{"magFilter": 9728, "minFilter": 9728}],
        "textures": [{"source": 0, "sampler": 0}, {"source": 1, "sampler": 0}],
        "images": [{"bufferView": base, "mimeType": "image/png"}, {"bufferView": normal, "mimeType": "image/png"}]
    });
    glb(&finish(&b, root, None), &b.bin)
}

/// Positions only (no normals, no tangents, no indices on the first primitive): a masked quad
/// whose texture is transparent on its left half, and a half-transparent blue quad in front.
/// An external `.bin` and `.png`.
fn alpha(dir: &Path) -> Value {
    let mut b = Buffers::default();
    let q = quad(2.0);
    // Unindexed: the six corners of the two triangles, facing +z (the quad stood up).
    let up = |p: [f32; 3], z: f32| [p[0], -p[2], z];
    let soup: Vec<[f32; 3]> = q.3.iter().map(|&i| up(q.0[i as usize], 0.0)).collect();
    let soup_uv: Vec<[f32; 2]> = q.3.iter().map(|&i| q.2[i as usize]).collect();
    let p0 = b.floats(&soup, true);
    let uv0 = b.floats(&soup_uv, false);
    let front: Vec<[f32; 3]> = q.0.iter().map(|&p| up(p, 0.5)).collect();
    let p1 = b.floats(&front, true);
    let i1 = b.indices_u16(&q.3);
    write(&dir.join("alpha.bin"), &b.bin);
    write(&dir.join("alpha.png"), &png(8, 8, |x, _| if x < 4 { [255, 255, 255, 0] } else { [255, 255, 255, 255] }));
    let root = json!({
        "scenes": [{"nodes": [0, 1]}],
        "nodes": [{"name": "cutout", "mesh": 0}, {"name": "glass", "mesh": 1}],
        "meshes": [
            {"primitives": [{"attributes": {"POSITION": p0, "TEXCOORD_0": uv0}, "material": 0}]},
            {"primitives": [{"attributes": {"POSITION": p1}, "indices": i1, "material": 1}]}
        ],
        "materials": [
            {"name": "cutout", "alphaMode": "MASK", "alphaCutoff": 0.5, "doubleSided": true,
             "pbrMetallicRoughness": {"baseColorTexture": {"index": 0}, "baseColorFactor": [0.1, 0.9, 0.1, 1.0], "metallicFactor": 0.0}},
            {"name": "glass", "alphaMode": "BLEND",
             "pbrMetallicRoughness": {"baseColorFactor": [0.1, 0.2, 1.0, 0.5], "metallicFactor": 0.0}}
        ],
        "textures": [{"source": 0}],
        "images": [{"uri": "alpha.png"}]
    });
    finish(&b, root, Some("alpha.bin".into()))
}

/// The PBR graph's scene: spheres from smooth metal to rough plastic, a normal-mapped
/// floor, an emissive cube, a sun and a point light, a camera.
fn spheres() -> Vec<u8> {
    let mut b = Buffers::default();
    let ball = sphere(32, 16);
    let mut materials = Vec::new();
    let mut nodes = vec![];
    let mut meshes = vec![];
    for i in 0..4 {
        let metal = if i % 2 == 0 { 1.0 } else { 0.0 };
        let rough = [0.2, 0.3, 0.6, 0.8][i];
        let color = [[0.95, 0.7, 0.3, 1.0], [0.8, 0.1, 0.1, 1.0], [0.9, 0.9, 0.95, 1.0], [0.1, 0.4, 0.8, 1.0]][i];
        materials.push(json!({"name": format!("ball{i}"), "pbrMetallicRoughness": {"baseColorFactor": color, "metallicFactor": metal, "roughnessFactor": rough}}));
        meshes.push(json!({"name": format!("ball{i}"), "primitives": [primitive(&mut b, &ball, false, i)]}));
        nodes.push(json!({"name": format!("ball{i}"), "mesh": i, "translation": [-2.4 + 1.6 * i as f32, 0.7, 0.0], "scale": [0.7, 0.7, 0.7]}));
    }
    // A floor tiled with bumps: the normal map's bumps, the base colour's checks.
    let floor = quad(8.0);
    let floor = (floor.0, floor.1, floor.2.iter().map(|uv| [uv[0] * 4.0, uv[1] * 4.0]).collect(), floor.3);
    let n = 64;
    let bumps = png(n, n, |x, y| {
        let (u, v) = (x as f32 / n as f32 * TAU, y as f32 / n as f32 * TAU);
        let (dx, dy) = (0.6 * u.cos() * v.sin(), 0.6 * u.sin() * v.cos());
        let len = (dx * dx + dy * dy + 1.0).sqrt();
        let e = |c: f32| ((c / len * 0.5 + 0.5) * 255.0).round() as u8;
        [e(-dx), e(-dy), e(1.0), 255]
    });
    let checks = png(n, n, |x, y| if (x / 32 + y / 32) % 2 == 0 { [200, 190, 170, 255] } else { [120, 110, 100, 255] });
    let (bv, cv) = (b.view(&bumps), b.view(&checks));
    materials.push(json!({"name": "floor", "pbrMetallicRoughness": {"baseColorTexture": {"index": 1}, "metallicFactor": 0.0, "roughnessFactor": 0.7}, "normalTexture": {"index": 0, "scale": 1.0}}));
    meshes.push(json!({"name": "floor", "primitives": [primitive(&mut b, &floor, true, 4)]}));
    nodes.push(json!({"name": "floor", "mesh": 4}));
    materials.push(json!({"name": "glow", "emissiveFactor": [1.0, 0.5, 0.1], "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": 2.0}}, "pbrMetallicRoughness": {"baseColorFactor": [0.1, 0.05, 0.0, 1.0], "metallicFactor": 0.0}}));
    meshes.push(json!({"name": "glow", "primitives": [primitive(&mut b, &cube(), false, 5)]}));
    nodes.push(json!({"name": "glow", "mesh": 5, "translation": [0.0, 0.35, 1.6], "scale": [0.5, 0.7, 0.5], "rotation": [0.0, 0.3826834, 0.0, 0.9238795]}));
    // Pitched 20 degrees down.
    let (sin, cos) = ((-10f32).to_radians().sin(), (-10f32).to_radians().cos());
    nodes
        .push(json!({"name": "camera", "translation": [0.0, 2.6, 6.5], "rotation": [sin, 0.0, 0.0, cos], "camera": 0}));
    // The sun shines down -z of its node: turned to come from the upper left, in front.
    nodes.push(json!({"name": "sun", "rotation": [-0.4777144, -0.2310976, -0.1281525, 0.8381984], "extensions": {"KHR_lights_punctual": {"light": 0}}}));
    nodes.push(
        json!({"name": "lamp", "translation": [2.5, 2.0, 2.0], "extensions": {"KHR_lights_punctual": {"light": 1}}}),
    );
    let count = nodes.len();
    let root = json!({
        "scenes": [{"nodes": (0..count).collect::<Vec<_>>()}],
        "nodes": nodes,
        "meshes": meshes,
        "materials": materials,
        "textures": [{"source": 0}, {"source": 1}],
        "images": [{"bufferView": bv, "mimeType": "image/png"}, {"bufferView": cv, "mimeType": "image/png"}],
        "cameras": [{"type": "perspective", "perspective": {"yfov": 0.75, "znear": 0.1, "zfar": 60.0}}],
        "extensionsUsed": ["KHR_lights_punctual", "KHR_materials_emissive_strength"],
        "extensions": {"KHR_lights_punctual": {"lights": [
            {"type": "directional", "color": [1.0, 0.96, 0.9], "intensity": 3.0},
            {"type": "point", "color": [1.0, 0.7, 0.4], "intensity": 6.0}
        ]}}
    });
    glb(&finish(&b, root, None), &b.bin)
}

/// A buoy that floats with its origin at the waterline: a magenta ball of radius 0.6 centred
/// 0.15 above the origin (a unit sphere under a node's scale), and a pale mast from its top.
/// Magenta, a colour nothing in the pool has, so that tests find it by its pixels.
fn buoy() -> Vec<u8> {
    let mut b = Buffers::default();
    let (ball, mast) = (primitive(&mut b, &sphere(24, 12), false, 0), primitive(&mut b, &cube(), false, 1));
    let root = json!({
        "scenes": [{"nodes": [0]}],
        "nodes": [
            {"name": "buoy", "translation": [0.0, 0.15, 0.0], "children": [1, 2]},
            {"name": "ball", "mesh": 0, "scale": [0.6, 0.6, 0.6]},
            {"name": "mast", "mesh": 1, "translation": [0.0, 0.95, 0.0], "scale": [0.1, 0.8, 0.1]}
        ],
        "meshes": [{"name": "ball", "primitives": [ball]}, {"name": "mast", "primitives": [mast]}],
        "materials": [
            {"name": "magenta", "pbrMetallicRoughness": {"baseColorFactor": [0.9, 0.02, 0.7, 1.0], "metallicFactor": 0.0, "roughnessFactor": 0.5}},
            {"name": "mast", "pbrMetallicRoughness": {"baseColorFactor": [0.85, 0.85, 0.8, 1.0], "metallicFactor": 0.0, "roughnessFactor": 0.7}}
        ]
    });
    glb(&finish(&b, root, None), &b.bin)
}

/// A quad whose material samples its base colour with `TEXCOORD_1`, which the mesh lacks: a
/// file that loads, but that no pipeline reading `Uv1` can draw.
fn needs_uv1() -> Value {
    let mut b = Buffers::default();
    let prim = primitive(&mut b, &quad(2.0), false, 0);
    let image = format!("data:image/png;base64,{}", base64(&png(2, 2, |_, _| [255, 255, 255, 255])));
    let root = json!({
        "scenes": [{"nodes": [0]}],
        "nodes": [{"name": "quad", "mesh": 0}],
        "meshes": [{"primitives": [prim]}],
        "materials": [{"name": "second_set", "pbrMetallicRoughness": {"baseColorTexture": {"index": 0, "texCoord": 1}}}],
        "textures": [{"source": 0}],
        "images": [{"uri": image}]
    });
    let uri = format!("data:application/octet-stream;base64,{}", base64(&b.bin));
    finish(&b, root, Some(uri))
}

/// Animated nodes (one animation, period 2 s): `carrier` moves linearly through (-1, 0, 0),
/// (1, 0, 0) and (0, 1, 0) at 0, 1 and 2 s, carrying its child `box` (a red cube of edge 0.5,
/// 0.5 above it); `slider` moves by a cubic spline with zero tangents from the origin to
/// (1, 0, 0) over 1 s, and `stepper` jumps from (0, -1, 0) to (0, -2, 0) at 1 s; a weights
/// channel (skipped with a warning). An orthographic camera (xmag = ymag = 3) at (0, 0, 10)
/// looks down -z. `bad_times` writes the carrier's key times out of order.
fn animated(bad_times: bool) -> Value {
    let mut b = Buffers::default();
    let prim = primitive(&mut b, &cube(), false, 0);
    let times = if bad_times { [[0.0], [1.5], [1.0]] } else { [[0.0], [1.0], [2.0]] };
    let t3 = b.floats(&times, true);
    let carrier = b.floats(&[[-1.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]], false);
    let t2 = b.floats(&[[0.0], [1.0]], true);
    // CUBICSPLINE: in-tangent, value, out-tangent per key.
    let zero = [0.0, 0.0, 0.0];
    let slider = b.floats(&[zero, zero, zero, zero, [1.0, 0.0, 0.0], zero], false);
    let stepper = b.floats(&[[0.0, -1.0, 0.0], [0.0, -2.0, 0.0]], false);
    let weights = b.floats(&[[0.0], [1.0]], false);
    let root = json!({
        "scene": 0,
        "scenes": [{"nodes": [0, 2, 3, 4]}],
        "nodes": [
            {"name": "carrier", "translation": [-1.0, 0.0, 0.0], "children": [1]},
            {"name": "box", "translation": [0.0, 0.5, 0.0], "scale": [0.5, 0.5, 0.5], "mesh": 0},
            {"name": "slider"},
            {"name": "stepper", "translation": [0.0, -1.0, 0.0]},
            {"name": "eye", "translation": [0.0, 0.0, 10.0], "camera": 0}
        ],
        "meshes": [{"name": "cube", "primitives": [prim]}],
        "materials": [{"name": "red", "pbrMetallicRoughness": {"baseColorFactor": [1.0, 0.0, 0.0, 1.0], "metallicFactor": 0.0}}],
        "cameras": [{"type": "orthographic", "orthographic": {"xmag": 3.0, "ymag": 3.0, "znear": 0.1, "zfar": 20.0}}],
        "animations": [{
            "name": "move",
            "samplers": [
                {"input": t3, "output": carrier, "interpolation": "LINEAR"},
                {"input": t2, "output": slider, "interpolation": "CUBICSPLINE"},
                {"input": t2, "output": stepper, "interpolation": "STEP"},
                {"input": t2, "output": weights}
            ],
            "channels": [
                {"sampler": 0, "target": {"node": 0, "path": "translation"}},
                {"sampler": 1, "target": {"node": 2, "path": "translation"}},
                {"sampler": 2, "target": {"node": 3, "path": "translation"}},
                {"sampler": 3, "target": {"node": 1, "path": "weights"}}
            ]
        }]
    });
    let uri = format!("data:application/octet-stream;base64,{}", base64(&b.bin));
    finish(&b, root, Some(uri))
}

/// Broken animations for `tests/bad/`.
fn bad_animations(dir: &Path, good: &Value) {
    let mut v = good.clone();
    // The carrier's three times with the slider's six values.
    v["animations"][0]["samplers"][0]["output"] = good["animations"][0]["samplers"][1]["output"].clone();
    write(&dir.join("gltf_animation_counts.gltf"), &pretty(&v));
    let mut v = good.clone();
    v["animations"][0]["channels"][1]["sampler"] = json!(7);
    write(&dir.join("gltf_animation_sampler.gltf"), &pretty(&v));
    write(&dir.join("gltf_animation_times.gltf"), &pretty(&animated(true)));
}

/// Broken files for `tests/bad/`, each derived from a good one by one change.
fn bad(dir: &Path, good: &Value) {
    let text = String::from_utf8(pretty(good)).unwrap();
    // Cut in the middle of the JSON, inside the node list.
    let cut = text.find("\"arm\"").unwrap();
    write(&dir.join("gltf_truncated.gltf"), &text.as_bytes()[..cut]);
    let mut v = good.clone();
    v["meshes"][0]["primitives"][0]["attributes"]["NORMAL"] = json!(9);
    write(&dir.join("gltf_bad_index.gltf"), &pretty(&v));
    let mut v = good.clone();
    v["buffers"][0]["byteLength"] = json!(v["buffers"][0]["byteLength"].as_u64().unwrap() + 64);
    write(&dir.join("gltf_short_buffer.gltf"), &pretty(&v));
    let mut v = good.clone();
    v["accessors"][0]["count"] = json!(4000);
    write(&dir.join("gltf_accessor_past_view.gltf"), &pretty(&v));
    let mut v = good.clone();
    v["extensionsRequired"] = json!(["KHR_draco_mesh_compression"]);
    v["extensionsUsed"] = json!(["KHR_lights_punctual", "KHR_draco_mesh_compression"]);
    write(&dir.join("gltf_required_extension.gltf"), &pretty(&v));
    let mut v = good.clone();
    v["images"] = json!([{"uri": format!("data:image/png;base64,{}", base64(b"\x89PNG\r\n\x1a\n not really"))}]);
    v["textures"] = json!([{"source": 0}]);
    v["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"] = json!({"index": 0});
    write(&dir.join("gltf_bad_image.gltf"), &pretty(&v));
    let mut v = good.clone();
    v["meshes"][0]["primitives"][0]["attributes"]["NORMAL"] =
        v["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"].clone();
    write(&dir.join("gltf_wrong_accessor_type.gltf"), &pretty(&v));
    // Found by the robustness test: the `gltf` crate's own validation indexed with it.
    let mut v = good.clone();
    v["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = json!(99);
    write(&dir.join("gltf_position_out_of_range.gltf"), &pretty(&v));
    let mut v = good.clone();
    v["nodes"][1]["children"] = json!([0]);
    write(&dir.join("gltf_cyclic_nodes.gltf"), &pretty(&v));
}

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let tests = root.join("tests/gltf");
    let h = hierarchy();
    write(&tests.join("hierarchy.gltf"), &pretty(&h));
    let quad = normal_quad();
    write(&tests.join("normal_quad.glb"), &quad);
    let a = alpha(&tests);
    write(&tests.join("alpha.gltf"), &pretty(&a));
    write(&tests.join("needs_uv1.gltf"), &pretty(&needs_uv1()));
    let anim = animated(false);
    write(&tests.join("animated.gltf"), &pretty(&anim));
    write(&root.join("assets/models/spheres.glb"), &spheres());
    write(&root.join("assets/models/buoy.glb"), &buoy());
    let bad_dir = root.join("tests/bad");
    bad(&bad_dir, &h);
    bad_animations(&bad_dir, &anim);
    write(&bad_dir.join("gltf_truncated.glb"), &quad[..quad.len() - 100]);
    content_models::write_all(root, &|p, b| write(p, b), &pretty);
}
