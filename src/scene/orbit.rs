//! The orbit camera of the viewers: a target, and yaw, pitch and distance around it.

use glam::Vec3;

use super::Camera;

/// An orbit around a target.
#[derive(Clone, Debug)]
pub struct Orbit {
    /// What it looks at.
    pub target: Vec3,
    /// Around the vertical, in radians.
    pub yaw: f32,
    /// Above the horizon, in radians.
    pub pitch: f32,
    /// From the target.
    pub distance: f32,
}

impl Orbit {
    /// The orbit that puts the eye where `c`'s is.
    pub fn from(c: &Camera) -> Orbit {
        let d = c.eye - c.target;
        let distance = d.length().max(1e-3);
        Orbit { target: c.target, yaw: d.x.atan2(d.z), pitch: (d.y / distance).asin(), distance }
    }

    /// Turns by a drag of `dx`, `dy` pixels.
    pub fn drag(&mut self, dx: f32, dy: f32) {
        self.yaw -= dx * 0.008;
        self.pitch = (self.pitch + dy * 0.008).clamp(-1.5, 1.5);
    }

    /// Moves closer (positive `lines`) or away.
    pub fn zoom(&mut self, lines: f32) {
        self.distance = (self.distance * (1.0 - lines * 0.1)).clamp(0.5, 500.0);
    }

    /// Where the eye is.
    pub fn eye(&self) -> Vec3 {
        self.target
            + self.distance
                * Vec3::new(self.pitch.cos() * self.yaw.sin(), self.pitch.sin(), self.pitch.cos() * self.yaw.cos())
    }

    /// Forward and right on the ground plane, for flying.
    pub fn axes(&self) -> (Vec3, Vec3) {
        let forward = (self.target - self.eye()).with_y(0.0).normalize_or_zero();
        (forward, forward.cross(Vec3::Y).normalize_or_zero())
    }

    /// `base` (its lens) seen from the orbit.
    pub fn camera(&self, base: &Camera) -> Camera {
        Camera { eye: self.eye(), target: self.target, ..base.clone() }
    }
}
