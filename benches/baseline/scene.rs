//! The pool scene (`assets/scenes/pool.ron`) and the water pass's parameters, written out as
//! constants, with the scene loader's defaults filled in by hand.

use glam::Vec3;

/// A generated mesh: the shapes the scene format offers, with its parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shape {
    /// A flat square in xz, `subdivisions` quads along each edge.
    Plane {
        size: f32,
        subdivisions: u32,
    },
    Cube {
        size: f32,
    },
    Sphere {
        radius: f32,
        segments: u32,
        rings: u32,
    },
    /// A bowl-shaped grid in xz.
    Heightfield {
        size: f32,
        resolution: u32,
        depth: f32,
        flat_radius: f32,
        roughness: f32,
    },
}

pub const BASIN: Shape =
    Shape::Heightfield { size: 24.0, resolution: 96, depth: 3.2, flat_radius: 0.3, roughness: 0.12 };
/// `subdivisions` is the format's default.
pub const WATER: Shape = Shape::Plane { size: 24.0, subdivisions: 1 };
pub const CUBE: Shape = Shape::Cube { size: 1.0 };
pub const BALL: Shape = Shape::Sphere { radius: 1.0, segments: 40, rings: 20 };

/// The PNGs the frame samples, compiled in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Png {
    Sand,
    SandSpecular,
    Crate,
    CrateSpecular,
    Stone,
    StoneSpecular,
    WaterNormal,
}

impl Png {
    pub fn bytes(self) -> &'static [u8] {
        match self {
            Png::Sand => include_bytes!("../../assets/textures/sand.png"),
            Png::SandSpecular => include_bytes!("../../assets/textures/sand_specular.png"),
            Png::Crate => include_bytes!("../../assets/textures/crate.png"),
            Png::CrateSpecular => include_bytes!("../../assets/textures/crate_specular.png"),
            Png::Stone => include_bytes!("../../assets/textures/stone.png"),
            Png::StoneSpecular => include_bytes!("../../assets/textures/stone_specular.png"),
            Png::WaterNormal => include_bytes!("../../assets/textures/water_normal.png"),
        }
    }
}

pub struct Material {
    /// Diffuse (sRGB) and specular mask (linear) maps; the water has none.
    pub maps: Option<(Png, Png)>,
    pub color: [f32; 4],
    pub shininess: f32,
    pub specular: f32,
    pub uv_scale: f32,
    pub emissive: f32,
}

const WHITE: [f32; 4] = [1.0; 4];

pub const SAND: Material = Material {
    maps: Some((Png::Sand, Png::SandSpecular)),
    color: WHITE,
    shininess: 16.0,
    specular: 0.2,
    uv_scale: 6.0,
    emissive: 0.0,
};
pub const CRATE: Material = Material {
    maps: Some((Png::Crate, Png::CrateSpecular)),
    color: WHITE,
    shininess: 24.0,
    specular: 0.6,
    uv_scale: 1.0,
    emissive: 0.0,
};
pub const STONE: Material = Material {
    maps: Some((Png::Stone, Png::StoneSpecular)),
    color: WHITE,
    shininess: 48.0,
    specular: 0.5,
    uv_scale: 2.0,
    emissive: 0.0,
};
pub const RED: Material = Material {
    maps: Some((Png::Stone, Png::StoneSpecular)),
    color: [1.0, 0.25, 0.2, 1.0],
    shininess: 64.0,
    specular: 0.9,
    uv_scale: 2.0,
    emissive: 0.0,
};
/// Shininess and specular are the format's defaults (the water shader reads neither).
pub const WATER_MATERIAL: Material =
    Material { maps: None, color: WHITE, shininess: 32.0, specular: 0.5, uv_scale: 3.0, emissive: 0.0 };

pub struct Object {
    pub shape: Shape,
    pub material: &'static Material,
    pub translation: [f32; 3],
    /// Euler angles in degrees, applied x, then y, then z.
    pub rotation: [f32; 3],
    pub scale: [f32; 3],
}

const fn object(
    shape: Shape,
    material: &'static Material,
    translation: [f32; 3],
    rotation: [f32; 3],
    scale: f32,
) -> Object {
    Object { shape, material, translation, rotation, scale: [scale; 3] }
}

/// The objects tagged `solid`, in the scene's order (the order the lit passes draw them in).
pub const SOLIDS: [Object; 7] = [
    object(BASIN, &SAND, [0.0, 0.9, 0.0], [0.0; 3], 1.0),
    object(CUBE, &CRATE, [-2.6, 0.1, 1.2], [0.0, 25.0, 0.0], 1.6),
    Object { shape: CUBE, material: &STONE, translation: [2.4, 0.2, -1.0], rotation: [0.0; 3], scale: [0.7, 3.2, 0.7] },
    object(BALL, &RED, [2.4, 2.6, -1.0], [0.0; 3], 0.8),
    object(CUBE, &CRATE, [-5.5, 1.7, -6.0], [0.0, -15.0, 0.0], 1.4),
    object(BALL, &STONE, [0.2, -1.7, 2.6], [0.0; 3], 0.6),
    object(CUBE, &CRATE, [-0.6, -1.9, -1.8], [20.0, 40.0, 10.0], 0.8),
];

/// The one object tagged `water`.
pub const WATER_OBJECT: Object = object(WATER, &WATER_MATERIAL, [0.0; 3], [0.0; 3], 1.0);

pub enum Light {
    /// `direction` is where the light travels (not yet unit length).
    Directional {
        direction: [f32; 3],
        color: [f32; 3],
        intensity: f32,
    },
    Point {
        position: [f32; 3],
        color: [f32; 3],
        intensity: f32,
        range: f32,
    },
}

pub const LIGHTS: [Light; 2] = [
    Light::Directional { direction: [-0.35, -0.8, -0.5], color: [1.0, 0.95, 0.85], intensity: 1.1 },
    Light::Point { position: [-1.5, 2.8, 3.0], color: [1.0, 0.6, 0.3], intensity: 1.6, range: 9.0 },
];

/// The scene's first camera, the one every pass uses; `up` is the format's default.
pub struct Camera {
    pub eye: Vec3,
    pub target: Vec3,
    pub up: Vec3,
    pub fov_y_degrees: f32,
    pub near: f32,
    pub far: f32,
}

pub const CAMERA: Camera = Camera {
    eye: Vec3::new(0.0, 4.2, 10.5),
    target: Vec3::new(0.0, 0.3, 0.0),
    up: Vec3::Y,
    fov_y_degrees: 50.0,
    near: 0.1,
    far: 60.0,
};

/// The water plane: through `WATER_POINT`, `WATER_NORMAL` pointing above.
pub const WATER_NORMAL: Vec3 = Vec3::Y;
pub const WATER_POINT: Vec3 = Vec3::ZERO;

/// How far the refraction pass's clip plane is raised above the water.
pub const REFRACTION_CLIP_BIAS: f32 = 0.08;

/// The clear colours of the passes.
pub const SKY: wgpu::Color = wgpu::Color { r: 0.45, g: 0.62, b: 0.85, a: 1.0 };
pub const MURK: wgpu::Color = wgpu::Color { r: 0.02, g: 0.06, b: 0.08, a: 1.0 };

/// `WaterParams` of `water.wgsl`, laid out by hand (std140: vec3 members take 16 bytes with
/// the next scalar packed into their last 4).
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
pub struct WaterParams {
    pub scroll_dir: [f32; 2],
    pub scroll_period: f32,
    pub ripple_scale: f32,
    pub tint: [f32; 3],
    pub refraction_weight: f32,
    pub fresnel: u32,
    pub f0: f32,
    pub sun_specular: u32,
    pub sun_shininess: f32,
    pub shore_softness: f32,
    pub depth_check: u32,
    pub normal_strength: f32,
    pub _pad: f32,
    pub deep_color: [f32; 3],
    pub clarity: f32,
}

/// The water pass's `params`.
pub const WATER_PARAMS: WaterParams = WaterParams {
    scroll_dir: [0.0, 1.0],
    scroll_period: 40.0,
    ripple_scale: 0.02,
    tint: [0.0, 0.03, 0.08],
    refraction_weight: 0.6,
    fresnel: 1,
    f0: 0.02,
    sun_specular: 1,
    sun_shininess: 200.0,
    shore_softness: 0.35,
    depth_check: 1,
    normal_strength: 0.6,
    _pad: 0.0,
    deep_color: [0.02, 0.12, 0.16],
    clarity: 1.6,
};
