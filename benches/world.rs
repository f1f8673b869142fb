//! The world's costs on the CPU, measured side by side in one run (interleaved, medians):
//! moving objects from code against writing the bytes it uploads with one
//! `queue.write_buffer`, and adding and removing objects of a large world, per frame.
//! `cargo bench --bench world` (`-- quick` for fewer rounds).

use std::time::{Duration, Instant};

use glam::{Mat4, Vec3};
use tidegraph::gpu::{GpuContext, RenderOptions, Renderer};
use tidegraph::world::ObjectSpec;
use tidegraph::Frame;

fn median(mut v: Vec<Duration>) -> Duration {
    v.sort();
    v[v.len() / 2]
}

fn repo() -> std::path::PathBuf {
    std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A renderer of `graph` with `n` boats of the scene's first mesh and material added.
fn boats(ctx: &GpuContext, graph: &str, n: usize) -> (Renderer, Vec<tidegraph::world::ObjectId>) {
    let c = tidegraph::compile(&repo().join(graph), None).unwrap_or_else(|e| panic!("{e}"));
    let mut r = Renderer::with_options(&ctx.device, &ctx.queue, c, (64, 64), RenderOptions::default()).unwrap();
    let w = r.world_mut();
    let mesh = w.scene().objects.iter().find(|o| o.tags.iter().any(|t| t == "solid")).map(|o| o.mesh).unwrap_or(0);
    let (mesh, material) = (
        w.mesh_named(&w.scene().meshes[mesh].name.clone()).unwrap(),
        w.material_named(&w.scene().materials[0].name.clone()).unwrap(),
    );
    let ids = (0..n)
        .map(|i| w.add_object(ObjectSpec::new(mesh, material).at(place(i, 0.0)).tagged(["solid"])).unwrap())
        .collect();
    r.sync(&ctx.queue).unwrap();
    (r, ids)
}

fn place(i: usize, t: f32) -> Mat4 {
    let (x, z) = ((i % 100) as f32 * 0.3 - 15.0, (i / 100) as f32 * 0.3 - 15.0);
    Mat4::from_translation(Vec3::new(x, (t + i as f32 * 0.1).sin() * 0.2, z)) * Mat4::from_scale(Vec3::splat(0.1))
}

/// Moving every boat, with the sync that uploads it, against one `write_buffer` of as many
/// bytes as the sync uploaded, alternating.
fn moves(ctx: &GpuContext, graph: &str, n: usize, rounds: usize) {
    let (mut r, ids) = boats(ctx, graph, n);
    let probe = ctx.device.create_buffer(&wgpu::BufferDescriptor {
        label: None,
        size: 64 << 20,
        usage: wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    let (mut ours, mut floor, mut synced) = (Vec::new(), Vec::new(), Vec::new());
    let mut bytes = 0;
    for round in 0..rounds {
        let t = round as f32 * 0.1;
        let start = Instant::now();
        for (i, &id) in ids.iter().enumerate() {
            r.world_mut().set_transform(id, place(i, t)).unwrap();
        }
        let sync = Instant::now();
        r.sync(&ctx.queue).unwrap();
        synced.push(sync.elapsed());
        ours.push(start.elapsed());
        bytes = r.last_sync_bytes();
        ctx.queue.submit([]);
        let data = vec![round as u8; bytes];
        let start = Instant::now();
        ctx.queue.write_buffer(&probe, 0, &data);
        floor.push(start.elapsed());
        ctx.queue.submit([]);
        ctx.device.poll(wgpu::PollType::wait_indefinitely()).unwrap();
    }
    let (a, b, c) = (median(ours), median(floor), median(synced));
    println!(
        "move {n} objects ({graph}): {:.3} ms (of which the sync {:.3} ms); one write_buffer of the same {bytes} \
         bytes: {:.3} ms; ratio {:.2}",
        a.as_secs_f64() * 1e3,
        c.as_secs_f64() * 1e3,
        b.as_secs_f64() * 1e3,
        a.as_secs_f64() / b.as_secs_f64()
    );
}

/// Removing and adding `churn` objects a frame on a world of `n`, with the sync and the
/// frame's recording.
fn churn(ctx: &GpuContext, graph: &str, n: usize, churn: usize, rounds: usize) {
    let (mut r, mut ids) = boats(ctx, graph, n);
    let (mesh, material) = {
        let o = r.world().object(ids[0]).unwrap();
        let w = r.world();
        (
            w.mesh_named(&w.scene().meshes[o.mesh].name).unwrap(),
            w.material_named(&w.scene().materials[o.material].name).unwrap(),
        )
    };
    let mut times = Vec::new();
    for round in 0..rounds {
        let start = Instant::now();
        for k in 0..churn {
            let i = (round * churn + k * 97) % ids.len();
            r.world_mut().remove_object(ids[i]).unwrap();
            ids[i] =
                r.world_mut().add_object(ObjectSpec::new(mesh, material).at(place(i, 1.0)).tagged(["solid"])).unwrap();
        }
        let mut encoder = ctx.device.create_command_encoder(&Default::default());
        r.render(&ctx.queue, &mut encoder, &Frame::default(), None);
        times.push(start.elapsed());
        ctx.queue.submit([encoder.finish()]);
        ctx.device.poll(wgpu::PollType::wait_indefinitely()).unwrap();
    }
    println!(
        "add and remove {churn} of {n} objects a frame ({graph}), with the frame's recording: {:.3} ms of CPU",
        median(times).as_secs_f64() * 1e3
    );
}

fn main() {
    let quick = std::env::args().any(|a| a == "quick" || a == "--test");
    let ctx = GpuContext::headless().expect("an adapter");
    println!("adapter: {}", ctx.describe());
    // `moves` or `churn` alone, where named.
    let only: Vec<String> = std::env::args().skip(1).filter(|a| a == "moves" || a == "churn").collect();
    let runs = |what: &str| only.is_empty() || only.iter().any(|a| a == what);
    let rounds = if quick { 3 } else { 15 };
    if runs("moves") {
        moves(&ctx, "graphs/gpu_culling.ron", 10_000, rounds);
        moves(&ctx, "graphs/water.ron", if quick { 1_000 } else { 10_000 }, rounds);
    }
    if runs("churn") {
        churn(&ctx, "graphs/gpu_culling.ron", if quick { 10_000 } else { 100_000 }, 1_000, rounds.min(5));
    }
}
