//! An include's `prefix` put on the names of the included file: every string that names one
//! of the file's own textures, samplers, pipelines, passes or templates, where a name or a
//! reference to one stands (`name`, `texture`, `sampler`, `pipeline`, `resolve`, `after`,
//! `template`), gets the prefix, so that the file is written with plain names and still
//! stays apart from its includer. Strings elsewhere (tags, planes, slots, shader paths,
//! parameter keys) are left alone, as are names the file does not declare: those are the
//! includer's.

use std::collections::BTreeSet;

use super::skim;
use super::subst::Substituted;

/// The fields whose string values are names of graph items or templates.
const KEYS: [&str; 7] = ["name", "texture", "sampler", "pipeline", "resolve", "after", "template"];

/// `text` with `prefix` put on every string in a name position whose contents are in
/// `names`, and the map back to `text`'s offsets.
pub fn apply(text: &str, names: &BTreeSet<String>, prefix: &str) -> Substituted {
    let at = insertions(text.as_bytes(), names);
    Substituted::with_insertions(text, &at, prefix)
}

/// The offsets (just past an opening quote) where the prefix goes.
fn insertions(src: &[u8], names: &BTreeSet<String>) -> Vec<usize> {
    let mut out = Vec::new();
    // Each open group with the field it is the value of: a list's strings take its field.
    let mut groups: Vec<Option<String>> = Vec::new();
    let mut key: Option<String> = None;
    let mut pos = 0;
    while pos < src.len() {
        let next = skim::skip_ws(src, pos);
        if next != pos {
            pos = next;
            continue;
        }
        let c = src[pos];
        match c {
            b'"' => {
                let end = skim::string_end(src, pos);
                let field = key.take().or_else(|| groups.last().cloned().flatten());
                let inside = std::str::from_utf8(&src[pos + 1..end.saturating_sub(1).max(pos + 1)]).unwrap_or("");
                if field.is_some_and(|f| KEYS.contains(&f.as_str())) && names.contains(inside) {
                    out.push(pos + 1);
                }
                pos = end;
            }
            b'(' | b'[' | b'{' => {
                // A list takes the field; a struct's own fields start afresh.
                groups.push(if c == b'[' { key.take() } else { None });
                key = None;
                pos += 1;
            }
            b')' | b']' | b'}' => {
                groups.pop();
                key = None;
                pos += 1;
            }
            _ if c.is_ascii_alphabetic() || c == b'_' => {
                let n = src[pos..].iter().take_while(|c| c.is_ascii_alphanumeric() || **c == b'_').count();
                let after = skim::skip_ws(src, pos + n);
                if src.get(after) == Some(&b':') && src.get(after + 1) != Some(&b':') {
                    key = Some(String::from_utf8_lossy(&src[pos..pos + n]).into_owned());
                    pos = after + 1;
                } else {
                    // A variant (`Texture(`) or a value token: a field's value that is not a string.
                    key = None;
                    pos += n;
                }
            }
            _ => {
                if c == b',' {
                    key = None;
                }
                pos += 1;
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn prefixes_declared_names_in_name_positions_only() {
        let names: BTreeSet<String> = ["blur", "half", "lit"].iter().map(|s| s.to_string()).collect();
        let text = r#"(textures: [(name: "half")], passes: [Render(name: "blur", pipeline: "lit",
            color: [(texture: "half")], inputs: [Texture(binding: 1, texture: "frame")],
            draw: Objects(tags: ["blur"]), after: ["main", "blur"], params: {"half": 1.0})])"#;
        let s = apply(text, &names, "sky_");
        let want = r#"(textures: [(name: "sky_half")], passes: [Render(name: "sky_blur", pipeline: "sky_lit",
            color: [(texture: "sky_half")], inputs: [Texture(binding: 1, texture: "frame")],
            draw: Objects(tags: ["blur"]), after: ["main", "sky_blur"], params: {"half": 1.0})])"#;
        assert_eq!(s.text, want);
        // Offsets map back: `draw` stands where it was written.
        assert_eq!(s.original(s.text.find("draw").unwrap()), text.find("draw").unwrap());
    }
}
