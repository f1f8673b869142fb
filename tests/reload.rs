//! Hot reload, headless: through the library (`LiveGraph`, `Watcher`) and through
//! `render --watch`, against a copy of the shipped files in a temporary directory.

mod common;

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use tidegraph::gpu::RenderOptions;
use tidegraph::headless::render_frame;
use tidegraph::reload::{LiveGraph, ReloadOutcome, Watcher};
use tidegraph::Frame;

const SIZE: (u32, u32) = (128, 72);

fn edit(path: &Path, from: &str, to: &str) {
    let text = std::fs::read_to_string(path).unwrap();
    assert!(text.contains(from), "`{from}` not in {}", path.display());
    std::fs::write(path, text.replacen(from, to, 1)).unwrap();
}

fn frame(live: &mut LiveGraph) -> image::RgbaImage {
    render_frame(common::gpu().unwrap(), live.renderer_mut(), &Frame::default()).unwrap()
}

fn live(dir: &Path, graph: &str) -> LiveGraph {
    let ctx = common::gpu().unwrap();
    LiveGraph::new(ctx, &dir.join("graphs").join(graph), None, SIZE, RenderOptions::default())
        .unwrap_or_else(|e| panic!("{e}"))
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn shader_edits_reload_and_broken_shaders_keep_the_old_pipeline() {
    let ctx = gpu_or_skip!();
    let dir = common::project_copy();
    let mut live = live(dir.path(), "water.ron");
    let before = frame(&mut live);
    let water = dir.path().join("shaders/water.wgsl");

    // A valid edit: only the pipeline that uses the shader is compiled again.
    edit(
        &water,
        "var color = mix(reflection, refraction, weight);",
        "var color = mix(reflection, refraction, weight) * vec3f(1.0, 0.5, 0.5);",
    );
    match live.reload(ctx) {
        ReloadOutcome::Reloaded { pipelines_built, .. } => assert_eq!(pipelines_built, 1),
        other => panic!("{other:?}"),
    }
    let edited = frame(&mut live);
    assert!(edited != before, "the edit did not change the picture");

    // Garbage: refused with the shader's own line; the last good state keeps rendering.
    let good = std::fs::read_to_string(&water).unwrap();
    std::fs::write(&water, format!("{good}\nfn broken( {{\n")).unwrap();
    let line = good.lines().count() + 2;
    match live.reload(ctx) {
        ReloadOutcome::Failed { message, repeated } => {
            assert!(message.contains(&format!("water.wgsl:{line}:")), "{message}");
            assert!(!repeated);
        }
        other => panic!("{other:?}"),
    }
    assert!(
        matches!(live.reload(ctx), ReloadOutcome::Failed { repeated: true, .. }),
        "the same error is reported once"
    );
    assert!(frame(&mut live) == edited, "a failed reload changed the picture");

    // Fixed again: recovers by itself.
    std::fs::write(&water, &good).unwrap();
    assert!(matches!(live.reload(ctx), ReloadOutcome::Reloaded { .. }));
    assert!(live.error().is_none());
    assert!(frame(&mut live) == edited);
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn module_edits_reload_the_shaders_that_import_them() {
    let ctx = gpu_or_skip!();
    let dir = common::project_copy();
    let mut live = live(dir.path(), "water.ron");
    let before = frame(&mut live);
    // water.wgsl imports the vertex stage; lit.wgsl does not.
    let module = dir.path().join("shaders/modules/projected.wgsl");
    assert!(live.files().contains(&module), "{:?}", live.files());
    let mut w = Watcher::new(Duration::from_millis(30)).unwrap();
    w.watch_files(live.files()).unwrap();

    edit(&module, "v.uv * object.material.z", "v.uv * object.material.z * 3.0");
    let changes = w.wait(Duration::from_secs(5)).expect("the module's edit is seen");
    assert!(changes.paths.contains(&module.canonicalize().unwrap()), "{:?}", changes.paths);
    match live.reload(ctx) {
        ReloadOutcome::Reloaded { pipelines_built, .. } => assert_eq!(pipelines_built, 1, "only the water pipeline"),
        other => panic!("{other:?}"),
    }
    let edited = frame(&mut live);
    assert!(edited != before, "the module's edit did not change the picture");

    // Broken: refused at the module's own line; the last good state keeps rendering.
    let good = std::fs::read_to_string(&module).unwrap();
    std::fs::write(&module, format!("{good}\nfn broken( {{\n")).unwrap();
    let line = good.lines().count() + 2;
    match live.reload(ctx) {
        ReloadOutcome::Failed { message, .. } => {
            assert!(message.contains(&format!("modules/projected.wgsl:{line}:")), "{message}")
        }
        other => panic!("{other:?}"),
    }
    assert!(frame(&mut live) == edited, "a failed reload changed the picture");
    std::fs::write(&module, &good).unwrap();
    assert!(matches!(live.reload(ctx), ReloadOutcome::Reloaded { .. }));
    assert!(frame(&mut live) == edited);
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn graph_edits_reschedule_and_cycles_are_refused() {
    let ctx = gpu_or_skip!();
    let dir = common::project_copy();
    let mut live = live(dir.path(), "postprocess.ron");
    let graph = dir.path().join("graphs/postprocess.ron");
    let order = |l: &LiveGraph| {
        let c = l.renderer().compiled();
        c.plan.order.iter().map(|&p| c.graph.desc.passes[p].name().to_owned()).collect::<Vec<_>>()
    };
    let chain = ["scene", "bright", "down0", "down1", "down2", "down3", "up2", "up1", "up0", "glow"];
    assert_eq!(order(&live), [&chain[..], &["composite"]].concat());

    // Add a pass: the glow spread once more, between `glow` and the composite.
    edit(
        &graph,
        r#"(name: "glow", format: Rgba16Float, size: Scale(0.5)),"#,
        r#"(name: "glow", format: Rgba16Float, size: Scale(0.5)),
        (name: "glow2", format: Rgba16Float, size: Scale(0.5)),"#,
    );
    edit(
        &graph,
        "        Render(\n            name: \"composite\",\n            pipeline: \"composite\",",
        r#"        Render(
            name: "again",
            pipeline: "tent",
            color: [(texture: "glow2")],
            inputs: [Texture(binding: 1, texture: "glow"), Sampler(binding: 2, sampler: "linear")],
        ),
        Render(
            name: "composite",
            pipeline: "composite","#,
    );
    edit(&graph, r#"Texture(binding: 2, texture: "glow"),"#, r#"Texture(binding: 2, texture: "glow2"),"#);
    assert!(matches!(live.reload(ctx), ReloadOutcome::Reloaded { pipelines_built: 0, .. }), "{:?}", live.error());
    assert_eq!(order(&live), [&chain[..], &["again", "composite"]].concat());
    let good = frame(&mut live);

    // A cycle: refused, with its path; the old graph keeps rendering.
    edit(
        &graph,
        r#"inputs: [Texture(binding: 1, texture: "hdr"), Storage(binding: 2, texture: "bright")"#,
        r#"inputs: [Texture(binding: 1, texture: "glow2"), Storage(binding: 2, texture: "bright")"#,
    );
    match live.reload(ctx) {
        ReloadOutcome::Failed { message, .. } => {
            assert!(message.contains("error[E0300]") && message.contains(" -> "), "{message}")
        }
        other => panic!("{other:?}"),
    }
    assert!(frame(&mut live) == good);
    assert_eq!(order(&live).len(), 12);
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn a_deleted_file_is_reported_and_its_return_recovers() {
    let ctx = gpu_or_skip!();
    let dir = common::project_copy();
    let mut live = live(dir.path(), "mirror_floor.ron");
    let shader = dir.path().join("shaders/mirror.wgsl");
    let text = std::fs::read_to_string(&shader).unwrap();
    std::fs::remove_file(&shader).unwrap();
    match live.reload(ctx) {
        ReloadOutcome::Failed { message, .. } => {
            assert!(message.contains("error[E0500]") && message.contains("mirror.wgsl"), "{message}")
        }
        other => panic!("{other:?}"),
    }
    // An editor's save-by-rename: written elsewhere, renamed over the path.
    let tmp = dir.path().join("shaders/.mirror.wgsl.swp");
    std::fs::write(&tmp, &text).unwrap();
    std::fs::rename(&tmp, &shader).unwrap();
    assert!(matches!(live.reload(ctx), ReloadOutcome::Reloaded { .. }), "{:?}", live.error());
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn persistent_textures_keep_their_contents_across_a_reload() {
    let ctx = gpu_or_skip!();
    let dir = common::project_copy();
    let graph = dir.path().join("graphs/mirror_floor.ron");
    edit(
        &graph,
        r#"(name: "depth", format: Depth32Float),"#,
        r#"(name: "depth", format: Depth32Float, kind: Persistent),"#,
    );
    let mut live = live(dir.path(), "mirror_floor.ron");
    frame(&mut live);
    let before = live.renderer().texture("depth").unwrap().clone();
    edit(
        &dir.path().join("shaders/mirror.wgsl"),
        "mix(lit, reflection, params.reflectivity)",
        "mix(lit, reflection, params.reflectivity * 0.5)",
    );
    assert!(matches!(live.reload(ctx), ReloadOutcome::Reloaded { .. }));
    assert!(live.renderer().texture("depth").unwrap() == &before, "the persistent texture was recreated");
}

#[test]
fn the_watcher_sees_writes_renames_and_deletions_but_not_reads() {
    let dir = common::project_copy();
    let shader = dir.path().join("shaders/lit.wgsl");
    let mut w = Watcher::new(Duration::from_millis(30)).unwrap();
    w.watch_files(std::slice::from_ref(&shader)).unwrap();
    std::fs::read_to_string(&shader).unwrap();
    assert!(w.wait(Duration::from_millis(300)).is_none(), "a read is not a change");
    let text = std::fs::read_to_string(&shader).unwrap();
    std::fs::write(&shader, format!("{text}\n")).unwrap();
    let c = w.wait(Duration::from_secs(5)).expect("a write is seen");
    assert_eq!(c.paths, vec![shader.canonicalize().unwrap()]);
    let tmp = dir.path().join("shaders/lit.wgsl.new");
    std::fs::write(&tmp, &text).unwrap();
    std::fs::rename(&tmp, &shader).unwrap();
    let c = w.wait(Duration::from_secs(5)).expect("a rename over the file is seen");
    assert!(c.paths.contains(&shader.canonicalize().unwrap()), "{:?}", c.paths);
}

/// Lines printed by a running `render --watch`, read on a thread.
struct Running {
    child: std::process::Child,
    lines: std::sync::mpsc::Receiver<String>,
}

impl Running {
    fn start(dir: &Path, out: &Path) -> Running {
        let mut child = Command::new(env!("CARGO_BIN_EXE_tidegraph"))
            .args(["render", "--watch", "--size", "96x54", "--out", out.to_str().unwrap()])
            .current_dir(dir)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let (tx, lines) = std::sync::mpsc::channel();
        for stream in [
            Box::new(child.stdout.take().unwrap()) as Box<dyn std::io::Read + Send>,
            Box::new(child.stderr.take().unwrap()),
        ] {
            let tx = tx.clone();
            std::thread::spawn(move || {
                for line in BufReader::new(stream).lines().map_while(Result::ok) {
                    let _ = tx.send(line);
                }
            });
        }
        Running { child, lines }
    }

    /// Waits for a line containing `needle`, checking `out` decodes whenever it exists.
    fn expect(&mut self, needle: &str, out: &PathBuf) -> String {
        let deadline = Instant::now() + Duration::from_secs(60);
        let mut seen = Vec::new();
        while Instant::now() < deadline {
            if let Ok(bytes) = std::fs::read(out) {
                image::load_from_memory(&bytes).expect("the PNG on disk is always whole");
            }
            match self.lines.recv_timeout(Duration::from_millis(20)) {
                Ok(line) if line.contains(needle) => return line,
                Ok(line) => seen.push(line),
                Err(_) => assert!(self.child.try_wait().unwrap().is_none(), "watch mode exited: {seen:?}"),
            }
        }
        panic!("no `{needle}` in {seen:?}");
    }
}

impl Drop for Running {
    fn drop(&mut self) {
        let _ = self.child.kill();
    }
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn watch_mode_reloads_reports_and_recovers_without_ever_writing_a_partial_png() {
    gpu_or_skip!();
    let dir = common::project_copy();
    let out = dir.path().join("watched.png");
    let mut run = Running::start(dir.path(), &out);
    run.expect("watching", &out);
    let first = std::fs::read(&out).unwrap();

    let lit = dir.path().join("shaders/lit.wgsl");
    edit(&lit, "vec3f(0.16, 0.18, 0.22)", "vec3f(0.6, 0.18, 0.22)");
    run.expect("reloaded", &out);
    let edited = std::fs::read(&out).unwrap();
    assert!(edited != first, "the PNG did not change after a shader edit");

    let good = std::fs::read_to_string(&lit).unwrap();
    std::fs::write(&lit, format!("{good}\n@@ not wgsl\n")).unwrap();
    let line = run.expect("error[E0501]", &out);
    assert!(line.contains(&format!("lit.wgsl:{}:", good.lines().count() + 2)), "{line}");
    std::thread::sleep(Duration::from_millis(300));
    assert!(std::fs::read(&out).unwrap() == edited, "a failed reload replaced the PNG");

    std::fs::write(&lit, &good).unwrap();
    run.expect("reloaded", &out);
    assert!(run.child.try_wait().unwrap().is_none(), "watch mode must not exit on its own");
}

/// Every file a graph's scene reads is followed, whatever its kind: a placed `.glb` model,
/// and a glTF file with its `.bin` buffer and a JPEG image (once, only `ron`, `wgsl`, `png`
/// and `jpg` files were).
#[test]
fn the_watcher_follows_gltf_files_their_buffers_and_jpeg_images() {
    let dir = common::project_copy();
    let buoy =
        tidegraph::compile(&dir.path().join("graphs/water.ron"), Some(&dir.path().join("assets/scenes/buoy.ron")))
            .unwrap_or_else(|e| panic!("{e}"));
    let glb = dir.path().join("assets/models/buoy.glb");
    assert!(buoy.files().contains(&glb), "{:?}", buoy.files());

    let models = dir.path().join("assets/models");
    let gltf = std::fs::read_to_string(common::repo().join("tests/gltf/alpha.gltf")).unwrap();
    assert!(gltf.contains("\"alpha.png\""));
    std::fs::write(models.join("alpha.gltf"), gltf.replace("\"alpha.png\"", "\"alpha.jpeg\"")).unwrap();
    std::fs::copy(common::repo().join("tests/gltf/alpha.bin"), models.join("alpha.bin")).unwrap();
    let png = image::open(common::repo().join("tests/gltf/alpha.png")).unwrap().to_rgb8();
    png.save_with_format(models.join("alpha.jpeg"), image::ImageFormat::Jpeg).unwrap();
    let c = tidegraph::compile(&dir.path().join("graphs/pbr.ron"), Some(&models.join("alpha.gltf")))
        .unwrap_or_else(|e| panic!("{e}"));
    let files = c.files();
    let mut w = Watcher::new(Duration::from_millis(30)).unwrap();
    w.watch_files(&files).unwrap();
    w.watch_files(&buoy.files()).unwrap();
    for f in [glb, models.join("alpha.gltf"), models.join("alpha.bin"), models.join("alpha.jpeg")] {
        assert!(files.contains(&f) || f.ends_with("buoy.glb"), "{} is not among {files:?}", f.display());
        let bytes = std::fs::read(&f).unwrap();
        std::fs::write(&f, &bytes).unwrap();
        let changes = w.wait(Duration::from_secs(5)).unwrap_or_else(|| panic!("no change seen to {}", f.display()));
        assert!(changes.paths.contains(&f.canonicalize().unwrap()), "{}: {:?}", f.display(), changes.paths);
    }
}
