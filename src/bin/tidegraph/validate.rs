//! `tidegraph validate FILE...`

use std::path::PathBuf;

use crate::{EXIT_INVALID, EXIT_USAGE};

pub fn run(files: &[PathBuf]) -> u8 {
    let mut status = 0;
    for f in files {
        if !f.exists() {
            eprintln!("error: `{}` does not exist", f.display());
            status = EXIT_USAGE;
            continue;
        }
        match tidegraph::check_file(f) {
            Ok(warnings) => {
                eprint!("{warnings}");
                println!("{}: ok", f.display());
            }
            Err(errors) => {
                eprint!("{errors}");
                if status == 0 {
                    status = EXIT_INVALID;
                }
            }
        }
    }
    status
}
