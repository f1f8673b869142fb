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
