//! The showcase's water frame written by hand in plain wgpu, with no graph: the baseline that
//! `tidegraph bench --against-baseline` measures the graph against. Same shaders, meshes,
//! draws, formats, sizes and uniform values as `graphs/water.ron` with its scene; everything
//! that the graph file says is written out here as code.
//!
//! It lives outside `src/` because it knows about water; the CLI and a test include it.

use std::num::NonZeroU64;
use std::path::Path;

use bytemuck::{Pod, Zeroable};
use glam::{Mat4, Vec4};
use tidegraph::gpu::{GpuMesh, GpuTimer};
use tidegraph::scene::{Light, Scene};
use tidegraph::shader::{ShaderInfo, CLIP_DISTANCES, DEPTH_LOAD};
use tidegraph::uniforms::{FrameUniforms, LightUniform, ObjectUniforms, MAX_LIGHTS};

/// `WaterParams` of `shaders/water.wgsl`, laid out by hand.
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct WaterParams {
    scroll_dir: [f32; 2],
    scroll_period: f32,
    ripple_scale: f32,
    tint: [f32; 3],
    refraction_weight: f32,
    fresnel: u32,
    f0: f32,
    sun_specular: u32,
    sun_shininess: f32,
    shore_softness: f32,
    depth_check: u32,
    normal_strength: f32,
    _pad: f32,
    deep_color: [f32; 3],
    clarity: f32,
}

const PARAMS: WaterParams = WaterParams {
    scroll_dir: [0.0, 1.0],
    scroll_period: 40.0,
    ripple_scale: 0.02,
    tint: [0.0, 0.03, 0.08],
    refraction_weight: 0.6,
    fresnel: 1,
    f0: 0.02,
    sun_specular: 1,
    sun_shininess: 200.0,
    shore_softness: 0.35,
    depth_check: 1,
    normal_strength: 0.6,
    _pad: 0.0,
    deep_color: [0.02, 0.12, 0.16],
    clarity: 1.6,
};

const SKY: wgpu::Color = wgpu::Color { r: 0.45, g: 0.62, b: 0.85, a: 1.0 };
const MURK: wgpu::Color = wgpu::Color { r: 0.02, g: 0.06, b: 0.08, a: 1.0 };

struct Target {
    texture: wgpu::Texture,
    view: wgpu::TextureView,
}

/// The three lit passes, then the water pass.
const REFRACTION: usize = 0;
const REFLECTION: usize = 1;
const MAIN: usize = 2;

/// The water frame, by hand.
pub struct HandWritten {
    frame: Target,
    depth: Target,
    refraction: Target,
    refraction_depth: Target,
    reflection: Target,
    reflection_depth: Target,
    lit_back: wgpu::RenderPipeline,
    lit_front: wgpu::RenderPipeline,
    water: wgpu::RenderPipeline,
    lit_frames: Vec<wgpu::BindGroup>,
    materials: Vec<wgpu::BindGroup>,
    water_frame: wgpu::BindGroup,
    water_object: wgpu::BindGroup,
    meshes: Vec<GpuMesh>,
    /// Per lit pass: (object, uniform offset); then the water object's offset.
    draws: [Vec<(usize, u32)>; 3],
    water_draw: (usize, u32),
    frame_offsets: [u64; 4],
    uniforms: wgpu::Buffer,
    cpu: Vec<u8>,
    size: (u32, u32),
    timer: Option<GpuTimer>,
    /// Microseconds to record the last frame.
    pub cpu_us: f64,
}

fn target(device: &wgpu::Device, size: (u32, u32), format: wgpu::TextureFormat, sampled: bool) -> Target {
    let mut usage = wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC;
    if sampled {
        usage |= wgpu::TextureUsages::TEXTURE_BINDING;
    }
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: None,
        size: wgpu::Extent3d { width: size.0, height: size.1, depth_or_array_layers: 1 },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage,
        view_formats: &[],
    });
    let view = texture.create_view(&Default::default());
    Target { texture, view }
}

fn image(device: &wgpu::Device, queue: &wgpu::Queue, path: &Path, format: wgpu::TextureFormat) -> wgpu::TextureView {
    use wgpu::util::DeviceExt;
    let img = image::open(path).expect("baseline image").to_rgba8();
    device
        .create_texture_with_data(
            queue,
            &wgpu::TextureDescriptor {
                label: None,
                size: wgpu::Extent3d { width: img.width(), height: img.height(), depth_or_array_layers: 1 },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage: wgpu::TextureUsages::TEXTURE_BINDING,
                view_formats: &[],
            },
            wgpu::util::TextureDataOrder::LayerMajor,
            img.as_raw(),
        )
        .create_view(&Default::default())
}

fn entry(binding: u32, ty: wgpu::BindingType) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry { binding, visibility: wgpu::ShaderStages::VERTEX_FRAGMENT, ty, count: None }
}

fn uniform(size: usize, dynamic: bool) -> wgpu::BindingType {
    wgpu::BindingType::Buffer {
        ty: wgpu::BufferBindingType::Uniform,
        has_dynamic_offset: dynamic,
        min_binding_size: NonZeroU64::new(size as u64),
    }
}

fn texture(sample_type: wgpu::TextureSampleType) -> wgpu::BindingType {
    wgpu::BindingType::Texture { sample_type, view_dimension: wgpu::TextureViewDimension::D2, multisampled: false }
}

const FLOAT: wgpu::TextureSampleType = wgpu::TextureSampleType::Float { filterable: true };
const SAMPLER: wgpu::BindingType = wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering);

impl HandWritten {
    /// Whether a compiled graph is the one this program writes out by hand.
    #[allow(dead_code)] // used by the CLI's bench, not by the test
    pub fn renders(c: &tidegraph::Compiled) -> bool {
        let names: std::collections::BTreeSet<&str> = c.graph.desc.passes.iter().map(|p| p.name()).collect();
        names == ["main", "reflection", "refraction", "water"].into_iter().collect()
            && c.scene.planes.contains_key("water")
    }

    /// Builds everything for the scene `pool.ron` at `size`; `root` is the repository.
    pub fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        root: &Path,
        scene: &Scene,
        size: (u32, u32),
        clip_distances: bool,
    ) -> HandWritten {
        let half = (size.0.div_ceil(2), size.1.div_ceil(2));
        let srgb = wgpu::TextureFormat::Rgba8UnormSrgb;
        let d32 = wgpu::TextureFormat::Depth32Float;
        // As the graph on every backend this baseline runs on: depth reads, clip distances where
        // the device has them.
        let defines: &[&str] = if clip_distances { &[CLIP_DISTANCES, DEPTH_LOAD] } else { &[DEPTH_LOAD] };
        let module = |name: &str| {
            let info = ShaderInfo::load(&root.join("shaders").join(name)).expect("baseline shader");
            device.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: None,
                source: wgpu::ShaderSource::Wgsl(info.gpu_source(defines).into()),
            })
        };
        let lit_module = module("lit.wgsl");
        let water_module = module("water.wgsl");
        let frame_size = std::mem::size_of::<FrameUniforms>();
        let object_size = std::mem::size_of::<ObjectUniforms>();
        let bgl = |entries: &[wgpu::BindGroupLayoutEntry]| {
            device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor { label: None, entries })
        };
        let lit0 = bgl(&[entry(0, uniform(frame_size, false))]);
        let lit1 = bgl(&[
            entry(0, uniform(object_size, true)),
            entry(1, texture(FLOAT)),
            entry(2, texture(FLOAT)),
            entry(3, SAMPLER),
        ]);
        let water0 = bgl(&[
            entry(0, uniform(frame_size, false)),
            entry(1, uniform(std::mem::size_of::<WaterParams>(), false)),
            entry(2, texture(FLOAT)),
            entry(3, texture(FLOAT)),
            entry(4, texture(wgpu::TextureSampleType::Depth)),
            entry(5, texture(FLOAT)),
            entry(6, SAMPLER),
            entry(7, SAMPLER),
        ]);
        let water1 = bgl(&[entry(0, uniform(object_size, true))]);
        let layout = |a: &wgpu::BindGroupLayout, b: &wgpu::BindGroupLayout| {
            device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: None,
                bind_group_layouts: &[Some(a), Some(b)],
                immediate_size: 0,
            })
        };
        let attributes = wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x2];
        let buffers = [Some(wgpu::VertexBufferLayout {
            array_stride: 32,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &attributes,
        })];
        let pipeline = |module: &wgpu::ShaderModule,
                        layout: &wgpu::PipelineLayout,
                        cull: Option<wgpu::Face>,
                        depth_write: bool| {
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: None,
                layout: Some(layout),
                vertex: wgpu::VertexState {
                    module,
                    entry_point: Some("vs_main"),
                    compilation_options: Default::default(),
                    buffers: &buffers,
                },
                primitive: wgpu::PrimitiveState { cull_mode: cull, ..Default::default() },
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: d32,
                    depth_write_enabled: Some(depth_write),
                    depth_compare: Some(wgpu::CompareFunction::Less),
                    stencil: Default::default(),
                    bias: Default::default(),
                }),
                multisample: Default::default(),
                fragment: Some(wgpu::FragmentState {
                    module,
                    entry_point: Some("fs_main"),
                    compilation_options: Default::default(),
                    targets: &[Some(srgb.into())],
                }),
                multiview_mask: None,
                cache: None,
            })
        };
        let lit_layout = layout(&lit0, &lit1);
        let lit_back = pipeline(&lit_module, &lit_layout, Some(wgpu::Face::Back), true);
        let lit_front = pipeline(&lit_module, &lit_layout, Some(wgpu::Face::Front), true);
        let water = pipeline(&water_module, &layout(&water0, &water1), None, false);

        let frame = target(device, size, srgb, false);
        let depth = target(device, size, d32, false);
        let refraction = target(device, size, srgb, true);
        let refraction_depth = target(device, size, d32, true);
        let reflection = target(device, half, srgb, true);
        let reflection_depth = target(device, half, d32, false);
        let screen = device.create_sampler(&wgpu::SamplerDescriptor {
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        let repeat = wgpu::AddressMode::Repeat;
        let tiling = device.create_sampler(&wgpu::SamplerDescriptor {
            address_mode_u: repeat,
            address_mode_v: repeat,
            address_mode_w: repeat,
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        let normal_map =
            image(device, queue, &root.join("assets/textures/water_normal.png"), wgpu::TextureFormat::Rgba8Unorm);

        // Uniforms: four frame blocks, the parameters, then every drawn object's block.
        let align = u64::from(device.limits().min_uniform_buffer_offset_alignment).max(16);
        let up = |x: u64| x.div_ceil(align) * align;
        let mut cursor = 0;
        let mut frame_offsets = [0; 4];
        for o in &mut frame_offsets {
            *o = cursor;
            cursor = up(cursor + frame_size as u64);
        }
        let params_offset = cursor;
        cursor = up(cursor + std::mem::size_of::<WaterParams>() as u64);
        let plane = scene.planes["water"];
        let solid = |o: usize| scene.objects[o].tags.iter().any(|t| t == "solid");
        let mut draws: [Vec<(usize, u32)>; 3] = Default::default();
        let below = |o: usize| scene.objects[o].touches(&plane, tidegraph::desc::Side::Below);
        let above = |o: usize| scene.objects[o].touches(&plane, tidegraph::desc::Side::Above);
        for (pass, keep) in [(REFRACTION, &below as &dyn Fn(usize) -> bool), (REFLECTION, &above), (MAIN, &|_| true)] {
            for o in (0..scene.objects.len()).filter(|&o| solid(o) && keep(o)) {
                draws[pass].push((o, cursor as u32));
                cursor = up(cursor + object_size as u64);
            }
        }
        let water_object =
            scene.objects.iter().position(|o| o.tags.iter().any(|t| t == "water")).expect("a water object");
        let water_draw = (water_object, cursor as u32);
        cursor = up(cursor + object_size as u64);
        let uniforms = device.create_buffer(&wgpu::BufferDescriptor {
            label: None,
            size: cursor,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let mut cpu = vec![0u8; cursor as usize];
        cpu[params_offset as usize..params_offset as usize + std::mem::size_of::<WaterParams>()]
            .copy_from_slice(bytemuck::bytes_of(&PARAMS));

        let buffer = |offset: u64, size: usize| {
            wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                buffer: &uniforms,
                offset,
                size: NonZeroU64::new(size as u64),
            })
        };
        let lit_frames = (0..3)
            .map(|k| {
                device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: None,
                    layout: &lit0,
                    entries: &[wgpu::BindGroupEntry { binding: 0, resource: buffer(frame_offsets[k], frame_size) }],
                })
            })
            .collect();
        let white = {
            let img = image::RgbaImage::from_pixel(1, 1, image::Rgba([255; 4]));
            use wgpu::util::DeviceExt;
            device
                .create_texture_with_data(
                    queue,
                    &wgpu::TextureDescriptor {
                        label: None,
                        size: wgpu::Extent3d { width: 1, height: 1, depth_or_array_layers: 1 },
                        mip_level_count: 1,
                        sample_count: 1,
                        dimension: wgpu::TextureDimension::D2,
                        format: wgpu::TextureFormat::Rgba8Unorm,
                        usage: wgpu::TextureUsages::TEXTURE_BINDING,
                        view_formats: &[],
                    },
                    wgpu::util::TextureDataOrder::LayerMajor,
                    img.as_raw(),
                )
                .create_view(&Default::default())
        };
        let materials = scene
            .materials
            .iter()
            .map(|m| {
                let slot = |name: &str, format| m.textures.get(name).map(|p| image(device, queue, p, format));
                let diffuse = slot("diffuse", srgb);
                let specular = slot("specular", wgpu::TextureFormat::Rgba8Unorm);
                device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: None,
                    layout: &lit1,
                    entries: &[
                        wgpu::BindGroupEntry { binding: 0, resource: buffer(0, object_size) },
                        wgpu::BindGroupEntry {
                            binding: 1,
                            resource: wgpu::BindingResource::TextureView(diffuse.as_ref().unwrap_or(&white)),
                        },
                        wgpu::BindGroupEntry {
                            binding: 2,
                            resource: wgpu::BindingResource::TextureView(specular.as_ref().unwrap_or(&white)),
                        },
                        wgpu::BindGroupEntry { binding: 3, resource: wgpu::BindingResource::Sampler(&tiling) },
                    ],
                })
            })
            .collect();
        let water_frame = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: None,
            layout: &water0,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: buffer(frame_offsets[3], frame_size) },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: buffer(params_offset, std::mem::size_of::<WaterParams>()),
                },
                wgpu::BindGroupEntry { binding: 2, resource: wgpu::BindingResource::TextureView(&reflection.view) },
                wgpu::BindGroupEntry { binding: 3, resource: wgpu::BindingResource::TextureView(&refraction.view) },
                wgpu::BindGroupEntry {
                    binding: 4,
                    resource: wgpu::BindingResource::TextureView(&refraction_depth.view),
                },
                wgpu::BindGroupEntry { binding: 5, resource: wgpu::BindingResource::TextureView(&normal_map) },
                wgpu::BindGroupEntry { binding: 6, resource: wgpu::BindingResource::Sampler(&screen) },
                wgpu::BindGroupEntry { binding: 7, resource: wgpu::BindingResource::Sampler(&tiling) },
            ],
        });
        let water_object_bg = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: None,
            layout: &water1,
            entries: &[wgpu::BindGroupEntry { binding: 0, resource: buffer(0, object_size) }],
        });
        HandWritten {
            frame,
            depth,
            refraction,
            refraction_depth,
            reflection,
            reflection_depth,
            lit_back,
            lit_front,
            water,
            lit_frames,
            materials,
            water_frame,
            water_object: water_object_bg,
            meshes: scene.meshes.iter().map(|m| GpuMesh::new(device, m)).collect(),
            draws,
            water_draw,
            frame_offsets,
            uniforms,
            cpu,
            size,
            timer: None,
            cpu_us: 0.0,
        }
    }

    /// Turns on per-pass GPU timing where the device has timestamp queries.
    #[allow(dead_code)] // used by the CLI's bench, not by the test
    pub fn enable_gpu_timing(&mut self, device: &wgpu::Device, queue: &wgpu::Queue) -> bool {
        self.timer = GpuTimer::new(device, queue, 4);
        self.timer.is_some()
    }

    /// The last frame's GPU milliseconds, summed over its passes (waits for it).
    #[allow(dead_code)] // used by the CLI's bench, not by the test
    pub fn gpu_ms(&self, device: &wgpu::Device) -> Option<f64> {
        self.timer.as_ref()?.read(device).map(|t| t.iter().sum())
    }

    /// The output texture.
    #[allow(dead_code)] // read by the test that compares the two pictures
    pub fn output(&self) -> &wgpu::Texture {
        &self.frame.texture
    }

    /// Records one frame at `time` seconds.
    pub fn render(&mut self, queue: &wgpu::Queue, encoder: &mut wgpu::CommandEncoder, scene: &Scene, time: f32) {
        let start = std::time::Instant::now();
        let cam = &scene.cameras[0];
        let plane = scene.planes["water"];
        let mirror = plane.reflection();
        let half = (self.size.0.div_ceil(2), self.size.1.div_ceil(2));
        // Per pass: world transform, light transform, clip plane, target size.
        let keep_all = Vec4::new(0.0, 0.0, 0.0, 1.0);
        let below = plane.flipped().to_vec4();
        let passes = [
            (Mat4::IDENTITY, Mat4::IDENTITY, Vec4::new(below.x, below.y, below.z, below.w + 0.08), self.size),
            (mirror, mirror, below, half),
            (Mat4::IDENTITY, Mat4::IDENTITY, keep_all, self.size),
            (Mat4::IDENTITY, Mat4::IDENTITY, keep_all, self.size),
        ];
        for (k, (_, lights_m, clip, target)) in passes.iter().enumerate() {
            let view = cam.view() * Mat4::IDENTITY;
            let proj = cam.projection(target.0 as f32 / target.1 as f32);
            let view_proj = proj * view;
            let mut lights = [LightUniform::default(); MAX_LIGHTS];
            for (slot, l) in lights.iter_mut().zip(&scene.lights) {
                *slot = match l.transformed(lights_m) {
                    Light::Directional { direction, color } => {
                        LightUniform { position: (-direction).extend(0.0).into(), color: color.extend(0.0).into() }
                    }
                    Light::Point { position, color, range } => {
                        LightUniform { position: position.extend(1.0).into(), color: color.extend(range).into() }
                    }
                };
            }
            let eye = Mat4::IDENTITY.inverse().transform_point3(cam.eye);
            let f = FrameUniforms {
                view: view.to_cols_array_2d(),
                proj: proj.to_cols_array_2d(),
                view_proj: view_proj.to_cols_array_2d(),
                inv_view_proj: view_proj.inverse().to_cols_array_2d(),
                camera_pos: eye.extend(1.0).into(),
                clip_plane: (*clip).into(),
                target_size: [target.0 as f32, target.1 as f32, 1.0 / target.0 as f32, 1.0 / target.1 as f32],
                time: [time, cam.near, cam.far, 0.0],
                light_count: [scene.lights.len().min(MAX_LIGHTS) as u32, 0, 0, 0],
                lights,
            };
            let at = self.frame_offsets[k] as usize;
            self.cpu[at..at + std::mem::size_of::<FrameUniforms>()].copy_from_slice(bytemuck::bytes_of(&f));
        }
        let object = |world_m: &Mat4, o: usize| {
            let obj = &scene.objects[o];
            let m = &scene.materials[obj.material];
            let world = *world_m * obj.world;
            ObjectUniforms {
                world: world.to_cols_array_2d(),
                normal_world: world.inverse().transpose().to_cols_array_2d(),
                color: m.color,
                material: [m.shininess, m.specular, m.uv_scale, m.emissive],
            }
        };
        for (draws, pass) in self.draws.iter().zip(&passes) {
            for &(o, offset) in draws {
                let u = object(&pass.0, o);
                self.cpu[offset as usize..offset as usize + std::mem::size_of::<ObjectUniforms>()]
                    .copy_from_slice(bytemuck::bytes_of(&u));
            }
        }
        let u = object(&Mat4::IDENTITY, self.water_draw.0);
        let at = self.water_draw.1 as usize;
        self.cpu[at..at + std::mem::size_of::<ObjectUniforms>()].copy_from_slice(bytemuck::bytes_of(&u));
        queue.write_buffer(&self.uniforms, 0, &self.cpu);

        let order = [MAIN, REFLECTION, REFRACTION];
        for (slot, &k) in order.iter().enumerate() {
            let (color, depth, clear, pipeline) = match k {
                MAIN => (&self.frame.view, &self.depth.view, SKY, &self.lit_back),
                REFLECTION => (&self.reflection.view, &self.reflection_depth.view, SKY, &self.lit_front),
                _ => (&self.refraction.view, &self.refraction_depth.view, MURK, &self.lit_back),
            };
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: None,
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: color,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations { load: wgpu::LoadOp::Clear(clear), store: wgpu::StoreOp::Store },
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: depth,
                    depth_ops: Some(wgpu::Operations { load: wgpu::LoadOp::Clear(1.0), store: wgpu::StoreOp::Store }),
                    stencil_ops: None,
                }),
                timestamp_writes: self.timer.as_ref().map(|t| t.render_writes(slot)),
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_pipeline(pipeline);
            pass.set_bind_group(0, &self.lit_frames[k], &[]);
            for &(o, offset) in &self.draws[k] {
                let obj = &scene.objects[o];
                let mesh = &self.meshes[obj.mesh];
                pass.set_bind_group(1, &self.materials[obj.material], &[offset]);
                pass.set_vertex_buffer(0, mesh.vertices.slice(..));
                pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
                pass.draw_indexed(0..mesh.count, 0, 0..1);
            }
        }
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: None,
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &self.frame.view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations { load: wgpu::LoadOp::Load, store: wgpu::StoreOp::Store },
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &self.depth.view,
                    depth_ops: Some(wgpu::Operations { load: wgpu::LoadOp::Load, store: wgpu::StoreOp::Store }),
                    stencil_ops: None,
                }),
                timestamp_writes: self.timer.as_ref().map(|t| t.render_writes(3)),
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_pipeline(&self.water);
            pass.set_bind_group(0, &self.water_frame, &[]);
            let obj = &scene.objects[self.water_draw.0];
            let mesh = &self.meshes[obj.mesh];
            pass.set_bind_group(1, &self.water_object, &[self.water_draw.1]);
            pass.set_vertex_buffer(0, mesh.vertices.slice(..));
            pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
            pass.draw_indexed(0..mesh.count, 0, 0..1);
        }
        if let Some(t) = &self.timer {
            t.resolve(encoder);
        }
        self.cpu_us = start.elapsed().as_secs_f64() * 1e6;
    }
}
