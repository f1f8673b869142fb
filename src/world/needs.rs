//! What a graph needs of the world it draws, so that a change the graph cannot draw is
//! refused when it is made, naming the item: an object that a pass would draw (by its tags,
//! whatever side of a plane it is on) lacking an attribute the pass's pipeline reads, more
//! lights than the graph's frames carry. A renderer gives its world these needs; a world
//! without them checks handles only.

use std::sync::Arc;

use super::{World, WorldError};
use crate::desc::{Selection, Semantic};
use crate::scene::Object;

/// A graph's needs of the objects and lights it draws.
#[derive(Clone, Debug, Default)]
pub struct DrawNeeds {
    /// Each pass that draws objects one by one or instanced: what it selects and reads.
    pub passes: Vec<PassNeeds>,
    /// The most lights the graph's passes see.
    pub light_limit: usize,
}

/// One pass's needs.
#[derive(Clone, Debug)]
pub struct PassNeeds {
    /// The pass.
    pub pass: String,
    /// Its pipeline.
    pub pipeline: String,
    /// What it draws.
    pub selection: Selection,
    /// The attributes its pipeline reads.
    pub attributes: Vec<Semantic>,
}

impl World {
    /// Gives the world a graph's needs, and checks every live object and the lights against
    /// them: the errors of items already there (the world keeps them, and the needs).
    pub fn set_needs(&mut self, needs: Arc<DrawNeeds>) -> Vec<WorldError> {
        self.needs = Some(needs);
        let mut errors: Vec<WorldError> =
            self.objects().filter_map(|id| self.check_object(&self.scene.objects[id.index()]).err()).collect();
        errors.extend(self.check_lights(self.lights.count()).err());
        errors
    }

    /// The needs given, if any.
    pub fn needs(&self) -> Option<&DrawNeeds> {
        self.needs.as_deref()
    }

    /// Whether every pass that would draw `obj` can: its mesh has each attribute read.
    pub(super) fn check_object(&self, obj: &Object) -> Result<(), WorldError> {
        let Some(needs) = &self.needs else { return Ok(()) };
        for p in &needs.passes {
            if !self.scene.selects_object(&p.selection, obj, false) {
                continue;
            }
            if let Some(&a) = p.attributes.iter().find(|&&a| self.scene.lacks(obj, a)) {
                return Err(WorldError::MissingAttribute {
                    object: obj.name.clone(),
                    mesh: self.scene.meshes[obj.mesh].name.clone(),
                    attribute: a,
                    pass: p.pass.clone(),
                    pipeline: p.pipeline.clone(),
                });
            }
        }
        Ok(())
    }

    /// Whether `count` lights fit the graph.
    pub(super) fn check_lights(&self, count: usize) -> Result<(), WorldError> {
        let Some(needs) = &self.needs else { return Ok(()) };
        if count <= needs.light_limit {
            return Ok(());
        }
        let mut named: Vec<(usize, &String)> = self.scene.light_names.iter().map(|(n, &l)| (l, n)).collect();
        named.sort();
        let dropped = (needs.light_limit..count)
            .map(|l| named.iter().find(|(i, _)| *i == l).map_or(format!("light {l}"), |(_, n)| format!("`{n}`")))
            .collect();
        Err(WorldError::TooManyLights { count, limit: needs.light_limit, dropped })
    }
}
