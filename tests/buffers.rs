//! Buffers: scheduling with textures, memory reuse against the brute-force optimum, the
//! framework's struct sizes against naga, and compute passes that fill, read and write
//! buffers on the device, checked by the values read back; the scene's lights as a pass sees
//! them, at two times.

mod common;

// One test binary for buffers: copies with buffer ends, and history and kept buffers.
#[path = "buffers/copies.rs"]
mod copies;
#[path = "buffers/history.rs"]
mod history;

use tidegraph::buffers::{plan_buffer_memory, BufferNode};
use tidegraph::layouts::{BATCH_BYTES, INSTANCE_BYTES, LIGHT_BYTES};
use tidegraph::plan::Lifetime;

/// The particle graph of tests/bad/ (valid as written there), with edits.
fn particles(edits: &[(&str, &str)]) -> common::TempGraph {
    let mut text = std::fs::read_to_string(common::repo().join("tests/bad/buffer_zero_size.ron")).unwrap();
    text = text.replace("size: Bytes(0)", "size: Struct(\"Particle\", 64)");
    for (from, to) in edits {
        assert!(text.contains(from), "`{from}` is not in the graph");
        text = text.replace(from, to);
    }
    let text = text.replace("\"buffer_", "\"{repo}/tests/bad/buffer_");
    common::temp_files(&[("particles.ron", &text)])
}

#[test]
fn framework_structs_have_the_sizes_the_renderer_writes() {
    let s = tidegraph::shader::ShaderInfo::load(&common::repo().join("shaders/cull.wgsl")).unwrap();
    assert_eq!(s.structs["TgInstance"], INSTANCE_BYTES as u32);
    assert_eq!(s.structs["TgBatch"], BATCH_BYTES as u32);
    assert_eq!(s.structs["TgLight"], LIGHT_BYTES as u32);
}

#[test]
fn a_reader_follows_the_writer_whatever_the_names() {
    // `a_step` sorts before `fill` by name, the scheduler's tie-break.
    let g = particles(&[("name: \"step\",\n            pipeline", "name: \"a_step\",\n            pipeline")]);
    let c = common::compile(&g.path, None);
    let order: Vec<&str> = c.plan.order.iter().map(|&p| c.graph.desc.passes[p].name()).collect();
    assert_eq!(order, ["fill", "a_step"]);
    let particles = c.graph.buffers.get("particles").copied().unwrap();
    assert_eq!(c.plan.buffer_lifetimes[particles], Some(Lifetime { first: 0, last: 1 }));
}

#[test]
fn two_read_write_passes_must_be_ordered() {
    // A second pass writes `moved` too, and nothing orders it against `step`.
    let second = r#"Compute(
            name: "again",
            pipeline: "fill",
            inputs: [StorageBufferReadWrite(binding: 0, buffer: "moved")],
            dispatch: Fixed(1, 1, 1),
        ),
        Compute(
            name: "step","#;
    let g = particles(&[("Compute(\n            name: \"step\",", second)]);
    let e = tidegraph::compile(&g.path, None).map(|_| ()).unwrap_err().to_string();
    assert!(e.contains("error[E0302]") && e.contains("`again`") && e.contains("`step`"), "{e}");
    let ordered = second.replace(
        "dispatch: Fixed(1, 1, 1),\n        ),",
        "dispatch: Fixed(1, 1, 1),\n            after: [\"step\"],\n        ),",
    );
    let g = particles(&[("Compute(\n            name: \"step\",", &ordered)]);
    let c = common::compile(&g.path, None);
    let order: Vec<&str> = c.plan.order.iter().map(|&p| c.graph.desc.passes[p].name()).collect();
    assert_eq!(order, ["fill", "step"]);
    // Ordered, it is culled as a texture's writer would be: nothing reads what it writes.
    let again = c.graph.passes.get("again").copied().unwrap();
    assert_eq!(c.plan.culled, [again]);
}

/// The least bytes any assignment of buffers to slots reaches: every partition into groups
/// of pairwise disjoint lifetimes, each group costing its largest buffer.
fn optimum(nodes: &[BufferNode]) -> u64 {
    fn go(nodes: &[BufferNode], i: usize, groups: &mut Vec<Vec<usize>>, best: &mut u64) {
        let cost: u64 = groups.iter().map(|g| g.iter().map(|&b| nodes[b].bytes).max().unwrap_or(0)).sum();
        if cost >= *best {
            return;
        }
        if i == nodes.len() {
            *best = cost;
            return;
        }
        let li = nodes[i].lifetime.unwrap();
        for g in 0..groups.len() {
            if groups[g].iter().all(|&b| !nodes[b].lifetime.unwrap().overlaps(&li)) {
                groups[g].push(i);
                go(nodes, i + 1, groups, best);
                groups[g].pop();
            }
        }
        groups.push(vec![i]);
        go(nodes, i + 1, groups, best);
        groups.pop();
    }
    let mut best = u64::MAX;
    go(nodes, 0, &mut Vec::new(), &mut best);
    best
}

#[test]
fn buffer_reuse_is_within_a_bound_of_the_brute_force_optimum() {
    // A small deterministic generator: lifetimes over 8 positions, sizes of 1 to 16 units.
    let mut state = 0x2545_f491_4f6c_dd1du64;
    let mut next = |n: u64| {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        state % n
    };
    let (mut worst, mut exact, cases) = (1.0f64, 0, 400);
    for _ in 0..cases {
        let count = 2 + next(6) as usize;
        let nodes: Vec<BufferNode> = (0..count)
            .map(|_| {
                let first = next(8) as usize;
                let last = first + next(8 - first as u64) as usize;
                BufferNode { bytes: 256 * (1 + next(16)), lifetime: Some(Lifetime { first, last }), shareable: true }
            })
            .collect();
        let planned = plan_buffer_memory(&nodes, true);
        // Slots never hold two buffers alive at once, and are as large as their largest.
        for (s, &bytes) in planned.slot_bytes.iter().enumerate() {
            let members: Vec<usize> = (0..count).filter(|&b| planned.slot_of[b] == Some(s)).collect();
            assert_eq!(bytes, members.iter().map(|&b| nodes[b].bytes).max().unwrap());
            for (i, &a) in members.iter().enumerate() {
                for &b in &members[i + 1..] {
                    assert!(!nodes[a].lifetime.unwrap().overlaps(&nodes[b].lifetime.unwrap()));
                }
            }
        }
        let best = optimum(&nodes);
        assert!(planned.planned_bytes >= best);
        exact += usize::from(planned.planned_bytes == best);
        worst = worst.max(planned.planned_bytes as f64 / best as f64);
    }
    eprintln!("buffer reuse: optimal in {exact} of {cases} cases, at worst {worst:.3} times the optimum");
    // The figures docs/architecture.md quotes.
    assert!(worst <= 1.5, "first fit, largest first, reached {worst:.3} times the optimum");
    assert!(exact * 10 >= cases * 8, "optimal in only {exact} of {cases} cases");
}

#[test]
fn persistent_buffers_and_buffers_in_use_keep_their_own_memory() {
    let life = |first, last| Some(Lifetime { first, last });
    let nodes = [
        BufferNode { bytes: 64, lifetime: life(0, 0), shareable: true },
        BufferNode { bytes: 32, lifetime: life(1, 1), shareable: true },
        BufferNode { bytes: 32, lifetime: life(1, 2), shareable: false },
        BufferNode { bytes: 16, lifetime: None, shareable: true },
    ];
    let m = plan_buffer_memory(&nodes, true);
    assert_eq!(m.slot_of[0], m.slot_of[1], "disjoint transient buffers share");
    assert_ne!(m.slot_of[2], m.slot_of[0], "a persistent buffer shares with none");
    assert_eq!(m.slot_of[3], None, "an unused buffer is not allocated");
    assert_eq!((m.planned_bytes, m.naive_bytes), (96, 128));
    let none = plan_buffer_memory(&nodes, false);
    assert_eq!(none.planned_bytes, 128);
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn compute_passes_fill_read_and_write_buffers() {
    let ctx = gpu_or_skip!();
    let g = particles(&[]);
    let (r, img) = common::render(ctx, &g.path, None, (8, 8), 0.0);
    // `fill` puts particle i at x = i; `step` paints texel i with red i / 64.
    for (x, y, p) in img.enumerate_pixels() {
        let i = y * 8 + x;
        let want = (i as f32 / 64.0 * 255.0).round() as i32;
        assert!((i32::from(p[0]) - want).abs() <= 1, "texel {i}: red {} instead of {want}", p[0]);
    }
    // `step` moved each particle by its velocity (0, 1, 0) times dt, 0.5 from the settings file.
    let moved = r.read_buffer(&ctx.device, &ctx.queue, "moved").unwrap().unwrap();
    let floats: &[f32] = bytemuck::cast_slice(&moved);
    assert_eq!(floats.len(), 64 * 8);
    for i in 0..64 {
        let p = &floats[i * 8..i * 8 + 8];
        assert_eq!(p[..4], [i as f32, 0.5, 0.0, 1.0], "particle {i}");
        assert_eq!(p[4..], [0.0, 1.0, 0.0, 0.0], "particle {i}");
    }
    assert!(r.read_buffer(&ctx.device, &ctx.queue, "nothing").unwrap().is_none());
}

/// Light `l` of `tests/graphs/buffers/lights_scene.ron` at `time`, mirrored across its plane
/// y = 0.5, as a `TgLight`'s 16 floats: computed here from the scene file's numbers.
fn mirrored_light(l: usize, time: f32) -> [f32; 16] {
    let mirror = |v: [f32; 3], point: bool| [v[0], if point { 1.0 - v[1] } else { -v[1] }, v[2]];
    let unit = |v: [f32; 3]| {
        let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        [v[0] / n, v[1] / n, v[2] / n]
    };
    match l {
        // The direction towards the light, w 0; colour times intensity.
        0 => {
            let d = mirror(unit([-0.3, -0.8, 0.5]), false);
            [-d[0], -d[1], -d[2], 0.0, 2.0, 1.0, 0.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
        }
        // Linear from (1, 2, 3) at 0 s to (3, 2, -1) at 2 s; range in colour's w.
        1 => {
            let f = time / 2.0;
            let p = mirror([1.0 + 2.0 * f, 2.0, 3.0 - 4.0 * f], true);
            [p[0], p[1], p[2], 1.0, 0.3, 0.6, 0.9, 7.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
        }
        _ => {
            let p = mirror([0.0, 3.0, -1.0], true);
            let d = mirror(unit([0.0, -1.0, 0.5]), false);
            let (inner, outer) = (20f32.to_radians().cos(), 30f32.to_radians().cos());
            [p[0], p[1], p[2], 1.0, 1.0, 1.0, 1.0, 8.0, d[0], d[1], d[2], 1.0, inner, outer, 0.0, 0.0]
        }
    }
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn scene_lights_are_the_frames_lights_after_the_passs_transform_at_each_time() {
    let ctx = gpu_or_skip!();
    let c = common::compile(&common::repo().join("tests/graphs/buffers/lights.ron"), None);
    let mut r = tidegraph::gpu::Renderer::new(&ctx.device, &ctx.queue, c, (1, 1)).unwrap();
    for time in [0.5, 1.5] {
        tidegraph::headless::render_frame(ctx, &mut r, &tidegraph::Frame { time, camera: None }).unwrap();
        let bytes = r.read_buffer(&ctx.device, &ctx.queue, "grabbed").unwrap().unwrap();
        let got: &[f32] = bytemuck::cast_slice(&bytes);
        // `SceneLights` first, then `TgFrame.lights`: both must be the lights at this time.
        for (copy, what) in ["SceneLights", "TgFrame.lights"].iter().enumerate() {
            for l in 0..3 {
                let at = (copy * 3 + l) * 16;
                let want = mirrored_light(l, time);
                let close = got[at..at + 16].iter().zip(&want).all(|(a, b)| (a - b).abs() < 1e-5);
                assert!(close, "{what} light {l} at {time} s: {:?}, want {want:?}", &got[at..at + 16]);
            }
        }
    }
}
