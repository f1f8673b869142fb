//! Keyframed motion in scene files: what moves, and its translation, rotation and scale keys.

use serde::Deserialize;

/// The motion of one object, camera or light.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(rename = "Animation")]
pub struct AnimationDesc {
    /// What moves.
    pub target: AnimationTarget,
    /// Positions (replacing an object's `translation`, a camera's `eye`, a point light's
    /// `position`).
    #[serde(default)]
    pub translation: Option<KeysDesc>,
    /// Rotations as Euler angles in degrees, applied x then y then z, interpolated as
    /// quaternions (the shorter way between two keys). They replace an object's `rotation`;
    /// they turn a camera's `direction` and a directional light's `direction`.
    #[serde(default)]
    pub rotation: Option<KeysDesc>,
    /// Scales per axis (objects only), replacing its `scale`.
    #[serde(default)]
    pub scale: Option<KeysDesc>,
    /// Start again after `period`; otherwise hold the last keys.
    #[serde(default = "yes")]
    pub looping: bool,
    /// Seconds before it repeats; the last key time of its tracks by default.
    #[serde(default)]
    pub period: Option<f32>,
}

fn yes() -> bool {
    true
}

/// What an animation moves.
#[derive(Clone, Debug, PartialEq, Eq, Hash, Deserialize)]
pub enum AnimationTarget {
    /// An object, by name.
    Object(String),
    /// A camera, by name.
    Camera(String),
    /// A light, by its index in `lights`.
    Light(u32),
}

/// One track: key times and a value per key.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(rename = "Keys")]
pub struct KeysDesc {
    /// Seconds, strictly increasing, from 0 on.
    pub times: Vec<f32>,
    /// One value per time.
    pub values: Vec<[f32; 3]>,
    /// How values between keys are found.
    #[serde(default)]
    pub interpolation: Interpolation,
}

/// How a track moves between keys.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize)]
pub enum Interpolation {
    /// Straight between keys (rotations: spherically).
    #[default]
    Linear,
    /// Jumps to each key's value at its time.
    Step,
    /// A cubic Hermite spline (glTF's `CUBICSPLINE`; in scene files the tangents are
    /// Catmull-Rom's, from the neighbouring keys).
    Cubic,
}
