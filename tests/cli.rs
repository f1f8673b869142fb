//! The command line, as a user runs it: exit codes, messages, files written.

mod common;

use std::process::{Command, Output};

fn tidegraph(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_tidegraph"))
        .args(args)
        .current_dir(common::repo())
        .output()
        .expect("run tidegraph")
}

fn text(o: &Output) -> String {
    format!("{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr))
}

#[test]
fn validate_accepts_every_shipped_graph_and_scene() {
    let mut args = vec!["validate"];
    let files: Vec<String> = ["graphs", "assets/scenes"]
        .iter()
        .flat_map(|d| std::fs::read_dir(common::repo().join(d)).unwrap())
        .map(|e| e.unwrap().path().strip_prefix(common::repo()).unwrap().display().to_string())
        .filter(|p| p.ends_with(".ron"))
        .collect();
    args.extend(files.iter().map(String::as_str));
    let o = tidegraph(&args);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
}

#[test]
fn validate_garbage_exits_1_with_a_located_error_and_missing_exits_2() {
    let t = common::temp_files(&[("garbage.ron", "Graph(output: \"x\", passes: [ @@@ ])")]);
    let o = tidegraph(&["validate", t.path.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(text(&o).contains("garbage.ron:1:30: error[E0100]"), "{}", text(&o));
    let o = tidegraph(&["validate", "no/such/file.ron"]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
}

#[test]
fn plan_and_dot_work_on_every_shipped_graph() {
    for g in ["graphs/water.ron", "graphs/postprocess.ron", "graphs/mirror_floor.ron"] {
        let o = tidegraph(&["plan", g]);
        assert_eq!(o.status.code(), Some(0), "{}", text(&o));
        assert!(text(&o).contains("passes, in order"), "{}", text(&o));
        let o = tidegraph(&["plan", g, "--size", "3840x2160", "--json"]);
        let json: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap_or_else(|e| panic!("{e}: {}", text(&o)));
        assert!(json["passes"].as_array().unwrap().len() >= 3);
        assert!(json["naive_bytes"].as_u64().unwrap() > 0);
        let o = tidegraph(&["dot", g]);
        assert_eq!(o.status.code(), Some(0), "{}", text(&o));
        assert!(String::from_utf8_lossy(&o.stdout).starts_with("digraph"));
    }
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn render_with_no_arguments_writes_the_showcase_and_dumps_its_textures() {
    gpu_or_skip!();
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("f.png");
    let dump = dir.path().join("dump");
    let o = tidegraph(&["render", "--out", out.to_str().unwrap(), "--dump", dump.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    assert!(text(&o).contains("adapter: "), "{}", text(&o));
    let img = image::open(&out).unwrap().to_rgba8();
    assert_eq!(img.dimensions(), (1280, 720));
    assert!(common::distinct_colors(&img) > 1000);
    let names: Vec<String> =
        std::fs::read_dir(&dump).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    assert!(names.iter().any(|n| n.contains("reflection")), "{names:?}");
    assert!(names.iter().any(|n| n.contains("refraction")), "{names:?}");
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn render_time_is_periodic_in_the_default_data() {
    gpu_or_skip!();
    let dir = tempfile::tempdir().unwrap();
    let at = |t: &str| {
        let out = dir.path().join(format!("t{t}.png"));
        let o = tidegraph(&["render", "--size", "320x180", "--time", t, "--out", out.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(0), "{}", text(&o));
        std::fs::read(out).unwrap()
    };
    let (t0, t10, t40) = (at("0"), at("10"), at("40"));
    assert!(t0 == t40, "--time 0 and --time 40 differ");
    assert!(t0 != t10, "--time 0 and --time 10 are the same");
}

#[test]
fn render_of_an_invalid_graph_exits_1_and_of_a_missing_one_2() {
    let t = common::temp_files(&[("bad.ron", "Graph(output: \"frame\", passes: [])")]);
    let o = tidegraph(&["render", "--graph", t.path.to_str().unwrap(), "--out", "/dev/null"]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(text(&o).contains("error[E0200]"), "{}", text(&o));
    let o = tidegraph(&["render", "--graph", "missing.ron"]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn plan_json_at_4k_meets_the_optimum_and_reuse_keeps_pngs_identical() {
    gpu_or_skip!();
    let dir = tempfile::tempdir().unwrap();
    let mut saved = false;
    for g in ["graphs/water.ron", "graphs/postprocess.ron", "graphs/mirror_floor.ron"] {
        let o = tidegraph(&["plan", g, "--size", "3840x2160", "--json"]);
        let json: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        assert_eq!(json["planned_bytes"], json["optimal_bytes"], "{g}");
        saved |= json["planned_bytes"].as_u64() < json["naive_bytes"].as_u64();
        for t in json["textures"].as_array().unwrap() {
            assert!(t.get("lifetime").is_some() && t.get("bytes").is_some() && t.get("slot").is_some(), "{t}");
        }
        let on = dir.path().join("on.png");
        let off = dir.path().join("off.png");
        for (out, extra) in [(&on, None), (&off, Some("--no-reuse"))] {
            let mut args = vec!["render", "--graph", g, "--size", "200x120", "--out", out.to_str().unwrap()];
            args.extend(extra);
            let o = tidegraph(&args);
            assert_eq!(o.status.code(), Some(0), "{}", text(&o));
        }
        assert!(std::fs::read(&on).unwrap() == std::fs::read(&off).unwrap(), "{g}: --no-reuse changed the PNG");
    }
    assert!(saved);
}

#[test]
fn view_without_a_display_exits_with_a_message_pointing_to_render() {
    let o = Command::new(env!("CARGO_BIN_EXE_tidegraph"))
        .arg("view")
        .current_dir(common::repo())
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .env_remove("WAYLAND_SOCKET")
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("tidegraph render"), "{}", text(&o));
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn every_graph_renders_on_the_gl_fallback_too() {
    gpu_or_skip!();
    let dir = tempfile::tempdir().unwrap();
    for g in ["graphs/water.ron", "graphs/postprocess.ron", "graphs/mirror_floor.ron"] {
        let out = dir.path().join("gl.png");
        let o = Command::new(env!("CARGO_BIN_EXE_tidegraph"))
            .args(["render", "--graph", g, "--size", "160x90", "--out", out.to_str().unwrap()])
            .env("WGPU_BACKEND", "gl")
            .current_dir(common::repo())
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(0), "{g}: {}", text(&o));
        assert!(text(&o).contains("Gl)"), "{g} did not run on GL: {}", text(&o));
        assert!(common::distinct_colors(&image::open(&out).unwrap().to_rgba8()) > 100, "{g}");
    }
}

/// `--dump` writes every single-sampled texture, depth formats that cannot be copied out
/// (`Depth24Plus`) and 16-bit depth included, beside the frame; `--timings` still writes the
/// PNG. Once, the dump stopped at the first such depth texture and `--timings` wrote nothing.
#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn dump_writes_every_depth_format_and_timings_still_write_the_frame() {
    let _ = gpu_or_skip!();
    for depth in ["Depth24Plus", "Depth16Unorm"] {
        let g = common::shipped_variant("water.ron", &[]);
        let text_of = std::fs::read_to_string(&g.path).unwrap().replace("Depth32Float", depth);
        std::fs::write(&g.path, text_of).unwrap();
        let dir = g.dir.path();
        let out = dir.join("frame.png");
        let dump = dir.join("dump");
        let args = ["render", "--graph", g.path.to_str().unwrap(), "--size", "96x54", "--time", "1"];
        let o = tidegraph(
            &[&args[..], &["--out", out.to_str().unwrap(), "--dump", dump.to_str().unwrap(), "--timings"]].concat(),
        );
        assert_eq!(o.status.code(), Some(0), "{depth}: {}", text(&o));
        assert!(text(&o).contains("frame "), "{depth}: no timings printed: {}", text(&o));
        assert_eq!(image::open(&out).unwrap().width(), 96, "{depth}");
        for t in ["depth", "refraction_depth", "reflection_depth", "refraction", "reflection", "frame"] {
            let img = image::open(dump.join(format!("{t}.png"))).unwrap_or_else(|e| panic!("{depth} {t}: {e}"));
            let img = img.to_rgba8();
            assert!(common::distinct_colors(&img) > 8, "{depth} {t}: a flat dump");
        }
    }
}

/// `plan` and `dot` take the graph arguments of `render`: a positional graph, `--graph`,
/// `--scene`, or the project's default graph.
#[test]
fn plan_and_dot_take_the_same_graph_arguments_as_render() {
    for args in [
        vec!["plan"],
        vec!["plan", "graphs/water.ron"],
        vec!["plan", "--graph", "graphs/water.ron", "--scene", "assets/scenes/pool.ron"],
        vec!["dot"],
        vec!["dot", "--graph", "graphs/water.ron", "--scene", "assets/scenes/pool.ron"],
    ] {
        let o = tidegraph(&args);
        assert_eq!(o.status.code(), Some(0), "{args:?}: {}", text(&o));
    }
    // The scene given is the one checked: the mirror floor's plane is not in the pool.
    let o = tidegraph(&["dot", "--graph", "graphs/mirror_floor.ron", "--scene", "assets/scenes/pool.ron"]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(text(&o).contains("unknown plane `floor`"), "{}", text(&o));
    let o = tidegraph(&["plan", "--graph", "graphs/water.ron", "--scene", "no/such/scene.ron"]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("no/such/scene.ron"), "{}", text(&o));
    let o = tidegraph(&["plan", "graphs/water.ron", "--graph", "graphs/water.ron"]);
    assert_eq!(o.status.code(), Some(2), "a positional graph and --graph together: {}", text(&o));
}

/// What an output size decides is checked at that size: a view of level 8 of a half-size
/// full chain is fine at 1280x720 and invalid input at 64x36, reported located with exit 1 by
/// `plan --size`, `validate --size` and `render --size` alike (once `render` failed with
/// exit 3 and no location, and `plan` accepted it).
#[test]
fn size_dependent_errors_are_located_invalid_input() {
    let graph = "tests/graphs/regressions/scale_mip_8.ron";
    let at = "tests/graphs/regressions/scale_mip_8.ron:17:";
    let ok = tidegraph(&["plan", graph, "--size", "1280x720"]);
    assert_eq!(ok.status.code(), Some(0), "{}", text(&ok));
    let out = std::env::temp_dir().join("tidegraph-scale-mip-8.png");
    for args in [
        vec!["plan", graph, "--size", "64x36"],
        vec!["validate", graph, "--size", "64x36"],
        vec!["validate", graph, "--size", "64x36", "--all-configurations"],
        vec!["render", "--graph", graph, "--size", "64x36", "--out", out.to_str().unwrap()],
    ] {
        let o = tidegraph(&args);
        assert_eq!(o.status.code(), Some(1), "{args:?}: {}", text(&o));
        let t = text(&o);
        assert!(t.contains(at) && t.contains("error[E0703]"), "{args:?}: {t}");
        assert!(t.contains("`chain` has 6 mip level(s) at 32x18 (for an output of 64x36)"), "{args:?}: {t}");
    }
    assert!(!out.exists(), "no picture is written");
}

/// Output into a closed pipe ends quietly, as `cat` ends: no panic, no "Broken pipe" message,
/// killed by SIGPIPE (or exit 0 where the output fitted the pipe before it closed).
#[cfg(unix)]
#[test]
fn writing_into_a_closed_pipe_ends_quietly() {
    use std::os::unix::process::ExitStatusExt;
    for args in [&["validate", "--all-configurations", "graphs/water.ron"][..], &["plan", "graphs/harbour.ron"][..]] {
        let mut child = Command::new(env!("CARGO_BIN_EXE_tidegraph"))
            .args(args)
            .current_dir(common::repo())
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        drop(child.stdout.take());
        let o = child.wait_with_output().unwrap();
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert!(!stderr.contains("panicked") && !stderr.contains("Broken pipe"), "{args:?}: {stderr}");
        assert!(o.status.signal() == Some(SIGPIPE) || o.status.code() == Some(0), "{args:?}: {:?} {stderr}", o.status);
    }
}

/// SIGPIPE's number on Linux and the BSDs.
#[cfg(unix)]
const SIGPIPE: i32 = 13;
