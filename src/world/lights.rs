//! Lights, cameras and planes. A light may be turned off and on (it keeps its slot, and the
//! passes that render from it by name keep it, dark); cameras and planes are found by the
//! names passes give.

use super::{CameraId, ItemKind, LightId, PlaneId, What, World, WorldError};
use crate::scene::{Camera, Light, Plane};

/// A light to add.
#[derive(Clone, Debug)]
pub struct LightSpec {
    /// Its name: light views find it by name.
    pub name: Option<String>,
    /// The light.
    pub light: Light,
    /// Whether it shines.
    pub enabled: bool,
}

impl LightSpec {
    /// An enabled, unnamed light.
    pub fn new(light: Light) -> LightSpec {
        LightSpec { name: None, light, enabled: true }
    }

    /// Named.
    pub fn named(mut self, name: impl Into<String>) -> LightSpec {
        self.name = Some(name.into());
        self
    }
}

/// A light giving no light: what a disabled light's slot holds.
fn dark(l: Light) -> Light {
    use glam::Vec3;
    match l {
        Light::Directional { direction, .. } => Light::Directional { direction, color: Vec3::ZERO },
        Light::Point { position, range, .. } => Light::Point { position, color: Vec3::ZERO, range },
        Light::Spot { position, direction, range, cos_cone, .. } => {
            Light::Spot { position, direction, color: Vec3::ZERO, range, cos_cone }
        }
    }
}

impl World {
    fn live_light(&self, id: LightId) -> Result<usize, WorldError> {
        if self.lights.live(id) {
            Ok(id.index())
        } else {
            Err(WorldError::stale("light", id))
        }
    }

    /// Adds a light. A name another light has is refused.
    pub fn add_light(&mut self, spec: LightSpec) -> Result<LightId, WorldError> {
        if let Some(n) = spec.name.as_ref().filter(|n| self.scene.light_names.contains_key(*n)) {
            return Err(WorldError::Duplicate { kind: "light", name: n.clone() });
        }
        let slots = if self.lights.count() < self.lights.len() { self.lights.len() } else { self.lights.len() + 1 };
        self.check_lights(slots)?;
        let shown = if spec.enabled { spec.light } else { dark(spec.light) };
        let (id, new): (LightId, bool) = self.lights.take();
        if new {
            self.scene.lights.push(shown);
            self.light_values.push((spec.light, spec.enabled));
        } else {
            self.scene.lights[id.index()] = shown;
            self.light_values[id.index()] = (spec.light, spec.enabled);
        }
        if let Some(m) = self.scene.animation.lights.get_mut(id.index()) {
            *m = None;
        }
        if let Some(n) = spec.name {
            self.scene.light_names.insert(n, id.index());
        }
        self.note(ItemKind::Light, id.index(), What::Added);
        Ok(id)
    }

    /// Changes a light (its kind, place, colour); it stops following any animation.
    pub fn set_light(&mut self, id: LightId, light: Light) -> Result<(), WorldError> {
        let l = self.live_light(id)?;
        let enabled = self.light_values[l].1;
        self.light_values[l].0 = light;
        self.scene.lights[l] = if enabled { light } else { dark(light) };
        if let Some(m) = self.scene.animation.lights.get_mut(l) {
            *m = None;
        }
        self.note(ItemKind::Light, l, What::Changed);
        Ok(())
    }

    /// Turns a light on or off.
    pub fn set_light_enabled(&mut self, id: LightId, enabled: bool) -> Result<(), WorldError> {
        let l = self.live_light(id)?;
        let light = self.light_values[l].0;
        self.light_values[l].1 = enabled;
        self.scene.lights[l] = if enabled { light } else { dark(light) };
        self.note(ItemKind::Light, l, What::Changed);
        Ok(())
    }

    /// A light as set, and whether it is on.
    pub fn light(&self, id: LightId) -> Result<(Light, bool), WorldError> {
        Ok(self.light_values[self.live_light(id)?])
    }

    /// Removes a light: it gives no more light, and light views can no longer name it.
    pub fn remove_light(&mut self, id: LightId) -> Result<(), WorldError> {
        let l = self.live_light(id)?;
        self.lights.release(id);
        self.scene.lights[l] = dark(self.light_values[l].0);
        self.scene.light_names.retain(|_, &mut i| i != l);
        self.note(ItemKind::Light, l, What::Removed);
        Ok(())
    }

    /// Every live light's handle.
    pub fn lights(&self) -> impl Iterator<Item = LightId> + '_ {
        (0..self.lights.len()).filter_map(|i| self.lights.handle(i))
    }

    fn live_camera(&self, id: CameraId) -> Result<usize, WorldError> {
        if self.cameras.live(id) {
            Ok(id.index())
        } else {
            Err(WorldError::stale("camera", id))
        }
    }

    /// Adds a camera; passes and frames name it by its name, which must be new.
    pub fn add_camera(&mut self, camera: Camera) -> Result<CameraId, WorldError> {
        if self.camera_named(&camera.name).is_some() {
            return Err(WorldError::Duplicate { kind: "camera", name: camera.name });
        }
        let (id, new): (CameraId, bool) = self.cameras.take();
        if new {
            self.scene.cameras.push(camera);
        } else {
            self.scene.cameras[id.index()] = camera;
        }
        self.note(ItemKind::Camera, id.index(), What::Added);
        Ok(id)
    }

    /// Moves or changes a camera (its name stays); it stops following any animation.
    pub fn set_camera(&mut self, id: CameraId, camera: Camera) -> Result<(), WorldError> {
        let c = self.live_camera(id)?;
        let name = std::mem::take(&mut self.scene.cameras[c].name);
        self.scene.cameras[c] = Camera { name, ..camera };
        if let Some(m) = self.scene.animation.cameras.get_mut(c) {
            *m = None;
        }
        self.note(ItemKind::Camera, c, What::Changed);
        Ok(())
    }

    /// A camera.
    pub fn camera(&self, id: CameraId) -> Result<&Camera, WorldError> {
        Ok(&self.scene.cameras[self.live_camera(id)?])
    }

    /// Adds a plane, found by passes by its name, which must be new.
    pub fn add_plane(&mut self, name: impl Into<String>, plane: Plane) -> Result<PlaneId, WorldError> {
        let name = name.into();
        if self.scene.planes.contains_key(&name) {
            return Err(WorldError::Duplicate { kind: "plane", name });
        }
        let (id, new): (PlaneId, bool) = self.planes.take();
        if new {
            self.plane_names.push(name.clone());
        } else {
            self.plane_names[id.index()] = name.clone();
        }
        self.scene.planes.insert(name, plane);
        self.note(ItemKind::Plane, id.index(), What::Added);
        Ok(id)
    }

    /// Moves a plane: mirrors, clips and `touches` selections follow.
    pub fn set_plane(&mut self, id: PlaneId, plane: Plane) -> Result<(), WorldError> {
        if !self.planes.live(id) {
            return Err(WorldError::stale("plane", id));
        }
        self.scene.planes.insert(self.plane_names[id.index()].clone(), plane);
        self.note(ItemKind::Plane, id.index(), What::Changed);
        Ok(())
    }
}
