//! The graph in Graphviz DOT: passes as boxes, textures as ellipses, buffers as cylinders,
//! culled and disabled passes dashed; what a template instance made inside a box labelled
//! with its name and template, nested as the instances are.

use std::fmt::Write;

use crate::compile::Compiled;
use crate::plan::WriteMode;

/// DOT text for a compiled graph.
pub fn to_dot(c: &Compiled) -> String {
    let g = &c.graph;
    let mut out = String::from("digraph tidegraph {\n  rankdir=LR;\n  node [fontname=\"Helvetica\"];\n");
    let (tex, pass) = (|t: usize| g.textures.name(t), |p: usize| g.passes.name(p));
    let made = &c.composition.made_by;
    // Each node's declaration goes to the instance that made it (`None`: the graph's own).
    let mut decls: Vec<(Option<usize>, String)> = Vec::new();
    for i in 0..g.texture_nodes.len() {
        let shape = if i == g.output { "doubleoctagon" } else { "ellipse" };
        let line = format!("\"tex:{}\" [label=\"{}\", shape={shape}];", tex(i), tex(i));
        decls.push((made.textures.get(tex(i)).copied(), line));
    }
    for p in 0..g.pass_nodes.len() {
        let culled = c.plan.culled.contains(&p);
        let style = if culled { ", style=dashed, color=gray" } else { "" };
        let pos = c.plan.order.iter().position(|&o| o == p).map(|i| format!("{}. ", i + 1)).unwrap_or_default();
        let line = format!("\"pass:{}\" [label=\"{pos}{}\", shape=box{style}];", pass(p), pass(p));
        decls.push((made.passes.get(pass(p)).copied(), line));
    }
    for (owner, line) in &decls {
        if owner.is_none() {
            let _ = writeln!(out, "  {line}");
        }
    }
    for (i, parent) in c.composition.instance_parents.iter().enumerate() {
        if parent.is_none() {
            cluster(c, i, &decls, 1, &mut out);
        }
    }
    for b in 0..g.buffers.len() {
        let name = g.buffers.name(b);
        let _ = writeln!(out, "  \"buf:{name}\" [label=\"{name}\", shape=cylinder];");
    }
    for (p, u) in g.buffer_uses.iter().enumerate() {
        for &b in &u.reads {
            let _ = writeln!(out, "  \"buf:{}\" -> \"pass:{}\";", g.buffers.name(b), pass(p));
        }
        for &b in &u.writes {
            let _ = writeln!(out, "  \"pass:{}\" -> \"buf:{}\" [label=\"read_write\"];", pass(p), g.buffers.name(b));
        }
    }
    for (p, node) in g.pass_nodes.iter().enumerate() {
        for r in &node.reads {
            let _ = writeln!(out, "  \"tex:{}\" -> \"pass:{}\";", tex(r.texture), pass(p));
        }
        for &(w, mode) in &node.writes {
            let t = w.texture;
            let label = match mode {
                WriteMode::Load => " [label=\"load\"]",
                WriteMode::Partial => " [label=\"partial\"]",
                WriteMode::Clear => "",
            };
            let _ = writeln!(out, "  \"pass:{}\" -> \"tex:{}\"{label};", pass(p), tex(t));
        }
        for &a in &node.after {
            let _ = writeln!(out, "  \"pass:{}\" -> \"pass:{}\" [style=dotted];", pass(a), pass(p));
        }
    }
    // Passes the options disabled are gone from the graph, and with them what they use: they
    // stand alone, dashed, with the option values that disabled them.
    for d in &c.composition.disabled {
        let by = d.disabled_by.join(", ");
        let _ = writeln!(
            out,
            "  \"pass:{}\" [label=\"{}\\ndisabled: {}\", shape=box, style=dashed, color=gray, fontcolor=gray];",
            d.name,
            d.name,
            by.replace('"', "\\\"")
        );
    }
    out.push_str("}\n");
    out
}

/// Instance `i`'s box: the nodes it made, then the boxes of the instances its template holds.
fn cluster(c: &Compiled, i: usize, decls: &[(Option<usize>, String)], depth: usize, out: &mut String) {
    let (name, template) = &c.composition.instances[i];
    let pad = "  ".repeat(depth);
    let _ = writeln!(out, "{pad}subgraph \"cluster_{name}\" {{");
    let _ = writeln!(out, "{pad}  label=\"{name}: {template}\"; style=rounded; color=gray;");
    for (_, line) in decls.iter().filter(|(owner, _)| *owner == Some(i)) {
        let _ = writeln!(out, "{pad}  {line}");
    }
    for (j, parent) in c.composition.instance_parents.iter().enumerate() {
        if *parent == Some(i) {
            cluster(c, j, decls, depth + 1, out);
        }
    }
    let _ = writeln!(out, "{pad}}}");
}
