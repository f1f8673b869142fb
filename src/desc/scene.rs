//! The scene file: meshes, materials, objects, lights, cameras and planes.

use std::collections::BTreeMap;

use serde::Deserialize;

/// A whole scene file.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(rename = "Scene")]
pub struct SceneDesc {
    /// Meshes, generated in code from a shape.
    #[serde(default)]
    pub meshes: Vec<MeshDesc>,
    /// Materials: textures by slot and a few numbers.
    #[serde(default)]
    pub materials: Vec<MaterialDesc>,
    /// Instances of meshes.
    #[serde(default)]
    pub objects: Vec<ObjectDesc>,
    /// Lights; the frame uniforms carry up to eight.
    #[serde(default)]
    pub lights: Vec<LightDesc>,
    /// Named cameras; passes pick one, the first is the default.
    pub cameras: Vec<CameraDesc>,
    /// Named planes, for mirrors, clipping and selection.
    #[serde(default)]
    pub planes: Vec<PlaneDesc>,
    /// glTF files placed as objects.
    #[serde(default)]
    pub models: Vec<ModelDesc>,
    /// Keyframed motion of objects, cameras and lights.
    #[serde(default)]
    pub animations: Vec<super::AnimationDesc>,
}

/// A glTF file placed in the scene: each of its primitives becomes an object named
/// `name/node/primitive`, at the model's transform times its node's.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(rename = "Model")]
pub struct ModelDesc {
    /// Its name, the prefix of its objects' names.
    pub name: String,
    /// The `.gltf` or `.glb` file, relative to the scene file.
    pub file: String,
    /// Position.
    #[serde(default)]
    pub translation: [f32; 3],
    /// Rotation as Euler angles in degrees, applied x then y then z.
    #[serde(default)]
    pub rotation: [f32; 3],
    /// Scale per axis.
    #[serde(default = "ones")]
    pub scale: [f32; 3],
    /// Tags of all its objects.
    #[serde(default)]
    pub tags: Vec<String>,
    /// Turns each of its objects about its own origin, in degrees per second about x, y and
    /// z (the whole model, where its nodes share its origin).
    #[serde(default)]
    pub spin: [f32; 3],
}

/// A named mesh.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(rename = "Mesh")]
pub struct MeshDesc {
    /// Its name.
    pub name: String,
    /// How it is generated.
    pub shape: Shape,
}

/// A generated mesh shape. All are centred on the origin, y up.
#[derive(Clone, Debug, Deserialize)]
pub enum Shape {
    /// A square in the xz plane, facing +y, `size` wide, split into `subdivisions` squared quads.
    Plane {
        /// Edge length.
        size: f32,
        /// Quads per edge.
        #[serde(default = "one")]
        subdivisions: u32,
    },
    /// A cube of edge `size`.
    Cube {
        /// Edge length.
        size: f32,
    },
    /// A UV sphere.
    Sphere {
        /// Radius.
        radius: f32,
        /// Segments around.
        #[serde(default = "segments")]
        segments: u32,
        /// Rings from pole to pole.
        #[serde(default = "rings")]
        rings: u32,
    },
    /// A square heightfield: a bowl of `depth` below its rim, with gentle noise.
    Heightfield {
        /// Edge length.
        size: f32,
        /// Quads per edge.
        resolution: u32,
        /// How far the middle lies below the rim.
        depth: f32,
        /// Where the slope starts, as a fraction of half the edge.
        #[serde(default = "half")]
        flat_radius: f32,
        /// Amplitude of the noise added on top.
        #[serde(default)]
        roughness: f32,
    },
}

fn one() -> u32 {
    1
}
fn segments() -> u32 {
    32
}
fn rings() -> u32 {
    16
}
fn half() -> f32 {
    0.5
}

/// A material.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(rename = "Material")]
pub struct MaterialDesc {
    /// Its name.
    pub name: String,
    /// Textures by slot name (`"diffuse"`, `"specular"`, ...), paths relative to the scene file.
    #[serde(default)]
    pub textures: BTreeMap<String, String>,
    /// Base colour, multiplied with the diffuse texture.
    #[serde(default = "white")]
    pub color: [f32; 4],
    /// Specular exponent.
    #[serde(default = "shininess")]
    pub shininess: f32,
    /// Specular strength.
    #[serde(default = "half")]
    pub specular: f32,
    /// Texture coordinate scale.
    #[serde(default = "unit")]
    pub uv_scale: f32,
    /// Light the surface gives off by itself, as a multiple of its colour.
    #[serde(default)]
    pub emissive: f32,
    /// Metalness for PBR shaders, 0 to 1.
    #[serde(default)]
    pub metallic: f32,
    /// Perceptual roughness for PBR shaders, 0 to 1.
    #[serde(default = "half")]
    pub roughness: f32,
    /// How alpha is used: `Opaque`, `Mask` (cut off below `alpha_cutoff`) or `Blend`.
    #[serde(default)]
    pub alpha: AlphaMode,
    /// The cut-off of `Mask`.
    #[serde(default = "half")]
    pub alpha_cutoff: f32,
    /// Whether back faces are drawn.
    #[serde(default)]
    pub double_sided: bool,
}

/// How a material's alpha is used (glTF's alpha modes).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Deserialize)]
pub enum AlphaMode {
    /// Alpha is ignored.
    #[default]
    Opaque,
    /// Fragments below the cut-off are discarded.
    Mask,
    /// Blended over what is behind; drawn back to front.
    Blend,
}

fn white() -> [f32; 4] {
    [1.0; 4]
}
fn shininess() -> f32 {
    32.0
}
fn unit() -> f32 {
    1.0
}

/// An instance of a mesh.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(rename = "Object")]
pub struct ObjectDesc {
    /// Its name.
    pub name: String,
    /// The mesh.
    pub mesh: String,
    /// The material.
    pub material: String,
    /// Position.
    #[serde(default)]
    pub translation: [f32; 3],
    /// Rotation as Euler angles in degrees, applied x then y then z.
    #[serde(default)]
    pub rotation: [f32; 3],
    /// Scale per axis.
    #[serde(default = "ones")]
    pub scale: [f32; 3],
    /// Tags that passes select by.
    #[serde(default)]
    pub tags: Vec<String>,
    /// Turns about its own origin, in degrees per second about x, y and z.
    #[serde(default)]
    pub spin: [f32; 3],
}

fn ones() -> [f32; 3] {
    [1.0; 3]
}

/// A light.
#[derive(Clone, Debug, Deserialize)]
#[serde(rename = "Light")]
pub enum LightDesc {
    /// Light from a direction, like the sun.
    Directional {
        /// Its name, for passes that render from it.
        #[serde(default)]
        name: Option<String>,
        /// The direction the light travels in.
        direction: [f32; 3],
        /// Linear RGB colour.
        #[serde(default = "white3")]
        color: [f32; 3],
        /// Multiplies the colour.
        #[serde(default = "unit")]
        intensity: f32,
    },
    /// Light from a point, fading to nothing at `range`.
    Point {
        /// Its name, for passes that render from it.
        #[serde(default)]
        name: Option<String>,
        /// Its position.
        position: [f32; 3],
        /// Linear RGB colour.
        #[serde(default = "white3")]
        color: [f32; 3],
        /// Multiplies the colour.
        #[serde(default = "unit")]
        intensity: f32,
        /// Distance at which it no longer lights.
        #[serde(default = "range")]
        range: f32,
    },
    /// Light from a point into a cone, fading to nothing at `range` and across the cone's edge.
    Spot {
        /// Its name, for passes that render from it.
        #[serde(default)]
        name: Option<String>,
        /// Its position.
        position: [f32; 3],
        /// The direction the cone points in.
        direction: [f32; 3],
        /// Linear RGB colour.
        #[serde(default = "white3")]
        color: [f32; 3],
        /// Multiplies the colour.
        #[serde(default = "unit")]
        intensity: f32,
        /// Distance at which it no longer lights.
        #[serde(default = "range")]
        range: f32,
        /// Half-angle in degrees inside which it is at full strength.
        #[serde(default = "inner_cone")]
        inner_cone: f32,
        /// Half-angle in degrees outside which it gives no light.
        #[serde(default = "outer_cone")]
        outer_cone: f32,
    },
}

impl LightDesc {
    /// Its name, if it has one.
    pub fn name(&self) -> Option<&str> {
        match self {
            LightDesc::Directional { name, .. } | LightDesc::Point { name, .. } | LightDesc::Spot { name, .. } => {
                name.as_deref()
            }
        }
    }
}

fn inner_cone() -> f32 {
    20.0
}
fn outer_cone() -> f32 {
    30.0
}

fn white3() -> [f32; 3] {
    [1.0; 3]
}
fn range() -> f32 {
    10.0
}

/// A camera.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(rename = "Camera")]
pub struct CameraDesc {
    /// Its name.
    pub name: String,
    /// Where it is.
    pub eye: [f32; 3],
    /// What it looks at (or give `direction`).
    #[serde(default)]
    pub target: Option<[f32; 3]>,
    /// The direction it looks along, instead of a `target`.
    #[serde(default)]
    pub direction: Option<[f32; 3]>,
    /// Perspective (with `fov_y`) or orthographic.
    #[serde(default)]
    pub projection: super::Projection,
    /// Up direction.
    #[serde(default = "up")]
    pub up: [f32; 3],
    /// Vertical field of view in degrees.
    #[serde(default = "fov")]
    pub fov_y: f32,
    /// Near plane distance.
    #[serde(default = "near")]
    pub near: f32,
    /// Far plane distance.
    #[serde(default = "far")]
    pub far: f32,
    /// Sub-pixel jitter for temporal anti-aliasing: the length of the Halton (2, 3) sequence
    /// its offsets cycle through; 0 for none.
    #[serde(default)]
    pub jitter: u32,
}

fn up() -> [f32; 3] {
    [0.0, 1.0, 0.0]
}
fn fov() -> f32 {
    60.0
}
fn near() -> f32 {
    0.1
}
fn far() -> f32 {
    200.0
}

/// A named plane through `point` with `normal` pointing to its "above" side.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(rename = "Plane")]
pub struct PlaneDesc {
    /// Its name.
    pub name: String,
    /// Normal, towards "above"; need not be unit length.
    pub normal: [f32; 3],
    /// Any point on the plane.
    pub point: [f32; 3],
}
