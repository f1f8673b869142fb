//! Built-in mip generation: a pass that fills a texture's mip levels from level 0.

use serde::Deserialize;

/// Fills every mip level below 0 of a texture, for every layer: each texel of level k + 1 the
/// mean of the 2x2 texels of level k above it (clamped at the edge of odd sizes), averaged
/// as the format's shader values (linear for sRGB formats).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(rename = "GenerateMipsPass")]
pub struct GenerateMipsDesc {
    /// Its name, unique among passes.
    pub name: String,
    /// The texture: its level 0 is read, the levels below it written.
    pub texture: String,
    /// Passes that must run before this one.
    #[serde(default)]
    pub after: Vec<String>,
    /// An expression over the graph's options; the pass exists only where it is true.
    #[serde(default)]
    pub enabled: Option<String>,
    /// Every frame, or only when what it makes is out of date ([`Run`]).
    #[serde(default)]
    pub run: super::Run,
}
