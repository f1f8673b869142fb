//! Composition: options, `enabled`, templates and includes, checked through what users see
//! (pictures, `plan`, `validate`, diagnostics), with expectations computed here.

mod common;

use std::process::Command;

use glam::Vec3;
use tidegraph::gpu::RenderOptions;
use tidegraph::scene::Camera;
use tidegraph::Settings;

const SIZE: (u32, u32) = (160, 90);

fn tidegraph(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_tidegraph")).args(args).current_dir(common::repo()).output().unwrap()
}

fn render_set(ctx: &tidegraph::GpuContext, graph: &std::path::Path, settings: &Settings) -> tidegraph::gpu::Image {
    let c = tidegraph::compile_with(graph, None, settings).unwrap_or_else(|e| panic!("{e}"));
    common::render_with(ctx, c, SIZE, 1.0, RenderOptions { reuse: false, ..Default::default() }).1
}

/// Pixel position of a world point for the ponds scene's camera.
fn project(p: Vec3) -> (f32, f32) {
    let cam = Camera {
        name: "main".into(),
        eye: Vec3::new(0.0, 5.0, 7.5),
        target: Vec3::new(0.0, 0.8, 0.0),
        up: Vec3::Y,
        fov_y: 50.0,
        near: 0.1,
        far: 60.0,
        jitter: 0,
        projection: Default::default(),
    };
    let clip = cam.projection(SIZE.0 as f32 / SIZE.1 as f32) * cam.view() * p.extend(1.0);
    let ndc = clip.truncate() / clip.w;
    ((ndc.x * 0.5 + 0.5) * SIZE.0 as f32, (0.5 - ndc.y * 0.5) * SIZE.1 as f32)
}

fn near(pixels: &[(u32, u32)], (x, y): (f32, f32), radius: f32) -> usize {
    pixels.iter().filter(|&&(px, py)| (px as f32 + 0.5 - x).hypot(py as f32 + 0.5 - y) < radius).count()
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn two_planes_at_different_heights_reflect_from_one_template() {
    let ctx = gpu_or_skip!();
    let graph = common::repo().join("graphs/ponds.ron");
    let c = common::compile(&graph, None);
    let from_template = c.composition.instances.iter().filter(|(_, t)| t == "planar_reflection").count();
    assert_eq!(from_template, 2, "{:?}", c.composition.instances);
    let (r, frame) = common::render_with(ctx, c, SIZE, 0.0, RenderOptions { reuse: false, ..Default::default() });
    // The ball's centre mirrored across each plane: y = 2.0 becomes 2 * 1.2 - 2.0 across
    // the mirror and -2.0 across the pond.
    let ball = Vec3::new(0.0, 2.0, -0.8);
    let in_mirror = project(Vec3::new(ball.x, 2.0 * 1.2 - ball.y, ball.z));
    let in_pond = project(Vec3::new(ball.x, -ball.y, ball.z));
    assert!((in_mirror.1 - in_pond.1).abs() > 8.0, "the two mirror images must fall apart: {in_mirror:?} {in_pond:?}");
    let mirror_red = common::red_pixels(&common::texture(ctx, &r, "mirror_reflection"));
    let pond_red = common::red_pixels(&common::texture(ctx, &r, "pond_reflection"));
    assert!(near(&mirror_red, in_mirror, 4.0) > 5, "no ball at {in_mirror:?} in the mirror's reflection");
    assert_eq!(near(&mirror_red, in_pond, 4.0), 0, "the mirror's reflection has the pond's mirror image");
    // In the pond's reflection the plinth hides most of the ball: only its edge shows, near
    // where the pond's mirror image lies, nowhere near the mirror's.
    assert!(!pond_red.is_empty(), "no ball in the pond's reflection");
    assert_eq!(near(&pond_red, in_mirror, 4.0), 0, "the pond's reflection has the mirror's mirror image");
    // The frame shows the mirror's reflection on the plinth's top, and not without it.
    // Blended with the mirror's own colour, the ball is reddish rather than red there.
    let reddish = |img: &tidegraph::gpu::Image| -> Vec<(u32, u32)> {
        img.enumerate_pixels()
            .filter(|(_, _, p)| i32::from(p[0]) > i32::from(p[1]) + 40 && i32::from(p[0]) > i32::from(p[2]) + 40)
            .map(|(x, y, _)| (x, y))
            .collect()
    };
    assert!(near(&reddish(&frame), in_mirror, 3.0) > 3, "no reflected ball on the mirror in the frame");
    let dull = common::shipped_variant("ponds.ron", &[("\"reflectivity\": 0.7", "\"reflectivity\": 0.0")]);
    let (_, dull_frame) = common::render(ctx, &dull.path, None, SIZE, 0.0);
    assert_eq!(near(&reddish(&dull_frame), in_mirror, 3.0), 0, "red on a mirror that reflects nothing");
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn the_report_configuration_is_the_graph_with_the_reports_values_written_in() {
    let ctx = gpu_or_skip!();
    let water = common::repo().join("graphs/water.ron");
    let full = render_set(ctx, &water, &Settings::none());
    let report = render_set(ctx, &water, &Settings::none().set("technique", "report"));
    assert!(full != report, "technique=report changes nothing");
    // The same frame from the graph with the report's values written by hand.
    let edits = [
        ("$(half_res_reflection && technique == full ? 0.5 : 1)", "1.0"),
        ("$(fresnel && technique == full)", "false"),
        ("$(sun_specular && technique == full)", "false"),
        ("$(soft_shore && technique == full ? 0.35 : 0)", "0.0"),
        ("$(depth_check && technique == full)", "false"),
        ("$(absorption && technique == full ? 1.6 : 0)", "0.0"),
        // The report has no shadows: the map is cleared, not drawn.
        ("enabled: \"shadows && technique == full\"", "enabled: \"false\""),
        ("enabled: \"shadows && technique == report\"", "enabled: \"shadows\""),
    ];
    let by_hand = common::shipped_variant("water.ron", &edits);
    let (_, by_hand) = common::render_with(
        ctx,
        common::compile(&by_hand.path, None),
        SIZE,
        1.0,
        RenderOptions { reuse: false, ..Default::default() },
    );
    assert!(report == by_hand, "technique=report differs from the report's values");
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn reflection_off_disables_the_reflection_pass_and_the_water_shows_the_sky() {
    let ctx = gpu_or_skip!();
    let water = common::repo().join("graphs/water.ron");
    let off = Settings::none().set("reflection", "false");
    let c = tidegraph::compile_with(&water, None, &off).unwrap();
    let names: Vec<&str> = c.graph.desc.passes.iter().map(|p| p.name()).collect();
    assert!(!names.contains(&"reflection") && names.contains(&"sky_reflection"), "{names:?}");
    let (r, frame) = common::render_with(ctx, c, SIZE, 1.0, RenderOptions { reuse: false, ..Default::default() });
    // The stand-in reflection is the sky's colour everywhere (sRGB of linear 0.45, 0.62, 0.85).
    let sky = common::texture(ctx, &r, "reflection");
    let srgb = |c: f32| (if c <= 0.0031308 { c * 12.92 } else { 1.055 * c.powf(1.0 / 2.4) - 0.055 } * 255.0).round();
    let want = [srgb(0.45), srgb(0.62), srgb(0.85)];
    for p in sky.pixels() {
        for ch in 0..3 {
            assert!((f32::from(p[ch]) - want[ch]).abs() <= 1.0, "{p:?} is not the sky {want:?}");
        }
    }
    let on = render_set(ctx, &water, &Settings::none());
    let differ = frame.pixels().zip(on.pixels()).filter(|(a, b)| a != b).count();
    assert!(differ > 200, "only {differ} pixels change without the reflection");
    // The plan says which option did it.
    let o = tidegraph(&["plan", "graphs/water.ron", "--set", "reflection=false", "--json"]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let json: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let disabled = json["disabled"].as_array().unwrap();
    let reflection = disabled.iter().find(|d| d["pass"] == "reflection").expect("reflection not listed as disabled");
    assert_eq!(reflection["disabled_by"], serde_json::json!(["reflection=false"]));
    let option = json["options"].as_array().unwrap().iter().find(|o| o["name"] == "reflection").unwrap();
    assert_eq!((option["default"].as_str(), option["value"].as_str()), (Some("true"), Some("false")));
    let text = String::from_utf8_lossy(&tidegraph(&["plan", "graphs/water.ron", "--set", "reflection=false"]).stdout)
        .into_owned();
    assert!(text.contains("reflection: disabled by reflection=false"), "{text}");
}

#[test]
fn every_configuration_of_the_water_is_valid() {
    let o = tidegraph(&["validate", "--all-configurations", "graphs/water.ron"]);
    let out = String::from_utf8_lossy(&o.stdout);
    assert_eq!(o.status.code(), Some(0), "{out}{}", String::from_utf8_lossy(&o.stderr));
    let report = tidegraph::check_all_configurations(common::repo().join("graphs/water.ron")).unwrap();
    // Two techniques and eight switches: 512 combinations, more than every combination is
    // checked for, so a cover of every pair of values.
    assert_eq!(report.options, 9);
    assert!(report.checked >= 4 && out.contains("every pair of values"), "{out}");
}

/// A graph where one option's value breaks it: the failure names that configuration.
#[test]
fn a_failing_configuration_is_named() {
    let g = common::shipped_variant(
        "water.ron",
        // Without the sky's stand-in nothing draws the reflection when it is off.
        &[("enabled: \"!reflection\",", "enabled: \"!reflection && technique == report\",")],
    );
    assert!(tidegraph::check(&g.path).is_ok(), "the default configuration is valid");
    let e = tidegraph::check_all_configurations(&g.path).expect_err("reflection=false, technique=full fails");
    let text = e.to_string();
    assert!(text.contains("error[E0301]"), "{text}");
    assert!(text.contains("technique=full") && text.contains("reflection=false"), "{text}");
    assert!(!text.contains("technique=report, fresnel"), "{text}");
}

#[test]
fn many_options_are_covered_by_pairs() {
    let options: String =
        (0..12).map(|i| format!("(name: \"o{i}\", type: Bool, default: true),")).collect::<Vec<_>>().join("\n");
    let text = format!(
        "Graph(output: \"frame\", options: [{options}], textures: [(name: \"frame\", format: Rgba8UnormSrgb)],
  pipelines: [Render(name: \"fill\", shader: \"{{repo}}/shaders/fill.wgsl\", vertex_layout: None, targets: [(format: Rgba8UnormSrgb)])],
  passes: [Render(name: \"a\", pipeline: \"fill\", color: [(texture: \"frame\")], inputs: [Params(binding: 0)], params: {{\"color\": (1.0, 0.0, 0.0, 1.0)}})])"
    );
    let g = common::temp_files(&[("many.ron", &text)]);
    let r = tidegraph::check_all_configurations(&g.path).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(r.coverage, tidegraph::compose::configs::Coverage::Pairs);
    assert!(r.checked > 1 && r.checked < 4096 / 100, "{} configurations", r.checked);
}

#[test]
fn an_unknown_option_on_the_command_line_exits_2_with_a_suggestion() {
    for cmd in [vec!["plan", "graphs/water.ron"], vec!["validate", "graphs/water.ron"], vec!["dot", "graphs/water.ron"]]
    {
        let mut args = cmd.clone();
        args.extend(["--set", "fresnell=false"]);
        let o = tidegraph(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains("error[E0805]") && err.contains("did you mean `fresnel`?"), "{err}");
    }
    let o = tidegraph(&["plan", "graphs/water.ron", "--set", "technique=reprt"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("error[E0804]") && err.contains("did you mean `report`?"), "{err}");
}

#[test]
fn the_project_file_sets_options_and_set_overrides_them() {
    let project = common::project_copy();
    let file = project.path().join("tidegraph.ron");
    std::fs::write(
        &file,
        "Project(default_graph: \"graphs/water.ron\", options: {\"reflection\": false, \"technique\": \"report\"})",
    )
    .unwrap();
    let plan = |extra: &[&str]| {
        let o = Command::new(env!("CARGO_BIN_EXE_tidegraph"))
            .args(["plan", "--json"])
            .args(extra)
            .current_dir(project.path())
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
        let json: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        let value =
            |n: &str| json["options"].as_array().unwrap().iter().find(|o| o["name"] == n).unwrap()["value"].clone();
        (value("reflection"), value("technique"))
    };
    assert_eq!(plan(&[]), (serde_json::json!("false"), serde_json::json!("report")));
    assert_eq!(plan(&["--set", "reflection=true"]), (serde_json::json!("true"), serde_json::json!("report")));
    let run = |args: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_tidegraph")).args(args).current_dir(project.path()).output().unwrap()
    };
    // They reach dot too.
    let dot = String::from_utf8_lossy(&run(&["dot", "graphs/water.ron"]).stdout).into_owned();
    assert!(dot.contains("disabled: reflection=false"), "{dot}");
    // The project's options serve every graph that declares them: a graph without them is
    // not refused for them, while `--set` of an option the graph lacks still is.
    let o = run(&["validate", "graphs/ponds.ron", "graphs/water.ron"]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let o = run(&["validate", "graphs/ponds.ron", "--set", "reflection=false"]);
    assert_eq!(o.status.code(), Some(2), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stderr).contains("error[E0805]: unknown option `reflection`"));
    // A value of the wrong type for a graph that declares the option is refused.
    std::fs::write(&file, "Project(default_graph: \"graphs/water.ron\", options: {\"reflection\": \"maybe\"})")
        .unwrap();
    let o = run(&["validate", "graphs/water.ron"]);
    assert_eq!(o.status.code(), Some(2), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stderr).contains("error[E0804]"), "{}", String::from_utf8_lossy(&o.stderr));
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn the_project_files_options_reach_render() {
    gpu_or_skip!();
    let project = common::project_copy();
    let run = |args: &[&str]| {
        let o = Command::new(env!("CARGO_BIN_EXE_tidegraph")).args(args).current_dir(project.path()).output().unwrap();
        assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
        std::fs::read(project.path().join("out.png")).unwrap()
    };
    let render = ["render", "--size", "64x36", "--out", "out.png"];
    let plain = run(&render);
    let set = run(&[&render[..], &["--set", "reflection=false"]].concat());
    assert!(plain != set, "reflection=false changes nothing");
    std::fs::write(
        project.path().join("tidegraph.ron"),
        "Project(default_graph: \"graphs/water.ron\", options: {\"reflection\": false})",
    )
    .unwrap();
    assert!(run(&render) == set, "the project's reflection=false is not what render drew");
    assert!(run(&[&render[..], &["--set", "reflection=true"]].concat()) == plain, "--set does not win");
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn a_viewer_control_changes_one_option_and_keeps_the_others() {
    use tidegraph::reload::{LiveGraph, ReloadOutcome};
    let ctx = gpu_or_skip!();
    let g = common::shipped_variant("water.ron", &[]);
    let text = std::fs::read_to_string(&g.path).unwrap();
    // Settings as a project file gives them.
    let project = Settings::none().set_where_declared("reflection", "false");
    let mut live = LiveGraph::with_settings(ctx, &g.path, None, SIZE, RenderOptions::default(), &project).unwrap();
    let value = |live: &LiveGraph, n: &str| {
        let options = &live.renderer().compiled().composition.options;
        options.iter().find(|o| o.decl.name == n).map(|o| o.value.to_string())
    };
    // What the overlay does when a control changes.
    assert!(matches!(live.set_option(ctx, "fresnel", false), ReloadOutcome::Reloaded { .. }));
    assert_eq!(value(&live, "fresnel").as_deref(), Some("false"));
    assert_eq!(value(&live, "reflection").as_deref(), Some("false"), "the project's value was lost");
    assert!(live.renderer().compiled().composition.disabled.iter().any(|d| d.name == "reflection"));
    // The options no one set follow their defaults as the file is edited.
    let edited = text.replace(
        "(name: \"sun_specular\", type: Bool, default: true,",
        "(name: \"sun_specular\", type: Bool, default: false,",
    );
    std::fs::write(&g.path, &edited).unwrap();
    assert!(matches!(live.reload(ctx), ReloadOutcome::Reloaded { .. }));
    assert_eq!(value(&live, "sun_specular").as_deref(), Some("false"), "an edited default was not followed");
    assert_eq!(value(&live, "fresnel").as_deref(), Some("false"));
    // An edit that removes the option the control set still reloads.
    let removed = edited
        .replace(
            "(name: \"fresnel\", type: Bool, default: true, doc: \"Schlick Fresnel instead of the fixed blend\"),",
            "",
        )
        .replace("$(fresnel && technique == full)", "true");
    assert!(removed.len() < edited.len() - 50 && !removed.contains("$(fresnel"));
    std::fs::write(&g.path, &removed).unwrap();
    let outcome = live.reload(ctx);
    assert!(matches!(outcome, ReloadOutcome::Reloaded { .. }), "{outcome:?}");
    assert_eq!(value(&live, "fresnel"), None);
    assert_eq!(value(&live, "reflection").as_deref(), Some("false"));
}

#[test]
fn instances_appear_by_name_in_plan_and_dot() {
    let o = tidegraph(&["plan", "graphs/ponds.ron", "--json"]);
    let json: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let origins = json["pass_origins"].as_array().unwrap();
    let mirror =
        origins.iter().find(|o| o["pass"] == "mirror_reflection").unwrap()["origin"].as_str().unwrap().to_owned();
    assert!(mirror.starts_with("graphs/water.ron:"), "{mirror}");
    assert!(
        mirror.contains("`mirror_reflection`, an instance of template `planar_reflection` at graphs/ponds.ron:11:"),
        "{mirror}"
    );
    let dot = String::from_utf8_lossy(&tidegraph(&["dot", "graphs/ponds.ron"]).stdout).into_owned();
    assert!(dot.contains("mirror_reflection") && dot.contains("pond_reflection"), "{dot}");
}

#[test]
fn dot_draws_disabled_passes_dashed_with_the_options_that_disabled_them() {
    let dot = |args: &[&str]| String::from_utf8_lossy(&tidegraph(args).stdout).into_owned();
    let off = dot(&["dot", "graphs/water.ron", "--set", "reflection=false"]);
    let line = off.lines().find(|l| l.starts_with("  \"pass:reflection\"")).unwrap_or_else(|| panic!("{off}"));
    assert!(line.contains("style=dashed") && line.contains("disabled: reflection=false"), "{line}");
    let on = dot(&["dot", "graphs/water.ron", "--set", "reflection=true"]);
    let line = on.lines().find(|l| l.starts_with("  \"pass:reflection\"")).unwrap_or_else(|| panic!("{on}"));
    assert!(!line.contains("disabled:"), "{line}");
}

#[test]
fn an_error_in_a_template_points_at_the_template_and_names_the_instance() {
    let g =
        common::shipped_variant("ponds.ron", &[("args: {\"plane\": \"mirror\", ", "args: {\"plane\": \"mirorr\", ")]);
    let e = tidegraph::compile(&g.path, None).unwrap_err().to_string();
    // The plane is used in the template, in the included water graph.
    let first = e.lines().next().unwrap();
    assert!(first.starts_with(&format!("{}:", common::repo().join("graphs/water.ron").display())), "{e}");
    assert!(first.contains("error[E0200]: unknown plane `mirorr`"), "{e}");
    assert!(e.contains("in `mirror_reflection`, an instance of template `planar_reflection`"), "{e}");
    assert!(e.contains("included from"), "{e}");
}

#[test]
fn an_error_in_an_included_file_shows_the_include_chain() {
    let t = common::temp_files(&[
        ("a.ron", "Graph(output: \"frame\", includes: [(file: \"b.ron\")], textures: [(name: \"frame\", format: Rgba8UnormSrgb)], passes: [])"),
        ("b.ron", "Graph(includes: [(file: \"c.ron\")])"),
        ("c.ron", "Graph(\n  passes: [\n    Render(name: \"x\", pipeline: \"nope\", color: [(texture: \"frame\")]),\n  ],\n)"),
    ]);
    let e = tidegraph::compile(&t.path, None).unwrap_err().to_string();
    let c = t.dir.path().join("c.ron").display().to_string();
    assert!(e.starts_with(&format!("{c}:3:33: error[E0200]: unknown pipeline `nope`")), "{e}");
    let b = e.find("included from").map(|i| &e[i..]).unwrap_or("");
    assert!(b.contains("b.ron:1:25") && b.contains("a.ron:1:42"), "{e}");
}

#[test]
fn disabled_passes_change_the_composed_graph_only() {
    // A pass whose `enabled` is false is not validated, planned or built, but is reported.
    let c = common::compile(&common::repo().join("graphs/water.ron"), None);
    assert!(c.graph.desc.passes.iter().all(|p| p.name() != "sky_reflection"));
    assert_eq!(c.composition.disabled.len(), 2);
    assert_eq!(c.composition.disabled[0].name, "no_sun_shadow");
    assert_eq!(c.composition.disabled[0].disabled_by, ["shadows=true", "technique=full"]);
    assert_eq!(c.composition.disabled[1].name, "sky_reflection");
    assert_eq!(c.composition.disabled[1].disabled_by, ["reflection=true"]);
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn set_param_changes_the_next_frame_without_a_rebuild() {
    use tidegraph::desc::ParamValue;
    use tidegraph::headless::render_frame;
    let ctx = gpu_or_skip!();
    let water = common::repo().join("graphs/water.ron");
    let options = RenderOptions { reuse: false, ..Default::default() };
    let (mut r, before) = common::render_with(ctx, common::compile(&water, None), SIZE, 1.0, options);
    let frame = tidegraph::Frame { time: 1.0, camera: None };
    r.set_param("water", "ripple_scale", ParamValue::Number(0.0)).unwrap();
    r.set_param("water", "tint", ParamValue::Vector(vec![0.3, 0.0, 0.0])).unwrap();
    let after = render_frame(ctx, &mut r, &frame).unwrap();
    assert!(before != after, "set_param changed nothing");
    // The same as a graph with those values written in.
    let written = common::shipped_variant(
        "water.ron",
        &[
            ("\"ripple_scale\": 0.02", "\"ripple_scale\": 0.0"),
            ("\"tint\": (0.0, 0.03, 0.08)", "\"tint\": (0.3, 0.0, 0.0)"),
        ],
    );
    let (_, expected) = common::render_with(ctx, common::compile(&written.path, None), SIZE, 1.0, options);
    assert!(after == expected, "set_param's frame differs from the graph with the values written in");
    // Checked against the shader's struct: names, kinds and sizes.
    let e = r.set_param("water", "ripple_scal", ParamValue::Number(0.1)).unwrap_err().to_string();
    assert!(e.contains("did you mean `ripple_scale`?"), "{e}");
    let e = r.set_param("water", "tint", ParamValue::Number(0.1)).unwrap_err().to_string();
    assert!(e.contains("does not fit member `tint`"), "{e}");
    let e = r.set_param("water", "fresnel", ParamValue::Number(0.5)).unwrap_err().to_string();
    assert!(e.contains("does not fit member `fresnel`"), "{e}");
    let e = r.set_param("watr", "tint", ParamValue::Number(0.1)).unwrap_err().to_string();
    assert!(e.contains("did you mean `water`?"), "{e}");
    assert!(render_frame(ctx, &mut r, &frame).unwrap() == after, "a refused change changed the frame");
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn reconfigure_rebuilds_with_other_options_and_reuses_pipelines() {
    let ctx = gpu_or_skip!();
    let water = common::repo().join("graphs/water.ron");
    let options = RenderOptions { reuse: false, ..Default::default() };
    let (r, _) = common::render_with(ctx, common::compile(&water, None), SIZE, 1.0, options);
    let off = Settings::none().set("reflection", "false");
    let mut r2 = r.reconfigure(&ctx.device, &ctx.queue, &off).unwrap();
    // Only the sky's fill is new; the lit and water pipelines are reused.
    assert!(r2.pipelines_built() <= 1, "{} pipelines built", r2.pipelines_built());
    let img = tidegraph::headless::render_frame(ctx, &mut r2, &tidegraph::Frame { time: 1.0, camera: None }).unwrap();
    assert!(img == render_set(ctx, &water, &off), "reconfigured frame differs from a fresh build");
    let Err(e) = r.reconfigure(&ctx.device, &ctx.queue, &Settings::none().set("reflection", "maybe")) else {
        panic!("reflection=maybe accepted");
    };
    assert!(e.to_string().contains("error[E0804]"), "{e}");
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn options_set_between_frames_keep_persistent_textures() {
    use tidegraph::reload::{LiveGraph, ReloadOutcome};
    let ctx = gpu_or_skip!();
    let g = common::shipped_variant(
        "water.ron",
        &[(r#"(name: "depth", format: Depth32Float),"#, r#"(name: "depth", format: Depth32Float, kind: Persistent),"#)],
    );
    let mut live =
        LiveGraph::with_settings(ctx, &g.path, None, SIZE, RenderOptions::default(), &Settings::none()).unwrap();
    tidegraph::headless::render_frame(ctx, live.renderer_mut(), &tidegraph::Frame::default()).unwrap();
    let before = live.renderer().texture("depth").unwrap().clone();
    let off = Settings::none().set("reflection", "false");
    assert!(matches!(live.set_options(ctx, &off), ReloadOutcome::Reloaded { .. }));
    assert!(live.renderer().texture("depth").unwrap() == &before, "the persistent texture was recreated");
    assert_eq!(live.renderer().compiled().settings, off);
    // A reload keeps the options set.
    assert!(matches!(live.reload(ctx), ReloadOutcome::Reloaded { .. }));
    assert!(live.renderer().compiled().composition.disabled.iter().any(|d| d.name == "reflection"));
    // A bad value keeps the running state.
    let bad = live.set_options(ctx, &Settings::none().set("reflection", "perhaps"));
    assert!(matches!(&bad, ReloadOutcome::Failed { message, .. } if message.contains("E0804")), "{bad:?}");
    assert_eq!(live.renderer().compiled().settings, off);
}

const TINT_GRAPH: &str = r#"Graph(
    output: "frame",
    options: [
        (name: "warm", type: Bool, default: false, define: "WARM"),
        (name: "encoding", type: Choice(["Rgba8Unorm", "Rgba8UnormSrgb"]), default: "Rgba8Unorm"),
    ],
    textures: [(name: "frame", format: ${encoding})],
    pipelines: [Render(name: "tint", shader: "tint.wgsl", vertex_layout: None, cull: None, targets: [(format: ${encoding})])],
    passes: [Render(name: "tint", pipeline: "tint", color: [(texture: "frame")])],
)"#;

const TINT_SHADER: &str = "@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4f {
    return tg_fullscreen(i);
}

@fragment
fn fs_main() -> @location(0) vec4f {
#ifdef WARM
    return vec4f(0.5, 0.2, 0.1, 1.0);
#else
    return vec4f(0.1, 0.2, 0.5, 1.0);
#endif
}
";

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn options_pick_shader_defines_and_formats() {
    let ctx = gpu_or_skip!();
    let t = common::temp_files(&[("tint.ron", TINT_GRAPH), ("tint.wgsl", TINT_SHADER)]);
    let pixel = |settings: Settings| {
        let img = render_set(ctx, &t.path, &settings);
        let p = img.get_pixel(SIZE.0 / 2, SIZE.1 / 2);
        [p[0], p[1], p[2]]
    };
    // 0.5 is 128 in a linear format and 187.5 once sRGB-encoded; 0.1 is 26 and 89.
    let close = |a: [u8; 3], b: [u8; 3]| a.iter().zip(b).all(|(x, y)| x.abs_diff(y) <= 1);
    let cases = [
        (Settings::none(), [26, 51, 128]),
        (Settings::none().set("warm", true), [128, 51, 26]),
        (Settings::none().set("warm", true).set("encoding", "Rgba8UnormSrgb"), [188, 124, 89]),
    ];
    for (settings, want) in cases {
        let got = pixel(settings.clone());
        assert!(close(got, want), "{settings:?}: {got:?}, expected {want:?}");
    }
}

#[test]
fn a_shader_error_only_under_an_options_define_is_found_by_every_configuration() {
    let broken = TINT_SHADER.replace("return vec4f(0.5, 0.2, 0.1, 1.0);", "return vec3f(0.5, 0.2, 0.1);");
    let t = common::temp_files(&[("tint.ron", TINT_GRAPH), ("tint.wgsl", &broken)]);
    assert!(tidegraph::check(&t.path).is_ok(), "the default configuration does not define WARM");
    let e = tidegraph::check_all_configurations(&t.path).unwrap_err().to_string();
    assert!(e.contains("tint.wgsl:") && e.contains("WARM defined"), "{e}");
    assert!(e.contains("in the configuration warm=true, encoding=Rgba8Unorm"), "{e}");
    assert!(!e.contains("warm=false"), "{e}");
}

#[test]
fn every_configuration_is_validated_under_each_capability_define() {
    // Under DEPTH_LOAD (every backend but GL) the shader reads a binding the graph does not
    // give: the plain variant validates, the adapter's would be refused by wgpu.
    let shader = TINT_SHADER.replace(
        "@fragment\nfn fs_main() -> @location(0) vec4f {\n",
        "#ifdef DEPTH_LOAD\n@group(0) @binding(1) var<uniform> shade: vec4f;\n#endif\n@fragment\nfn fs_main() -> @location(0) vec4f {\n#ifdef DEPTH_LOAD\n    if shade.x > 2.0 { discard; }\n#endif\n",
    );
    assert!(shader.contains("binding(1)"));
    let t = common::temp_files(&[("tint.ron", TINT_GRAPH), ("tint.wgsl", &shader)]);
    assert!(tidegraph::check(&t.path).is_ok(), "the plain variant is valid");
    let e = tidegraph::check_all_configurations(&t.path).unwrap_err().to_string();
    assert!(e.contains("error[E0506]") && e.contains("`shade` (group 0, binding 1)"), "{e}");
    assert!(e.contains("in the configuration warm=false, encoding=Rgba8Unorm, with DEPTH_LOAD defined"), "{e}");
    assert!(!e.contains("DEPTH_LOAD undefined"), "{e}");
    // The graph's own shader, with no capability define: one validation per configuration.
    let t = common::temp_files(&[("tint.ron", TINT_GRAPH), ("tint.wgsl", TINT_SHADER)]);
    let r = tidegraph::check_all_configurations(&t.path).unwrap();
    assert_eq!((r.checked, r.validations), (4, 4));
    assert!(r.capabilities.is_empty());
    // The water's shaders test both: four validations per configuration.
    let r = tidegraph::check_all_configurations(common::repo().join("graphs/water.ron")).unwrap();
    assert_eq!(r.capabilities, ["CLIP_DISTANCES", "DEPTH_LOAD"]);
    assert_eq!(r.validations, 4 * r.checked);
    let o = tidegraph(&["validate", "--all-configurations", "graphs/water.ron"]);
    let out = String::from_utf8_lossy(&o.stdout);
    let want = format!("each with and without CLIP_DISTANCES and DEPTH_LOAD: {} validation(s))", r.validations);
    assert!(out.contains(&want), "{out}");
}
