//! Embedding tidegraph in an application that owns its `wgpu::Device` and `Queue`:
//! load a graph, then record it into the application's encoder and target view.
//!
//! `cargo run --release --example embed -- graphs/mirror_floor.ron embed.png`

use tidegraph::gpu::read_texture;
use tidegraph::{Frame, Renderer};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let graph = args.next().unwrap_or_else(|| "graphs/mirror_floor.ron".into());
    let out = args.next().unwrap_or_else(|| "embed.png".into());

    // The application's own device.
    let instance = wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
    let adapter = pollster::block_on(instance.request_adapter(&Default::default()))?;
    let (device, queue) = pollster::block_on(adapter.request_device(&Default::default()))?;

    // The graph, checked without the GPU, then realized on the application's device.
    let compiled = tidegraph::compile(graph.as_ref(), None).map_err(|e| e.to_string())?;
    let size = (800, 450);
    let mut renderer = Renderer::new(&device, &queue, compiled, size)?;

    // The application's own target, of the graph's output format.
    let target = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("app target"),
        size: wgpu::Extent3d { width: size.0, height: size.1, depth_or_array_layers: 1 },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Rgba8UnormSrgb,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    });
    let view = target.create_view(&Default::default());

    // The application's own encoder: the graph records into it, the application submits.
    let mut encoder = device.create_command_encoder(&Default::default());
    renderer.render(&queue, &mut encoder, &Frame { time: 1.0, camera: None }, Some(&view));
    queue.submit([encoder.finish()]);

    read_texture(&device, &queue, &target)?.save(&out)?;
    println!("wrote {out}");
    Ok(())
}
