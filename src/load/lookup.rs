//! Finding nodes in a tree: by path (`passes[3].inputs[1].texture`, the way every check
//! names the value it is about) and by byte offset (what an editor asks about a cursor).
//! Both walk down from the root, so each costs the depth of the tree, not its size.

use super::origin::ItemOrigin;
use super::tree::{Kind, Node, Note, Span};

/// What a path led to.
pub struct Found<'a> {
    /// The deepest node on the path (the value itself when the whole path exists).
    pub node: &'a Node,
    /// The innermost item origin on the way down, if the tree is a composed graph's.
    pub origin: Option<&'a ItemOrigin>,
    /// For a path ending in `@`: where the map key or field name was written.
    pub key: Option<Span>,
}

/// One step of a path.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Step<'p> {
    /// `[3]`.
    Index(usize),
    /// `.name`, `.0`, or a map key.
    Name(&'p str),
}

fn steps(path: &str) -> impl Iterator<Item = Step<'_>> {
    let mut rest = path;
    std::iter::from_fn(move || {
        rest = rest.strip_prefix('.').unwrap_or(rest);
        if rest.is_empty() {
            return None;
        }
        if let Some(inner) = rest.strip_prefix('[') {
            let close = inner.find(']').unwrap_or(inner.len());
            let step = inner[..close].parse().map_or(Step::Name(&inner[..close]), Step::Index);
            rest = inner.get(close + 1..).unwrap_or("");
            return Some(step);
        }
        let end = rest.find(['.', '[']).unwrap_or(rest.len());
        let (name, after) = rest.split_at(end);
        rest = after;
        Some(Step::Name(name))
    })
}

/// The node at `path` under `root`, or its nearest ancestor that exists.
pub fn find<'a>(root: &'a Node, path: &str) -> Found<'a> {
    let mut found = Found { node: root, origin: origin_of(root), key: None };
    for step in steps(path) {
        let (step, key) = match step {
            Step::Name(n) if n.ends_with('@') => (Step::Name(&n[..n.len() - 1]), true),
            s => (s, false),
        };
        let Some((child, key_span)) = child(found.node, step) else { break };
        if key {
            found.key = Some(key_span);
        }
        found.node = child;
        found.origin = origin_of(child).or(found.origin);
    }
    found
}

fn origin_of(node: &Node) -> Option<&ItemOrigin> {
    match &node.note {
        Some(Note::Item(o)) => Some(o),
        _ => None,
    }
}

/// The child a step names, with where its key was written; a tuple of one value named by a
/// variant or `Some` is looked through (`Some((layer: 1))` has `layer`).
fn child<'a>(node: &'a Node, step: Step<'_>) -> Option<(&'a Node, Span)> {
    let index = match step {
        Step::Index(i) => Some(i),
        Step::Name(n) => n.parse().ok(),
    };
    let direct = match (&node.kind, step) {
        (Kind::Struct(_, fields), Step::Name(n)) => {
            fields.iter().rev().find(|f| &*f.name == n).map(|f| (&f.value, f.name_span))
        }
        (Kind::Map(entries), Step::Name(n)) => {
            entries.iter().rev().find(|e| key_text(&e.key) == Some(n)).map(|e| (&e.value, e.key.span))
        }
        (Kind::Tuple(_, items) | Kind::List(items), _) => index.and_then(|i| items.get(i)).map(|n| (n, n.span)),
        _ => None,
    };
    direct.or_else(|| match &node.kind {
        Kind::Tuple(Some(_), items) if items.len() == 1 => child(&items[0], step),
        _ => None,
    })
}

/// A map key's text: a string's contents, or an identifier or number as written.
pub fn key_text(key: &Node) -> Option<&str> {
    match &key.kind {
        Kind::Str(s) | Kind::Ident(s) | Kind::Number(s) => Some(s),
        _ => None,
    }
}

/// The nodes that contain byte `offset`, outermost first (empty when the root does not):
/// what an editor asks about its cursor. Children are in text order, so each level is a
/// binary search.
#[allow(dead_code)]
pub fn at_offset(root: &Node, offset: usize) -> Vec<&Node> {
    let mut chain = Vec::new();
    let mut node = root;
    while node.span.range().contains(&offset) {
        chain.push(node);
        let Some(next) = child_at(node, offset) else { break };
        node = next;
    }
    chain
}

/// The child of `node` whose span holds `offset`.
fn child_at(node: &Node, offset: usize) -> Option<&Node> {
    let holds = |n: &&Node| n.span.range().contains(&offset);
    let offset = offset as u32;
    match &node.kind {
        Kind::Struct(_, fields) => {
            let i = fields.partition_point(|f| f.value.span.end <= offset);
            fields.get(i).map(|f| &f.value).filter(holds)
        }
        Kind::Tuple(_, items) | Kind::List(items) => {
            let i = items.partition_point(|n| n.span.end <= offset);
            items.get(i).filter(holds)
        }
        Kind::Map(entries) => {
            let i = entries.partition_point(|e| e.value.span.end <= offset);
            entries.get(i).and_then(|e| [&e.key, &e.value].into_iter().find(holds))
        }
        _ => None,
    }
}

/// The paths of map keys written a second time in the same map (`passes[3].params.tint`):
/// serde keeps the last value, so validation reports them.
pub fn duplicate_keys(root: &Node) -> Vec<String> {
    let mut out = Vec::new();
    walk_keys(root, &mut String::new(), &mut out);
    out
}

fn walk_keys(node: &Node, path: &mut String, out: &mut Vec<String>) {
    let len = path.len();
    let dot = if path.is_empty() { "" } else { "." };
    match &node.kind {
        Kind::Struct(_, fields) => {
            for f in fields {
                path.push_str(dot);
                path.push_str(&f.name);
                walk_keys(&f.value, path, out);
                path.truncate(len);
            }
        }
        Kind::Tuple(_, items) | Kind::List(items) => {
            let list = matches!(node.kind, Kind::List(_));
            for (i, item) in items.iter().enumerate() {
                if list {
                    path.push_str(&format!("[{i}]"));
                } else {
                    path.push_str(&format!("{dot}{i}"));
                }
                walk_keys(item, path, out);
                path.truncate(len);
            }
        }
        Kind::Map(entries) => {
            for (i, e) in entries.iter().enumerate() {
                let key = key_text(&e.key).unwrap_or("");
                path.push_str(dot);
                path.push_str(key);
                if entries[..i].iter().any(|other| key_text(&other.key) == Some(key)) {
                    out.push(path.clone());
                }
                walk_keys(&e.value, path, out);
                path.truncate(len);
            }
        }
        _ => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_split_into_steps() {
        let s: Vec<_> = steps("passes[3].inputs[1].texture").collect();
        assert_eq!(
            s,
            [Step::Name("passes"), Step::Index(3), Step::Name("inputs"), Step::Index(1), Step::Name("texture")]
        );
        let s: Vec<_> = steps("params.tint@").collect();
        assert_eq!(s, [Step::Name("params"), Step::Name("tint@")]);
        assert_eq!(steps("").count(), 0);
        let s: Vec<_> = steps("a[x].0").collect();
        assert_eq!(s, [Step::Name("a"), Step::Name("x"), Step::Name("0")]);
    }
}
