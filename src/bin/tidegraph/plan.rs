//! `tidegraph plan FILE [--size WxH] [--json]`

use std::path::PathBuf;

use tidegraph::gpu::texture_bytes;

#[derive(clap::Args)]
pub struct Args {
    /// The graph file.
    file: PathBuf,
    /// Output size the texture sizes are computed for.
    #[arg(long, default_value = "1280x720", value_parser = crate::parse_size)]
    size: (u32, u32),
    /// Print JSON instead of text.
    #[arg(long)]
    json: bool,
}

pub fn run(args: Args) -> u8 {
    let c = match crate::compile_or_report(&args.file, None) {
        Ok(c) => c,
        Err(code) => return code,
    };
    let g = &c.graph;
    let plan = &c.plan;
    let pass_name = |p: usize| g.desc.passes[p].name().to_owned();
    let textures: Vec<serde_json::Value> = g
        .desc
        .textures
        .iter()
        .enumerate()
        .map(|(t, desc)| {
            let (w, h) = tidegraph::gpu::texture_size(&desc.size, args.size);
            serde_json::json!({
                "name": desc.name,
                "format": format!("{:?}", desc.format),
                "width": w,
                "height": h,
                "samples": desc.samples,
                "kind": format!("{:?}", desc.kind),
                "bytes": texture_bytes(desc, args.size),
                "lifetime": plan.lifetimes[t].map(|l| serde_json::json!({"first": l.first, "last": l.last})),
            })
        })
        .collect();
    let naive: u64 = g
        .desc
        .textures
        .iter()
        .enumerate()
        .filter(|(t, _)| plan.lifetimes[*t].is_some())
        .map(|(_, d)| texture_bytes(d, args.size))
        .sum();
    if args.json {
        let out = serde_json::json!({
            "graph": g.path.display().to_string(),
            "size": [args.size.0, args.size.1],
            "passes": plan.order.iter().map(|&p| pass_name(p)).collect::<Vec<_>>(),
            "culled": plan.culled.iter().map(|c| serde_json::json!({"pass": pass_name(c.pass), "reason": c.reason})).collect::<Vec<_>>(),
            "textures": textures,
            "naive_bytes": naive,
        });
        println!("{}", serde_json::to_string_pretty(&out).unwrap_or_default());
        return 0;
    }
    println!("{} at {}x{}", g.path.display(), args.size.0, args.size.1);
    println!("\npasses, in order:");
    for (i, &p) in plan.order.iter().enumerate() {
        println!("  {:>2}. {}", i + 1, pass_name(p));
    }
    if !plan.culled.is_empty() {
        println!("\nculled:");
        for c in &plan.culled {
            println!("  {}: {}", pass_name(c.pass), c.reason);
        }
    }
    let width = g.desc.textures.iter().map(|t| t.name.len()).max().unwrap_or(4).max(7);
    println!("\ntextures (columns are passes in order; # used, - alive between uses):");
    for (t, desc) in g.desc.textures.iter().enumerate() {
        let row: String = (0..plan.order.len())
            .map(|pos| {
                let p = plan.order[pos];
                let node = &g.pass_nodes[p];
                let used = node.reads.contains(&t) || node.writes.iter().any(|w| w.0 == t);
                match plan.lifetimes[t] {
                    _ if used => '#',
                    Some(l) if l.first <= pos && pos <= l.last => '-',
                    _ => '.',
                }
            })
            .collect();
        let (w, h) = tidegraph::gpu::texture_size(&desc.size, args.size);
        println!("  {:<width$} {row}  {:?} {w}x{h} {}", desc.name, desc.format, human(texture_bytes(desc, args.size)));
    }
    println!("\ntotal: {}", human(naive));
    0
}

fn human(bytes: u64) -> String {
    if bytes >= 1 << 20 {
        format!("{:.1} MiB", bytes as f64 / f64::from(1 << 20))
    } else {
        format!("{:.1} KiB", bytes as f64 / 1024.0)
    }
}
