//! Deforming meshes on the GPU: before a frame's passes, one compute pass poses every
//! deforming object's mesh (skinned to its joints at the frame's time, morphed by its
//! animated weights) into that mesh's own vertex buffers, from a copy of the mesh as loaded.
//! The joint matrices and weights are the only upload; nothing is created per frame. The mesh
//! pool that indirect draws bind keeps the loaded pose (a limit, documented).

use wgpu::util::DeviceExt;

use super::resources::GpuMesh;
use crate::scene::deform::{Deformer, MAX_JOINTS};
use crate::scene::Scene;

/// `Params` of deform.wgsl.
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Params {
    counts: [u32; 4],
    weights: [f32; 8],
}

/// One deforming object's buffers.
struct Item {
    deformer: usize,
    params: wgpu::Buffer,
    joints: wgpu::Buffer,
    bind: wgpu::BindGroup,
    vertices: u32,
    targets: u32,
}

/// Every deforming object of a scene, and the pipeline that poses them.
pub(super) struct Deform {
    pipeline: Option<wgpu::ComputePipeline>,
    items: Vec<Item>,
    /// Scratch for joint matrices, kept to allocate nothing per frame.
    scratch: Vec<glam::Mat4>,
}

/// Five vec4s per vertex: position and u, normal and v, tangent, joints (as bits), weights.
fn rest_data(m: &crate::scene::MeshData) -> Vec<[f32; 4]> {
    let mut out = Vec::with_capacity(m.vertices.len() * 5);
    for (i, v) in m.vertices.iter().enumerate() {
        let [px, py, pz] = v.position;
        let [nx, ny, nz] = v.normal;
        out.push([px, py, pz, v.uv[0]]);
        out.push([nx, ny, nz, v.uv[1]]);
        out.push(m.tangents.get(i).copied().unwrap_or([1.0, 0.0, 0.0, 1.0]));
        out.push(m.joints.get(i).copied().unwrap_or_default().map(f32::from_bits));
        out.push(m.joint_weights.get(i).copied().unwrap_or_default());
    }
    out
}

/// Two vec4s per target and vertex: the displacements from the loaded pose's weights, so
/// that the weights a frame gives replace the loaded ones.
fn delta_data(m: &crate::scene::MeshData) -> Vec<[f32; 4]> {
    let mut out = Vec::new();
    for t in m.targets.iter().take(crate::scene::deform::MAX_MORPH_TARGETS) {
        for i in 0..m.vertices.len() {
            let p = t.positions.get(i).copied().unwrap_or_default();
            let n = t.normals.get(i).copied().unwrap_or_default();
            out.push([p[0], p[1], p[2], 0.0]);
            out.push([n[0], n[1], n[2], 0.0]);
        }
    }
    if out.is_empty() {
        out.push([0.0; 4]);
    }
    out
}

impl Deform {
    /// The buffers of every deformer of `scene`, whose meshes are `meshes`.
    pub(super) fn new(device: &wgpu::Device, scene: &Scene, meshes: &[GpuMesh]) -> Deform {
        let deformers = &scene.animation.deformers;
        if deformers.is_empty() {
            return Deform { pipeline: None, items: Vec::new(), scratch: Vec::new() };
        }
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("tidegraph deform"),
            source: wgpu::ShaderSource::Wgsl(include_str!("deform.wgsl").into()),
        });
        let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some("tidegraph deform"),
            layout: None,
            module: &module,
            entry_point: Some("cs_main"),
            compilation_options: Default::default(),
            cache: None,
        });
        let layout = pipeline.get_bind_group_layout(0);
        // A world may have given a deformer's slot to another object since: only objects whose
        // meshes deform (their buffers writable) are posed.
        let posable = |d: &Deformer| scene.objects.get(d.object).is_some_and(|o| scene.meshes[o.mesh].deforms);
        let items = deformers
            .iter()
            .enumerate()
            .filter(|(_, d)| posable(d))
            .map(|(k, d)| item(device, scene, meshes, &layout, k, d))
            .collect();
        Deform { pipeline: Some(pipeline), items, scratch: Vec::with_capacity(MAX_JOINTS) }
    }

    /// Writes this frame's joint matrices and weights.
    pub(super) fn update(&mut self, queue: &wgpu::Queue, scene: &Scene, time: f32) {
        let anim = &scene.animation;
        for item in &self.items {
            let d = &anim.deformers[item.deformer];
            let mesh = &scene.meshes[scene.objects[d.object].mesh];
            // The mesh holds its loaded weights' shape: the shader adds the difference.
            let at = d.weights_at(time, &mesh.weights).0;
            let w = std::array::from_fn(|i| at[i] - mesh.weights.get(i).copied().unwrap_or(0.0));
            let params = Params { counts: [item.vertices, item.targets, d.joints.len() as u32, 0], weights: w };
            queue.write_buffer(&item.params, 0, bytemuck::bytes_of(&params));
            if !d.joints.is_empty() {
                d.joint_matrices(&anim.rig, time, &mut self.scratch);
                let cols: &[f32] = bytemuck::cast_slice(self.scratch.as_slice());
                queue.write_buffer(&item.joints, 0, bytemuck::cast_slice(cols));
            }
        }
    }

    /// Records the poses, one dispatch per deforming object.
    pub(super) fn record(&self, encoder: &mut wgpu::CommandEncoder) {
        let Some(pipeline) = &self.pipeline else { return };
        let mut cp =
            encoder.begin_compute_pass(&wgpu::ComputePassDescriptor { label: Some("deform"), timestamp_writes: None });
        cp.set_pipeline(pipeline);
        for item in &self.items {
            cp.set_bind_group(0, &item.bind, &[]);
            cp.dispatch_workgroups(item.vertices.div_ceil(64), 1, 1);
        }
    }
}

fn item(
    device: &wgpu::Device,
    scene: &Scene,
    meshes: &[GpuMesh],
    layout: &wgpu::BindGroupLayout,
    k: usize,
    d: &Deformer,
) -> Item {
    let mesh_index = scene.objects[d.object].mesh;
    let m = &scene.meshes[mesh_index];
    let init = |label: &str, bytes: &[u8], usage: wgpu::BufferUsages| {
        device.create_buffer_init(&wgpu::util::BufferInitDescriptor { label: Some(label), contents: bytes, usage })
    };
    let storage = wgpu::BufferUsages::STORAGE;
    let rest = init("deform rest", bytemuck::cast_slice(&rest_data(m)), storage);
    let deltas = init("deform targets", bytemuck::cast_slice(&delta_data(m)), storage);
    let joints = init(
        "deform joints",
        bytemuck::cast_slice(&vec![glam::Mat4::IDENTITY; d.joints.len().max(1)]),
        storage | wgpu::BufferUsages::COPY_DST,
    );
    let params = init(
        "deform params",
        &[0u8; std::mem::size_of::<Params>()],
        wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
    );
    let gpu = &meshes[mesh_index];
    let entries = [
        wgpu::BindGroupEntry { binding: 0, resource: params.as_entire_binding() },
        wgpu::BindGroupEntry { binding: 1, resource: rest.as_entire_binding() },
        wgpu::BindGroupEntry { binding: 2, resource: deltas.as_entire_binding() },
        wgpu::BindGroupEntry { binding: 3, resource: joints.as_entire_binding() },
        wgpu::BindGroupEntry { binding: 4, resource: gpu.vertices.as_entire_binding() },
        wgpu::BindGroupEntry { binding: 5, resource: gpu.tangents.as_entire_binding() },
    ];
    let bind = device.create_bind_group(&wgpu::BindGroupDescriptor { label: Some(&m.name), layout, entries: &entries });
    Item {
        deformer: k,
        params,
        joints,
        bind,
        vertices: m.vertices.len() as u32,
        targets: m.targets.len().min(crate::scene::deform::MAX_MORPH_TARGETS) as u32,
    }
}
