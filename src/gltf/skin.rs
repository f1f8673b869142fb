//! glTF skins: each skin's joints (node indices) and inverse bind matrices, checked; skinned
//! vertices posed at rest on the CPU where nothing animates the joints (the GPU poses them
//! every frame where something does: `gpu/deform.rs`).

use glam::{Mat4, Vec3};
use gltf::accessor::{DataType, Dimensions};

use super::accessors::read_floats;
use super::Fault;
use crate::diag::Code;
use crate::scene::deform::MAX_JOINTS;
use crate::scene::MeshData;

/// A skin: per joint, its node and inverse bind matrix.
pub type Skin = Vec<(usize, Mat4)>;

/// Every skin of the file.
pub fn skins(doc: &gltf::Document, buffers: &[Vec<u8>]) -> Result<Vec<Skin>, Fault> {
    let mut out = Vec::new();
    for skin in doc.skins() {
        let at = format!("skins[{}]", skin.index());
        let joints: Vec<usize> = skin.joints().map(|j| j.index()).collect();
        if joints.len() > MAX_JOINTS {
            return Err(Fault::new(
                Code::GltfUnsupported,
                &format!("{at}.joints"),
                format!("a skin of {} joints; tidegraph plays skins of at most {MAX_JOINTS}", joints.len()),
            ));
        }
        let matrices = match skin.inverse_bind_matrices() {
            Some(a) => {
                let path = format!("{at}.inverseBindMatrices");
                let m: Vec<[f32; 16]> =
                    read_floats(doc, buffers, a.index(), &path, &[Dimensions::Mat4], &[DataType::F32])?;
                if m.len() < joints.len() {
                    return Err(Fault::new(
                        Code::GltfInvalid,
                        &path,
                        format!("{} inverse bind matrices for {} joints", m.len(), joints.len()),
                    ));
                }
                m.iter().map(Mat4::from_cols_array).collect()
            }
            None => vec![Mat4::IDENTITY; joints.len()],
        };
        out.push(joints.into_iter().zip(matrices).collect());
    }
    Ok(out)
}

/// Checks that a skinned mesh's joint indices name joints of its skin.
pub fn check_joints(mesh: &MeshData, skin: &Skin, at: &str) -> Result<(), Fault> {
    match mesh.joints.iter().flatten().find(|&&j| j as usize >= skin.len()) {
        Some(j) => Err(Fault::new(
            Code::GltfInvalid,
            &format!("{at}.attributes.JOINTS_0"),
            format!("joint {j} is past the skin's {} joints", skin.len()),
        )),
        None => Ok(()),
    }
}

/// Poses a skinned mesh at the joints' world matrices `world(node)` (their rest pose): each
/// vertex the weighted sum of its joints' matrices times the inverse bind matrices.
pub fn pose(mesh: &mut MeshData, skin: &Skin, world: &dyn Fn(usize) -> Mat4) {
    let matrices: Vec<Mat4> = skin.iter().map(|&(node, ibm)| world(node) * ibm).collect();
    for (i, v) in mesh.vertices.iter_mut().enumerate() {
        let (Some(j), Some(w)) = (mesh.joints.get(i), mesh.joint_weights.get(i)) else { continue };
        let m =
            (0..4).fold(Mat4::ZERO, |sum, k| sum + matrices.get(j[k] as usize).copied().unwrap_or(Mat4::ZERO) * w[k]);
        v.position = m.transform_point3(Vec3::from(v.position)).into();
        v.normal = m.transform_vector3(Vec3::from(v.normal)).normalize_or(Vec3::Y).into();
        if let Some(t) = mesh.tangents.get_mut(i) {
            let d = m.transform_vector3(Vec3::from_slice(&t[..3])).normalize_or(Vec3::X);
            t[..3].copy_from_slice(&d.to_array());
        }
    }
}

/// Every node's world matrix at rest, from the file's own transforms (the hierarchy was
/// checked for cycles when it was walked).
fn rest_worlds(doc: &gltf::Document) -> Vec<Mat4> {
    let n = doc.nodes().len();
    let mut parent = vec![None; n];
    for node in doc.nodes() {
        for c in node.children() {
            parent[c.index()] = Some(node.index());
        }
    }
    let local: Vec<Mat4> = doc.nodes().map(|node| Mat4::from_cols_array_2d(&node.transform().matrix())).collect();
    (0..n)
        .map(|i| {
            let (mut m, mut at) = (Mat4::IDENTITY, Some(i));
            for _ in 0..n {
                let Some(k) = at else { break };
                m = local[k] * m;
                at = parent[k];
            }
            m
        })
        .collect()
}

/// The model's deforming objects: a skinned object whose joints something animates, or
/// whose morph weights are animated, deforms every frame on the GPU; a skinned object whose
/// joints hold still is posed here once. `moving` says which nodes animations move (`None`:
/// the file has no animations).
pub fn deformers(
    doc: &gltf::Document,
    model: &mut super::Model,
    skins: &[Skin],
    moving: Option<&[bool]>,
    weights: Vec<(usize, crate::scene::animation::Track<crate::scene::deform::Weights>)>,
) -> Result<(), Fault> {
    use crate::scene::deform::Deformer;
    let rest = rest_worlds(doc);
    for (object, s, at) in std::mem::take(&mut model.skinned) {
        let Some(skin) = skins.get(s) else { continue };
        let mesh = model.objects[object].mesh;
        check_joints(&model.meshes[mesh], skin, at.as_str())?;
        let animated = moving.is_some_and(|m| skin.iter().any(|&(node, _)| m.get(node).copied().unwrap_or(false)));
        if animated {
            model.meshes[mesh].deforms = true;
            model.deformers.push(Deformer { object, joints: skin.clone(), weights: None });
        } else {
            pose(&mut model.meshes[mesh], skin, &|node| rest.get(node).copied().unwrap_or(Mat4::IDENTITY));
        }
    }
    for (node, track) in weights {
        let objects: Vec<usize> = (0..model.objects.len()).filter(|&o| model.objects[o].source == node).collect();
        for object in objects {
            let mesh = model.objects[object].mesh;
            // The object's mesh becomes its own, unless it is already (skinned, own weights).
            if !model.deformers.iter().any(|d| d.object == object)
                && model.objects.iter().filter(|o| o.mesh == mesh).count() > 1
            {
                let copy = model.meshes[mesh].clone();
                model.meshes.push(copy);
                model.objects[object].mesh = model.meshes.len() - 1;
            }
            let mesh = model.objects[object].mesh;
            model.meshes[mesh].deforms = true;
            match model.deformers.iter_mut().find(|d| d.object == object) {
                Some(d) => d.weights = Some(track.clone()),
                None => model.deformers.push(Deformer { object, joints: Vec::new(), weights: Some(track.clone()) }),
            }
        }
    }
    Ok(())
}
