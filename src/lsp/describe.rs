//! Texture and pass descriptions from a compiled graph, for hover.

use crate::compile::Compiled;
use crate::load::reader::read;
use crate::load::tree::{Kind, Node};

/// A texture: size at `output`, format, mips, layers, samples, kind, who writes and reads
/// it, its lifetime and its memory slot.
pub fn texture(c: &Compiled, name: &str, output: (u32, u32)) -> Option<String> {
    let t = *c.graph.textures.get(name)?;
    let desc = c.graph.desc.textures.get(t)?;
    let (w, h) = c.texture_extent(t, output);
    let mut lines = vec![format!(
        "{w}x{h} at {}x{} ({:?}), {:?}, {} mip(s), {} layer(s), {} sample(s), {:?}",
        output.0,
        output.1,
        desc.size,
        desc.format,
        desc.mip_count((w, h)),
        desc.layer_count(),
        desc.samples,
        desc.kind
    )];
    let (writers, readers) = users(c, t);
    lines.push(format!("written by: {}", list(&writers)));
    lines.push(format!("read by: {}", list(&readers)));
    lines.push(match c.plan.lifetimes.get(t).copied().flatten() {
        Some(l) => format!("lives from pass {} to pass {} of the order", l.first + 1, l.last + 1),
        None => "not used by any pass that runs".to_owned(),
    });
    let memory = c.memory_plan(output, true);
    if let Some((slot, shared)) = memory.slots().enumerate().find(|(_, s)| s.contains(&t)) {
        let others: Vec<String> = shared.iter().filter(|&&o| o != t).map(|&o| name_of(c, o)).collect();
        lines.push(format!("memory slot {slot} of {}; shared with: {}", memory.slot_count(), list(&others)));
    }
    Some(lines.join("  \n"))
}

/// A pass: its place in the order or why it is culled, what it reads and writes.
pub fn pass(c: &Compiled, name: &str) -> Option<String> {
    let p = *c.graph.passes.get(name)?;
    let node = c.graph.pass_nodes.get(p)?;
    let place = match c.plan.order.iter().position(|&q| q == p) {
        Some(i) => format!("runs {} of {}", i + 1, c.plan.order.len()),
        None if c.plan.culled.contains(&p) => {
            let out = name_of(c, c.graph.output);
            format!("culled: nothing it writes reaches the output `{out}`")
        }
        None => "disabled by the options".to_owned(),
    };
    let reads: Vec<String> = node.reads.iter().map(|u| name_of(c, u.texture)).collect();
    let writes: Vec<String> = node.writes.iter().map(|(u, _)| name_of(c, u.texture)).collect();
    Some(format!("{place}  \nreads: {}  \nwrites: {}", list(&reads), list(&writes)))
}

fn users(c: &Compiled, t: usize) -> (Vec<String>, Vec<String>) {
    let (mut writers, mut readers) = (Vec::new(), Vec::new());
    for (p, node) in c.graph.pass_nodes.iter().enumerate() {
        let pname = || c.graph.passes.name(p).to_owned();
        if node.writes.iter().any(|(u, _)| u.texture == t) {
            writers.push(pname());
        }
        if node.reads.iter().any(|u| u.texture == t) {
            readers.push(pname());
        }
    }
    (writers, readers)
}

fn name_of(c: &Compiled, t: usize) -> String {
    c.graph.desc.textures.get(t).map(|d| d.name.clone()).unwrap_or_default()
}

fn list(names: &[String]) -> String {
    if names.is_empty() {
        return "none".to_owned();
    }
    names.iter().map(|n| format!("`{n}`")).collect::<Vec<_>>().join(", ")
}

/// The text of the item whose `name` string starts at byte `name_start`.
pub fn item_text(text: &str, name_start: usize) -> Option<&str> {
    let read = read(text, true).ok()?;
    let node = item(&read.root, name_start)?;
    text.get(node.span.range())
}

fn item(node: &Node, name_start: usize) -> Option<&Node> {
    let inside = (node.span.start as usize..node.span.end as usize).contains(&name_start);
    if !inside {
        return None;
    }
    match &node.kind {
        Kind::Struct(_, fields) => {
            let named = fields.iter().any(|f| f.name == "name" && f.value.span.start as usize == name_start);
            if named {
                return Some(node);
            }
            fields.iter().find_map(|f| item(&f.value, name_start))
        }
        Kind::Tuple(_, items) | Kind::List(items) => items.iter().find_map(|n| item(n, name_start)),
        Kind::Map(entries) => entries.iter().find_map(|e| item(&e.value, name_start)),
        _ => None,
    }
}
