//! What a renderer makes of the world it draws: the meshes on the device, the materials'
//! images and factors, each pass's transforms (mirrors, clip planes, cameras), the uniform
//! arena with every drawn object's `TgObject` block, and the scene's storage buffers. Made
//! when the renderer is built, and again when the world changes in a way a move does not
//! cover (see `world_sync.rs`); the graph's pipelines, textures and buffers stay.

use glam::Mat4;

use super::arena::{layout, Layout, PassSlots};
use super::frame::{write_static_objects, PassTransforms};
use super::mipgen::MipGenerator;
use super::resources::{GpuMesh, MaterialImages};
use super::scene_buffers::SceneBuffers;
use super::GpuError;
use crate::compile::Compiled;
use crate::desc::{MaterialBinding, PipelineDesc};
use crate::scene::Scene;
use crate::world::{World, WorldError};

/// The scene's meshes on the device and its materials' images and factors: made again only
/// where a mesh or material changed (objects, lights, cameras and planes do not touch them).
pub(super) struct SceneAssets {
    pub(super) meshes: Vec<GpuMesh>,
    pub(super) materials: MaterialImages,
}

impl SceneAssets {
    pub(super) fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        compiled: &Compiled,
        world: &World,
        mipgen: &MipGenerator,
    ) -> Result<SceneAssets, GpuError> {
        Ok(SceneAssets {
            meshes: world.scene().meshes.iter().map(|m| GpuMesh::new(device, m)).collect(),
            materials: material_images(device, queue, compiled, world, mipgen)?,
        })
    }
}

/// The scene-dependent half of a renderer, less its assets.
pub(super) struct SceneState {
    pub(super) transforms: Vec<PassTransforms>,
    pub(super) slots: Vec<PassSlots>,
    pub(super) blocks: Vec<Vec<u64>>,
    pub(super) drawn: Vec<Mat4>,
    pub(super) arena: wgpu::Buffer,
    pub(super) arena_cpu: Vec<u8>,
    pub(super) per_frame: usize,
    pub(super) scene_buffers: SceneBuffers,
}

impl SceneState {
    /// Everything of `scene` but its assets that the graph's passes draw and bind.
    pub(super) fn new(device: &wgpu::Device, queue: &wgpu::Queue, compiled: &Compiled, scene: &Scene) -> SceneState {
        let g = &compiled.graph.desc;
        let transforms: Vec<PassTransforms> =
            compiled.plan.order.iter().map(|&p| PassTransforms::new(&g.passes[p], scene)).collect();
        let scene_buffers = SceneBuffers::new(device, compiled, scene, &transforms);
        let align = u64::from(device.limits().min_uniform_buffer_offset_alignment).max(16);
        let Layout { slots, bytes: mut arena_cpu, per_frame } = layout(compiled, scene, align);
        write_static_objects(scene, &transforms, &slots, &mut arena_cpu);
        let arena = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("tidegraph uniforms"),
            size: arena_cpu.len() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        // Frames upload only the part before `per_frame`; the static objects' blocks go now.
        queue.write_buffer(&arena, 0, &arena_cpu);
        let blocks = slots
            .iter()
            .map(|s| {
                let mut b = vec![u64::MAX; scene.objects.len()];
                for &(o, at) in &s.objects {
                    b[o] = at;
                }
                b
            })
            .collect();
        let drawn = (0..scene.objects.len()).map(|o| scene.world_at(o, 0.0)).collect();
        SceneState { transforms, slots, blocks, drawn, arena, arena_cpu, per_frame, scene_buffers }
    }
}

/// The images of every material slot some pipeline binds (files, images held in the world,
/// the application's textures), and every material's factors.
fn material_images(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    compiled: &Compiled,
    world: &World,
    mipgen: &MipGenerator,
) -> Result<MaterialImages, GpuError> {
    let scene = world.scene();
    let mut materials = MaterialImages::new(device, queue)?;
    for p in &compiled.graph.desc.pipelines {
        let PipelineDesc::Render(p) = p else { continue };
        for m in &p.material {
            let MaterialBinding::Texture { slot, srgb, .. } = m else { continue };
            let srgb = srgb.unwrap_or(crate::desc::srgb_slot(slot));
            for mat in &scene.materials {
                let Some(path) = mat.textures.get(slot) else { continue };
                match world.gpu_texture(path) {
                    Some(t) => {
                        app_texture_fits(&mat.name, slot, srgb, t).map_err(|e| GpuError::World { errors: vec![e] })?;
                        materials.insert_app_texture(path, srgb, t);
                    }
                    None => materials.load(device, queue, path, srgb, scene.images.get(path).map(|i| &**i), mipgen)?,
                }
            }
        }
    }
    materials.prepare(device, &scene.materials);
    Ok(materials)
}

/// Whether the application's texture can stand in a material slot read as sRGB or not: a
/// single 2D image, sampled, of the slot's colour space.
fn app_texture_fits(material: &str, slot: &str, srgb: bool, t: &wgpu::Texture) -> Result<(), WorldError> {
    let space = |srgb: bool| if srgb { "sRGB colours" } else { "linear data" };
    let unfit = |reason: String| WorldError::AppTexture { material: material.into(), slot: slot.into(), reason };
    if !t.usage().contains(wgpu::TextureUsages::TEXTURE_BINDING) {
        return Err(unfit("it lacks the TEXTURE_BINDING usage".into()));
    }
    if t.dimension() != wgpu::TextureDimension::D2 || t.depth_or_array_layers() != 1 || t.sample_count() != 1 {
        return Err(unfit(format!("it is not one single-sampled 2D image ({:?})", t.size())));
    }
    if t.format().is_srgb() != srgb {
        return Err(WorldError::ColourSpace {
            material: material.into(),
            slot: slot.into(),
            holds: space(t.format().is_srgb()),
            wanted: space(srgb),
            format: t.format(),
        });
    }
    Ok(())
}
