//! The scene, resolved: meshes generated, transforms and bounds computed, names checked.

mod camera;
mod load;
mod mesh;
mod plane;

pub use camera::Camera;
pub use load::{load_scene, load_scene_source};
pub use mesh::{MeshData, Vertex};
pub use plane::Plane;

use std::collections::BTreeMap;
use std::path::PathBuf;

use glam::{Mat4, Vec3};

use crate::desc::Side;

/// A scene ready to draw.
#[derive(Clone, Debug)]
pub struct Scene {
    /// The scene file.
    pub path: PathBuf,
    /// Generated meshes.
    pub meshes: Vec<MeshData>,
    /// Materials, with texture paths resolved.
    pub materials: Vec<Material>,
    /// Objects.
    pub objects: Vec<Object>,
    /// Lights.
    pub lights: Vec<Light>,
    /// Cameras by name, in file order.
    pub cameras: Vec<Camera>,
    /// Planes by name.
    pub planes: BTreeMap<String, Plane>,
}

/// A material.
#[derive(Clone, Debug)]
pub struct Material {
    /// Its name.
    pub name: String,
    /// Texture files by slot.
    pub textures: BTreeMap<String, PathBuf>,
    /// Base colour.
    pub color: [f32; 4],
    /// Specular exponent.
    pub shininess: f32,
    /// Specular strength.
    pub specular: f32,
    /// Texture coordinate scale.
    pub uv_scale: f32,
    /// Self-illumination, as a multiple of the colour.
    pub emissive: f32,
}

/// An instance of a mesh.
#[derive(Clone, Debug)]
pub struct Object {
    /// Its name.
    pub name: String,
    /// Index into `Scene::meshes`.
    pub mesh: usize,
    /// Index into `Scene::materials`.
    pub material: usize,
    /// Object to world.
    pub world: Mat4,
    /// Its tags.
    pub tags: Vec<String>,
    /// World-space bounds: min and max corner.
    pub bounds: (Vec3, Vec3),
}

impl Object {
    /// Whether its bounds reach at least partly to `side` of `plane`.
    pub fn touches(&self, plane: &Plane, side: Side) -> bool {
        let (lo, hi) = self.bounds;
        let corners = (0..8).map(|i| {
            Vec3::new(
                if i & 1 == 0 { lo.x } else { hi.x },
                if i & 2 == 0 { lo.y } else { hi.y },
                if i & 4 == 0 { lo.z } else { hi.z },
            )
        });
        match side {
            Side::Above => corners.map(|c| plane.distance(c)).any(|d| d > 0.0),
            Side::Below => corners.map(|c| plane.distance(c)).any(|d| d < 0.0),
        }
    }
}

/// A light in world space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Light {
    /// Light travelling in `direction`.
    Directional {
        /// Unit direction the light travels in.
        direction: Vec3,
        /// Colour times intensity.
        color: Vec3,
    },
    /// Light from a point.
    Point {
        /// Where it is.
        position: Vec3,
        /// Colour times intensity.
        color: Vec3,
        /// Where it fades out.
        range: f32,
    },
}

impl Light {
    /// The light transformed by `m` (a mirror, for reflections).
    pub fn transformed(&self, m: &Mat4) -> Light {
        match *self {
            Light::Directional { direction, color } => {
                Light::Directional { direction: m.transform_vector3(direction).normalize_or_zero(), color }
            }
            Light::Point { position, color, range } => {
                Light::Point { position: m.transform_point3(position), color, range }
            }
        }
    }
}

impl Scene {
    /// The camera of that name.
    pub fn camera(&self, name: &str) -> Option<&Camera> {
        self.cameras.iter().find(|c| c.name == name)
    }
}

impl Scene {
    /// A scene with nothing in it but a default camera, for graphs that draw no objects.
    pub fn empty() -> Scene {
        Scene {
            path: PathBuf::new(),
            meshes: Vec::new(),
            materials: Vec::new(),
            objects: Vec::new(),
            lights: Vec::new(),
            cameras: vec![Camera::default()],
            planes: BTreeMap::new(),
        }
    }
}
