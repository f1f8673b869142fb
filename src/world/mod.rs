//! The world a renderer draws: meshes, materials, objects, instanced groups, lights, cameras
//! and planes, owned by the application and changed by it every frame, behind typed handles.
//!
//! A scene file or a glTF file is one way to fill a world ([`World::from_scene`]); code is
//! another. Every change is written in a journal, so that each renderer drawing the world
//! uploads only what changed since it last drew (see `gpu/world_sync.rs`); nothing here
//! needs a GPU, but a material may name a texture the application made on its device.
//!
//! Items live in dense slots (their handles' indices), which is what the renderer's GPU
//! buffers are indexed by; a removed item's slot is reused under a new generation, so its
//! old handle is refused as stale.

mod assets;
mod error;
mod handle;
mod journal;
mod lights;
mod mesh_builder;
mod needs;
mod objects;

pub use error::{Refused, WorldError};
pub use handle::Handle;
pub use journal::{Change, ItemKind, What};
pub use lights::LightSpec;
pub use mesh_builder::MeshBuilder;
pub use needs::{DrawNeeds, PassNeeds};
pub use objects::{GroupSpec, ObjectSpec};

use std::sync::atomic::{AtomicU64, Ordering};

use handle::Slots;
use journal::Journal;

use crate::scene::{Camera, Light, Material, MeshData, Object, Plane, Scene};

/// A mesh's handle.
pub type MeshId = Handle<MeshData>;
/// A material's handle.
pub type MaterialId = Handle<Material>;
/// An object's handle.
pub type ObjectId = Handle<Object>;
/// An instanced group's handle.
pub type GroupId = Handle<Group>;
/// A light's handle.
pub type LightId = Handle<Light>;
/// A camera's handle.
pub type CameraId = Handle<Camera>;
/// A plane's handle.
pub type PlaneId = Handle<Plane>;

/// An instanced group: one mesh and material drawn many times, each instance an object of
/// the world (so that every pass draws it as it draws objects, per object or instanced).
#[derive(Clone, Debug)]
pub struct Group {
    /// Its name; instance `i`'s object is named `name[i]`.
    pub name: String,
    /// The objects of its instances, in order.
    pub(crate) members: Vec<ObjectId>,
    pub(crate) mesh: MeshId,
    pub(crate) material: MaterialId,
    pub(crate) tags: Vec<String>,
}

/// The application's world. Cloning it copies every item (meshes included).
#[derive(Clone, Debug)]
pub struct World {
    /// Tells renderers one world from another, so that a renderer given another world
    /// syncs it whole.
    id: u64,
    /// The items, in slots: what validation, the renderer and the loaders read.
    scene: Scene,
    meshes: Slots,
    materials: Slots,
    objects: Slots,
    groups: Slots,
    group_list: Vec<Group>,
    lights: Slots,
    /// Per light slot: its light as set (a disabled light's slot in the scene is dark).
    light_values: Vec<(Light, bool)>,
    cameras: Slots,
    planes: Slots,
    /// Per plane slot: its name (the scene keeps planes by name).
    plane_names: Vec<String>,
    /// Live objects' slots by name: names are unique, and a world of 100k objects adds one
    /// without comparing its name against every other.
    object_names: std::collections::HashMap<String, usize>,
    /// Per mesh slot: its object-space bounds, so that a move does not walk its vertices.
    mesh_bounds: Vec<(glam::Vec3, glam::Vec3)>,
    /// Textures the application made, by the key material textures name them with.
    gpu_textures: std::collections::BTreeMap<std::path::PathBuf, wgpu::Texture>,
    /// What the graph drawing it needs of its items, checked at each change.
    needs: Option<std::sync::Arc<DrawNeeds>>,
    journal: Journal,
}

fn next_id() -> u64 {
    static NEXT: AtomicU64 = AtomicU64::new(1);
    NEXT.fetch_add(1, Ordering::Relaxed)
}

impl World {
    /// A world holding a loaded scene's items, every one at the slot of its index in the
    /// scene (so the scene's object `o` is the world's object in slot `o`).
    pub fn from_scene(scene: Scene) -> World {
        let light_values = scene.lights.iter().map(|l| (*l, true)).collect();
        let plane_names: Vec<String> = scene.planes.keys().cloned().collect();
        let mut object_names = std::collections::HashMap::with_capacity(scene.objects.len());
        for (i, o) in scene.objects.iter().enumerate() {
            object_names.entry(o.name.clone()).or_insert(i);
        }
        World {
            object_names,
            mesh_bounds: scene.meshes.iter().map(MeshData::bounds).collect(),
            id: next_id(),
            meshes: Slots::full(scene.meshes.len()),
            materials: Slots::full(scene.materials.len()),
            objects: Slots::full(scene.objects.len()),
            groups: Slots::default(),
            group_list: Vec::new(),
            lights: Slots::full(scene.lights.len()),
            light_values,
            cameras: Slots::full(scene.cameras.len()),
            planes: Slots::full(plane_names.len()),
            plane_names,
            gpu_textures: Default::default(),
            needs: None,
            journal: Journal::default(),
            scene,
        }
    }

    /// An empty world with one default camera.
    pub fn new() -> World {
        World::from_scene(Scene::empty())
    }

    /// Its items as a scene: slot `i` of each kind is index `i`; removed objects are not
    /// visible, removed meshes and materials are empty.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// This world's identity among worlds.
    pub fn id(&self) -> u64 {
        self.id
    }

    /// How far the journal runs: a renderer that has read up to here is in sync.
    pub fn revision(&self) -> u64 {
        self.journal.end()
    }

    /// The changes from revision `since` on, or `None` where the journal has forgotten some
    /// (the reader then syncs the whole world).
    pub fn changes_since(&self, since: u64) -> Option<&[Change]> {
        self.journal.since(since)
    }

    /// How many objects live.
    pub fn object_count(&self) -> usize {
        self.objects.count()
    }

    /// The slot count of objects, live or not: the length of per-object GPU buffers.
    pub fn object_slots(&self) -> usize {
        self.objects.len()
    }

    /// The handle of the object in slot `i`, if one lives there.
    pub fn object_at(&self, i: usize) -> Option<ObjectId> {
        self.objects.handle(i)
    }

    fn note(&mut self, kind: ItemKind, index: usize, what: What) {
        self.journal.push(kind, index, what);
        let items = self.objects.len() + self.lights.len() + self.meshes.len();
        self.journal.trim(items);
    }
}

impl Default for World {
    fn default() -> Self {
        World::new()
    }
}

/// Finds a live item by name among the slots of one kind.
fn find_named<T>(slots: &Slots, names: impl Iterator<Item = impl AsRef<str>>, name: &str) -> Option<Handle<T>> {
    names.enumerate().find(|(i, n)| n.as_ref() == name && slots.occupied(*i)).and_then(|(i, _)| slots.handle(i))
}

impl World {
    /// The live mesh of that name.
    pub fn mesh_named(&self, name: &str) -> Option<MeshId> {
        find_named(&self.meshes, self.scene.meshes.iter().map(|m| &m.name), name)
    }
    /// The live material of that name.
    pub fn material_named(&self, name: &str) -> Option<MaterialId> {
        find_named(&self.materials, self.scene.materials.iter().map(|m| &m.name), name)
    }
    /// The live object of that name.
    pub fn object_named(&self, name: &str) -> Option<ObjectId> {
        self.object_names.get(name).and_then(|&o| self.objects.handle(o))
    }
    /// The live camera of that name.
    pub fn camera_named(&self, name: &str) -> Option<CameraId> {
        find_named(&self.cameras, self.scene.cameras.iter().map(|c| &c.name), name)
    }
    /// The live plane of that name.
    pub fn plane_named(&self, name: &str) -> Option<PlaneId> {
        find_named(&self.planes, self.plane_names.iter(), name)
    }
    /// The live light of that name.
    pub fn light_named(&self, name: &str) -> Option<LightId> {
        self.scene.light_names.get(name).and_then(|&l| self.lights.handle(l))
    }
}

#[cfg(test)]
mod tests;
