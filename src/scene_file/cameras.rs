//! Scene-file cameras: checked, and resolved to where they look.

use glam::Vec3;

use crate::desc::{CameraDesc, SceneDesc};
use crate::diag::{Code, Diagnostics};
use crate::load::Parsed;
use crate::scene::Camera;

/// Checks camera `i`: its depth range, projection and aim.
pub fn check(parsed: &Parsed<SceneDesc>, i: usize, c: &CameraDesc, diags: &mut Diagnostics) {
    let at = |f: &str| format!("cameras[{i}].{f}");
    if !(c.near > 0.0 && c.far > c.near && c.far.is_finite()) {
        diags.push(parsed.error(
            Code::CameraDepthRange,
            &at(if c.near > 0.0 { "far" } else { "near" }),
            format!("camera `{}` needs 0 < near < far; it has near {} and far {}", c.name, c.near, c.far),
        ));
    }
    let fov_ok = c.fov_y > 0.0 && c.fov_y < 180.0;
    if !c.projection.is_orthographic() && !fov_ok {
        diags.push(parsed.error(
            Code::BadValue,
            &at("fov_y"),
            format!("camera `{}` needs 0 < fov_y < 180, not {}", c.name, c.fov_y),
        ));
    }
    if let Some(why) = crate::scene::projection::problem(&c.projection) {
        diags.push(parsed.error(Code::OrthographicBox, &at("projection"), format!("camera `{}`: {why}", c.name)));
    }
    let aim = match (c.target, c.direction) {
        (Some(_), Some(_)) => Some(("direction", "give a target or a direction, not both".to_owned())),
        (None, None) => Some(("name", "give a `target` to look at or a `direction` to look along".to_owned())),
        (Some(t), None) if t == c.eye => Some(("target", "its target is its eye".to_owned())),
        (_, Some(d)) if Vec3::from(d).length() <= 1e-6 || !Vec3::from(d).is_finite() => {
            Some(("direction", "its direction is zero".to_owned()))
        }
        _ => None,
    };
    if let Some((field, why)) = aim {
        diags.push(parsed.error(Code::CameraAim, &at(field), format!("camera `{}`: {why}", c.name)));
    } else if Vec3::from(c.up).cross(forward(c)).length() < 1e-6 * Vec3::from(c.up).length().max(1e-6) {
        diags.push(parsed.error(
            Code::CameraAim,
            &at(if c.direction.is_some() { "direction" } else { "target" }),
            format!("camera `{}` looks along its up direction, which leaves its roll undefined", c.name),
        ));
    }
}

/// Where a (checked) camera looks, unit length.
fn forward(c: &CameraDesc) -> Vec3 {
    match (c.target, c.direction) {
        (Some(t), _) => (Vec3::from(t) - Vec3::from(c.eye)).normalize_or_zero(),
        (None, Some(d)) => Vec3::from(d).normalize_or_zero(),
        (None, None) => Vec3::NEG_Z,
    }
}

/// A checked camera; one that looks along a direction gets the target one unit along it.
pub fn camera(c: &CameraDesc) -> Camera {
    let eye = Vec3::from(c.eye);
    Camera {
        name: c.name.clone(),
        eye,
        target: c.target.map_or_else(|| eye + forward(c), Vec3::from),
        up: c.up.into(),
        fov_y: c.fov_y,
        near: c.near,
        far: c.far,
        jitter: c.jitter,
        projection: c.projection,
    }
}
