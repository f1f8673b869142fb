//! Objects and instanced groups: added, moved, changed and removed. An object is a mesh and
//! a material at a transform, with tags that passes select it by; moving one changes its
//! transform and world bounds (which `touches` selections and GPU culling read) and nothing
//! else.

use glam::{Mat4, Vec3};

use super::{GroupId, ItemKind, MaterialId, MeshId, ObjectId, What, World, WorldError};
use crate::scene::{Object, Scene};

/// An object to add.
#[derive(Clone, Debug)]
pub struct ObjectSpec {
    /// Its name (for messages, and for finding it again); made unique where it is taken.
    pub name: String,
    /// Its mesh.
    pub mesh: MeshId,
    /// Its material.
    pub material: MaterialId,
    /// Object to world.
    pub transform: Mat4,
    /// What passes select it by.
    pub tags: Vec<String>,
    /// Whether passes draw it.
    pub visible: bool,
}

impl ObjectSpec {
    /// A visible, untagged object of `mesh` and `material` at the origin.
    pub fn new(mesh: MeshId, material: MaterialId) -> ObjectSpec {
        ObjectSpec { name: String::new(), mesh, material, transform: Mat4::IDENTITY, tags: Vec::new(), visible: true }
    }

    /// Named.
    pub fn named(mut self, name: impl Into<String>) -> ObjectSpec {
        self.name = name.into();
        self
    }

    /// At a transform.
    pub fn at(mut self, transform: Mat4) -> ObjectSpec {
        self.transform = transform;
        self
    }

    /// With tags.
    pub fn tagged<S: Into<String>>(mut self, tags: impl IntoIterator<Item = S>) -> ObjectSpec {
        self.tags = tags.into_iter().map(Into::into).collect();
        self
    }
}

/// An instanced group to add: one mesh and material at many transforms.
#[derive(Clone, Debug)]
pub struct GroupSpec {
    /// Its name.
    pub name: String,
    /// The mesh of every instance.
    pub mesh: MeshId,
    /// The material of every instance.
    pub material: MaterialId,
    /// One transform per instance.
    pub transforms: Vec<Mat4>,
    /// What passes select its instances by.
    pub tags: Vec<String>,
}

impl World {
    fn live_object(&self, id: ObjectId) -> Result<usize, WorldError> {
        if self.objects.live(id) {
            Ok(id.index())
        } else {
            Err(WorldError::stale("object", id))
        }
    }

    /// Adds an object; its mesh and material must be live.
    pub fn add_object(&mut self, spec: ObjectSpec) -> Result<ObjectId, WorldError> {
        let mesh = self.live_mesh(spec.mesh)?;
        let material = self.live_material(spec.material)?;
        let name = self.unique_object_name(if spec.name.is_empty() { "object" } else { &spec.name });
        let bounds = crate::scene::world_bounds(&spec.transform, self.mesh_bounds[mesh]);
        let object = Object {
            name,
            mesh,
            material,
            world: spec.transform,
            spin: Vec3::ZERO,
            tags: spec.tags,
            bounds,
            visible: spec.visible,
        };
        self.check_object(&object)?;
        let (id, new): (ObjectId, bool) = self.objects.take();
        self.object_names.insert(object.name.clone(), id.index());
        if new {
            self.scene.objects.push(object);
        } else {
            self.scene.objects[id.index()] = object;
        }
        // What follows keyframes is the scene file's; an added object follows its handle.
        if let Some(m) = self.scene.animation.objects.get_mut(id.index()) {
            *m = None;
        }
        self.note(ItemKind::Object, id.index(), What::Added);
        Ok(id)
    }

    fn unique_object_name(&self, base: &str) -> String {
        if !self.object_names.contains_key(base) {
            return base.to_owned();
        }
        (self.objects.len()..)
            .map(|i| format!("{base}#{i}"))
            .find(|n| !self.object_names.contains_key(n))
            .unwrap_or_default()
    }

    /// Moves an object: its transform, and with it its world bounds. An object a scene file
    /// animates (or spins) stops following its animation.
    pub fn set_transform(&mut self, id: ObjectId, transform: Mat4) -> Result<(), WorldError> {
        let o = self.live_object(id)?;
        let bounds = crate::scene::world_bounds(&transform, self.mesh_bounds[self.scene.objects[o].mesh]);
        let obj = &mut self.scene.objects[o];
        obj.world = transform;
        obj.bounds = bounds;
        let animated = obj.spin != Vec3::ZERO || self.scene.animation.object(o).is_some();
        if animated {
            obj.spin = Vec3::ZERO;
            self.scene.animation.objects[o] = None;
        }
        self.note(ItemKind::Object, o, if animated { What::Changed } else { What::Moved });
        Ok(())
    }

    /// An object's transform.
    pub fn transform(&self, id: ObjectId) -> Result<Mat4, WorldError> {
        Ok(self.scene.objects[self.live_object(id)?].world)
    }

    /// The object's item as the scene holds it (mesh and material as slot indices).
    pub fn object(&self, id: ObjectId) -> Result<&Object, WorldError> {
        Ok(&self.scene.objects[self.live_object(id)?])
    }

    /// Shows or hides an object.
    pub fn set_visible(&mut self, id: ObjectId, visible: bool) -> Result<(), WorldError> {
        let o = self.live_object(id)?;
        self.check_object(&Object { visible, ..self.scene.objects[o].clone() })?;
        self.scene.objects[o].visible = visible;
        self.note(ItemKind::Object, o, What::Changed);
        Ok(())
    }

    /// Replaces an object's tags.
    pub fn set_tags<S: Into<String>>(
        &mut self,
        id: ObjectId,
        tags: impl IntoIterator<Item = S>,
    ) -> Result<(), WorldError> {
        let o = self.live_object(id)?;
        let tags: Vec<String> = tags.into_iter().map(Into::into).collect();
        self.check_object(&Object { tags: tags.clone(), ..self.scene.objects[o].clone() })?;
        self.scene.objects[o].tags = tags;
        self.note(ItemKind::Object, o, What::Changed);
        Ok(())
    }

    /// Gives an object another mesh and material.
    pub fn set_object_look(&mut self, id: ObjectId, mesh: MeshId, material: MaterialId) -> Result<(), WorldError> {
        let o = self.live_object(id)?;
        let (mesh, material) = (self.live_mesh(mesh)?, self.live_material(material)?);
        self.check_object(&Object { mesh, material, ..self.scene.objects[o].clone() })?;
        let obj = &mut self.scene.objects[o];
        obj.mesh = mesh;
        obj.material = material;
        obj.bounds = crate::scene::world_bounds(&obj.world, self.mesh_bounds[mesh]);
        self.note(ItemKind::Object, o, What::Changed);
        Ok(())
    }

    /// Removes an object; its handle is stale from now on.
    pub fn remove_object(&mut self, id: ObjectId) -> Result<(), WorldError> {
        let o = self.live_object(id)?;
        self.objects.release(id);
        let obj = &mut self.scene.objects[o];
        obj.visible = false;
        obj.tags.clear();
        obj.spin = Vec3::ZERO;
        if self.object_names.get(&obj.name) == Some(&o) {
            self.object_names.remove(&obj.name);
        }
        obj.name.clear();
        if let Some(m) = self.scene.animation.objects.get_mut(o) {
            *m = None;
        }
        self.note(ItemKind::Object, o, What::Removed);
        Ok(())
    }

    /// Every live object's handle.
    pub fn objects(&self) -> impl Iterator<Item = ObjectId> + '_ {
        (0..self.objects.len()).filter_map(|i| self.objects.handle(i))
    }

    /// Adds an instanced group: one object per transform, named `name[i]`.
    pub fn add_group(&mut self, spec: GroupSpec) -> Result<GroupId, WorldError> {
        self.live_mesh(spec.mesh)?;
        self.live_material(spec.material)?;
        let mut members = Vec::with_capacity(spec.transforms.len());
        for (i, t) in spec.transforms.iter().enumerate() {
            let object = ObjectSpec::new(spec.mesh, spec.material).named(format!("{}[{i}]", spec.name)).at(*t);
            members.push(self.add_object(object.tagged(spec.tags.iter().cloned()))?);
        }
        let group =
            super::Group { name: spec.name, members, mesh: spec.mesh, material: spec.material, tags: spec.tags };
        let (id, new): (GroupId, bool) = self.groups.take();
        if new {
            self.group_list.push(group);
        } else {
            self.group_list[id.index()] = group;
        }
        Ok(id)
    }

    /// The objects of a group's instances.
    pub fn group_members(&self, id: GroupId) -> Result<&[ObjectId], WorldError> {
        self.live_group(id).map(|g| self.group_list[g].members.as_slice())
    }

    fn live_group(&self, id: GroupId) -> Result<usize, WorldError> {
        if self.groups.live(id) {
            Ok(id.index())
        } else {
            Err(WorldError::stale("group", id))
        }
    }

    /// Moves a group's instances: one transform each, in order; more transforms add
    /// instances, fewer remove the last ones.
    pub fn set_group_transforms(&mut self, id: GroupId, transforms: &[Mat4]) -> Result<(), WorldError> {
        let g = self.live_group(id)?;
        let members = std::mem::take(&mut self.group_list[g].members);
        let mut kept = Vec::with_capacity(transforms.len());
        for (i, t) in transforms.iter().enumerate() {
            match members.get(i) {
                Some(&m) => {
                    self.set_transform(m, *t)?;
                    kept.push(m);
                }
                None => {
                    let grp = &self.group_list[g];
                    let spec = ObjectSpec::new(grp.mesh, grp.material)
                        .named(format!("{}[{i}]", grp.name))
                        .at(*t)
                        .tagged(grp.tags.clone());
                    kept.push(self.add_object(spec)?);
                }
            }
        }
        for &m in members.iter().skip(transforms.len()) {
            self.remove_object(m)?;
        }
        self.group_list[g].members = kept;
        Ok(())
    }

    /// Removes a group and its instances.
    pub fn remove_group(&mut self, id: GroupId) -> Result<(), WorldError> {
        let g = self.live_group(id)?;
        for m in std::mem::take(&mut self.group_list[g].members) {
            self.remove_object(m)?;
        }
        self.groups.release(id);
        Ok(())
    }
}

/// The first live object of a scene that `uses` something (removed objects have no name).
pub(super) fn user_of(scene: &Scene, uses: impl Fn(&Object) -> bool) -> Option<String> {
    scene.objects.iter().find(|o| !o.name.is_empty() && uses(o)).map(|o| o.name.clone())
}
