//! An include's `prefix` put on the names of the included file: every string that names one
//! of the file's own textures, samplers, pipelines, passes or templates, where a name or a
//! reference to one stands (the value of a field `name`, `texture`, `sampler`, `pipeline`,
//! `resolve`, `after` or `template`, or a string in a list that is such a value), gets the
//! prefix, so that the file is written with plain names and still stays apart from its
//! includer. Strings elsewhere (tags, planes, slots, shader paths, parameter keys) are left
//! alone, as are names the file does not declare: those are the includer's. Done on the
//! tree, so every value keeps its place.

use std::collections::BTreeSet;

use crate::load::tree::{Kind, Node};

/// The fields whose string values are names of graph items or templates.
const KEYS: [&str; 7] = ["name", "texture", "sampler", "pipeline", "resolve", "after", "template"];

/// Puts `prefix` on every string in a name position of `node` whose text is in `names`.
pub fn apply(node: &mut Node, names: &BTreeSet<String>, prefix: &str) {
    match &mut node.kind {
        Kind::Struct(_, fields) => {
            for f in fields {
                if KEYS.contains(&&*f.name) {
                    name_value(&mut f.value, names, prefix);
                }
                apply(&mut f.value, names, prefix);
            }
        }
        Kind::Tuple(_, items) | Kind::List(items) => items.iter_mut().for_each(|n| apply(n, names, prefix)),
        Kind::Map(entries) => entries.iter_mut().for_each(|e| apply(&mut e.value, names, prefix)),
        _ => {}
    }
}

/// A name position's value: a string, or a list whose strings are names.
fn name_value(value: &mut Node, names: &BTreeSet<String>, prefix: &str) {
    match &mut value.kind {
        Kind::Str(s) if names.contains(&**s) => *s = format!("{prefix}{s}").into(),
        Kind::List(items) => {
            for item in items {
                if let Kind::Str(s) = &mut item.kind {
                    if names.contains(&**s) {
                        *s = format!("{prefix}{s}").into();
                    }
                }
            }
        }
        _ => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::load::print::to_ron;
    use crate::load::reader::read;

    #[test]
    fn prefixes_declared_names_in_name_positions_only() {
        let names: BTreeSet<String> = ["blur", "half", "lit"].iter().map(|s| s.to_string()).collect();
        let text = r#"(textures: [(name: "half")], passes: [Render(name: "blur", pipeline: "lit",
            color: [(texture: "half")], inputs: [Texture(binding: 1, texture: "frame")],
            draw: Objects(tags: ["blur"]), after: ["main", "blur"], params: {"half": 1.0})])"#;
        let mut node = read(text, false).unwrap().root;
        apply(&mut node, &names, "sky_");
        let want = r#"(textures: [(name: "sky_half")], passes: [Render(name: "sky_blur", pipeline: "sky_lit", color: [(texture: "sky_half")], inputs: [Texture(binding: 1, texture: "frame")], draw: Objects(tags: ["blur"]), after: ["main", "sky_blur"], params: {"half": 1.0})])"#;
        assert_eq!(to_ron(&node), want);
    }
}
