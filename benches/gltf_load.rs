//! glTF loading: time per million triangles and per 100 MB of decoded textures, against the
//! `gltf` crate's own `import` plus the same upload. `cargo bench --bench gltf_load`.
//!
//! The files are generated here into a temporary folder: a `.glb` grid of one million
//! triangles (positions, normals, uv0, tangents, u32 indices; and a variant without tangents,
//! which tidegraph generates with MikkTSpace), and a `.glb` of four 2560x2560 PNGs (100 MB
//! decoded). "Upload" is the same for both sides: vertex and index buffers, or RGBA8
//! textures, created on the adapter and waited for.

use std::path::{Path, PathBuf};
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use serde_json::json;
use tidegraph::GpuContext;
use wgpu::util::DeviceExt;

// The glTF writer the asset generators use.
#[path = "../examples/gltf_writer/mod.rs"]
mod gltf_writer;

use gltf_writer::{glb, png, Buffers};

/// Quads per edge: 707^2 * 2 = 999,698 triangles.
const EDGE: usize = 707;
const IMAGE: u32 = 2560;
const IMAGES: usize = 4;

fn grid_file(dir: &Path, tangents: bool) -> PathBuf {
    let n = EDGE + 1;
    let mut pos = Vec::with_capacity(n * n * 12);
    let mut nrm = Vec::with_capacity(n * n * 12);
    let mut uv = Vec::with_capacity(n * n * 8);
    let mut tan = Vec::with_capacity(n * n * 16);
    for j in 0..n {
        for i in 0..n {
            let (u, v) = (i as f32 / EDGE as f32, j as f32 / EDGE as f32);
            for f in [u - 0.5, 0.0, v - 0.5] {
                pos.extend_from_slice(&f.to_le_bytes());
            }
            for f in [0.0f32, 1.0, 0.0] {
                nrm.extend_from_slice(&f.to_le_bytes());
            }
            for f in [u, v] {
                uv.extend_from_slice(&f.to_le_bytes());
            }
            for f in [1.0f32, 0.0, 0.0, -1.0] {
                tan.extend_from_slice(&f.to_le_bytes());
            }
        }
    }
    let mut idx = Vec::with_capacity(EDGE * EDGE * 24);
    for j in 0..EDGE {
        for i in 0..EDGE {
            let a = (j * n + i) as u32;
            for k in [a, a + n as u32, a + 1, a + 1, a + n as u32, a + n as u32 + 1] {
                idx.extend_from_slice(&k.to_le_bytes());
            }
        }
    }
    let mut b = Buffers::default();
    let vp = b.view(&pos);
    let vn = b.view(&nrm);
    let vu = b.view(&uv);
    let vi = b.view(&idx);
    let mut accessors = vec![
        json!({"bufferView": vp, "componentType": 5126, "count": n * n, "type": "VEC3", "min": [-0.5, 0.0, -0.5], "max": [0.5, 0.0, 0.5]}),
        json!({"bufferView": vn, "componentType": 5126, "count": n * n, "type": "VEC3"}),
        json!({"bufferView": vu, "componentType": 5126, "count": n * n, "type": "VEC2"}),
        json!({"bufferView": vi, "componentType": 5125, "count": EDGE * EDGE * 6, "type": "SCALAR"}),
    ];
    let mut attributes = json!({"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2});
    if tangents {
        let vt = b.view(&tan);
        accessors.push(json!({"bufferView": vt, "componentType": 5126, "count": n * n, "type": "VEC4"}));
        attributes["TANGENT"] = json!(4);
    }
    let root = json!({
        "asset": {"version": "2.0"},
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": attributes, "indices": 3}]}],
        "buffers": [{"byteLength": b.bin.len()}],
        "bufferViews": b.views,
        "accessors": accessors,
    });
    let path = dir.join(if tangents { "grid.glb" } else { "grid_no_tangents.glb" });
    std::fs::write(&path, glb(&root, &b.bin)).unwrap();
    path
}

fn texture_file(dir: &Path) -> PathBuf {
    let mut b = Buffers::default();
    let mut images = Vec::new();
    for k in 0..IMAGES as u32 {
        // Smooth colour with some texture-like detail, so it compresses as photographs do not
        // and as most baked textures do.
        let image = png(IMAGE, IMAGE, |x, y| {
            let h = (x.wrapping_mul(2_654_435_761) ^ y.wrapping_mul(40_503) ^ k) >> 28;
            [(x / 10) as u8, (y / 10) as u8, (128 + h * 8) as u8, 255]
        });
        let v = b.view(&image);
        images.push(json!({"bufferView": v, "mimeType": "image/png"}));
    }
    let root = json!({
        "asset": {"version": "2.0"},
        "images": images,
        "buffers": [{"byteLength": b.bin.len()}],
        "bufferViews": b.views,
    });
    let path = dir.join("textures.glb");
    std::fs::write(&path, glb(&root, &b.bin)).unwrap();
    path
}

fn upload_mesh(ctx: &GpuContext, buffers: &[&[u8]], indices: &[u8]) {
    let mut keep = Vec::new();
    for b in buffers {
        keep.push(ctx.device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: None,
            contents: b,
            usage: wgpu::BufferUsages::VERTEX,
        }));
    }
    keep.push(ctx.device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: None,
        contents: indices,
        usage: wgpu::BufferUsages::INDEX,
    }));
    ctx.queue.submit([]);
    let _ = ctx.device.poll(wgpu::PollType::wait_indefinitely());
}

fn upload_image(ctx: &GpuContext, rgba: &[u8], w: u32, h: u32) -> wgpu::Texture {
    ctx.device.create_texture_with_data(
        &ctx.queue,
        &wgpu::TextureDescriptor {
            label: None,
            size: wgpu::Extent3d { width: w, height: h, depth_or_array_layers: 1 },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: wgpu::TextureFormat::Rgba8UnormSrgb,
            usage: wgpu::TextureUsages::TEXTURE_BINDING,
            view_formats: &[],
        },
        wgpu::util::TextureDataOrder::LayerMajor,
        rgba,
    )
}

fn wait(ctx: &GpuContext) {
    ctx.queue.submit([]);
    let _ = ctx.device.poll(wgpu::PollType::wait_indefinitely());
}

/// tidegraph: load (checks, flat normals or tangents where missing) and upload the streams a
/// renderer uploads: interleaved position, normal and uv0, tangents, uv1 (uv0 where the file
/// has none), colours (white where it has none), indices.
fn tidegraph_mesh(ctx: &GpuContext, path: &Path) {
    let m = tidegraph::gltf::load_model(path).unwrap();
    for mesh in &m.meshes {
        let n = mesh.vertices.len();
        let uv0: Vec<[f32; 2]>;
        let uv1: &[[f32; 2]] = if mesh.uv1.len() == n {
            &mesh.uv1
        } else {
            uv0 = mesh.vertices.iter().map(|v| v.uv).collect();
            &uv0
        };
        let white = vec![[1.0f32; 4]; if mesh.colors.len() == n { 0 } else { n }];
        let colors: &[[f32; 4]] = if mesh.colors.len() == n { &mesh.colors } else { &white };
        upload_mesh(
            ctx,
            &[
                bytemuck::cast_slice(&mesh.vertices),
                bytemuck::cast_slice(&mesh.tangents),
                bytemuck::cast_slice(uv1),
                bytemuck::cast_slice(colors),
            ],
            bytemuck::cast_slice(&mesh.indices),
        );
    }
}

/// The `gltf` crate's own import, its reader for the same attributes, and their upload.
fn gltf_crate_mesh(ctx: &GpuContext, path: &Path) {
    let (doc, buffers, _) = gltf::import(path).unwrap();
    for mesh in doc.meshes() {
        for prim in mesh.primitives() {
            let r = prim.reader(|b| Some(&buffers[b.index()]));
            let pos: Vec<[f32; 3]> = r.read_positions().unwrap().collect();
            let nrm: Vec<[f32; 3]> = r.read_normals().unwrap().collect();
            let uv: Vec<[f32; 2]> = r.read_tex_coords(0).unwrap().into_f32().collect();
            let tan: Vec<[f32; 4]> = r.read_tangents().map(|t| t.collect()).unwrap_or_default();
            let idx: Vec<u32> = r.read_indices().unwrap().into_u32().collect();
            upload_mesh(
                ctx,
                &[
                    bytemuck::cast_slice(&pos),
                    bytemuck::cast_slice(&nrm),
                    bytemuck::cast_slice(&uv),
                    bytemuck::cast_slice(&tan),
                ],
                bytemuck::cast_slice(&idx),
            );
        }
    }
}

fn tidegraph_textures(ctx: &GpuContext, path: &Path) {
    let m = tidegraph::gltf::load_model(path).unwrap();
    for (_, img) in &m.images {
        let rgba = img.to_rgba8();
        upload_image(ctx, &rgba, rgba.width(), rgba.height());
    }
    wait(ctx);
}

fn gltf_crate_textures(ctx: &GpuContext, path: &Path) {
    let (_, _, images) = gltf::import(path).unwrap();
    for img in &images {
        upload_image(ctx, &img.pixels, img.width, img.height);
    }
    wait(ctx);
}

fn bench(c: &mut Criterion) {
    let ctx = GpuContext::headless().expect("a GPU adapter (lavapipe will do)");
    let dir = tempfile::tempdir().unwrap();
    let grid = grid_file(dir.path(), true);
    let bare = grid_file(dir.path(), false);
    let textures = texture_file(dir.path());

    let mut g = c.benchmark_group("gltf_mesh_1M_triangles");
    g.sample_size(10).measurement_time(Duration::from_secs(20));
    g.throughput(Throughput::Elements((EDGE * EDGE * 2) as u64));
    g.bench_function("tidegraph_load_upload", |b| b.iter(|| tidegraph_mesh(&ctx, &grid)));
    g.bench_function("gltf_import_upload", |b| b.iter(|| gltf_crate_mesh(&ctx, &grid)));
    g.bench_function("tidegraph_load_upload_mikktspace", |b| b.iter(|| tidegraph_mesh(&ctx, &bare)));
    g.finish();

    let mut g = c.benchmark_group("gltf_textures_100MB");
    g.sample_size(10).measurement_time(Duration::from_secs(20));
    g.throughput(Throughput::Bytes(u64::from(IMAGE) * u64::from(IMAGE) * 4 * IMAGES as u64));
    g.bench_function("tidegraph_load_upload", |b| b.iter(|| tidegraph_textures(&ctx, &textures)));
    g.bench_function("gltf_import_upload", |b| b.iter(|| gltf_crate_textures(&ctx, &textures)));
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
