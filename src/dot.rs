//! The graph in Graphviz DOT: passes as boxes, textures as ellipses, culled passes dashed.

use std::fmt::Write;

use crate::compile::Compiled;
use crate::plan::WriteMode;

/// DOT text for a compiled graph.
pub fn to_dot(c: &Compiled) -> String {
    let g = &c.graph;
    let mut out = String::from("digraph tidegraph {\n  rankdir=LR;\n  node [fontname=\"Helvetica\"];\n");
    for (i, t) in g.texture_nodes.iter().enumerate() {
        let shape = if i == g.output { "doubleoctagon" } else { "ellipse" };
        let _ = writeln!(out, "  \"tex:{}\" [label=\"{}\", shape={shape}];", t.name, t.name);
    }
    for (p, node) in g.pass_nodes.iter().enumerate() {
        let culled = c.plan.culled.iter().any(|x| x.pass == p);
        let style = if culled { ", style=dashed, color=gray" } else { "" };
        let pos = c.plan.order.iter().position(|&o| o == p).map(|i| format!("{}. ", i + 1)).unwrap_or_default();
        let _ = writeln!(out, "  \"pass:{}\" [label=\"{pos}{}\", shape=box{style}];", node.name, node.name);
        for &t in &node.reads {
            let _ = writeln!(out, "  \"tex:{}\" -> \"pass:{}\";", g.texture_nodes[t].name, node.name);
        }
        for &(t, mode) in &node.writes {
            let label = if mode == WriteMode::Load { " [label=\"load\"]" } else { "" };
            let _ = writeln!(out, "  \"pass:{}\" -> \"tex:{}\"{label};", node.name, g.texture_nodes[t].name);
        }
        for &a in &node.after {
            let _ = writeln!(out, "  \"pass:{}\" -> \"pass:{}\" [style=dotted];", g.pass_nodes[a].name, node.name);
        }
    }
    out.push_str("}\n");
    out
}
