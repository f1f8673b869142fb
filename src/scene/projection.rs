//! View to clip matrices (depth 0..1) for each kind of projection.

use glam::Mat4;

use crate::desc::Projection;

/// The projection matrix of a camera with `fov_y` degrees (perspective only), near and far
/// planes, for a target of `aspect` (width / height).
pub fn matrix(projection: &Projection, fov_y: f32, near: f32, far: f32, aspect: f32) -> Mat4 {
    let aspect = aspect.max(1e-4);
    match *projection {
        Projection::Perspective => Mat4::perspective_rh(fov_y.to_radians(), aspect, near, far),
        Projection::Orthographic(height) => {
            let (h, w) = (height * 0.5, height * 0.5 * aspect);
            Mat4::orthographic_rh(-w, w, -h, h, near, far)
        }
        Projection::OrthographicBox { left, right, bottom, top } => {
            Mat4::orthographic_rh(left, right, bottom, top, near, far)
        }
    }
}

/// Why a projection cannot be used, if it cannot: a box of no area, or not finite.
pub fn problem(projection: &Projection) -> Option<String> {
    match *projection {
        Projection::Perspective => None,
        Projection::Orthographic(h) if !(h.is_finite() && h > 0.0) => {
            Some(format!("an orthographic camera needs a height > 0, not {h}"))
        }
        Projection::OrthographicBox { left, right, bottom, top }
            if !(left.is_finite() && right.is_finite() && bottom.is_finite() && top.is_finite())
                || right == left
                || top == bottom =>
        {
            Some(format!(
                "the orthographic box ({left} to {right}, {bottom} to {top}) has no area: left and right, bottom and top must differ"
            ))
        }
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use glam::Vec3;

    use super::*;

    #[test]
    fn orthographic_sizes_do_not_depend_on_distance() {
        let m = matrix(&Projection::Orthographic(4.0), 60.0, 0.1, 100.0, 2.0);
        // 2 units up is the top edge; 4 units right is the right edge at aspect 2.
        for z in [-1.0, -50.0] {
            let top = m.project_point3(Vec3::new(0.0, 2.0, z));
            let right = m.project_point3(Vec3::new(4.0, 0.0, z));
            assert!((top.y - 1.0).abs() < 1e-5 && (right.x - 1.0).abs() < 1e-5, "{top} {right}");
        }
        let near = m.project_point3(Vec3::new(0.0, 0.0, -0.1)).z;
        let far = m.project_point3(Vec3::new(0.0, 0.0, -100.0)).z;
        assert!(near.abs() < 1e-5 && (far - 1.0).abs() < 1e-5);
    }
}
