//! `tidegraph sheet DIR`: every glTF file of a folder drawn through a graph, as one labelled
//! contact sheet.

use std::path::PathBuf;

use tidegraph::headless::write_png;

use crate::{EXIT_INVALID, EXIT_USAGE};

#[derive(clap::Args)]
pub struct Args {
    /// The folder of `.gltf` and `.glb` files.
    dir: PathBuf,
    /// The graph each file is drawn with, as its scene.
    #[arg(long, default_value = "graphs/pbr.ron")]
    graph: PathBuf,
    /// Set a graph option (repeatable).
    #[arg(long = "set", value_name = "NAME=VALUE")]
    set: Vec<String>,
    /// Each tile's size.
    #[arg(long, default_value = "240x180", value_parser = crate::parse_size)]
    tile: (u32, u32),
    /// The PNG to write.
    #[arg(long, default_value = "sheet.png")]
    out: PathBuf,
}

pub fn run(args: Args) -> u8 {
    let settings = match crate::settings_or_report(&args.set) {
        Ok(s) => s,
        Err(code) => return code,
    };
    if !args.graph.is_file() {
        eprintln!("error: cannot read graph file `{}`", args.graph.display());
        return EXIT_USAGE;
    }
    let ctx = match crate::open_gpu() {
        Ok(c) => c,
        Err(code) => return code,
    };
    let (sheet, count) = match tidegraph::model_sheet::model_sheet(&ctx, &args.graph, &args.dir, args.tile, &settings) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: cannot read `{}`: {e}", args.dir.display());
            return EXIT_USAGE;
        }
    };
    if count == 0 {
        eprintln!("error: `{}` holds no .gltf or .glb files", args.dir.display());
        return EXIT_INVALID;
    }
    if let Err(e) = write_png(&args.out, &sheet) {
        eprintln!("error: cannot write `{}`: {e}", args.out.display());
        return EXIT_USAGE;
    }
    println!("wrote {} ({count} files, {}x{})", args.out.display(), sheet.width(), sheet.height());
    0
}
