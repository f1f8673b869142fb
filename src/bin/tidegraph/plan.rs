//! `tidegraph plan [GRAPH] [--graph FILE] [--scene FILE] [--size WxH] [--json] [--no-reuse]`

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    input: crate::GraphArgs,
    /// Output size the texture sizes are computed for.
    #[arg(long, default_value = "1280x720", value_parser = crate::parse_size)]
    size: (u32, u32),
    /// Print JSON instead of text.
    #[arg(long)]
    json: bool,
    /// Plan without sharing memory between textures.
    #[arg(long)]
    no_reuse: bool,
}

/// What the report of one plan reads: the compiled graph at one output size and its memory
/// plans.
struct Report<'a> {
    c: &'a tidegraph::Compiled,
    size: (u32, u32),
    reuse: bool,
    memory: &'a tidegraph::plan::MemoryPlan,
    buffer_memory: &'a tidegraph::buffers::BufferMemory,
}

pub fn run(args: Args) -> u8 {
    let c = match args.input.open() {
        Ok((_, c)) => c,
        Err(code) => return code,
    };
    if let Err(d) = c.check_size(args.size) {
        eprint!("{d}");
        return crate::EXIT_INVALID;
    }
    let memory = c.memory_plan(args.size, !args.no_reuse);
    let buffer_memory = c.buffer_memory(!args.no_reuse);
    let r = Report { c: &c, size: args.size, reuse: !args.no_reuse, memory: &memory, buffer_memory: &buffer_memory };
    if args.json {
        println!("{}", serde_json::to_string_pretty(&r.json()).unwrap_or_default());
        return 0;
    }
    r.print();
    0
}

impl Report<'_> {
    /// A pass's name.
    fn pass_name(&self, p: usize) -> String {
        self.c.graph.desc.passes[p].name().to_owned()
    }

    /// Where a pass comes from (a template or an included file); empty for the graph's own.
    fn origin(&self, name: &str) -> String {
        self.c.composition.origins.get(name).cloned().unwrap_or_default()
    }

    /// The whole plan as JSON.
    fn json(&self) -> serde_json::Value {
        let (c, g, plan, comp, memory) = (self.c, &self.c.graph, &self.c.plan, &self.c.composition, self.memory);
        let origins: Vec<serde_json::Value> = g
            .desc
            .passes
            .iter()
            .map(|p| serde_json::json!({"pass": p.name(), "origin": self.origin(p.name())}))
            .collect();
        serde_json::json!({
            "graph": g.path.display().to_string(),
            "size": [self.size.0, self.size.1],
            "reuse": self.reuse,
            "passes": plan.order.iter().map(|&p| self.pass_name(p)).collect::<Vec<_>>(),
            "culled": plan.culled.iter().map(|&c| serde_json::json!({"pass": self.pass_name(c), "reason": g.why_culled(c)})).collect::<Vec<_>>(),
            "options": self.options_json(),
            "pass_origins": origins,
            "disabled": comp
                .disabled
                .iter()
                .map(|d| serde_json::json!({"pass": d.name, "origin": d.origin, "enabled": d.enabled, "disabled_by": d.disabled_by}))
                .collect::<Vec<_>>(),
            "instances": comp.instances.iter().zip(&comp.instance_parents).map(|((i, t), p)| {
                serde_json::json!({"name": i, "template": t, "in": p.map(|p| comp.instances[p].0.clone())})
            }).collect::<Vec<_>>(),
            "textures": self.textures_json(),
            "slots": memory.slots().map(|m| m.iter().map(|&t| g.desc.textures[t].name.clone()).collect::<Vec<_>>()).collect::<Vec<_>>(),
            "naive_bytes": memory.naive_bytes,
            "planned_bytes": memory.planned_bytes,
            "optimal_bytes": memory.optimal_bytes,
            "buffers": buffers_json(c, self.buffer_memory),
            "buffer_naive_bytes": self.buffer_memory.naive_bytes,
            "buffer_planned_bytes": self.buffer_memory.planned_bytes,
        })
    }

    /// The composition's options: type, default, value and doc.
    fn options_json(&self) -> Vec<serde_json::Value> {
        self.c
            .composition
            .options
            .iter()
            .map(|o| {
                serde_json::json!({
                    "name": o.decl.name,
                    "type": o.decl.kind.describe(),
                    "default": o.decl.default.to_string(),
                    "value": o.value.to_string(),
                    "doc": o.decl.doc,
                })
            })
            .collect()
    }

    /// Every texture: its description at this size, bytes, lifetime and slot.
    fn textures_json(&self) -> Vec<serde_json::Value> {
        let (c, size) = (self.c, self.size);
        c.graph
            .desc
            .textures
            .iter()
            .enumerate()
            .map(|(t, desc)| {
                let (w, h) = c.texture_extent(t, size);
                serde_json::json!({
                    "name": desc.name,
                    "format": format!("{:?}", desc.format),
                    "width": w,
                    "height": h,
                    "samples": desc.samples,
                    "dimension": format!("{:?}", desc.dimension),
                    "layers": desc.layer_count(),
                    "mip_levels": desc.mip_count((w, h)),
                    "history": desc.kind.is_history(),
                    "kind": format!("{:?}", desc.kind),
                    "bytes": c.texture_bytes(t, size),
                    "lifetime": c.plan.lifetimes[t].map(|l| serde_json::json!({"first": l.first, "last": l.last})),
                    "slot": self.memory.slot_of[t],
                })
            })
            .collect()
    }

    /// The plan as text: options, the passes in order, those disabled and culled, the
    /// textures' lifetimes, shared memory, the buffers and the totals.
    fn print(&self) {
        let (c, memory) = (self.c, self.memory);
        println!("{} at {}x{}", c.graph.path.display(), self.size.0, self.size.1);
        self.print_options();
        self.print_order();
        if !c.composition.disabled.is_empty() {
            println!("\ndisabled by options:");
            for d in &c.composition.disabled {
                println!("  {}: disabled by {} (enabled: \"{}\")", d.name, d.disabled_by.join(", "), d.enabled);
            }
        }
        if !c.plan.culled.is_empty() {
            println!("\nculled:");
            for &p in &c.plan.culled {
                println!("  {}: {}", self.pass_name(p), c.graph.why_culled(p));
            }
        }
        self.print_textures();
        self.print_shared();
        print_buffers(c, self.buffer_memory);
        println!("\nwithout reuse: {}", human(memory.naive_bytes));
        println!("planned:       {}", human(memory.planned_bytes));
        println!("optimum:       {} (peak of compatible textures alive at once)", human(memory.optimal_bytes));
    }

    /// The options, with their defaults where set otherwise.
    fn print_options(&self) {
        let comp = &self.c.composition;
        if comp.options.is_empty() {
            return;
        }
        println!("\noptions:");
        for o in &comp.options {
            let set = if o.value == o.decl.default { String::new() } else { format!(" (default {})", o.decl.default) };
            println!("  {}={}{set}  [{}] {}", o.decl.name, o.value, o.decl.kind.describe(), o.decl.doc);
        }
    }

    /// The passes in order, with where each comes from and whether it runs on change.
    fn print_order(&self) {
        let g = &self.c.graph;
        println!("\npasses, in order:");
        for (i, &p) in self.c.plan.order.iter().enumerate() {
            // Passes from a template or an included file say so.
            let from =
                self.origin(&self.pass_name(p)).split_once("; ").map(|(_, n)| format!("  ({n})")).unwrap_or_default();
            let on_change =
                if g.desc.passes[p].run() == tidegraph::desc::Run::OnChange { "  [runs on change]" } else { "" };
            println!("  {:>2}. {}{on_change}{from}", i + 1, self.pass_name(p));
        }
    }

    /// Each texture's row: a column per pass (used, alive, neither), its slot, format, size,
    /// shape and bytes.
    fn print_textures(&self) {
        let (c, g, plan) = (self.c, &self.c.graph, &self.c.plan);
        let width = g.desc.textures.iter().map(|t| t.name.len()).max().unwrap_or(4).max(7);
        println!("\ntextures (a column per pass in order: # used, - alive between uses):");
        for (t, desc) in g.desc.textures.iter().enumerate() {
            let row: String = (0..plan.order.len())
                .map(|pos| {
                    let node = &g.pass_nodes[plan.order[pos]];
                    let used =
                        node.reads.iter().any(|r| r.texture == t) || node.writes.iter().any(|w| w.0.texture == t);
                    match plan.lifetimes[t] {
                        _ if used => '#',
                        Some(l) if l.first <= pos && pos <= l.last => '-',
                        _ => '.',
                    }
                })
                .collect();
            let (w, h) = c.texture_extent(t, self.size);
            let slot = self.memory.slot_of[t].map_or("-".to_string(), |s| format!("slot {s}"));
            println!(
                "  {:<width$} {row}  {slot:<7} {:?} {w}x{h}{} {}",
                desc.name,
                desc.format,
                shape_note(desc, (w, h)),
                human(c.texture_bytes(t, self.size))
            );
        }
    }

    /// The memory slots that more than one texture shares.
    fn print_shared(&self) {
        let g = &self.c.graph;
        let shared: Vec<String> = self
            .memory
            .slots()
            .enumerate()
            .filter(|(_, m)| m.len() > 1)
            .map(|(s, m)| {
                format!(
                    "  slot {s}: {}",
                    m.iter().map(|&t| g.desc.textures[t].name.as_str()).collect::<Vec<_>>().join(", ")
                )
            })
            .collect();
        if !shared.is_empty() {
            println!("\nshared memory:\n{}", shared.join("\n"));
        }
    }
}

/// Every buffer: name, kind, bytes, lifetime and slot.
fn buffers_json(c: &tidegraph::Compiled, memory: &tidegraph::buffers::BufferMemory) -> Vec<serde_json::Value> {
    let plan = &c.plan;
    c.graph
        .desc
        .buffers
        .iter()
        .enumerate()
        .map(|(b, desc)| {
            serde_json::json!({
                "name": desc.name,
                "kind": format!("{:?}", desc.kind),
                "bytes": c.buffer_bytes(b),
                "lifetime": plan.buffer_lifetimes[b].map(|l| serde_json::json!({"first": l.first, "last": l.last})),
                "slot": memory.slot_of[b],
            })
        })
        .collect()
}

/// The buffers, as the textures are printed: a column per pass.
fn print_buffers(c: &tidegraph::Compiled, memory: &tidegraph::buffers::BufferMemory) {
    let (g, plan) = (&c.graph, &c.plan);
    if g.desc.buffers.is_empty() {
        return;
    }
    let width = g.desc.buffers.iter().map(|b| b.name.len()).max().unwrap_or(4).max(7);
    println!("\nbuffers (a column per pass in order: # used, - alive between uses):");
    for (b, desc) in g.desc.buffers.iter().enumerate() {
        let row: String = (0..plan.order.len())
            .map(|pos| {
                let u = &g.buffer_uses[plan.order[pos]];
                match plan.buffer_lifetimes[b] {
                    _ if u.reads.contains(&b) || u.writes.contains(&b) => '#',
                    Some(l) if l.first <= pos && pos <= l.last => '-',
                    _ => '.',
                }
            })
            .collect();
        let slot = memory.slot_of[b].map_or("-".to_string(), |s| format!("slot {s}"));
        println!("  {:<width$} {row}  {slot:<7} {:?} {} bytes", desc.name, desc.kind, c.buffer_bytes(b));
    }
    println!("buffers without reuse: {}; planned: {}", human(memory.naive_bytes), human(memory.planned_bytes));
}

/// The shape beyond one 2D image, as `x6 Cube, 9 mips`; empty for a plain 2D texture.
fn shape_note(desc: &tidegraph::desc::TextureDesc, extent: (u32, u32)) -> String {
    use tidegraph::desc::Dimension;
    let mut parts = Vec::new();
    match desc.dimension {
        Dimension::D2 => {}
        Dimension::D3 => parts.push(format!("x{} D3", desc.layer_count())),
        d => parts.push(format!("x{} {d:?}", desc.layer_count())),
    }
    let mips = desc.mip_count(extent);
    if mips > 1 {
        parts.push(format!("{mips} mips"));
    }
    if parts.is_empty() {
        String::new()
    } else {
        format!(" ({})", parts.join(", "))
    }
}

fn human(bytes: u64) -> String {
    if bytes >= 1 << 20 {
        format!("{:.1} MiB", bytes as f64 / f64::from(1 << 20))
    } else {
        format!("{:.1} KiB", bytes as f64 / 1024.0)
    }
}
