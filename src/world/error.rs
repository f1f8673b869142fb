//! What can go wrong when a world is changed, each naming the item concerned.

/// A change a world refuses, or an item a graph cannot draw. The world is left as it was.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum WorldError {
    /// A handle whose item was removed (or that came from another world).
    #[error("the {kind} handle {handle} is stale: its {kind} was removed")]
    Stale {
        /// Mesh, material, object, group, light, camera or plane.
        kind: &'static str,
        /// The handle, as `Object#3.1` (slot 3, generation 1).
        handle: String,
    },
    /// Something still uses the item being removed.
    #[error("{kind} `{name}` is still used by {user}; remove or change that first")]
    InUse {
        /// Mesh or material.
        kind: &'static str,
        /// Its name.
        name: String,
        /// The first item that uses it.
        user: String,
    },
    /// A mesh whose attributes or indices do not fit together.
    #[error("mesh `{mesh}`: {message}")]
    BadMesh {
        /// The mesh.
        mesh: String,
        /// What is wrong.
        message: String,
    },
    /// An object a pass would draw lacks an attribute the pass's pipeline reads.
    #[error(
        "object `{object}` would be drawn by pass `{pass}`, whose pipeline `{pipeline}` reads {attribute:?}, which its mesh `{mesh}` does not have"
    )]
    MissingAttribute {
        /// The object.
        object: String,
        /// Its mesh.
        mesh: String,
        /// The attribute.
        attribute: crate::desc::Semantic,
        /// The pass.
        pass: String,
        /// The pass's pipeline.
        pipeline: String,
    },
    /// A material slot given a texture in the wrong colour space.
    #[error(
        "material `{material}`: slot `{slot}` holds {holds} but is read as {wanted} (a texture format of the slot's colour space is needed: `{format:?}` is not one)"
    )]
    ColourSpace {
        /// The material.
        material: String,
        /// The slot.
        slot: String,
        /// What the texture holds ("sRGB colours", "linear data").
        holds: &'static str,
        /// How the slot is read.
        wanted: &'static str,
        /// The texture's format.
        format: wgpu::TextureFormat,
    },
    /// A texture the application made that cannot stand in a material slot.
    #[error("material `{material}`: the application's texture in slot `{slot}` cannot be sampled there: {reason}")]
    AppTexture {
        /// The material.
        material: String,
        /// The slot.
        slot: String,
        /// Why not.
        reason: String,
    },
    /// More lights than the graph has room for.
    #[error("{count} lights, over the graph's limit of {limit}; these would not light anything: {}", dropped.join(", "))]
    TooManyLights {
        /// Lights in the world.
        count: usize,
        /// What the graph takes.
        limit: usize,
        /// The lights past the limit, by name (or index).
        dropped: Vec<String>,
    },
    /// A name given twice where names must be unique.
    #[error("{kind} `{name}` exists already")]
    Duplicate {
        /// Camera, light or plane.
        kind: &'static str,
        /// The name.
        name: String,
    },
}

impl WorldError {
    pub(crate) fn stale<T>(kind: &'static str, h: super::Handle<T>) -> WorldError {
        WorldError::Stale { kind, handle: format!("{h:?}") }
    }
}

/// A world a renderer would not take, handed back whole with why.
#[derive(Debug)]
pub struct Refused {
    /// The world, unchanged.
    pub world: crate::world::World,
    /// The items the graph cannot draw.
    pub errors: Vec<WorldError>,
}

impl std::fmt::Display for Refused {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "the world holds {} item(s) this graph cannot draw", self.errors.len())?;
        for e in &self.errors {
            write!(f, "\n  {e}")?;
        }
        Ok(())
    }
}

impl std::error::Error for Refused {}
