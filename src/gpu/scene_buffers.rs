//! The scene as GPU data: every object (`TgInstance`) after a pass's world transform, the
//! draw batches (`TgBatch`), the objects an instanced pass draws (`SceneInstances`) and the
//! lights after a pass's light transform. Created once; each frame rewrites only the
//! objects that move (those that spin) and the lights that are animated, each light at the
//! frame's time as `TgFrame.lights` has it.

use bytemuck::{Pod, Zeroable};
use glam::{Mat4, Vec3};

use super::frame::{light_uniform, PassTransforms, Placement};
use crate::buffers::{batches, Batch};
use crate::compile::Compiled;
use crate::desc::{Draw, Input, PassDesc};
use crate::layouts::{LightUniform, ObjectUniforms, INSTANCE_BYTES};
use crate::scene::Scene;

/// `TgInstance`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub(super) struct InstanceData {
    object: ObjectUniforms,
    bounds_min: [f32; 4],
    bounds_max: [f32; 4],
    ids: [u32; 4],
}

const _: () = assert!(std::mem::size_of::<InstanceData>() as u64 == INSTANCE_BYTES);

/// An instanced pass's object indices grouped by batch, and its draws: (scene batch,
/// first instance, count).
pub(super) type InstanceList = (wgpu::Buffer, Vec<(usize, u32, u32)>);

/// What one scheduled pass binds of the scene, as indices into [`SceneBuffers`]' lists.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct PassScene {
    pub(super) objects: Option<usize>,
    pub(super) instances: Option<usize>,
    pub(super) lights: Option<usize>,
}

/// The scene's buffers, shared by passes with the same transforms.
pub(super) struct SceneBuffers {
    /// Objects buffers by the world transform they were made with, and the transforms.
    pub(super) objects: Vec<(Mat4, wgpu::Buffer, PassTransforms)>,
    /// Every object's batch, in order of each batch's first object.
    pub(super) batches: Vec<Batch>,
    pub(super) batch_buffer: wgpu::Buffer,
    /// Per instanced pass: its objects' indices grouped by batch, and its batches (scene
    /// batch index, first, count).
    pub(super) instances: Vec<InstanceList>,
    pub(super) lights: Vec<(Mat4, wgpu::Buffer)>,
    /// Per scheduled pass.
    pub(super) passes: Vec<PassScene>,
    /// Every mesh in one set of buffers, where a pass draws indirectly.
    pub(super) pool: Option<super::mesh_pool::MeshPool>,
    /// Objects whose matrices change from frame to frame.
    spinning: Vec<usize>,
    /// Lights that follow an animation.
    moving_lights: Vec<usize>,
    /// Per object: its batch.
    batch_of: Vec<u32>,
}

fn storage(device: &wgpu::Device, label: &str, bytes: &[u8]) -> wgpu::Buffer {
    use wgpu::util::DeviceExt;
    // A binding needs at least one element: an empty list is one zeroed element.
    let zero = [0u8; INSTANCE_BYTES as usize];
    device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some(label),
        contents: if bytes.is_empty() { &zero } else { bytes },
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
    })
}

/// An object's world box: its bounds, or for a spinning object a box about its origin
/// that holds every turn; then the pass's world transform.
fn world_box(scene: &Scene, o: usize, world: Mat4) -> (Vec3, Vec3) {
    let obj = &scene.objects[o];
    let (mut lo, mut hi) = obj.bounds;
    if obj.spin != Vec3::ZERO {
        let centre = obj.world.w_axis.truncate();
        let r = (lo - centre).abs().max((hi - centre).abs()).length();
        (lo, hi) = (centre - Vec3::splat(r), centre + Vec3::splat(r));
    }
    if world == Mat4::IDENTITY {
        return (lo, hi);
    }
    crate::scene::world_bounds(&world, (lo, hi))
}

impl SceneBuffers {
    /// The scene's buffers for the passes that bind them.
    pub(super) fn new(
        device: &wgpu::Device,
        compiled: &Compiled,
        scene: &Scene,
        transforms: &[PassTransforms],
    ) -> SceneBuffers {
        let all = batches(scene, 0..scene.objects.len());
        let mut batch_of = vec![0u32; scene.objects.len()];
        let mut rows: Vec<[u32; 8]> = Vec::with_capacity(all.len());
        let mut first = 0u32;
        // Batches name their meshes in the pool, which indirect draws bind.
        let offsets = super::mesh_pool::mesh_offsets(&scene.meshes);
        for (b, batch) in all.iter().enumerate() {
            for &o in &batch.objects {
                batch_of[o] = b as u32;
            }
            let count = batch.objects.len() as u32;
            let index_count = scene.meshes[batch.mesh].indices.len() as u32;
            let (first_index, base_vertex) = offsets[batch.mesh];
            rows.push([
                index_count,
                first_index,
                base_vertex as u32,
                first,
                count,
                batch.mesh as u32,
                batch.material as u32,
                0,
            ]);
            first += count;
        }
        let batch_buffer = storage(device, "scene batches", bytemuck::cast_slice(&rows));
        let mut out = SceneBuffers {
            objects: Vec::new(),
            batches: all,
            batch_buffer,
            instances: Vec::new(),
            lights: Vec::new(),
            passes: Vec::new(),
            pool: None,
            spinning: (0..scene.objects.len()).filter(|&o| scene.objects[o].spin != Vec3::ZERO).collect(),
            moving_lights: (0..scene.lights.len()).filter(|&l| scene.animation.light(l).is_some()).collect(),
            batch_of,
        };
        for (k, &p) in compiled.plan.order.iter().enumerate() {
            let pass = &compiled.graph.desc.passes[p];
            let tr = &transforms[k];
            let mut ps = PassScene::default();
            for input in pass.inputs() {
                match input {
                    Input::SceneObjects { .. } => {
                        ps.objects = Some(match out.objects.iter().position(|(w, ..)| *w == tr.world) {
                            Some(i) => i,
                            None => {
                                let data: Vec<InstanceData> = (0..scene.objects.len())
                                    .map(|o| instance(scene, tr, o, &out.batch_of, 0.0, 0.0))
                                    .collect();
                                let buffer = storage(device, "scene objects", bytemuck::cast_slice(&data));
                                out.objects.push((tr.world, buffer, tr.clone()));
                                out.objects.len() - 1
                            }
                        })
                    }
                    Input::SceneLights { .. } => {
                        ps.lights = Some(match out.lights.iter().position(|(m, _)| *m == tr.lights) {
                            Some(i) => i,
                            None => {
                                let data: Vec<LightUniform> =
                                    (0..scene.lights.len()).map(|l| scene_light(scene, l, &tr.lights, 0.0)).collect();
                                out.lights
                                    .push((tr.lights, storage(device, "scene lights", bytemuck::cast_slice(&data))));
                                out.lights.len() - 1
                            }
                        })
                    }
                    Input::SceneInstances { .. } => {
                        let PassDesc::Render(r) = pass else { continue };
                        let Draw::Objects(sel) = &r.draw else { continue };
                        let mine = batches(scene, scene.drawn(sel, compiled.topology_of(pass)));
                        let mut list: Vec<u32> = Vec::new();
                        let mut runs = Vec::with_capacity(mine.len());
                        for b in &mine {
                            let scene_batch = out.batch_of[b.objects[0]] as usize;
                            runs.push((scene_batch, list.len() as u32, b.objects.len() as u32));
                            list.extend(b.objects.iter().map(|&o| o as u32));
                        }
                        out.instances.push((storage(device, "scene instances", bytemuck::cast_slice(&list)), runs));
                        ps.instances = Some(out.instances.len() - 1);
                    }
                    _ => {}
                }
            }
            out.passes.push(ps);
        }
        let indirect = compiled.plan.order.iter().any(|&p| {
            matches!(&compiled.graph.desc.passes[p], PassDesc::Render(r) if matches!(r.draw, Draw::Indirect { .. }))
        });
        if indirect {
            out.pool = Some(super::mesh_pool::MeshPool::new(device, &scene.meshes));
        }
        out
    }

    /// Rewrites the records of objects the application moved, in every objects buffer, in
    /// runs of consecutive objects, from each one's placement (its `prev_world` the world
    /// matrix it was last drawn with). `objects` is sorted.
    pub(super) fn write_moved(
        &self,
        queue: &wgpu::Queue,
        scene: &Scene,
        (objects, placed): (&[usize], &[Placement]),
        scratch: &mut Vec<u8>,
    ) -> usize {
        let size = INSTANCE_BYTES as usize;
        let moved: Vec<usize> = (0..objects.len()).filter(|&i| objects[i] < self.batch_of.len()).collect();
        let mut bytes = 0;
        for (_, buffer, tr) in &self.objects {
            for run in moved.chunk_by(|&a, &b| objects[a] + 1 == objects[b]) {
                let record = |&i: &usize| {
                    let o = objects[i];
                    instance_with(scene, tr, o, &self.batch_of, tr.placed_block(scene, o, &placed[i]))
                };
                let at = (objects[run[0]] * size, size);
                bytes += super::world_sync::write_run(queue, buffer, at, run.iter().map(record), scratch);
            }
        }
        bytes
    }

    /// Rewrites the moving objects of every objects buffer, and the animated lights of every
    /// lights buffer, for this frame's time.
    pub(super) fn update(&self, queue: &wgpu::Queue, scene: &Scene, time: f32, prev_time: f32) {
        for (m, buffer) in &self.lights {
            for &l in &self.moving_lights {
                let data = scene_light(scene, l, m, time);
                queue.write_buffer(buffer, l as u64 * crate::layouts::LIGHT_BYTES, bytemuck::bytes_of(&data));
            }
        }
        if self.spinning.is_empty() || self.objects.is_empty() {
            return;
        }
        for (_, buffer, tr) in &self.objects {
            for &o in &self.spinning {
                let data = instance(scene, tr, o, &self.batch_of, time, prev_time);
                queue.write_buffer(buffer, o as u64 * INSTANCE_BYTES, bytemuck::bytes_of(&data));
            }
        }
    }
}

/// Light `l` at `time` after a pass's light transform: what `TgFrame.lights` holds for it.
fn scene_light(scene: &Scene, l: usize, lights: &Mat4, time: f32) -> LightUniform {
    light_uniform(&scene.light_at(l, time).transformed(lights))
}

fn instance(scene: &Scene, tr: &PassTransforms, o: usize, batch_of: &[u32], time: f32, prev_time: f32) -> InstanceData {
    instance_with(scene, tr, o, batch_of, tr.object_uniforms(scene, o, time, prev_time))
}

fn instance_with(
    scene: &Scene,
    tr: &PassTransforms,
    o: usize,
    batch_of: &[u32],
    object: ObjectUniforms,
) -> InstanceData {
    let obj = &scene.objects[o];
    let (lo, hi) = world_box(scene, o, tr.world);
    InstanceData {
        object,
        bounds_min: lo.extend(0.0).into(),
        bounds_max: hi.extend(0.0).into(),
        ids: [obj.mesh as u32, obj.material as u32, batch_of[o], scene.meshes[obj.mesh].indices.len() as u32],
    }
}

impl super::renderer::Renderer {
    /// The scene buffer a scene input of scheduled pass `k` binds.
    pub(super) fn scene_binding(&self, k: usize, input: &Input) -> Result<wgpu::BindingResource<'_>, super::GpuError> {
        let s = &self.scene_buffers;
        let ps = s.passes[k];
        let missing =
            |what: &'static str| super::GpuError::NotInGraph { kind: what, name: format!("scheduled pass {k}") };
        let buffer = match input {
            Input::SceneObjects { .. } => &s.objects[ps.objects.ok_or_else(|| missing("scene objects"))?].1,
            Input::SceneBatches { .. } => &s.batch_buffer,
            Input::SceneInstances { .. } => &s.instances[ps.instances.ok_or_else(|| missing("scene instances"))?].0,
            Input::SceneLights { .. } => &s.lights[ps.lights.ok_or_else(|| missing("scene lights"))?].1,
            _ => return Err(missing("scene input")),
        };
        Ok(buffer.as_entire_binding())
    }
}
