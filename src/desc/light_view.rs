//! Passes that render from a light: which light, how its view is fitted, and the depth bias
//! that keeps a surface from shadowing itself.

use serde::Deserialize;

/// The view a render pass renders from, instead of a scene camera.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(rename = "View")]
pub enum PassView {
    /// From a named scene light.
    Light {
        /// The light's name in the scene; the scene's first light that can have this kind
        /// of view (the first directional light, say) when left out.
        #[serde(default)]
        light: Option<String>,
        /// How the light's view is made.
        kind: LightViewKind,
    },
}

impl PassView {
    /// The light's name, if given.
    pub fn light(&self) -> Option<&str> {
        match self {
            PassView::Light { light, .. } => light.as_deref(),
        }
    }
    /// How its view is made.
    pub fn kind(&self) -> &LightViewKind {
        match self {
            PassView::Light { kind, .. } => kind,
        }
    }
}

/// How a light's view is made.
#[derive(Clone, Debug, PartialEq, Deserialize)]
pub enum LightViewKind {
    /// A directional light's orthographic view.
    Directional {
        /// What the view covers.
        fit: DirectionalFit,
    },
    /// A spot light's perspective view, its cone's width.
    Spot,
    /// A point light's six cube faces, one instance each, into the layers of a cube.
    CubeFaces,
}

impl LightViewKind {
    /// How many instances of the pass it renders.
    pub fn instances(&self) -> u32 {
        match self {
            LightViewKind::Directional { fit: DirectionalFit::Cascades { count, .. } } => *count,
            LightViewKind::CubeFaces => 6,
            _ => 1,
        }
    }
    /// What one instance is called in plans (`cascade 2`, `face +x`).
    pub fn instance_label(&self, i: u32) -> String {
        match self {
            LightViewKind::Directional { fit: DirectionalFit::Cascades { .. } } => format!("cascade {i}"),
            LightViewKind::CubeFaces => {
                format!("face {}", ["+x", "-x", "+y", "-y", "+z", "-z"].get(i as usize).unwrap_or(&"?"))
            }
            _ => String::new(),
        }
    }
}

/// What a directional light's orthographic view covers.
#[derive(Clone, Debug, PartialEq, Deserialize)]
pub enum DirectionalFit {
    /// The bounds of every object in the scene, in one view.
    Scene,
    /// The pass's camera's frustum, split along its depth into `count` cascades, each into
    /// the next layer of the depth attachment.
    Cascades {
        /// How many cascades (at most 4).
        count: u32,
        /// 0: splits evenly spaced; 1: logarithmically; between, a blend.
        #[serde(default = "lambda")]
        split_lambda: f32,
        /// How far from the camera the last cascade ends; the camera's far plane by default.
        #[serde(default)]
        distance: Option<f32>,
    },
}

fn lambda() -> f32 {
    0.7
}

/// Depth bias: a constant in units of the depth format's smallest step, a factor of the
/// surface's depth slope, and a clamp on the sum (0: none).
#[derive(Clone, Copy, Debug, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(rename = "DepthBias")]
pub struct DepthBias {
    /// Added to every depth, in the format's smallest steps.
    #[serde(default)]
    pub constant: i32,
    /// Times the depth's slope across the polygon.
    #[serde(default)]
    pub slope: f32,
    /// The largest bias applied; 0 for no limit.
    #[serde(default)]
    pub clamp: f32,
}

// Pipelines are cached by value: bias numbers are compared and hashed by their bits.
impl Eq for DepthBias {}

impl std::hash::Hash for DepthBias {
    fn hash<H: std::hash::Hasher>(&self, state: &mut H) {
        self.constant.hash(state);
        self.slope.to_bits().hash(state);
        self.clamp.to_bits().hash(state);
    }
}

/// Which instance of a light-view pass this is, set when the pass is expanded into its
/// instances (one per cascade or cube face).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ViewInstance {
    /// This instance, from 0.
    pub index: u32,
    /// How many the declaration asked for.
    pub count: u32,
    /// Where the declaration sits among the graph's light-view passes (its caster number).
    pub caster: u32,
}
