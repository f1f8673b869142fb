//! Templates holding instances of other templates: names derived from the enclosing
//! instance's, typed arguments passed through, cycles and runaway nesting reported.

mod common;

use tidegraph::gpu::RenderOptions;

/// Four tiles, each a nested instance, side by side across an 8 x 2 frame: `pair` holds two
/// `tile`s, and the graph holds two `pair`s.
const NESTED: &str = r#"Graph(
    output: "frame",
    templates: [
        (
            name: "tile",
            params: [(name: "color", type: Color), (name: "x", type: Number), (name: "after", type: Name)],
            passes: [
                Render(
                    name: "$name",
                    pipeline: "fill",
                    color: [(texture: "frame", load: Load)],
                    draw: FullScreen,
                    viewport: Fraction(x: $x, y: 0.0, width: 0.25, height: 1.0),
                    inputs: [Params(binding: 0)],
                    params: {"color": $color},
                    after: ["$after"],
                ),
            ],
        ),
        (
            name: "pair",
            params: [
                (name: "first", type: Color),
                (name: "second", type: Color, default: (0.0, 1.0, 0.0, 1.0)),
                (name: "x", type: Number),
                (name: "second_x", type: Number),
                (name: "after", type: Name),
            ],
            instances: [
                (template: "tile", name: "${name}_first", args: {"color": $first, "x": $x, "after": $after}),
                (template: "tile", name: "${name}_second", args: {"color": $second, "x": $second_x, "after": "${name}_first"}),
            ],
        ),
    ],
    instances: [
        (template: "pair", name: "a", args: {"first": (1.0, 0.0, 0.0, 1.0), "x": 0.0, "second_x": 0.25, "after": "clear"}),
        (template: "pair", name: "b", args: {
            "first": (0.0, 0.0, 1.0, 1.0), "second": (1.0, 1.0, 0.0, 1.0), "x": 0.5, "second_x": 0.75, "after": "a_second",
        }),
    ],
    textures: [(name: "frame", format: Rgba8UnormSrgb)],
    pipelines: [Render(name: "fill", shader: "{repo}/shaders/fill.wgsl", vertex_layout: None, targets: [(format: Rgba8UnormSrgb)])],
    passes: [
        Render(name: "clear", pipeline: "fill", color: [(texture: "frame")], draw: FullScreen,
               inputs: [Params(binding: 0)], params: {"color": (0.0, 0.0, 0.0, 1.0)}),
    ],
)"#;

#[test]
fn nested_instances_are_named_from_the_outer_and_listed() {
    let t = common::temp_files(&[("nested.ron", NESTED)]);
    let c = common::compile(&t.path, None);
    let mut got = c.composition.instances.clone();
    got.sort();
    let want: Vec<(String, String)> = [
        ("a", "pair"),
        ("a_first", "tile"),
        ("a_second", "tile"),
        ("b", "pair"),
        ("b_first", "tile"),
        ("b_second", "tile"),
    ]
    .iter()
    .map(|(i, t)| (i.to_string(), t.to_string()))
    .collect();
    assert_eq!(got, want);
    // A nested pass's origin names its own instance and the one that holds it.
    let origin = &c.composition.origins["b_second"];
    let inner = origin.find("in `b_second`, an instance of template `tile`").unwrap_or_else(|| panic!("{origin}"));
    let outer = origin.find("in `b`, an instance of template `pair`").unwrap_or_else(|| panic!("{origin}"));
    assert!(inner < outer, "innermost first: {origin}");
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn typed_arguments_pass_through_nested_instances() {
    let ctx = gpu_or_skip!();
    let t = common::temp_files(&[("nested.ron", NESTED)]);
    let c = common::compile(&t.path, None);
    let (_, img) = common::render_with(ctx, c, (8, 2), 0.0, RenderOptions { reuse: false, ..Default::default() });
    img.save("/tmp/tidegraph_nested_templates.png").ok();
    // Two columns per tile: red and the `pair` default green from `a`, blue and yellow from `b`.
    let want = [[255, 0, 0], [0, 255, 0], [0, 0, 255], [255, 255, 0]];
    for y in 0..2 {
        for x in 0..8 {
            let p = img.get_pixel(x, y);
            assert_eq!([p[0], p[1], p[2]], want[x as usize / 2], "pixel ({x}, {y})");
        }
    }
}

#[test]
fn a_template_cycle_is_located_with_its_chain() {
    let t = common::temp_files(&[(
        "cycle.ron",
        "Graph(\n  output: \"frame\",\n  templates: [\n    (name: \"a\", instances: [(template: \"b\", name: \"${name}_b\")]),\n    (name: \"b\", instances: [(template: \"a\", name: \"${name}_a\")]),\n  ],\n  instances: [(template: \"a\", name: \"x\")],\n  textures: [(name: \"frame\", format: Rgba8UnormSrgb)],\n  passes: [],\n)",
    )]);
    let e = tidegraph::compile(&t.path, None).unwrap_err().to_string();
    let first = e.lines().next().unwrap();
    assert!(first.ends_with("cycle.ron:5:40: error[E0807]: template `a` instantiates itself: a -> b -> a"), "{e}");
    // The instances that led there, innermost first.
    let b = e.find("in `x_b`, an instance of template `b`").unwrap_or_else(|| panic!("{e}"));
    let a = e.find("in `x`, an instance of template `a` at").unwrap_or_else(|| panic!("{e}"));
    assert!(b < a, "{e}");
}

#[test]
fn nesting_is_bounded() {
    // t0 holds t1 holds ... t9: ten distinct templates, one more level than allowed.
    let mut templates = String::new();
    for i in 0..10 {
        let inner = if i < 9 {
            format!("instances: [(template: \"t{}\", name: \"${{name}}_{}\")]", i + 1, i + 1)
        } else {
            String::new()
        };
        templates.push_str(&format!("    (name: \"t{i}\", {inner}),\n"));
    }
    let text = format!(
        "Graph(\n  output: \"frame\",\n  templates: [\n{templates}  ],\n  instances: [(template: \"t0\", name: \"x\")],\n  textures: [(name: \"frame\", format: Rgba8UnormSrgb)],\n  passes: [],\n)"
    );
    let t = common::temp_files(&[("deep.ron", &text)]);
    let e = tidegraph::compile(&t.path, None).unwrap_err().to_string();
    // x is an instance of t0, ..., x_1_..._7 of t7: eight deep; t8's instance, in t7, is one too many.
    assert!(
        e.lines().next().unwrap().ends_with("deep.ron:11:41: error[E0808]: instances nest more than 8 templates deep"),
        "{e}"
    );
}

/// A file meant to be included more than once, with plain names (no `$prefix`): its own
/// texture `tile`, red on the left and blue on the right, one half from a template.
const TILE: &str = r#"Graph(
    templates: [(name: "swatch", params: [(name: "color", type: Color), (name: "after", type: Name)], passes: [
        Render(name: "$name", pipeline: "fill", color: [(texture: "tile", load: Load)], draw: FullScreen,
               viewport: Fraction(x: 0.5, y: 0.0, width: 0.5, height: 1.0),
               inputs: [Params(binding: 0)], params: {"color": $color}, after: ["$after"]),
    ])],
    instances: [(template: "swatch", name: "right", args: {"color": (0.0, 0.0, 1.0, 1.0), "after": "left"})],
    textures: [(name: "tile", format: Rgba8UnormSrgb)],
    pipelines: [
        Render(name: "fill", shader: "{repo}/shaders/fill.wgsl", vertex_layout: None, targets: [(format: Rgba8UnormSrgb)]),
        Render(name: "present", shader: "{repo}/shaders/present.wgsl", vertex_layout: None, targets: [(format: Rgba8UnormSrgb)]),
    ],
    passes: [
        Render(name: "left", pipeline: "fill", color: [(texture: "tile", load: Clear(0.0, 0.0, 0.0, 1.0))], draw: FullScreen,
               viewport: Fraction(x: 0.0, y: 0.0, width: 0.5, height: 1.0),
               inputs: [Params(binding: 0)], params: {"color": (1.0, 0.0, 0.0, 1.0)}),
    ],
)"#;

/// `tile.ron` twice: the frame's left half from `a_tile`'s, its right half from `b_tile`'s.
const TWICE: &str = r#"Graph(
    output: "frame",
    includes: [(file: "tile.ron", prefix: "a_"), (file: "tile.ron", prefix: "b_")],
    textures: [(name: "frame", format: Rgba8UnormSrgb)],
    passes: [
        Render(name: "show_a", pipeline: "a_present", color: [(texture: "frame", load: Clear(0.0, 0.0, 0.0, 1.0))],
               draw: FullScreen, viewport: Fraction(x: 0.0, y: 0.0, width: 0.5, height: 1.0),
               inputs: [Texture(binding: 1, texture: "a_tile")]),
        Render(name: "show_b", pipeline: "b_present", color: [(texture: "frame", load: Load)],
               draw: FullScreen, viewport: Fraction(x: 0.5, y: 0.0, width: 0.5, height: 1.0),
               inputs: [Texture(binding: 1, texture: "b_tile")], after: ["show_a"]),
    ],
)"#;

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn an_include_prefix_goes_on_every_name_of_the_file_and_its_references() {
    let t = common::temp_files(&[("twice.ron", TWICE), ("tile.ron", TILE)]);
    let c = common::compile(&t.path, None);
    let names = |v: Vec<&str>| v.into_iter().map(str::to_owned).collect::<Vec<_>>();
    let passes = names(c.graph.desc.passes.iter().map(|p| p.name()).collect());
    assert_eq!(passes, ["show_a", "show_b", "a_left", "a_right", "b_left", "b_right"]);
    let pipelines = names(c.graph.desc.pipelines.iter().map(|p| p.name()).collect());
    assert_eq!(pipelines, ["a_fill", "a_present", "b_fill", "b_present"]);
    let textures = names(c.graph.desc.textures.iter().map(|t| t.name.as_str()).collect());
    assert_eq!(textures, ["frame", "a_tile", "b_tile"]);
    // A `Name` argument naming the file's own pass follows its prefix, as do the template's
    // and the instance's names.
    let right = c.graph.desc.passes.iter().find(|p| p.name() == "b_right").unwrap();
    assert_eq!(right.after(), ["b_left"]);
    let mut inst = c.composition.instances.clone();
    inst.sort();
    assert_eq!(inst, [("a_right".to_owned(), "a_swatch".to_owned()), ("b_right".to_owned(), "b_swatch".to_owned())]);

    let ctx = gpu_or_skip!();
    let (_, img) = common::render_with(ctx, c, (8, 2), 0.0, RenderOptions { reuse: false, ..Default::default() });
    for y in 0..2 {
        for x in 0..8 {
            let p = img.get_pixel(x, y);
            let (red, blue) = (p[0] > 150 && p[2] < 30, p[2] > 150 && p[0] < 30);
            assert!(if x < 4 { red } else { blue }, "pixel ({x}, {y}) is {p:?}");
        }
    }
}

#[test]
fn a_name_the_prefix_makes_twice_is_located() {
    let twice = TWICE.replace(
        "    passes: [\n",
        "    passes: [\n        Render(name: \"a_left\", pipeline: \"a_fill\", color: [(texture: \"a_tile\", load: Load)], draw: FullScreen, inputs: [Params(binding: 0)], params: {\"color\": (1.0, 1.0, 1.0, 1.0)}),\n",
    );
    let t = common::temp_files(&[("twice.ron", &twice), ("tile.ron", TILE)]);
    let e = tidegraph::compile(&t.path, None).unwrap_err().to_string();
    let first = e.lines().next().unwrap();
    assert!(first.ends_with("tile.ron:14:22: error[E0809]: two passes are named `a_left`"), "{e}");
    assert!(e.contains("`left` in ") && e.contains("becomes `a_left` by the include's prefix `a_`"), "{e}");
    assert!(e.contains("the other is at ") && e.contains("twice.ron:6:"), "{e}");
    assert!(e.contains("included from "), "{e}");
}

fn tidegraph_cli(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_tidegraph")).args(args).current_dir(common::repo()).output().unwrap()
}

fn pairs(v: &[(&str, &str)]) -> Vec<(String, String)> {
    v.iter().map(|(a, b)| (a.to_string(), b.to_string())).collect()
}

#[test]
fn one_planar_water_per_plane_makes_its_refraction_and_reflection() {
    // The pool names its textures as the water pass reads them; the pond takes the default
    // names, derived from its own.
    let water = common::compile(&common::repo().join("graphs/water.ron"), None);
    let comp = &water.composition;
    let want =
        pairs(&[("pool", "planar_water"), ("refraction", "planar_refraction"), ("reflection", "planar_reflection")]);
    assert_eq!(comp.instances, want);
    assert_eq!(comp.instance_parents, [None, Some(0), Some(0)]);
    let textures: Vec<&str> = water.graph.desc.textures.iter().map(|t| t.name.as_str()).collect();
    for t in ["reflection", "reflection_depth", "refraction", "refraction_depth"] {
        assert!(textures.contains(&t), "{t} missing from {textures:?}");
        assert_eq!(comp.made_by.textures[t], if t.starts_with("refl") { 2 } else { 1 }, "{t}");
    }
    let ponds = common::compile(&common::repo().join("graphs/ponds.ron"), None);
    let comp = &ponds.composition;
    let want = pairs(&[
        ("pond", "planar_water"),
        ("pond_refraction", "planar_refraction"),
        ("pond_reflection", "planar_reflection"),
        ("mirror_reflection", "planar_reflection"),
    ]);
    assert_eq!(comp.instances, want);
    assert_eq!(comp.instance_parents, [None, Some(0), Some(0), None]);
    // The pond's passes say which instance made them, and in which instance that stands.
    let origin = &comp.origins["pond_reflection"];
    let inner = origin.find("in `pond_reflection`, an instance of template `planar_reflection` at ");
    let outer = origin.find("in `pond`, an instance of template `planar_water` at ");
    assert!(origin.contains("graphs/ponds.ron:10:42; included from"), "{origin}");
    assert!(inner.is_some() && outer.is_some() && inner < outer, "{origin}");
}

#[test]
fn plan_and_dot_show_instances_nested() {
    let o = tidegraph_cli(&["plan", "graphs/water.ron", "--json"]);
    let json: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let instances = json["instances"].as_array().unwrap();
    let of = |n: &str| instances.iter().find(|i| i["name"] == n).unwrap_or_else(|| panic!("{instances:?}")).clone();
    assert_eq!(of("pool")["in"], serde_json::Value::Null);
    assert_eq!(of("reflection")["in"], "pool");
    assert_eq!(of("refraction")["template"], "planar_refraction");
    let dot = String::from_utf8_lossy(&tidegraph_cli(&["dot", "graphs/water.ron"]).stdout).into_owned();
    let line = |needle: &str| dot.lines().position(|l| l.contains(needle)).unwrap_or_else(|| panic!("{needle}: {dot}"));
    let indent = |i: usize| dot.lines().nth(i).unwrap().len() - dot.lines().nth(i).unwrap().trim_start().len();
    let (pool, reflection, pass) = (
        line("subgraph \"cluster_pool\""),
        line("subgraph \"cluster_reflection\""),
        line("\"pass:reflection\" [label"),
    );
    // The reflection's box inside the pool's, its pass inside its own box.
    assert!(pool < reflection && reflection < pass, "{dot}");
    assert_eq!((indent(pool), indent(reflection), indent(pass)), (2, 4, 6), "{dot}");
    assert!(dot.contains("label=\"reflection: planar_reflection\""), "{dot}");
    assert_eq!(indent(line("\"pass:water\" [label")), 2, "the water pass is the graph's own: {dot}");
}

/// The water graph with its pool instance's arguments edited, compiled: the error text.
fn water_error(edits: &[(&str, &str)]) -> (String, String) {
    let g = common::shipped_variant("water.ron", edits);
    let text = std::fs::read_to_string(&g.path).unwrap();
    (tidegraph::compile(&g.path, None).unwrap_err().to_string(), text)
}

/// `line:col` of the first occurrence of `needle` in `text`, plus `skip` characters.
fn place(text: &str, needle: &str, skip: usize) -> String {
    let at = text.find(needle).unwrap() + skip;
    let line = text[..at].lines().count() + usize::from(text[..at].ends_with('\n'));
    let col = at - text[..at].rfind('\n').map_or(0, |n| n + 1) + 1;
    format!("{line}:{col}")
}

#[test]
fn a_name_argument_that_collides_is_located_where_it_was_given() {
    // The reflection named as the refraction already is.
    let (e, text) = water_error(&[("\"reflection\": \"reflection\",", "\"reflection\": \"refraction\",")]);
    let at = place(&text, "\"reflection\": \"refraction\"", "\"reflection\": ".len());
    let first = e.lines().next().unwrap();
    assert!(
        first.ends_with(&format!(
            "water.ron:{at}: error[E0810]: instance `refraction` of template `planar_reflection` makes names other items already have: texture `refraction`, texture `refraction_depth`, pass `refraction`"
        )),
        "{e}"
    );
    assert!(e.contains("the other texture `refraction` is at "), "{e}");
    assert!(e.contains("in `pool`, an instance of template `planar_water`"), "{e}");
    // Once, for the three names the argument made.
    assert_eq!(e.matches("error[").count(), 1, "{e}");
}

#[test]
fn a_name_parameter_is_checked_like_the_others() {
    let (e, text) = water_error(&[("\"reflection\": \"reflection\",", "\"reflektion\": \"reflection\",")]);
    let at = place(&text, "\"reflektion\"", 0);
    assert!(
        e.lines()
            .next()
            .unwrap()
            .ends_with(&format!("water.ron:{at}: error[E0802]: template `planar_water` has no parameter `reflektion`")),
        "{e}"
    );
    assert!(e.contains("did you mean `reflection`?"), "{e}");
    let (e, text) = water_error(&[("\"refraction\": \"refraction\",", "\"refraction\": 2,")]);
    let at = place(&text, "\"refraction\": 2", "\"refraction\": ".len());
    assert!(
        e.lines().next().unwrap().ends_with(&format!(
            "water.ron:{at}: error[E0803]: parameter `refraction` of template `planar_water`: `2` is not a name (a string)"
        )),
        "{e}"
    );
    // A default that names no parameter, found with the instance that reads it.
    let (e, _) = water_error(&[
        ("default: \"${name}_refraction\"", "default: \"${nam}_refraction\""),
        ("\"refraction\": \"refraction\",", ""),
    ]);
    assert!(e.contains("error[E0805]: `$nam` names no option or template parameter; did you mean `name`?"), "{e}");
}
