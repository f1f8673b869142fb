//! Planes: signed distance, reflection matrices, clip planes.

use glam::{Mat4, Vec3, Vec4};

/// The plane `normal . p + d = 0`, with a unit normal pointing to its "above" side.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plane {
    /// Unit normal.
    pub normal: Vec3,
    /// Offset.
    pub d: f32,
}

impl Plane {
    /// The plane through `point` with `normal` (any length but zero).
    pub fn from_point_normal(point: Vec3, normal: Vec3) -> Plane {
        let n = normal.normalize();
        Plane { normal: n, d: -n.dot(point) }
    }

    /// Signed distance of `p`: positive above.
    pub fn distance(&self, p: Vec3) -> f32 {
        self.normal.dot(p) + self.d
    }

    /// The matrix that mirrors points across the plane: `p - 2 (n . p + d) n`.
    pub fn reflection(&self) -> Mat4 {
        let n = self.normal;
        Mat4::from_cols(
            Vec4::new(1.0 - 2.0 * n.x * n.x, -2.0 * n.y * n.x, -2.0 * n.z * n.x, 0.0),
            Vec4::new(-2.0 * n.x * n.y, 1.0 - 2.0 * n.y * n.y, -2.0 * n.z * n.y, 0.0),
            Vec4::new(-2.0 * n.x * n.z, -2.0 * n.y * n.z, 1.0 - 2.0 * n.z * n.z, 0.0),
            Vec4::new(-2.0 * self.d * n.x, -2.0 * self.d * n.y, -2.0 * self.d * n.z, 1.0),
        )
    }

    /// The same plane facing the other way.
    pub fn flipped(&self) -> Plane {
        Plane { normal: -self.normal, d: -self.d }
    }

    /// As (a, b, c, d).
    pub fn to_vec4(self) -> Vec4 {
        self.normal.extend(self.d)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reflection_mirrors_points() {
        let p = Plane::from_point_normal(Vec3::new(0.0, 2.0, 0.0), Vec3::Y);
        let m = p.reflection();
        let q = m.transform_point3(Vec3::new(1.0, 5.0, -3.0));
        assert!((q - Vec3::new(1.0, -1.0, -3.0)).length() < 1e-5);
        assert!(m.determinant() < 0.0);
        assert!((m * m).abs_diff_eq(Mat4::IDENTITY, 1e-5));
    }

    #[test]
    fn tilted_plane() {
        let p = Plane::from_point_normal(Vec3::new(1.0, 0.0, 0.0), Vec3::new(1.0, 1.0, 0.0));
        let x = Vec3::new(3.0, 1.0, 2.0);
        let q = p.reflection().transform_point3(x);
        assert!((p.distance(q) + p.distance(x)).abs() < 1e-5);
    }
}
