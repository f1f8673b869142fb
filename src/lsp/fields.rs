//! The fields of graph files and their documentation, read from `docs/graph-format.md`'s
//! tables (one source for the reference and the editor): each table row's field names, its
//! meaning and default, and the enum values its meaning names.

use std::sync::OnceLock;

/// The reference, built into the server.
const REFERENCE: &str = include_str!("../../docs/graph-format.md");

/// One documented field.
#[derive(Clone, Debug)]
pub struct FieldDoc {
    /// The list its items stand in (`textures`, `passes`...), from the table's heading.
    pub list: String,
    /// The field's name.
    pub name: String,
    /// What the table says it means.
    pub meaning: String,
    /// Its default.
    pub default: String,
}

impl FieldDoc {
    /// The values its meaning names: capitalised identifiers in backticks (`Rgba8Unorm`,
    /// `Scale(f)` as `Scale`).
    pub fn values(&self) -> Vec<&str> {
        let mut out: Vec<&str> = Vec::new();
        for (i, quoted) in self.meaning.split('`').enumerate() {
            let ident = quoted.split(|c: char| !c.is_alphanumeric() && c != '_').next().unwrap_or_default();
            if i % 2 == 1 && ident.starts_with(|c: char| c.is_ascii_uppercase()) && !out.contains(&ident) {
                out.push(ident);
            }
        }
        out
    }

    /// Its documentation, as markdown.
    pub fn markdown(&self) -> String {
        format!("{}\n\ndefault: {}", self.meaning, self.default)
    }
}

/// Every documented field.
pub fn all() -> &'static [FieldDoc] {
    static DOCS: OnceLock<Vec<FieldDoc>> = OnceLock::new();
    DOCS.get_or_init(|| parse(REFERENCE))
}

/// The fields of the items of `list` (`None`: the graph's own).
pub fn of(list: Option<&str>) -> Vec<&'static FieldDoc> {
    let list = list.unwrap_or("graph");
    all().iter().filter(|f| f.list == list).collect()
}

/// The documentation of `field`, in `list` where that has it, else in any table.
pub fn find(list: Option<&str>, field: &str) -> Option<&'static FieldDoc> {
    let list = list.unwrap_or("graph");
    let mut named = all().iter().filter(|f| f.name == field);
    named.clone().find(|f| f.list == list).or_else(|| named.next())
}

/// The graph's own fields, which the reference shows as an example rather than a table.
const GRAPH_FIELDS: [(&str, &str); 11] = [
    ("scene", "the scene file (`--scene` overrides it)"),
    ("output", "the texture that is the frame's result"),
    ("textures", "the textures (see Textures)"),
    ("buffers", "the buffers"),
    ("samplers", "the samplers"),
    ("pipelines", "the pipelines"),
    ("passes", "the passes, in any order"),
    ("options", "the options (see Options)"),
    ("templates", "templates of textures and passes (see Templates)"),
    ("includes", "other graph files whose items this one takes (see Includes)"),
    ("instances", "instances of templates"),
];

fn parse(text: &str) -> Vec<FieldDoc> {
    let mut out: Vec<FieldDoc> = GRAPH_FIELDS.iter().map(|(n, m)| doc("graph", n, m, "none")).collect();
    let mut list = String::new();
    for line in text.lines() {
        if let Some(h) = line.strip_prefix("### ").or_else(|| line.strip_prefix("#### ")) {
            list = h.split_whitespace().next().unwrap_or_default().to_lowercase();
            continue;
        }
        let cells: Vec<&str> = line.trim().trim_matches('|').split('|').map(str::trim).collect();
        if cells.len() < 3 || !cells[0].starts_with('`') {
            continue;
        }
        let (meaning, default) = (cells[1..cells.len() - 1].join("|"), cells[cells.len() - 1]);
        for name in cells[0].split('`').skip(1).step_by(2) {
            out.push(doc(&list, name, &meaning, default));
        }
    }
    out
}

fn doc(list: &str, name: &str, meaning: &str, default: &str) -> FieldDoc {
    FieldDoc { list: list.to_owned(), name: name.to_owned(), meaning: meaning.to_owned(), default: default.to_owned() }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_reference_tables_document_fields_and_values() {
        let format = find(Some("textures"), "format").expect("textures' format");
        assert!(format.values().contains(&"Rgba16Float") && format.values().contains(&"Depth32Float"));
        let cull = find(Some("pipelines"), "cull").expect("pipelines' cull");
        assert_eq!(cull.values(), ["None", "Front", "Back"]);
        assert!(of(Some("passes")).iter().any(|f| f.name == "inputs"));
        assert!(of(None).iter().any(|f| f.name == "output"));
        let vertex = find(Some("pipelines"), "fragment").expect("fragment shares vertex's row");
        assert!(vertex.meaning.contains("entry points"));
    }
}
