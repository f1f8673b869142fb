//! Textures the application made on its own device, used by materials of the world: drawn
//! as they hold (left half green, right half blue, seen from above), and one of the wrong
//! colour space refused with a typed error while the last good frame stays.

mod common;

use tidegraph::gpu::{RenderOptions, Renderer};
use tidegraph::headless::render_frame;
use tidegraph::world::{MeshBuilder, ObjectSpec};
use tidegraph::Frame;

const GRAPH: &str = r#"Graph(
    scene: "scene.ron",
    output: "frame",
    textures: [(name: "frame", format: Rgba8Unorm, size: Fixed(32, 32)), (name: "depth", format: Depth32Float, size: Fixed(32, 32))],
    pipelines: [Render(name: "unlit", shader: "unlit.wgsl", cull: None, depth: (format: Depth32Float),
        vertex_layout: Attributes([(semantic: Position, location: 0), (semantic: Uv0, location: 3)]),
        targets: [(format: Rgba8Unorm)], uniforms: [Frame, Object],
        material: [Texture(binding: 2, slot: "base_color"), TextureSampler(binding: 3, slot: "base_color")])],
    passes: [Render(name: "draw", pipeline: "unlit", color: [(texture: "frame", load: Clear(1.0, 0.0, 0.0, 1.0))], depth: (texture: "depth"), draw: Objects(tags: ["app"]))],
)"#;

const SCENE: &str = r#"Scene(
    materials: [(name: "plain")],
    cameras: [(name: "top", eye: (0.0, 4.0, 0.0), target: (0.0, 0.0, 0.0), up: (0.0, 0.0, -1.0), fov_y: 40.0)],
)"#;

/// A 4x4 texture of `format`: its left two columns green, its right two blue.
fn halves(ctx: &tidegraph::gpu::GpuContext, format: wgpu::TextureFormat) -> wgpu::Texture {
    let t = ctx.device.create_texture(&wgpu::TextureDescriptor {
        label: Some("app texture"),
        size: wgpu::Extent3d { width: 4, height: 4, depth_or_array_layers: 1 },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    let texels: Vec<u8> = (0..16).flat_map(|i| if i % 4 < 2 { [0, 255, 0, 255] } else { [0, 0, 255, 255] }).collect();
    ctx.queue.write_texture(
        t.as_image_copy(),
        &texels,
        wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(16), rows_per_image: None },
        t.size(),
    );
    t
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn an_application_texture_is_sampled_and_one_of_the_wrong_colour_space_is_refused() {
    let ctx = gpu_or_skip!();
    let t = common::temp_files(&[("graph.ron", GRAPH), ("scene.ron", SCENE), ("unlit.wgsl", common::UNLIT_WGSL)]);
    let c = common::compile(&t.path, None);
    let options = RenderOptions { reuse: false, ..Default::default() };
    let mut r = Renderer::with_options(&ctx.device, &ctx.queue, c, (32, 32), options).unwrap();
    let w = r.world_mut();
    // A 2x2 quad facing up, u running along x, seen from above with -z at the image's top.
    let quad = MeshBuilder::new("quad", vec![[-1.0, 0.0, -1.0], [1.0, 0.0, -1.0], [1.0, 0.0, 1.0], [-1.0, 0.0, 1.0]])
        .normals(vec![[0.0, 1.0, 0.0]; 4])
        .uv0(vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
        .indices(vec![0, 2, 1, 0, 3, 2])
        .build()
        .unwrap();
    let quad = w.add_mesh(quad);
    w.add_gpu_texture("app:halves", halves(ctx, wgpu::TextureFormat::Rgba8UnormSrgb));
    let mut m = w.material(w.material_named("plain").unwrap()).unwrap().clone();
    m.name = "halves".into();
    m.textures.insert("base_color".into(), "app:halves".into());
    let m = w.add_material(m);
    w.add_object(ObjectSpec::new(quad, m).tagged(["app"])).unwrap();
    let img = render_frame(ctx, &mut r, &Frame::default()).unwrap();
    assert!(r.world_error().is_none(), "{:?}", r.world_error());
    let (left, right) = (img.get_pixel(12, 16).0, img.get_pixel(20, 16).0);
    assert!(left[1] > 200 && left[0] < 30 && left[2] < 30, "left half {left:?} is not the texture's green");
    assert!(right[2] > 200 && right[0] < 30 && right[1] < 30, "right half {right:?} is not the texture's blue");
    assert_eq!(img.get_pixel(1, 1).0, [255, 0, 0, 255], "the clear colour around the quad");

    // Linear data in a colour slot: refused, and the frame drawn as it was.
    let w = r.world_mut();
    w.add_gpu_texture("app:linear", halves(ctx, wgpu::TextureFormat::Rgba8Unorm));
    let mut m = w.material(w.material_named("plain").unwrap()).unwrap().clone();
    m.name = "linear".into();
    m.textures.insert("base_color".into(), "app:linear".into());
    w.add_material(m);
    let again = render_frame(ctx, &mut r, &Frame::default()).unwrap();
    let err = r.world_error().expect("a linear texture in the base colour slot is refused");
    assert!(err.contains("material `linear`") && err.contains("base_color") && err.contains("Rgba8Unorm"), "{err}");
    assert_eq!(again.as_raw(), img.as_raw(), "the last good state is drawn meanwhile");
}
