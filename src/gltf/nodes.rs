//! The default scene's node hierarchy: world matrices, and the meshes, cameras and lights
//! the nodes carry.

use glam::{Mat4, Vec3};

use super::{Fault, Model, ModelObject};
use crate::desc::Projection;
use crate::diag::Code;
use crate::scene::{Camera, Light};

/// Deeper hierarchies are refused (and a cycle is found this way too).
const MAX_DEPTH: usize = 256;

/// Per glTF mesh: where its primitives start in `Model::meshes`, and each one's material.
pub type MeshLayout = Vec<(usize, Vec<Option<usize>>)>;

/// Walks the default scene (else the first, else every root node) into `model`. A node with
/// morph weights of its own draws copies of its mesh's primitives at those weights.
pub fn instantiate(doc: &gltf::Document, meshes: &MeshLayout, model: &mut Model) -> Result<(), Fault> {
    let roots: Vec<gltf::Node> = match doc.default_scene().or_else(|| doc.scenes().next()) {
        Some(s) => s.nodes().collect(),
        None => {
            let mut is_child = vec![false; doc.nodes().len()];
            for n in doc.nodes() {
                for c in n.children() {
                    is_child[c.index()] = true;
                }
            }
            doc.nodes().filter(|n| !is_child[n.index()]).collect()
        }
    };
    let default_material = model.materials.len() - 1;
    let mut stack: Vec<(gltf::Node, Mat4, usize)> = roots.into_iter().rev().map(|n| (n, Mat4::IDENTITY, 0)).collect();
    let mut visits = 0usize;
    while let Some((node, parent, depth)) = stack.pop() {
        visits += 1;
        if depth > MAX_DEPTH || visits > doc.nodes().len() * 64 + 64 {
            return Err(Fault::new(
                Code::GltfInvalid,
                &format!("nodes[{}].children", node.index()),
                "the node hierarchy is cyclic or deeper than 256 levels",
            ));
        }
        let world = parent * Mat4::from_cols_array_2d(&node.transform().matrix());
        let node_name = node.name().map_or_else(|| format!("node{}", node.index()), str::to_owned);
        if let Some(mesh) = node.mesh() {
            let (first, materials) = &meshes[mesh.index()];
            let own_weights = node.weights().filter(|w| Some(*w) != mesh.weights());
            // A skinned mesh's node transform is ignored (glTF): its joints place it.
            let skin = node.skin().map(|s| s.index());
            for (k, material) in materials.iter().enumerate() {
                let mut index = first + k;
                // Deformed per object: a skinned object's mesh is its own.
                if own_weights.is_some() || skin.is_some() {
                    let mut copy = model.meshes[index].clone();
                    if let Some(w) = own_weights {
                        copy.set_weights(w);
                    }
                    model.meshes.push(copy);
                    index = model.meshes.len() - 1;
                }
                if let Some(s) = skin {
                    model.skinned.push((model.objects.len(), s, format!("meshes[{}].primitives[{k}]", mesh.index())));
                }
                model.objects.push(ModelObject {
                    name: format!("{node_name}/{k}"),
                    mesh: index,
                    material: material.unwrap_or(default_material),
                    world: if skin.is_some() { Mat4::IDENTITY } else { world },
                    node: skin.is_none().then_some(node.index()),
                    source: node.index(),
                });
            }
        }
        if let Some(cam) = node.camera() {
            if let Some(c) = camera(&cam, &world) {
                model.cameras.push(c);
                model.camera_nodes.push(Some(node.index()));
            }
        }
        if let Some(light) = node.light() {
            model.light_nodes.push(Some(node.index()));
            let color = Vec3::from(light.color()) * light.intensity();
            model.lights.push(match light.kind() {
                gltf::khr_lights_punctual::Kind::Directional => Light::Directional {
                    direction: world.transform_vector3(Vec3::NEG_Z).normalize_or(Vec3::NEG_Y),
                    color,
                },
                gltf::khr_lights_punctual::Kind::Spot { inner_cone_angle, outer_cone_angle } => Light::Spot {
                    position: world.transform_point3(Vec3::ZERO),
                    direction: world.transform_vector3(Vec3::NEG_Z).normalize_or(Vec3::NEG_Y),
                    color,
                    range: default_range(&light),
                    cos_cone: (inner_cone_angle.cos(), outer_cone_angle.cos()),
                },
                gltf::khr_lights_punctual::Kind::Point => {
                    Light::Point { position: world.transform_point3(Vec3::ZERO), color, range: default_range(&light) }
                }
            });
        }
        for c in node.children().collect::<Vec<_>>().into_iter().rev() {
            stack.push((c, world, depth + 1));
        }
    }
    Ok(())
}

/// A punctual light's range; without one, where the inverse-square falloff drops below 1/256.
fn default_range(light: &gltf::khr_lights_punctual::Light) -> f32 {
    light.range().unwrap_or_else(|| (light.intensity().max(0.0) * 256.0).sqrt().max(1.0))
}

/// A node's camera at its world matrix: perspective, or orthographic with glTF's half
/// extents (`xmag`, `ymag`) as the box. `None` for one that cannot project (skipped, as
/// viewers do).
fn camera(cam: &gltf::Camera, world: &Mat4) -> Option<Camera> {
    let eye = world.transform_point3(Vec3::ZERO);
    let forward = world.transform_vector3(Vec3::NEG_Z).normalize_or(Vec3::NEG_Z);
    let (near, far, fov_y, projection) = match cam.projection() {
        gltf::camera::Projection::Perspective(p) => {
            let near = p.znear();
            (near, p.zfar().unwrap_or(near * 10_000.0), p.yfov().to_degrees(), Projection::Perspective)
        }
        gltf::camera::Projection::Orthographic(o) => {
            let (x, y) = (o.xmag(), o.ymag());
            (o.znear(), o.zfar(), 60.0, Projection::OrthographicBox { left: -x, right: x, bottom: -y, top: y })
        }
    };
    // An orthographic camera may start at its eye (near 0); a perspective one may not.
    let near_ok = if projection.is_orthographic() { near >= 0.0 } else { near > 0.0 };
    let ok = near_ok
        && far > near
        && fov_y > 0.0
        && fov_y < 180.0
        && eye.is_finite()
        && crate::scene::projection::problem(&projection).is_none();
    ok.then(|| Camera {
        name: cam.name().map_or_else(|| format!("camera{}", cam.index()), str::to_owned),
        eye,
        target: eye + forward,
        up: world.transform_vector3(Vec3::Y).normalize_or(Vec3::Y),
        fov_y,
        near,
        far,
        jitter: 0,
        projection,
    })
}
