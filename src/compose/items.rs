//! The items composition gathers (textures, samplers, pipelines, passes), each with its
//! description, where it came from, and its node; and the tree of the composed graph that
//! messages are placed from, built from those nodes.

use std::sync::Arc;

use serde::Deserialize;

use crate::desc::{PassDesc, PipelineDesc, SamplerDesc, TextureDesc, TextureKind};
use crate::load::tree::{Field, Kind, Node, Note};
use crate::load::{ItemOrigin, Unit};

/// The item lists of a graph, in the order the composed graph has them.
pub const LISTS: [&str; 4] = ["textures", "samplers", "pipelines", "passes"];

/// An included file's graph: like a graph file, with every field optional.
#[derive(Deserialize)]
#[serde(rename = "Graph", deny_unknown_fields)]
pub struct Fragment {
    #[serde(default)]
    pub scene: Option<String>,
    #[serde(default)]
    pub output: Option<String>,
    #[serde(default)]
    pub textures: Vec<TextureDesc>,
    #[serde(default)]
    pub samplers: Vec<SamplerDesc>,
    #[serde(default)]
    pub pipelines: Vec<PipelineDesc>,
    #[serde(default)]
    pub passes: Vec<PassDesc>,
}

/// A template's body, once its parameters are replaced.
#[derive(Deserialize)]
#[serde(rename = "Template", deny_unknown_fields)]
pub struct TemplateBody {
    #[serde(default)]
    pub textures: Vec<TextureDesc>,
    #[serde(default)]
    pub samplers: Vec<SamplerDesc>,
    #[serde(default)]
    pub pipelines: Vec<PipelineDesc>,
    #[serde(default)]
    pub passes: Vec<PassDesc>,
}

/// Where an item's node is.
#[derive(Clone, Debug)]
pub enum ItemNode {
    /// Made by composition (references replaced, a prefix put on): its own.
    Owned(Node),
    /// Unchanged in its file's tree: the index in its file's list.
    InFile(usize),
}

/// One item.
pub struct Item<T> {
    /// Its description.
    pub desc: T,
    /// The file it was written in, and the instance and includes that brought it.
    pub origin: Arc<ItemOrigin>,
    /// Its node.
    pub node: ItemNode,
}

impl<T> Item<T> {
    /// The item's node, `list` naming the list it is in.
    pub fn node<'a>(&'a self, list: &str) -> Option<&'a Node> {
        match &self.node {
            ItemNode::Owned(n) => Some(n),
            ItemNode::InFile(i) => match &self.origin.unit.root()?.field(list)?.kind {
                Kind::List(items) => items.get(*i),
                _ => None,
            },
        }
    }

    /// The item's node, made its own to be changed.
    pub fn node_mut(&mut self, list: &str) -> Option<&mut Node> {
        if let ItemNode::InFile(_) = self.node {
            let owned = self.node(list)?.clone();
            self.node = ItemNode::Owned(owned);
        }
        match &mut self.node {
            ItemNode::Owned(n) => Some(n),
            ItemNode::InFile(_) => None,
        }
    }

    /// `file:line:col` of the item, with its instance and include notes.
    pub fn describe(&self, list: &str) -> String {
        describe(&self.origin, self.node(list))
    }

    /// The item as one of its list, for checks over every kind of item.
    pub fn named<'a>(&'a self, list: &'static str, name: &'a str) -> Named<'a> {
        Named { list, name, origin: &self.origin, node: self.node(list) }
    }
}

/// An item of any kind, by name.
pub struct Named<'a> {
    /// Its list.
    pub list: &'static str,
    /// Its name.
    pub name: &'a str,
    /// Where it came from.
    pub origin: &'a ItemOrigin,
    /// Its node.
    pub node: Option<&'a Node>,
}

/// `file:line:col` of an item's node, with its instance and include notes.
pub fn describe(origin: &ItemOrigin, node: Option<&Node>) -> String {
    let mut s = match node {
        Some(n) => origin.unit.place_of(n),
        None => format!("{}:1:1", origin.unit.source.path.display()),
    };
    for n in &origin.notes {
        s.push_str("; ");
        s.push_str(n);
    }
    s
}

/// The items gathered so far.
#[derive(Default)]
pub struct Items {
    pub textures: Vec<Item<TextureDesc>>,
    pub samplers: Vec<Item<SamplerDesc>>,
    pub pipelines: Vec<Item<PipelineDesc>>,
    pub passes: Vec<Item<PassDesc>>,
}

/// One file's or instance's items: the descriptions and, where composition changed them,
/// the nodes (in the same order).
pub struct Made {
    pub textures: Vec<TextureDesc>,
    pub samplers: Vec<SamplerDesc>,
    pub pipelines: Vec<PipelineDesc>,
    pub passes: Vec<PassDesc>,
    /// The node the descriptions were read from, if composition made it.
    pub node: Option<Node>,
}

fn push<T>(to: &mut Vec<Item<T>>, descs: Vec<T>, nodes: Option<Vec<Node>>, origin: &Arc<ItemOrigin>) {
    let mut nodes = nodes.map(Vec::into_iter);
    for (i, desc) in descs.into_iter().enumerate() {
        let node = match nodes.as_mut().and_then(Iterator::next) {
            Some(n) => ItemNode::Owned(n),
            None => ItemNode::InFile(i),
        };
        to.push(Item { desc, origin: origin.clone(), node });
    }
}

/// The items of list `name` taken out of `node`.
fn take_list(node: &mut Option<Node>, name: &str) -> Option<Vec<Node>> {
    let node = node.as_mut()?;
    let Kind::Struct(_, fields) = &mut node.kind else { return Some(Vec::new()) };
    match fields.iter_mut().find(|f| &*f.name == name).map(|f| &mut f.value.kind) {
        Some(Kind::List(items)) => Some(std::mem::take(items)),
        _ => Some(Vec::new()),
    }
}

impl Items {
    /// Adds what one file or instance made, all of it from `origin`; returns the node it was
    /// read from (if composition made one), without its item lists.
    pub fn add(&mut self, mut made: Made, origin: &Arc<ItemOrigin>) -> Option<Node> {
        push(&mut self.textures, made.textures, take_list(&mut made.node, "textures"), origin);
        push(&mut self.samplers, made.samplers, take_list(&mut made.node, "samplers"), origin);
        push(&mut self.pipelines, made.pipelines, take_list(&mut made.node, "pipelines"), origin);
        push(&mut self.passes, made.passes, take_list(&mut made.node, "passes"), origin);
        made.node
    }

    /// Moves all of `other` in, after these.
    pub fn append(&mut self, other: Items) {
        self.textures.extend(other.textures);
        self.samplers.extend(other.samplers);
        self.pipelines.extend(other.pipelines);
        self.passes.extend(other.passes);
    }

    /// Every item of each kind, by name.
    pub fn named(&self) -> [Vec<Named<'_>>; 4] {
        [
            self.textures.iter().map(|t| t.named("textures", &t.desc.name)).collect(),
            self.samplers.iter().map(|s| s.named("samplers", &s.desc.name)).collect(),
            self.pipelines.iter().map(|p| p.named("pipelines", p.desc.name())).collect(),
            self.passes.iter().map(|p| p.named("passes", p.desc.name())).collect(),
        ]
    }

    /// Every item's name.
    pub fn names(&self) -> impl Iterator<Item = &str> {
        let t = self.textures.iter().map(|t| t.desc.name.as_str());
        let s = self.samplers.iter().map(|s| s.desc.name.as_str());
        let p = self.pipelines.iter().map(|p| p.desc.name());
        t.chain(s).chain(p).chain(self.passes.iter().map(|p| p.desc.name()))
    }

    /// Whether every item is the root file's own, in its place: the composed graph is then
    /// the file as written, and messages can be placed from the file's own tree.
    pub fn as_written(&self, root: &Arc<Unit>) -> bool {
        fn list<T>(items: &[Item<T>], root: &Arc<Unit>) -> bool {
            items.iter().enumerate().all(|(i, item)| {
                Arc::ptr_eq(&item.origin.unit, root)
                    && item.origin.notes.is_empty()
                    && matches!(item.node, ItemNode::InFile(j) if j == i)
            })
        }
        list(&self.textures, root)
            && list(&self.samplers, root)
            && list(&self.pipelines, root)
            && list(&self.passes, root)
    }
}

/// Paths written in an included file, rewritten as the root would write them.
pub fn rebase_paths(from: &std::path::Path, root: &std::path::Path, made: &mut Made) {
    if from == root {
        return;
    }
    for t in &mut made.textures {
        if let TextureKind::Image(file) = &mut t.kind {
            *file = super::units::rebase(from, root, file);
        }
    }
    for p in &mut made.pipelines {
        let shader = match p {
            PipelineDesc::Render(r) => &mut r.shader,
            PipelineDesc::Compute(c) => &mut c.shader,
        };
        *shader = super::units::rebase(from, root, shader);
    }
}

/// The composed graph's tree: the root file's own fields (`root_fields`, or those of its
/// tree), with the item lists made of every item's node, each noting where it came from.
pub fn composed_tree(root: &Unit, root_fields: Option<&Node>, items: &Items) -> Node {
    let base = root_fields.or(root.root());
    let span = base.map(|b| b.span).unwrap_or_default();
    let mut fields: Vec<Field> = match base.map(|b| &b.kind) {
        Some(Kind::Struct(_, fields)) => fields.iter().filter(|f| !LISTS.contains(&&*f.name)).cloned().collect(),
        _ => Vec::new(),
    };
    let mut list = |name: &'static str, nodes: Vec<Node>| {
        let name_span = base.and_then(|b| field_span(b, name)).unwrap_or(span);
        let value = Node::new(name_span, Kind::List(nodes));
        fields.push(Field { name: name.into(), name_span, value });
    };
    list("textures", noted(&items.textures, "textures"));
    list("samplers", noted(&items.samplers, "samplers"));
    list("pipelines", noted(&items.pipelines, "pipelines"));
    list("passes", noted(&items.passes, "passes"));
    Node::new(span, Kind::Struct(Some("Graph".into()), fields))
}

fn field_span(node: &Node, name: &str) -> Option<crate::load::tree::Span> {
    match &node.kind {
        Kind::Struct(_, fields) => fields.iter().find(|f| &*f.name == name).map(|f| f.value.span),
        _ => None,
    }
}

fn noted<T>(items: &[Item<T>], list: &str) -> Vec<Node> {
    items
        .iter()
        .map(|item| {
            let mut node = item
                .node(list)
                .cloned()
                .unwrap_or_else(|| Node::new(Default::default(), Kind::Tuple(None, Vec::new())));
            node.note = Some(Note::Item(item.origin.clone()));
            node
        })
        .collect()
}
