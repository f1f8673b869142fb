//! What one frame's uniforms hold: per pass, the camera after its camera transform, the lights
//! after its light transform, its clip plane and time; per drawn object, its world matrix after
//! the pass's world transform.

use glam::{Mat4, Vec4};

use crate::desc::{ClipDesc, PassDesc, Side};
use crate::layouts::{FrameUniforms, LightUniform, ObjectUniforms, MAX_LIGHTS};
use crate::scene::{Camera, Light, Scene};

/// What changes from frame to frame.
#[derive(Clone, Debug, Default)]
pub struct Frame {
    /// Seconds since the start.
    pub time: f32,
    /// Replaces the scene's first camera (passes that name another camera keep theirs).
    pub camera: Option<Camera>,
}

/// What a renderer remembers from frame to frame, for history textures, motion vectors and
/// jitter.
#[derive(Clone, Debug, Default)]
pub struct FrameClock {
    /// Frames since the history was reset (the first frame, a resize, a camera cut).
    pub since_reset: u64,
    /// Frames rendered in all.
    pub total: u64,
    /// The previous frame, where there is one since the reset.
    pub previous: Option<Frame>,
}

impl FrameClock {
    /// Forgets the previous frame: history textures start again from their clear value.
    pub fn reset(&mut self) {
        self.since_reset = 0;
        self.previous = None;
    }

    /// Moves on after `frame` was rendered.
    pub fn advance(&mut self, frame: &Frame) {
        self.since_reset += 1;
        self.total += 1;
        self.previous = Some(frame.clone());
    }
}

/// A pass's transforms, resolved once from its description and the scene.
#[derive(Clone, Debug)]
pub struct PassTransforms {
    /// Index of its camera in the scene.
    pub camera: usize,
    /// Applied to every object's world matrix.
    pub world: Mat4,
    /// The inverse transpose of `world`, for normal matrices.
    world_normal: Mat4,
    /// Applied to the camera (view = view * this).
    pub camera_mirror: Mat4,
    /// Applied to the lights.
    pub lights: Mat4,
    /// The clip plane, (0, 0, 0, 1) for none.
    pub clip: Vec4,
    /// The light it renders from, for light-view passes.
    pub light_view: Option<super::shadow::LightPass>,
    /// The inverse of `lights`, for the shadow matrices.
    lights_inverse: Mat4,
    /// The camera's position after the camera transform is applied: the inverse of
    /// `camera_mirror`, kept rather than computed every frame.
    camera_mirror_inverse: Mat4,
}

impl PassTransforms {
    /// Resolves a pass's transforms. Names are known to exist (validation checked them).
    pub fn new(pass: &PassDesc, scene: &Scene) -> PassTransforms {
        let camera = pass.camera().and_then(|c| scene.cameras.iter().position(|x| x.name == c)).unwrap_or(0);
        let mirror = |name: &Option<String>| {
            name.as_ref().and_then(|p| scene.planes.get(p)).map_or(Mat4::IDENTITY, |p| p.reflection())
        };
        let (world, camera_mirror, lights, clip) = match pass {
            PassDesc::Render(r) => (
                mirror(&r.mirror_world),
                mirror(&r.mirror_camera),
                mirror(&r.mirror_lights),
                r.clip.as_ref().map_or(Vec4::new(0.0, 0.0, 0.0, 1.0), |c| clip_plane(c, scene)),
            ),
            _ => (Mat4::IDENTITY, Mat4::IDENTITY, Mat4::IDENTITY, Vec4::W),
        };
        let light_view = match pass {
            PassDesc::Render(r) => r.view.as_ref().and_then(|v| {
                Some(super::shadow::LightPass {
                    light: crate::scene::light_view::find_light(scene, v.light(), v.kind())?,
                    kind: v.kind().clone(),
                    instance: r.instance.unwrap_or_default(),
                })
            }),
            _ => None,
        };
        PassTransforms {
            camera,
            world,
            world_normal: world.inverse().transpose(),
            camera_mirror,
            lights,
            clip,
            light_view,
            lights_inverse: lights.inverse(),
            camera_mirror_inverse: camera_mirror.inverse(),
        }
    }

    /// The camera this pass renders `frame` from, where it is at the frame's time, and its
    /// view matrix (before the pass's camera transform).
    pub(super) fn camera_of<'a>(&self, scene: &'a Scene, frame: &'a Frame) -> (&'a Camera, glam::Vec3, Mat4) {
        match (&frame.camera, self.camera) {
            (Some(c), 0) => (c, c.eye, c.view()),
            _ => {
                let c = &scene.cameras[self.camera];
                let (eye, view) = scene.camera_pose(self.camera, c, frame.time);
                (c, eye, view)
            }
        }
    }

    /// The pass's frame uniforms; `clock` gives the previous frame (for its matrices), the
    /// jitter's place in its sequence and the frame counts. `target` is the attachments'
    /// size, `view_size` the viewport's (the projection's aspect and pixel size).
    pub fn frame_uniforms(
        &self,
        scene: &Scene,
        frame: &Frame,
        target: (u32, u32),
        view_size: (u32, u32),
        clock: &FrameClock,
        shadows: &super::shadow::ShadowTable,
    ) -> FrameUniforms {
        let (cam, eye, cam_view) = self.camera_of(scene, frame);
        let aspect = view_size.0 as f32 / view_size.1.max(1) as f32;
        let view = cam_view * self.camera_mirror;
        let jitter = cam.jitter_at(clock.since_reset, view_size);
        let before = clock.since_reset.checked_sub(1).map_or(glam::Vec2::ZERO, |i| cam.jitter_at(i, view_size));
        // The jitter moves clip positions by `jitter * w`: a translation applied after the
        // projection (w is 1 under an orthographic one).
        let proj = Mat4::from_translation(jitter.extend(0.0)) * cam.projection(aspect);
        let view_proj = proj * view;
        let prev_view_proj = match &clock.previous {
            Some(p) => {
                let (c, _, v) = self.camera_of(scene, p);
                c.projection(aspect) * v * self.camera_mirror
            }
            None => cam.projection(aspect) * view,
        };
        let eye = self.camera_mirror_inverse.transform_point3(eye);
        let mut lights = [LightUniform::default(); MAX_LIGHTS];
        for (l, slot) in lights.iter_mut().enumerate().take(scene.lights.len()) {
            *slot = light_uniform(&scene.light_at(l, frame.time).transformed(&self.lights));
        }
        // A light-view pass sees the light's view where a camera's would be.
        let light = self.light_view.as_ref().and_then(|lp| shadows.view(lp.instance.caster, lp.instance.index));
        let (view, proj, view_proj, prev_view_proj, eye, near, far) = match light {
            Some(m) => (m.view, m.proj, m.view_proj(), m.view_proj(), m.eye, m.near, m.far),
            None => (view, proj, view_proj, prev_view_proj, eye, cam.near, cam.far),
        };
        // An orthographic projection keeps w: its last row is (0, 0, 0, 1).
        let orthographic = proj.w_axis.w != 0.0;
        FrameUniforms {
            view: view.to_cols_array_2d(),
            proj: proj.to_cols_array_2d(),
            view_proj: view_proj.to_cols_array_2d(),
            inv_view_proj: view_proj.inverse().to_cols_array_2d(),
            camera_pos: eye.extend(1.0).into(),
            clip_plane: self.clip.into(),
            target_size: [target.0 as f32, target.1 as f32, 1.0 / target.0 as f32, 1.0 / target.1 as f32],
            time: [frame.time, near, far, if orthographic { 1.0 } else { 0.0 }],
            light_count: [scene.lights.len().min(MAX_LIGHTS) as u32, 0, 0, 0],
            lights,
            prev_view_proj: prev_view_proj.to_cols_array_2d(),
            jitter: [jitter.x, jitter.y, before.x, before.y],
            frame: [clock.since_reset as u32, u32::from(clock.since_reset > 0), clock.total as u32, 0],
            shadows: shadows.for_pass(&self.lights, &self.lights_inverse),
        }
    }

    /// An object's uniforms in this pass, at `time` and (for `prev_world`) `prev_time`.
    pub fn object_uniforms(&self, scene: &Scene, object: usize, time: f32, prev_time: f32) -> ObjectUniforms {
        self.object_block(scene, object, scene.world_at(object, time), scene.world_at(object, prev_time))
    }

    /// An object's uniforms in this pass with its world matrix now and last frame.
    pub fn object_block(&self, scene: &Scene, object: usize, now: Mat4, before: Mat4) -> ObjectUniforms {
        self.placed_block(scene, object, &Placement::new(now, before))
    }

    /// An object's uniforms in this pass from its placement: the pass's transform applied to
    /// what every pass shares. (The normal matrix is the pass's inverse transpose times the
    /// object's, so that each object is inverted once, however many passes draw it.)
    pub(super) fn placed_block(&self, scene: &Scene, object: usize, p: &Placement) -> ObjectUniforms {
        let o = &scene.objects[object];
        let m = scene.materials.get(o.material);
        ObjectUniforms {
            world: (self.world * p.now).to_cols_array_2d(),
            normal_world: (self.world_normal * p.normal).to_cols_array_2d(),
            color: m.map_or([1.0; 4], |m| m.color),
            material: m.map_or([32.0, 0.5, 1.0, 0.0], |m| [m.shininess, m.specular, m.uv_scale, m.emissive]),
            prev_world: (self.world * p.before).to_cols_array_2d(),
        }
    }
}

/// An object's world matrix now and last frame, with the inverse transpose of now: what its
/// blocks in every pass are made from.
#[derive(Clone, Copy, Debug)]
pub(super) struct Placement {
    now: Mat4,
    normal: Mat4,
    before: Mat4,
}

impl Placement {
    pub(super) fn new(now: Mat4, before: Mat4) -> Placement {
        Placement { now, normal: now.inverse().transpose(), before }
    }
}

fn clip_plane(c: &ClipDesc, scene: &Scene) -> Vec4 {
    let Some(plane) = scene.planes.get(&c.plane) else { return Vec4::W };
    let kept = match c.keep {
        Side::Above => *plane,
        Side::Below => plane.flipped(),
    };
    let v = kept.to_vec4();
    Vec4::new(v.x, v.y, v.z, v.w + c.bias)
}

pub(super) fn light_uniform(l: &Light) -> LightUniform {
    match *l {
        // The uniform holds the direction towards the light.
        Light::Directional { direction, color } => LightUniform {
            position: (-direction).extend(0.0).into(),
            color: color.extend(0.0).into(),
            ..Default::default()
        },
        Light::Point { position, color, range } => LightUniform {
            position: position.extend(1.0).into(),
            color: color.extend(range).into(),
            ..Default::default()
        },
        Light::Spot { position, direction, color, range, cos_cone } => LightUniform {
            position: position.extend(1.0).into(),
            color: color.extend(range).into(),
            spot: direction.extend(1.0).into(),
            cone: [cos_cone.0, cos_cone.1, 0.0, 0.0],
        },
    }
}

/// Writes the `TgObject` blocks of the objects that never move, once: their world matrices
/// (and so their previous ones) are the same every frame.
pub(super) fn write_static_objects(
    scene: &Scene,
    transforms: &[PassTransforms],
    slots: &[super::arena::PassSlots],
    arena: &mut [u8],
) {
    for (tr, slots) in transforms.iter().zip(slots) {
        for &(o, offset) in slots.objects.iter().filter(|(o, _)| !scene.moves(*o)) {
            let u = tr.object_uniforms(scene, o, 0.0, 0.0);
            let at = offset as usize;
            arena[at..at + std::mem::size_of::<ObjectUniforms>()].copy_from_slice(bytemuck::bytes_of(&u));
        }
    }
}

/// A pass's viewport or scissor in pixels on a target of `size`, clipped to it (validation
/// refuses regions outside targets of known size; one that follows the output's size is
/// clipped at each size), at least one pixel.
pub(super) fn region_in(region: &crate::desc::Region, size: (u32, u32)) -> [u32; 4] {
    let [x, y, w, h] = region.pixels(size);
    let x = x.min(size.0.saturating_sub(1));
    let y = y.min(size.1.saturating_sub(1));
    [x, y, w.min(size.0 - x).max(1), h.min(size.1 - y).max(1)]
}
