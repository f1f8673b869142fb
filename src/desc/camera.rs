//! How a camera projects: perspective (the default) or orthographic.

use serde::Deserialize;

/// A camera's projection.
#[derive(Clone, Copy, Debug, Default, PartialEq, Deserialize)]
pub enum Projection {
    /// Perspective with the camera's `fov_y`.
    #[default]
    Perspective,
    /// Orthographic, this many world units tall; as wide as the target's aspect makes it.
    Orthographic(f32),
    /// Orthographic onto this box of view space (x from `left` to `right`, y from `bottom` to
    /// `top`), stretched over the target whatever its aspect (glTF's `xmag`, `ymag`).
    OrthographicBox {
        /// Left edge.
        left: f32,
        /// Right edge.
        right: f32,
        /// Bottom edge.
        bottom: f32,
        /// Top edge.
        top: f32,
    },
}

impl Projection {
    /// Whether it is orthographic.
    pub fn is_orthographic(&self) -> bool {
        !matches!(self, Projection::Perspective)
    }
}
