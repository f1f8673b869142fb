//! `tidegraph dot FILE`

use std::path::Path;

pub fn run(file: &Path) -> u8 {
    match crate::compile_or_report(file, None) {
        Ok(c) => {
            print!("{}", tidegraph::dot::to_dot(&c));
            0
        }
        Err(code) => code,
    }
}
