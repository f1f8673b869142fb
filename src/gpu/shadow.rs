//! Shadow casters: each frame, every scheduled light-view pass's matrices, computed once, and
//! the table of them (`TgShadows`) that every pass's frame uniforms carry after its own light
//! transform. Fixed-size arrays: a frame allocates nothing.

use bytemuck::Zeroable;
use glam::Mat4;

use super::frame::{Frame, PassTransforms};
use crate::desc::{DirectionalFit, LightViewKind, ViewInstance};
use crate::layouts::{ShadowUniforms, MAX_CASTERS};
use crate::scene::light_view::{cascade_splits, light_matrices, LightMatrices, MAX_CASCADES};
use crate::scene::Scene;

/// A light-view pass, resolved: its light, how its view is made, which instance it is.
#[derive(Clone, Debug)]
pub struct LightPass {
    /// The light's index in the scene.
    pub light: usize,
    /// How its view is made.
    pub kind: LightViewKind,
    /// Which instance and caster.
    pub instance: ViewInstance,
}

impl LightPass {
    /// Matrices its caster puts in `TgShadows`: one per cascade, one for a cube or a spot.
    fn matrices(&self) -> u32 {
        match &self.kind {
            LightViewKind::Directional { fit: DirectionalFit::Cascades { count, .. } } => (*count).min(MAX_CASCADES),
            _ => 1,
        }
    }
    fn kind_code(&self) -> u32 {
        match self.kind {
            LightViewKind::Directional { .. } => 1,
            LightViewKind::Spot => 2,
            LightViewKind::CubeFaces => 3,
        }
    }
}

/// One frame's light views, in world space.
#[derive(Clone, Copy, Debug)]
pub struct ShadowTable {
    /// Per caster and instance, its matrices where the pass is scheduled.
    views: [[Option<LightMatrices>; 6]; MAX_CASTERS],
    /// The table shaders see, before any pass's light transform.
    world: ShadowUniforms,
}

impl ShadowTable {
    /// Every scheduled light-view pass's matrices for `frame`; `targets` are the passes'
    /// target sizes and `output` the output's (whose aspect cascades split the camera's
    /// frustum at).
    pub fn build(
        transforms: &[PassTransforms],
        targets: impl Iterator<Item = (u32, u32)>,
        scene: &Scene,
        frame: &Frame,
        output: (u32, u32),
    ) -> ShadowTable {
        let mut t = ShadowTable { views: [[None; 6]; MAX_CASTERS], world: ShadowUniforms::zeroed() };
        let aspect = output.0 as f32 / output.1.max(1) as f32;
        // Matrix slots by caster order, so a shader's indices do not depend on scheduling.
        // Layered casters (directional, spot) come first, in declaration order, so that a
        // matrix's index is its layer in the shadow array whatever order cube casters are
        // declared in; cube casters take the slots after them.
        let mut counts = [0u32; MAX_CASTERS];
        let mut cube = [false; MAX_CASTERS];
        for tr in transforms {
            if let Some(lp) = &tr.light_view {
                let c = lp.instance.caster as usize;
                if c < MAX_CASTERS {
                    counts[c] = lp.matrices();
                    cube[c] = lp.kind == LightViewKind::CubeFaces;
                }
            }
        }
        let mut first = [0u32; MAX_CASTERS];
        let mut next = 0;
        for layered in [true, false] {
            for c in 0..MAX_CASTERS {
                if cube[c] != layered {
                    first[c] = next;
                    next += counts[c];
                }
            }
        }
        for (tr, size) in transforms.iter().zip(targets) {
            let Some(lp) = &tr.light_view else { continue };
            let (c, i) = (lp.instance.caster as usize, lp.instance.index as usize);
            if c >= MAX_CASTERS || i >= 6 {
                continue;
            }
            // The camera and the light where they are at the frame's time.
            let (cam, eye, view) = tr.camera_of(scene, frame);
            let inv = view.inverse();
            let camera = &crate::scene::Camera {
                eye,
                target: eye + inv.transform_vector3(glam::Vec3::NEG_Z),
                up: inv.transform_vector3(glam::Vec3::Y),
                ..cam.clone()
            };
            if lp.light >= scene.lights.len() {
                continue;
            }
            let light = &scene.light_at(lp.light, frame.time);
            let Some(m) = light_matrices(scene, light, &lp.kind, i as u32, camera, aspect, size.0) else { continue };
            t.views[c][i] = Some(m);
            t.world.count[0] = t.world.count[0].max(c as u32 + 1);
            let caster = &mut t.world.casters[c];
            caster.index = [first[c], counts[c], lp.light as u32, lp.kind_code()];
            // A texel's width in world units: across an orthographic view, or at distance 1 of a
            // perspective one (both are 2 / (x scale * size)).
            let texel = 2.0 / (m.proj.x_axis.x.abs().max(1e-6) * size.0.max(1) as f32);
            caster.params = [m.near, m.far, 1.0 / size.0.max(1) as f32, texel];
            if let LightViewKind::Directional { fit: DirectionalFit::Cascades { count, split_lambda, distance } } =
                &lp.kind
            {
                let far = distance.unwrap_or(camera.far).min(camera.far);
                caster.splits = cascade_splits(camera.near, far, *count, *split_lambda);
            }
            let slot = first[c] as usize + if lp.kind == LightViewKind::CubeFaces { 0 } else { i };
            let matrix = match lp.kind {
                // Sampled by direction from the light: world to light-centred.
                LightViewKind::CubeFaces => Mat4::from_translation(-m.eye),
                _ => m.view_proj(),
            };
            if let Some(at) = t.world.matrices.get_mut(slot) {
                *at = matrix.to_cols_array_2d();
            }
        }
        t
    }

    /// The matrices of instance `index` of caster `caster`, where it is scheduled.
    pub fn view(&self, caster: u32, index: u32) -> Option<&LightMatrices> {
        self.views.get(caster as usize)?.get(index as usize)?.as_ref()
    }

    /// The table as a pass with light transform `lights` sees it: each matrix applied after
    /// undoing the transform, so a mirrored position looks up the shadow of what it mirrors.
    pub fn for_pass(&self, lights: &Mat4, lights_inverse: &Mat4) -> ShadowUniforms {
        if *lights == Mat4::IDENTITY {
            return self.world;
        }
        let mut u = self.world;
        for m in &mut u.matrices {
            *m = (Mat4::from_cols_array_2d(m) * *lights_inverse).to_cols_array_2d();
        }
        u
    }
}
