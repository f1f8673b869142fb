//! What one frame's uniforms hold: per pass, the camera after its camera transform, the lights
//! after its light transform, its clip plane and time; per drawn object, its world matrix after
//! the pass's world transform.

use glam::{Mat4, Vec4};

use crate::desc::{ClipDesc, PassDesc, Side};
use crate::scene::{Camera, Light, Scene};
use crate::uniforms::{FrameUniforms, LightUniform, ObjectUniforms, MAX_LIGHTS};

/// What changes from frame to frame.
#[derive(Clone, Debug, Default)]
pub struct Frame {
    /// Seconds since the start.
    pub time: f32,
    /// Replaces the scene's first camera (passes that name another camera keep theirs).
    pub camera: Option<Camera>,
}

/// A pass's transforms, resolved once from its description and the scene.
#[derive(Clone, Debug)]
pub struct PassTransforms {
    /// Index of its camera in the scene.
    pub camera: usize,
    /// Applied to every object's world matrix.
    pub world: Mat4,
    /// Applied to the camera (view = view * this).
    pub camera_mirror: Mat4,
    /// Applied to the lights.
    pub lights: Mat4,
    /// The clip plane, (0, 0, 0, 1) for none.
    pub clip: Vec4,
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
            PassDesc::Compute(_) => (Mat4::IDENTITY, Mat4::IDENTITY, Mat4::IDENTITY, Vec4::W),
        };
        PassTransforms { camera, world, camera_mirror, lights, clip, camera_mirror_inverse: camera_mirror.inverse() }
    }

    /// The pass's frame uniforms.
    pub fn frame_uniforms(&self, scene: &Scene, frame: &Frame, target: (u32, u32)) -> FrameUniforms {
        let cam = match (&frame.camera, self.camera) {
            (Some(c), 0) => c,
            _ => &scene.cameras[self.camera],
        };
        let view = cam.view() * self.camera_mirror;
        let proj = cam.projection(target.0 as f32 / target.1.max(1) as f32);
        let view_proj = proj * view;
        let eye = self.camera_mirror_inverse.transform_point3(cam.eye);
        let mut lights = [LightUniform::default(); MAX_LIGHTS];
        for (slot, light) in lights.iter_mut().zip(&scene.lights) {
            *slot = light_uniform(&light.transformed(&self.lights));
        }
        FrameUniforms {
            view: view.to_cols_array_2d(),
            proj: proj.to_cols_array_2d(),
            view_proj: view_proj.to_cols_array_2d(),
            inv_view_proj: view_proj.inverse().to_cols_array_2d(),
            camera_pos: eye.extend(1.0).into(),
            clip_plane: self.clip.into(),
            target_size: [target.0 as f32, target.1 as f32, 1.0 / target.0 as f32, 1.0 / target.1 as f32],
            time: [frame.time, cam.near, cam.far, 0.0],
            light_count: [scene.lights.len().min(MAX_LIGHTS) as u32, 0, 0, 0],
            lights,
        }
    }

    /// An object's uniforms in this pass.
    pub fn object_uniforms(&self, scene: &Scene, object: usize) -> ObjectUniforms {
        let o = &scene.objects[object];
        let m = scene.materials.get(o.material);
        let world = self.world * o.world;
        ObjectUniforms {
            world: world.to_cols_array_2d(),
            normal_world: world.inverse().transpose().to_cols_array_2d(),
            color: m.map_or([1.0; 4], |m| m.color),
            material: m.map_or([32.0, 0.5, 1.0, 0.0], |m| [m.shininess, m.specular, m.uv_scale, m.emissive]),
        }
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

fn light_uniform(l: &Light) -> LightUniform {
    match *l {
        // The uniform holds the direction towards the light.
        Light::Directional { direction, color } => {
            LightUniform { position: (-direction).extend(0.0).into(), color: color.extend(0.0).into() }
        }
        Light::Point { position, color, range } => {
            LightUniform { position: position.extend(1.0).into(), color: color.extend(range).into() }
        }
    }
}
