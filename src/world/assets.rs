//! Meshes and materials: added, replaced and removed. Replacing one changes every object that
//! uses it; removing one that an object still uses is refused.

use super::objects::user_of;
use super::{ItemKind, MaterialId, MeshId, What, World, WorldError};
use crate::scene::{Material, MeshData};

impl World {
    pub(super) fn live_mesh(&self, id: MeshId) -> Result<usize, WorldError> {
        if self.meshes.live(id) {
            Ok(id.index())
        } else {
            Err(WorldError::stale("mesh", id))
        }
    }

    pub(super) fn live_material(&self, id: MaterialId) -> Result<usize, WorldError> {
        if self.materials.live(id) {
            Ok(id.index())
        } else {
            Err(WorldError::stale("material", id))
        }
    }

    /// Adds a mesh (see [`super::MeshBuilder`] for one from attribute arrays).
    pub fn add_mesh(&mut self, mesh: MeshData) -> MeshId {
        let (id, new): (MeshId, bool) = self.meshes.take();
        if new {
            self.mesh_bounds.push(mesh.bounds());
            self.scene.meshes.push(mesh);
        } else {
            self.mesh_bounds[id.index()] = mesh.bounds();
            self.scene.meshes[id.index()] = mesh;
        }
        self.note(ItemKind::Mesh, id.index(), What::Added);
        id
    }

    /// Replaces a mesh: every object of it now draws the new one (its bounds follow).
    pub fn set_mesh(&mut self, id: MeshId, mesh: MeshData) -> Result<(), WorldError> {
        let m = self.live_mesh(id)?;
        let bounds = mesh.bounds();
        let old = std::mem::replace(&mut self.scene.meshes[m], mesh);
        if let Err(e) = self.check_users(|o| o.mesh == m) {
            self.scene.meshes[m] = old;
            return Err(e);
        }
        self.mesh_bounds[m] = bounds;
        self.note(ItemKind::Mesh, m, What::Changed);
        for o in 0..self.scene.objects.len() {
            let obj = &mut self.scene.objects[o];
            if obj.mesh == m && !obj.name.is_empty() {
                obj.bounds = crate::scene::world_bounds(&obj.world, bounds);
                self.journal.push(ItemKind::Object, o, What::Changed);
            }
        }
        Ok(())
    }

    /// Checks every live object that `uses` a changed mesh or material.
    fn check_users(&self, uses: impl Fn(&crate::scene::Object) -> bool) -> Result<(), WorldError> {
        self.scene.objects.iter().filter(|o| !o.name.is_empty() && uses(o)).try_for_each(|o| self.check_object(o))
    }

    /// A mesh's data.
    pub fn mesh(&self, id: MeshId) -> Result<&MeshData, WorldError> {
        Ok(&self.scene.meshes[self.live_mesh(id)?])
    }

    /// Removes a mesh no object uses.
    pub fn remove_mesh(&mut self, id: MeshId) -> Result<(), WorldError> {
        let m = self.live_mesh(id)?;
        if let Some(user) = user_of(&self.scene, |o| o.mesh == m) {
            return Err(WorldError::InUse { kind: "mesh", name: self.scene.meshes[m].name.clone(), user });
        }
        self.meshes.release(id);
        self.scene.meshes[m] = MeshData::default();
        self.note(ItemKind::Mesh, m, What::Removed);
        Ok(())
    }

    /// Adds a material. Its textures name image files, images held in the world
    /// ([`World::add_image`]) or textures the application made ([`World::add_gpu_texture`]).
    pub fn add_material(&mut self, material: Material) -> MaterialId {
        let (id, new): (MaterialId, bool) = self.materials.take();
        if new {
            self.scene.materials.push(material);
        } else {
            self.scene.materials[id.index()] = material;
        }
        self.note(ItemKind::Material, id.index(), What::Added);
        id
    }

    /// Replaces a material: its factors and textures, for every object of it.
    pub fn set_material(&mut self, id: MaterialId, material: Material) -> Result<(), WorldError> {
        let m = self.live_material(id)?;
        let old = std::mem::replace(&mut self.scene.materials[m], material);
        if let Err(e) = self.check_users(|o| o.material == m) {
            self.scene.materials[m] = old;
            return Err(e);
        }
        self.note(ItemKind::Material, m, What::Changed);
        Ok(())
    }

    /// A material.
    pub fn material(&self, id: MaterialId) -> Result<&Material, WorldError> {
        Ok(&self.scene.materials[self.live_material(id)?])
    }

    /// Removes a material no object uses.
    pub fn remove_material(&mut self, id: MaterialId) -> Result<(), WorldError> {
        let m = self.live_material(id)?;
        if let Some(user) = user_of(&self.scene, |o| o.material == m) {
            return Err(WorldError::InUse { kind: "material", name: self.scene.materials[m].name.clone(), user });
        }
        self.materials.release(id);
        self.note(ItemKind::Material, m, What::Removed);
        Ok(())
    }

    /// Holds an image in memory under `key`, a name for material textures to give as their
    /// path (`textures: {"base_color": key}`), so that no file is read for it.
    pub fn add_image(&mut self, key: impl Into<std::path::PathBuf>, image: image::DynamicImage) {
        self.scene.images.insert(key.into(), std::sync::Arc::new(image));
    }

    /// Holds a texture the application made on its device under `key`, for material
    /// textures to give as their path. Its format must be in the colour space of the slots
    /// it is used in (an `*Srgb` format for colour slots, a linear one for data slots), and
    /// it needs `TEXTURE_BINDING`; renderers check both.
    pub fn add_gpu_texture(&mut self, key: impl Into<std::path::PathBuf>, texture: wgpu::Texture) {
        self.gpu_textures.insert(key.into(), texture);
        for m in 0..self.scene.materials.len() {
            if self.materials.occupied(m) {
                self.journal.push(ItemKind::Material, m, What::Changed);
            }
        }
    }

    /// The application's texture held under `key`.
    pub fn gpu_texture(&self, key: &std::path::Path) -> Option<&wgpu::Texture> {
        self.gpu_textures.get(key)
    }
}
