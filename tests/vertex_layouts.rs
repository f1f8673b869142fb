//! Vertex layouts as data: the `Mesh` shorthand and its spelt-out attributes draw the same
//! pixels; attributes in their own buffers (tangents, colours) reach the shader; what wgpu
//! would refuse is refused by validation.

mod common;

use tidegraph::Code;

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn spelt_out_attributes_draw_what_the_mesh_shorthand_draws() {
    let ctx = gpu_or_skip!();
    let shorthand = common::shipped_variant("mirror_floor.ron", &[]);
    let spelt = common::shipped_variant(
        "mirror_floor.ron",
        &[(
            "shader: \"../shaders/lit.wgsl\",",
            "shader: \"../shaders/lit.wgsl\", vertex_layout: Attributes([(semantic: Uv0, location: 2), (semantic: Position, location: 0), (semantic: Normal, location: 1)]),",
        )],
    );
    let (_, a) = common::render(ctx, &shorthand.path, None, (96, 64), 0.5);
    let (_, b) = common::render(ctx, &spelt.path, None, (96, 64), 0.5);
    assert!(common::distinct_colors(&a) > 20, "the frame shows the scene");
    assert!(a.as_raw() == b.as_raw(), "the two layouts differ in pixels");
}

/// A shader that shows one attribute as colour: tangent xyz, or the vertex colour.
const SHOW: &str = r#"
@group(0) @binding(0) var<uniform> frame: TgFrame;
@group(1) @binding(0) var<uniform> object: TgObject;
struct VsOut { @builtin(position) clip: vec4f, @location(0) value: vec4f }
@vertex fn vs_main(@location(0) position: vec3f, @location(3) value: vec4f) -> VsOut {
    return VsOut(frame.view_proj * object.world * vec4f(position, 1.0), value);
}
@fragment fn fs_main(v: VsOut) -> @location(0) vec4f { return vec4f(v.value.xyz * 0.5 + 0.5, 1.0); }
"#;

fn show(semantic: &str) -> common::TempGraph {
    let graph = format!(
        r#"Graph(
    scene: "{{repo}}/tests/gltf/normal_quad.glb",
    output: "frame",
    textures: [(name: "frame", format: Rgba8Unorm, size: Fixed(32, 32)), (name: "depth", format: Depth32Float, size: Fixed(32, 32))],
    pipelines: [Render(name: "show", shader: "show.wgsl", cull: None, depth: (format: Depth32Float),
        vertex_layout: Attributes([(semantic: Position, location: 0), (semantic: {semantic}, location: 3)]),
        targets: [(format: Rgba8Unorm)], uniforms: [Frame, Object])],
    passes: [Render(name: "draw", pipeline: "show", color: [(texture: "frame", load: Clear(0.0, 0.0, 0.0, 1.0))], depth: (texture: "depth"), draw: Objects())],
)"#
    );
    common::temp_files(&[("g.ron", &graph), ("show.wgsl", SHOW)])
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn tangents_and_colours_come_from_their_own_buffers() {
    let ctx = gpu_or_skip!();
    // The quad's generated tangent is +x: shown as (1, 0.5, 0.5).
    let g = show("Tangent");
    let (_, img) = common::render(ctx, &g.path, None, (32, 32), 0.0);
    let p = img.get_pixel(16, 16);
    assert!(p[0] > 250 && (p[1] as i32 - 128).abs() < 3 && (p[2] as i32 - 128).abs() < 3, "{p:?}");
    // The file has no colours: white, shown as (1, 1, 1).
    let g = show("Color");
    let (_, img) = common::render(ctx, &g.path, None, (32, 32), 0.0);
    let p = img.get_pixel(16, 16);
    assert!(p[0] > 250 && p[1] > 250 && p[2] > 250, "{p:?}");
}

#[test]
fn what_wgpu_refuses_does_not_validate() {
    for (file, code) in [
        ("tests/bad/vertex_input_without_layout.ron", Code::VertexInputMismatch),
        ("tests/bad/vertex_input_wrong_type.ron", Code::VertexInputMismatch),
        ("tests/bad/stage_interface_mismatch.ron", Code::StageInterfaceMismatch),
        ("tests/bad/mesh_missing_attribute.ron", Code::MissingAttribute),
    ] {
        let e = tidegraph::check(common::repo().join(file)).unwrap_err();
        assert!(e.errors().any(|d| d.code == code), "{file}: {e}");
    }
}
