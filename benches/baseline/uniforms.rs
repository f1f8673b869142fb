//! The uniform blocks of the prelude (`TgFrame`, `TgLight`, `TgObject`) and the maths that
//! fills them: object transforms, the water plane's mirror and clip planes, lights.

use glam::{Mat3, Mat4, Quat, Vec3, Vec4};

use super::scene::{Light, Object, CAMERA, LIGHTS, WATER_NORMAL, WATER_POINT};

/// `TgLight`.
#[repr(C)]
#[derive(Clone, Copy, Default, bytemuck::Pod, bytemuck::Zeroable)]
pub struct LightBlock {
    /// w = 0: unit direction towards the light; w = 1: the light's position.
    pub position: Vec4,
    /// rgb: colour times intensity; a: range.
    pub color: Vec4,
}

/// `array<TgLight, 8>` in `TgFrame`.
pub const LIGHT_SLOTS: usize = 8;

/// `TgFrame`, one per pass.
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
pub struct FrameBlock {
    pub view: Mat4,
    pub proj: Mat4,
    pub view_proj: Mat4,
    pub inv_view_proj: Mat4,
    pub camera_pos: Vec4,
    pub clip_plane: Vec4,
    pub target_size: Vec4,
    /// x: seconds; y: near; z: far.
    pub time: Vec4,
    pub light_count: [u32; 4],
    pub lights: [LightBlock; LIGHT_SLOTS],
}

/// `TgObject`, one per draw.
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
pub struct ObjectBlock {
    pub world: Mat4,
    pub normal_world: Mat4,
    pub color: [f32; 4],
    /// shininess, specular strength, uv scale, emissive.
    pub material: [f32; 4],
}

/// The water plane as (n, d) with `n . p + d = 0`, n a unit vector pointing above.
pub fn water_plane() -> (Vec3, f32) {
    let n = WATER_NORMAL.normalize();
    (n, -n.dot(WATER_POINT))
}

/// Reflection across the water plane: `p - 2 (n . p + d) n`, as a matrix.
pub fn mirror() -> Mat4 {
    let (n, d) = water_plane();
    let outer = Mat3::from_cols(n * n.x, n * n.y, n * n.z);
    let linear = Mat3::IDENTITY - outer * 2.0;
    Mat4::from_cols(
        linear.x_axis.extend(0.0),
        linear.y_axis.extend(0.0),
        linear.z_axis.extend(0.0),
        (n * (-2.0 * d)).extend(1.0),
    )
}

/// The clip plane that keeps what lies below the water, raised by `bias`.
pub fn keep_below(bias: f32) -> Vec4 {
    let (n, d) = water_plane();
    (-n).extend(-d + bias)
}

/// A clip plane that keeps everything.
pub const KEEP_ALL: Vec4 = Vec4::W;

/// Object to world.
pub fn world(o: &Object) -> Mat4 {
    let [x, y, z] = o.rotation.map(f32::to_radians);
    // x first, then y, then z: R = Rz Ry Rx.
    let rotation = Quat::from_rotation_z(z) * Quat::from_rotation_y(y) * Quat::from_rotation_x(x);
    Mat4::from_scale_rotation_translation(o.scale.into(), rotation, o.translation.into())
}

/// One draw's block; `world` is the object's, after its pass's world transform.
pub fn object_block(world: Mat4, o: &Object) -> ObjectBlock {
    let m = o.material;
    ObjectBlock {
        world,
        normal_world: world.inverse().transpose(),
        color: m.color,
        material: [m.shininess, m.specular, m.uv_scale, m.emissive],
    }
}

/// The scene's lights after `transform` (the mirror in the reflection).
fn lights(transform: Option<Mat4>) -> [LightBlock; LIGHT_SLOTS] {
    let mut out = [LightBlock::default(); LIGHT_SLOTS];
    for (slot, light) in out.iter_mut().zip(&LIGHTS) {
        *slot = match *light {
            Light::Directional { direction, color, intensity } => {
                let mut travels = Vec3::from(direction).normalize();
                if let Some(m) = transform {
                    travels = m.transform_vector3(travels);
                }
                LightBlock { position: (-travels).extend(0.0), color: (Vec3::from(color) * intensity).extend(0.0) }
            }
            Light::Point { position, color, intensity, range } => {
                let mut at = Vec3::from(position);
                if let Some(m) = transform {
                    at = m.transform_point3(at);
                }
                LightBlock { position: at.extend(1.0), color: (Vec3::from(color) * intensity).extend(range) }
            }
        };
    }
    out
}

/// One pass's frame block: the scene's camera, lights after `light_transform`, a clip plane,
/// a target size.
pub fn frame_block(time: f32, light_transform: Option<Mat4>, clip_plane: Vec4, target: (u32, u32)) -> FrameBlock {
    let c = &CAMERA;
    let (w, h) = (target.0 as f32, target.1 as f32);
    let view = Mat4::look_at_rh(c.eye, c.target, c.up);
    let proj = Mat4::perspective_rh(c.fov_y_degrees.to_radians(), w / h, c.near, c.far);
    let view_proj = proj * view;
    FrameBlock {
        view,
        proj,
        view_proj,
        inv_view_proj: view_proj.inverse(),
        camera_pos: c.eye.extend(1.0),
        clip_plane,
        target_size: Vec4::new(w, h, 1.0 / w, 1.0 / h),
        time: Vec4::new(time, c.near, c.far, 0.0),
        light_count: [LIGHTS.len() as u32, 0, 0, 0],
        lights: lights(light_transform),
    }
}

/// Whether any vertex of `o` lies strictly above (`above`) or below the water. (The framework
/// tests the corners of world bounds instead; for this scene both pick the same objects.)
pub fn reaches(o: &Object, vertices: &[super::mesh::Vertex], above: bool) -> bool {
    let (n, d) = water_plane();
    let m = world(o);
    vertices
        .iter()
        .map(|v| n.dot(m.transform_point3(v.position.into())) + d)
        .any(|s| if above { s > 0.0 } else { s < 0.0 })
}
