//! The shipped files this program writes out by hand, compiled in: a graph run against the
//! baseline must be drawn from files with exactly these contents, or the two frames are not
//! the same frame.

use super::scene::Png;

/// The graph.
pub const GRAPH: (&str, &str) = ("graphs/water.ron", include_str!("../../graphs/water.ron"));

/// Its scene.
pub const SCENE: (&str, &str) = ("assets/scenes/pool.ron", include_str!("../../assets/scenes/pool.ron"));

/// The shaders it names and the modules they import, by their paths under `shaders/`
/// (`fill.wgsl` draws only where an option disables the reflection, `shadow.wgsl` only where
/// shadows are on, neither of which the baseline follows).
pub const SHADERS: [(&str, &str); 6] = [
    ("lit.wgsl", include_str!("../../shaders/lit.wgsl")),
    ("water.wgsl", include_str!("../../shaders/water.wgsl")),
    ("fill.wgsl", include_str!("../../shaders/fill.wgsl")),
    ("shadow.wgsl", include_str!("../../shaders/shadow.wgsl")),
    ("modules/shadow.wgsl", include_str!("../../shaders/modules/shadow.wgsl")),
    ("modules/projected.wgsl", include_str!("../../shaders/modules/projected.wgsl")),
];

/// The images the graph and the scene name, by file name (the same bytes the baseline
/// uploads).
pub const IMAGES: [(&str, Png); 7] = [
    ("sand.png", Png::Sand),
    ("sand_specular.png", Png::SandSpecular),
    ("crate.png", Png::Crate),
    ("crate_specular.png", Png::CrateSpecular),
    ("stone.png", Png::Stone),
    ("stone_specular.png", Png::StoneSpecular),
    ("water_normal.png", Png::WaterNormal),
];
