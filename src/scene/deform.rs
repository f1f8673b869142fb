//! Meshes that move by themselves: skinned to joints (rig nodes) and morphed by animated
//! weights. Each such object has a mesh of its own, whose vertices the GPU computes every
//! frame from the mesh as loaded (see `gpu/deform.rs`), so that every pass drawing it (shadow
//! maps, reflections) sees it posed.

use glam::Mat4;

use super::animation::{Key, Rig, Track};

/// The most morph targets an animation drives on one mesh.
pub const MAX_MORPH_TARGETS: usize = 8;
/// The most joints one skin has.
pub const MAX_JOINTS: usize = 256;

/// Morph target weights, a track's value (targets past the mesh's are zero).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Weights(pub [f32; MAX_MORPH_TARGETS]);

impl Key for Weights {
    fn lerp(a: Weights, b: Weights, u: f32) -> Weights {
        Weights(std::array::from_fn(|i| a.0[i] + (b.0[i] - a.0[i]) * u))
    }
    fn combine(v: [Weights; 4], w: [f32; 4]) -> Weights {
        Weights(std::array::from_fn(|i| v.iter().zip(w).map(|(k, w)| k.0[i] * w).sum()))
    }
    fn rate(a: Weights, b: Weights, s: f32) -> Weights {
        Weights(std::array::from_fn(|i| (b.0[i] - a.0[i]) * s))
    }
    fn zero() -> Weights {
        Weights::default()
    }
}

/// One object whose mesh deforms.
#[derive(Clone, Debug, PartialEq)]
pub struct Deformer {
    /// The scene object; its mesh is its own.
    pub object: usize,
    /// Skin joints as rig nodes, and each one's inverse bind matrix (empty: no skin).
    pub joints: Vec<(usize, Mat4)>,
    /// Animated morph target weights, if any.
    pub weights: Option<Track<Weights>>,
}

impl Deformer {
    /// Each joint's matrix at `time` (in the model's space, which the object's world matrix
    /// then places), into `out`.
    pub fn joint_matrices(&self, rig: &Rig, time: f32, out: &mut Vec<Mat4>) {
        out.clear();
        out.extend(self.joints.iter().map(|&(node, inverse_bind)| rig.world(node, Some(time)) * inverse_bind));
    }

    /// The morph weights at `time`: the track's, else `rest` (the mesh's own, as loaded).
    pub fn weights_at(&self, time: f32, rest: &[f32]) -> Weights {
        match &self.weights {
            Some(t) => t.sample(time),
            None => Weights(std::array::from_fn(|i| rest.get(i).copied().unwrap_or(0.0))),
        }
    }
}
