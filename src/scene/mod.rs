//! The scene, resolved: meshes generated, transforms and bounds computed, names checked.

pub mod animation;
mod camera;
mod cameras;
mod checks;
pub mod deform;
mod keys;
pub mod light_view;
mod load;
mod mesh;
mod orbit;
mod plane;
pub mod projection;
mod tangents;

pub use camera::Camera;
pub(crate) use load::world_bounds;
pub use load::{frame_bounds, is_gltf, load_scene, load_scene_source, scene_from_model};
pub use mesh::{MeshData, MorphTarget, Primitives, Vertex};
pub use orbit::Orbit;
pub use plane::Plane;

use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::Arc;

use glam::{Mat4, Vec3};

use crate::desc::{AlphaMode, PlaneSide, Selection, Semantic, Side, Topology};

/// What a pipeline's topology assembles, ranked as [`Primitives::rank`].
pub fn topology_rank(t: Topology) -> u8 {
    match t {
        Topology::PointList => 0,
        Topology::LineList => 1,
        Topology::TriangleList | Topology::TriangleStrip => 2,
    }
}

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
    /// Named lights' indices in `lights`, for passes that render from them.
    pub light_names: BTreeMap<String, usize>,
    /// Cameras by name, in file order.
    pub cameras: Vec<Camera>,
    /// Planes by name.
    pub planes: BTreeMap<String, Plane>,
    /// Images decoded at load (glTF textures), by the key path materials name them with.
    pub images: BTreeMap<PathBuf, Arc<image::DynamicImage>>,
    /// Other files the scene reads (glTF files, their buffers and images), for watching.
    pub files: Vec<PathBuf>,
    /// What moves, and how.
    pub animation: animation::Animation,
    /// Warnings from loading it (glTF animation channels skipped).
    pub warnings: crate::diag::Diagnostics,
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
    /// Metallic-roughness factors, alpha mode and sidedness.
    pub pbr: Pbr,
    /// Per texture slot: its coordinate set, transform and sampling.
    pub texture_info: BTreeMap<String, TextureInfo>,
}

/// The glTF metallic-roughness factors of a material.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pbr {
    /// Linear base colour and alpha.
    pub base_color: [f32; 4],
    /// 0 dielectric, 1 metal.
    pub metallic: f32,
    /// Perceptual roughness, 0 to 1.
    pub roughness: f32,
    /// Multiplies the normal map's x and y.
    pub normal_scale: f32,
    /// How much the occlusion texture darkens.
    pub occlusion_strength: f32,
    /// Emitted linear colour, times `KHR_materials_emissive_strength`.
    pub emissive: [f32; 3],
    /// Opaque, cut out below `alpha_cutoff`, or blended.
    pub alpha: AlphaMode,
    /// The cut-off of `AlphaMode::Mask`.
    pub alpha_cutoff: f32,
    /// Whether back faces are drawn (with flipped normals).
    pub double_sided: bool,
    /// Shown in its base colour, without lighting (`KHR_materials_unlit`).
    pub unlit: bool,
}

impl Default for Pbr {
    /// glTF's defaults.
    fn default() -> Self {
        Pbr {
            base_color: [1.0; 4],
            metallic: 1.0,
            roughness: 1.0,
            normal_scale: 1.0,
            occlusion_strength: 1.0,
            emissive: [0.0; 3],
            alpha: AlphaMode::Opaque,
            alpha_cutoff: 0.5,
            double_sided: false,
            unlit: false,
        }
    }
}

/// How a material's texture in one slot is read.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TextureInfo {
    /// 0 for `uv0`, 1 for `uv1`.
    pub texcoord: u32,
    /// Rows of the 2x3 affine transform of texture coordinates (`KHR_texture_transform`).
    pub transform: [[f32; 3]; 2],
    /// Its sampler.
    pub sampler: SamplerInfo,
}

impl Default for TextureInfo {
    fn default() -> Self {
        TextureInfo { texcoord: 0, transform: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]], sampler: SamplerInfo::default() }
    }
}

/// A material texture's sampler (glTF's; linear and repeating by default).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct SamplerInfo {
    /// Magnification filter.
    pub mag: crate::desc::Filter,
    /// Minification filter.
    pub min: crate::desc::Filter,
    /// Addressing in u and v.
    pub wrap: [crate::desc::Address; 2],
    /// Between mip levels; `None` samples level 0 only.
    pub mipmap: Option<crate::desc::Filter>,
}

impl Default for SamplerInfo {
    fn default() -> Self {
        use crate::desc::{Address, Filter};
        SamplerInfo {
            mag: Filter::Linear,
            min: Filter::Linear,
            wrap: [Address::Repeat; 2],
            mipmap: Some(Filter::Linear),
        }
    }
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
    /// Object to world at time 0 (without spin).
    pub world: Mat4,
    /// Degrees per second about its own x, y and z axes.
    pub spin: Vec3,
    /// Its tags.
    pub tags: Vec<String>,
    /// World-space bounds: min and max corner.
    pub bounds: (Vec3, Vec3),
    /// Whether passes draw it (a world's hidden and removed objects are not).
    pub visible: bool,
}

impl Object {
    /// Whether its world matrix mirrors (a negative determinant: an odd number of negative
    /// scales), so that its triangles wind the other way on screen. Judged at time 0.
    pub fn mirrored(&self) -> bool {
        self.world.determinant() < 0.0
    }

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
    /// Light from a point into a cone.
    Spot {
        /// Where it is.
        position: Vec3,
        /// Unit direction the cone points in.
        direction: Vec3,
        /// Colour times intensity.
        color: Vec3,
        /// Where it fades out.
        range: f32,
        /// Cosines of the inner (full strength) and outer (no light) half-angles.
        cos_cone: (f32, f32),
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
            Light::Spot { position, direction, color, range, cos_cone } => Light::Spot {
                position: m.transform_point3(position),
                direction: m.transform_vector3(direction).normalize_or_zero(),
                color,
                range,
                cos_cone,
            },
        }
    }
}

impl Scene {
    /// The objects a selection draws: any of its tags (all when none), none of `exclude`,
    /// reaching the side of the plane `touches` names (judged from their world bounds), with
    /// one of the alpha modes `alpha` names (all when none).
    pub fn selected<'s>(&'s self, sel: &'s Selection) -> impl Iterator<Item = usize> + 's {
        (0..self.objects.len()).filter(move |&o| self.selects(sel, o))
    }

    /// Whether a selection draws object `o` (see [`Scene::selected`]); hidden objects it
    /// never does.
    pub fn selects(&self, sel: &Selection, o: usize) -> bool {
        self.selects_object(sel, &self.objects[o], true)
    }

    /// Whether a selection draws `obj`; without `sides`, whatever side of a plane it is on
    /// (what it may draw once the object moves).
    pub fn selects_object(&self, sel: &Selection, obj: &Object, sides: bool) -> bool {
        let tagged = sel.tags.is_empty() || obj.tags.iter().any(|t| sel.tags.contains(t));
        let excluded = obj.tags.iter().any(|t| sel.exclude.contains(t));
        let side = !sides
            || sel.touches.as_ref().is_none_or(|s| {
                let side = match s {
                    PlaneSide::Above(_) => Side::Above,
                    PlaneSide::Below(_) => Side::Below,
                };
                self.planes.get(s.plane()).is_some_and(|pl| obj.touches(pl, side))
            });
        let alpha =
            sel.alpha.is_empty() || self.materials.get(obj.material).is_some_and(|m| sel.alpha.contains(&m.pbr.alpha));
        obj.visible && tagged && !excluded && side && alpha
    }

    /// Whether an object's mesh cannot feed an attribute to a pipeline that reads it.
    /// Texture coordinates a mesh lacks are fed as zeros (uv0) or as uv0 (uv1): only a
    /// material that samples with that set needs the real ones.
    pub fn lacks(&self, obj: &Object, s: Semantic) -> bool {
        let mesh = &self.meshes[obj.mesh];
        let samples = |set: u32| {
            self.materials.get(obj.material).is_some_and(|m| m.texture_info.values().any(|t| t.texcoord == set))
        };
        match s {
            Semantic::Uv0 => !mesh.has(s) && samples(0),
            Semantic::Uv1 => !mesh.has(s) && samples(1),
            _ => !mesh.has(s),
        }
    }

    /// The objects a selection draws with a pipeline of `topology`: those [`Scene::selected`]
    /// picks whose meshes that topology can draw (a triangle pipeline no points or lines).
    pub fn drawn<'s>(&'s self, sel: &'s Selection, topology: Topology) -> impl Iterator<Item = usize> + 's {
        let rank = topology_rank(topology);
        self.selected(sel).filter(move |&o| self.meshes[self.objects[o].mesh].primitives.rank() >= rank)
    }

    /// The objects [`Scene::drawn`] picks, or would pick on the other side of any plane the
    /// selection `touches` (what it may draw once they move).
    pub fn may_draw<'s>(&'s self, sel: &'s Selection, topology: Topology) -> impl Iterator<Item = usize> + 's {
        let rank = topology_rank(topology);
        (0..self.objects.len())
            .filter(move |&o| self.selects_object(sel, &self.objects[o], false))
            .filter(move |&o| self.meshes[self.objects[o].mesh].primitives.rank() >= rank)
    }

    /// The camera of that name.
    pub fn camera(&self, name: &str) -> Option<&Camera> {
        self.cameras.iter().find(|c| c.name == name)
    }

    /// Object `o`'s world matrix at `time` seconds: its animation, then its spin about its
    /// own origin (selections by plane side use its pose at time 0).
    pub fn world_at(&self, o: usize, time: f32) -> Mat4 {
        let obj = &self.objects[o];
        let world = self.animation.object(o).map_or(obj.world, |m| m.world(&self.animation.rig, time));
        if obj.spin == Vec3::ZERO {
            return world;
        }
        let a = obj.spin * time.to_radians();
        world * Mat4::from_euler(glam::EulerRot::ZYX, a.z, a.y, a.x)
    }

    /// Whether object `o` moves over time (else its uniforms never change).
    pub fn moves(&self, o: usize) -> bool {
        self.objects[o].spin != Vec3::ZERO || self.animation.object(o).is_some()
    }

    /// Light `l` at `time` seconds.
    pub fn light_at(&self, l: usize, time: f32) -> Light {
        match self.animation.light(l) {
            Some(m) => self.lights[l].transformed(&m.delta(&self.animation.rig, time)),
            None => self.lights[l],
        }
    }

    /// Where scene camera `c` (whose description is `cam`) is at `time` seconds, and its view
    /// matrix.
    pub fn camera_pose(&self, c: usize, cam: &Camera, time: f32) -> (Vec3, Mat4) {
        let Some(m) = self.animation.camera(c) else { return (cam.eye, cam.view()) };
        let d = m.delta(&self.animation.rig, time);
        let eye = d.transform_point3(cam.eye);
        let (target, up) = if m.keep_target {
            (cam.target, cam.up)
        } else {
            (d.transform_point3(cam.target), d.transform_vector3(cam.up).normalize_or(cam.up))
        };
        (eye, Mat4::look_at_rh(eye, target, up))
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
            light_names: BTreeMap::new(),
            cameras: vec![Camera::default()],
            planes: BTreeMap::new(),
            images: BTreeMap::new(),
            files: Vec::new(),
            animation: Default::default(),
            warnings: Default::default(),
        }
    }
}
