//! Views from lights: a directional light's orthographic view fitted to the scene or to a
//! cascade of a camera's frustum, a spot light's perspective view of its cone, a point
//! light's six cube faces.

use glam::{Mat4, Vec3, Vec4};

use super::{Camera, Light, Scene};
use crate::desc::{DirectionalFit, LightViewKind};

/// One instance's view from a light.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightMatrices {
    /// World to the light's view.
    pub view: Mat4,
    /// The light's view to clip (depth 0..1).
    pub proj: Mat4,
    /// Where the view is from.
    pub eye: Vec3,
    /// Near and far plane distances.
    pub near: f32,
    /// See `near`.
    pub far: f32,
}

impl LightMatrices {
    /// World to clip.
    pub fn view_proj(&self) -> Mat4 {
        self.proj * self.view
    }
}

/// The most cascades a directional view splits into.
pub const MAX_CASCADES: u32 = 4;

/// The union of every visible object's world bounds (a hidden or removed object casts
/// nothing); a unit box around the origin when there is none.
pub fn scene_bounds(scene: &Scene) -> (Vec3, Vec3) {
    let shown = || scene.objects.iter().filter(|o| o.visible);
    let lo = shown().fold(Vec3::splat(f32::INFINITY), |a, o| a.min(o.bounds.0));
    let hi = shown().fold(Vec3::splat(f32::NEG_INFINITY), |a, o| a.max(o.bounds.1));
    if lo.x <= hi.x && lo.is_finite() && hi.is_finite() {
        (lo, hi)
    } else {
        (Vec3::splat(-1.0), Vec3::ONE)
    }
}

/// The far distance of each of `count` cascades from the camera: a blend (`lambda`) of
/// logarithmic and even splits of `near..far`.
pub fn cascade_splits(near: f32, far: f32, count: u32, lambda: f32) -> [f32; MAX_CASCADES as usize] {
    let mut splits = [far; MAX_CASCADES as usize];
    let n = count.clamp(1, MAX_CASCADES);
    for (i, s) in splits.iter_mut().enumerate().take(n as usize) {
        let f = (i + 1) as f32 / n as f32;
        let log = near * (far / near).powf(f);
        let even = near + (far - near) * f;
        *s = lambda * log + (1.0 - lambda) * even;
    }
    splits
}

/// An up vector not parallel to `dir`.
fn up_for(dir: Vec3) -> Vec3 {
    if dir.y.abs() > 0.99 {
        Vec3::Z
    } else {
        Vec3::Y
    }
}

/// The orthographic view along `dir` covering the sphere (`centre`, `radius`) and, in depth,
/// everything in `bounds` (casters outside the sphere still shadow it). The sphere's centre
/// is snapped to whole texels of a `size`-texel map, so that the map does not shimmer as
/// the sphere moves.
fn orthographic(dir: Vec3, centre: Vec3, radius: f32, bounds: (Vec3, Vec3), size: u32) -> LightMatrices {
    let rotate = Mat4::look_to_rh(Vec3::ZERO, dir, up_for(dir));
    let texel = 2.0 * radius / size.max(1) as f32;
    let mut c = rotate.transform_point3(centre);
    c.x = (c.x / texel).floor() * texel;
    c.y = (c.y / texel).floor() * texel;
    // The light looks down -z: the nearest caster has the largest z.
    let (lo, hi) = bounds;
    let corners = (0..8).map(|i| {
        let p = Vec3::new(
            if i & 1 == 0 { lo.x } else { hi.x },
            if i & 2 == 0 { lo.y } else { hi.y },
            if i & 4 == 0 { lo.z } else { hi.z },
        );
        rotate.transform_point3(p).z
    });
    let (zmin, zmax) = corners.fold((c.z - radius, c.z + radius), |(a, b), z| (a.min(z), b.max(z)));
    let margin = 0.01 * radius.max(1e-3);
    let eye_light = Vec3::new(c.x, c.y, zmax + margin);
    let view = Mat4::from_translation(-eye_light) * rotate;
    let far = (zmax - zmin) + 2.0 * margin;
    let proj = Mat4::orthographic_rh(-radius, radius, -radius, radius, 0.0, far);
    LightMatrices { view, proj, eye: rotate.inverse().transform_point3(eye_light), near: 0.0, far }
}

/// The world-space corners of the camera's frustum between view distances `near` and `far`.
fn frustum_corners(camera: &Camera, aspect: f32, near: f32, far: f32) -> [Vec3; 8] {
    let to_world = camera.view().inverse();
    let t = (camera.fov_y.to_radians() * 0.5).tan();
    let mut out = [Vec3::ZERO; 8];
    for (i, c) in out.iter_mut().enumerate() {
        let z = if i & 4 == 0 { near } else { far };
        let x = if i & 1 == 0 { -1.0 } else { 1.0 } * z * t * aspect;
        let y = if i & 2 == 0 { -1.0 } else { 1.0 } * z * t;
        *c = to_world.transform_point3(Vec3::new(x, y, -z));
    }
    out
}

/// The cube face views of a point at `eye`: +x, -x, +y, -y, +z, -z, each looking along its
/// axis with the up vector the cube map convention gives it.
pub fn cube_face_view(eye: Vec3, face: u32) -> Mat4 {
    let (forward, up) = match face {
        0 => (Vec3::X, Vec3::NEG_Y),
        1 => (Vec3::NEG_X, Vec3::NEG_Y),
        2 => (Vec3::Y, Vec3::Z),
        3 => (Vec3::NEG_Y, Vec3::NEG_Z),
        4 => (Vec3::Z, Vec3::NEG_Y),
        _ => (Vec3::NEG_Z, Vec3::NEG_Y),
    };
    Mat4::look_to_rh(eye, forward, up)
}

/// A cube face's projection: 90 degrees, square, its y flipped, because cube maps are
/// addressed left-handed and views here are right-handed. The flip turns windings inside
/// out: cube shadow pipelines cull nothing (or the other faces).
pub fn cube_projection(near: f32, far: f32) -> Mat4 {
    Mat4::from_scale(Vec3::new(1.0, -1.0, 1.0)) * Mat4::perspective_rh(std::f32::consts::FRAC_PI_2, 1.0, near, far)
}

/// The near plane of a point or spot light's views.
pub fn light_near(range: f32) -> f32 {
    (range * 0.01).max(0.02)
}

/// Instance `index` of `kind` from `light`. `camera` and `aspect` are the camera whose
/// frustum cascades split and its output's aspect; `size` the shadow map's edge in texels.
/// `None` where the light cannot have this kind of view (validation reports those).
pub fn light_matrices(
    scene: &Scene,
    light: &Light,
    kind: &LightViewKind,
    index: u32,
    camera: &Camera,
    aspect: f32,
    size: u32,
) -> Option<LightMatrices> {
    let bounds = scene_bounds(scene);
    match (kind, *light) {
        (LightViewKind::Directional { fit }, Light::Directional { direction, .. }) => {
            let (centre, radius) = match fit {
                DirectionalFit::Scene => {
                    ((bounds.0 + bounds.1) * 0.5, ((bounds.1 - bounds.0).length() * 0.5).max(1e-3))
                }
                DirectionalFit::Cascades { count, split_lambda, distance } => {
                    let far = distance.unwrap_or(camera.far).min(camera.far);
                    let splits = cascade_splits(camera.near, far, *count, *split_lambda);
                    let i = index.min(MAX_CASCADES - 1) as usize;
                    let near = if i == 0 { camera.near } else { splits[i - 1] };
                    let corners = frustum_corners(camera, aspect, near, splits[i]);
                    let centre = corners.iter().copied().sum::<Vec3>() / 8.0;
                    let radius = corners.iter().map(|c| c.distance(centre)).fold(0.0f32, f32::max);
                    // Rounded up, so that the map's scale holds still as the camera turns.
                    (centre, ((radius * 16.0).ceil() / 16.0).max(1e-3))
                }
            };
            Some(orthographic(direction, centre, radius, bounds, size))
        }
        (LightViewKind::Spot, Light::Spot { position, direction, range, cos_cone, .. }) => {
            let near = light_near(range);
            let fov = 2.0 * cos_cone.1.clamp(-1.0, 1.0).acos();
            Some(LightMatrices {
                view: Mat4::look_to_rh(position, direction, up_for(direction)),
                proj: Mat4::perspective_rh(fov.clamp(0.01, 3.1), 1.0, near, range),
                eye: position,
                near,
                far: range,
            })
        }
        (LightViewKind::CubeFaces, Light::Point { position, range, .. }) => {
            let near = light_near(range);
            Some(LightMatrices {
                view: cube_face_view(position, index),
                proj: cube_projection(near, range),
                eye: position,
                near,
                far: range,
            })
        }
        _ => None,
    }
}

/// The light a view names, or, unnamed, the scene's first light that can have its kind.
pub fn find_light(scene: &Scene, name: Option<&str>, kind: &LightViewKind) -> Option<usize> {
    match name {
        Some(n) => scene.light_names.get(n).copied(),
        None => scene.lights.iter().position(|l| can_view(l, kind)),
    }
}

/// Whether a light can have a kind of view: directional lights orthographic ones, spot
/// lights spot views, point lights cube faces.
pub fn can_view(light: &Light, kind: &LightViewKind) -> bool {
    matches!(
        (kind, light),
        (LightViewKind::Directional { .. }, Light::Directional { .. })
            | (LightViewKind::Spot, Light::Spot { .. })
            | (LightViewKind::CubeFaces, Light::Point { .. })
    )
}

/// A world position's texture coordinates and depth in a view: what a shader's shadow look-up
/// computes, for tests and tools.
pub fn project(m: &LightMatrices, p: Vec3) -> Vec3 {
    let clip = m.view_proj() * Vec4::new(p.x, p.y, p.z, 1.0);
    let ndc = clip.truncate() / clip.w;
    Vec3::new(ndc.x * 0.5 + 0.5, 0.5 - ndc.y * 0.5, ndc.z)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splits_blend_even_and_logarithmic() {
        let even = cascade_splits(1.0, 100.0, 4, 0.0);
        assert_eq!(&even[..], &[25.75, 50.5, 75.25, 100.0]);
        let log = cascade_splits(1.0, 100.0, 2, 1.0);
        assert!((log[0] - 10.0).abs() < 1e-4 && (log[1] - 100.0).abs() < 1e-3);
    }

    #[test]
    fn cube_faces_look_along_their_axes() {
        let eye = Vec3::new(1.0, 2.0, 3.0);
        let proj = cube_projection(0.1, 10.0);
        // A point straight along each face's axis lands in the middle of that face.
        for (face, axis) in [Vec3::X, Vec3::NEG_X, Vec3::Y, Vec3::NEG_Y, Vec3::Z, Vec3::NEG_Z].into_iter().enumerate() {
            let clip = proj * cube_face_view(eye, face as u32) * (eye + axis * 2.0).extend(1.0);
            assert!(clip.w > 0.0 && (clip.x / clip.w).abs() < 1e-5 && (clip.y / clip.w).abs() < 1e-5, "face {face}");
        }
    }
}
