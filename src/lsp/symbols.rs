//! The names a graph or scene file declares and the places it uses them, read from its
//! tree: what hover, go-to-definition, references and rename look up. A name is declared by
//! the `name` of an item of a list that holds such things (`textures: [(name: ...)]`), and
//! used by a string under a field that names one (`texture: "..."`, `after: [...]`).

use crate::load::reader::read;
use crate::load::tree::{Kind, Node};

/// What a name names.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum SymKind {
    /// A texture.
    Texture,
    /// A buffer.
    Buffer,
    /// A sampler.
    Sampler,
    /// A pipeline.
    Pipeline,
    /// A pass.
    Pass,
    /// A template.
    Template,
    /// A template's instance.
    Instance,
    /// An option.
    Option,
    /// A scene mesh.
    Mesh,
    /// A scene material.
    Material,
    /// A scene object.
    Object,
    /// A light.
    Light,
    /// A camera.
    Camera,
    /// A plane.
    Plane,
    /// A file (include, shader, scene).
    File,
    /// A shader entry point.
    Entry,
}

impl SymKind {
    /// Its name in messages.
    pub fn word(self) -> &'static str {
        match self {
            SymKind::Texture => "texture",
            SymKind::Buffer => "buffer",
            SymKind::Sampler => "sampler",
            SymKind::Pipeline => "pipeline",
            SymKind::Pass => "pass",
            SymKind::Template => "template",
            SymKind::Instance => "instance",
            SymKind::Option => "option",
            SymKind::Mesh => "mesh",
            SymKind::Material => "material",
            SymKind::Object => "object",
            SymKind::Light => "light",
            SymKind::Camera => "camera",
            SymKind::Plane => "plane",
            SymKind::File => "file",
            SymKind::Entry => "entry point",
        }
    }

    /// Whether a use of this kind may name a declaration of `decl` (a plane is a scene
    /// plane or an object).
    pub fn meets(self, decl: SymKind) -> bool {
        self == decl || (self == SymKind::Plane && decl == SymKind::Object)
    }
}

/// One name written in a file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Symbol {
    /// What it names.
    pub kind: SymKind,
    /// The name (a file's as written).
    pub name: String,
    /// The string's byte range, quotes included.
    pub start: usize,
    /// One past its last byte.
    pub end: usize,
    /// Whether this is the declaration.
    pub decl: bool,
    /// The field it stands under.
    pub field: String,
}

impl Symbol {
    /// The name's byte range, without the quotes.
    pub fn inner(&self) -> (usize, usize) {
        (self.start + 1, self.end.saturating_sub(1).max(self.start + 1))
    }

    /// Whether the byte offset lies on it.
    pub fn covers(&self, offset: usize) -> bool {
        (self.start..=self.end).contains(&offset)
    }
}

/// The list fields whose items declare a name of a kind.
pub fn declared_by(list: &str) -> Option<SymKind> {
    Some(match list {
        "textures" => SymKind::Texture,
        "buffers" => SymKind::Buffer,
        "samplers" => SymKind::Sampler,
        "pipelines" => SymKind::Pipeline,
        "passes" => SymKind::Pass,
        "templates" => SymKind::Template,
        "instances" => SymKind::Instance,
        "options" => SymKind::Option,
        "meshes" => SymKind::Mesh,
        "materials" => SymKind::Material,
        "objects" => SymKind::Object,
        "lights" => SymKind::Light,
        "cameras" => SymKind::Camera,
        "planes" => SymKind::Plane,
        _ => return None,
    })
}

/// The fields whose strings name something of a kind.
pub fn used_by(field: &str) -> Option<SymKind> {
    Some(match field {
        "texture" | "output" | "resolve" => SymKind::Texture,
        "buffer" => SymKind::Buffer,
        "sampler" => SymKind::Sampler,
        "pipeline" => SymKind::Pipeline,
        "after" => SymKind::Pass,
        "template" => SymKind::Template,
        "enabled" => SymKind::Option,
        "mesh" => SymKind::Mesh,
        "material" => SymKind::Material,
        "camera" => SymKind::Camera,
        "plane" | "mirror_world" | "mirror_camera" | "mirror_lights" | "touches" => SymKind::Plane,
        "shader" | "file" | "scene" => SymKind::File,
        "vertex" | "fragment" | "entry" => SymKind::Entry,
        _ => return None,
    })
}

/// Every name a file's text declares or uses (none where it does not read as RON).
pub fn index(text: &str) -> Vec<Symbol> {
    let mut out = Vec::new();
    if let Ok(read) = read(text, true) {
        walk(&read.root, None, None, &mut out);
    }
    out
}

/// Walks a value under `field`; `item_of` is the kind an item's `name` declares.
fn walk(node: &Node, field: Option<&str>, item_of: Option<SymKind>, out: &mut Vec<Symbol>) {
    match &node.kind {
        Kind::Str(s) => {
            let Some(f) = field else { return };
            let (kind, decl) = match (f, item_of) {
                ("name", Some(k)) => (k, true),
                _ => match used_by(f) {
                    Some(k) => (k, false),
                    None => return,
                },
            };
            let (start, end) = (node.span.start as usize, node.span.end as usize);
            out.push(Symbol { kind, name: s.to_string(), start, end, decl, field: f.to_owned() });
        }
        Kind::Struct(_, fields) => {
            for f in fields {
                let of = if f.name == "name" { item_of } else { None };
                walk(&f.value, Some(&f.name), of, out);
            }
        }
        Kind::Tuple(_, items) => items.iter().for_each(|n| walk(n, field, item_of, out)),
        Kind::List(items) => {
            let of = field.and_then(declared_by);
            items.iter().for_each(|n| walk(n, field, of, out));
        }
        Kind::Map(entries) => entries.iter().for_each(|e| walk(&e.value, None, None, out)),
        _ => {}
    }
}

/// The symbol at a byte offset.
pub fn at(symbols: &[Symbol], offset: usize) -> Option<&Symbol> {
    symbols.iter().find(|s| s.covers(offset))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn declarations_and_uses_are_told_apart() {
        let text = r#"Graph(output: "frame", textures: [(name: "frame", format: Rgba8Unorm)],
            passes: [Render(name: "main", pipeline: "lit", color: [(texture: "frame")], after: ["pre"])])"#;
        let s = index(text);
        let found: Vec<(SymKind, &str, bool)> = s.iter().map(|s| (s.kind, s.name.as_str(), s.decl)).collect();
        assert_eq!(
            found,
            [
                (SymKind::Texture, "frame", false),
                (SymKind::Texture, "frame", true),
                (SymKind::Pass, "main", true),
                (SymKind::Pipeline, "lit", false),
                (SymKind::Texture, "frame", false),
                (SymKind::Pass, "pre", false),
            ]
        );
        assert_eq!(&text[s[0].start..s[0].end], "\"frame\"");
        assert!(index("Graph(").is_empty());
    }
}
