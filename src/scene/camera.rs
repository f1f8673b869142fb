//! Cameras: view and projection matrices.

use glam::{Mat4, Vec3};

/// A camera: perspective or orthographic.
#[derive(Clone, Debug, PartialEq)]
pub struct Camera {
    /// Its name.
    pub name: String,
    /// Where it is.
    pub eye: Vec3,
    /// What it looks at.
    pub target: Vec3,
    /// Up.
    pub up: Vec3,
    /// Vertical field of view in degrees.
    pub fov_y: f32,
    /// Near plane.
    pub near: f32,
    /// Far plane.
    pub far: f32,
    /// Halton sequence length of its sub-pixel jitter; 0 for none.
    pub jitter: u32,
    /// Perspective (with `fov_y`) or orthographic.
    pub projection: crate::desc::Projection,
}

impl Default for Camera {
    /// The camera of a scene that has none: at (0, 0, 3), looking at the origin.
    fn default() -> Camera {
        Camera {
            name: "default".into(),
            eye: Vec3::new(0.0, 0.0, 3.0),
            target: Vec3::ZERO,
            up: Vec3::Y,
            fov_y: 60.0,
            near: 0.1,
            far: 100.0,
            jitter: 0,
            projection: crate::desc::Projection::Perspective,
        }
    }
}

impl Camera {
    /// World to view (right-handed, looking down -z).
    pub fn view(&self) -> Mat4 {
        Mat4::look_at_rh(self.eye, self.target, self.up)
    }

    /// The clip-space offset of frame `index`'s jitter for a target of `size` pixels: the
    /// Halton (2, 3) point `index mod jitter + 1` (skipping the first, 0), less one half, in
    /// pixels; zero without jitter.
    pub fn jitter_at(&self, index: u64, size: (u32, u32)) -> glam::Vec2 {
        if self.jitter == 0 {
            return glam::Vec2::ZERO;
        }
        let i = (index % u64::from(self.jitter)) as u32 + 1;
        let px = glam::Vec2::new(halton(i, 2) - 0.5, halton(i, 3) - 0.5);
        // One pixel is 2 / size in clip space; y up.
        glam::Vec2::new(px.x * 2.0 / size.0.max(1) as f32, -px.y * 2.0 / size.1.max(1) as f32)
    }

    /// View to clip for a target of this aspect ratio (depth 0..1).
    pub fn projection(&self, aspect: f32) -> Mat4 {
        super::projection::matrix(&self.projection, self.fov_y, self.near, self.far, aspect)
    }
}

/// The radical inverse of `i` in `base`: the Halton sequence's `i`th value, in 0..1.
pub fn halton(mut i: u32, base: u32) -> f32 {
    let (mut f, mut r) = (1.0f32, 0.0f32);
    while i > 0 {
        f /= base as f32;
        r += f * (i % base) as f32;
        i /= base;
    }
    r
}

#[cfg(test)]
mod tests {
    #[test]
    fn halton_points_are_the_radical_inverses() {
        let h2: Vec<f32> = (1..5).map(|i| super::halton(i, 2)).collect();
        assert_eq!(h2, [0.5, 0.25, 0.75, 0.125]);
        let h3: Vec<f32> = (1..4).map(|i| super::halton(i, 3)).collect();
        assert_eq!(h3, [1.0 / 3.0, 2.0 / 3.0, 1.0 / 9.0]);
    }
}
