//! `tidegraph validate FILE... [--set NAME=VALUE]... [--all-configurations] [--size WxH]`

use std::path::PathBuf;

use crate::{EXIT_INVALID, EXIT_USAGE};

pub fn run(files: &[PathBuf], set: &[String], all_configurations: bool, size: Option<(u32, u32)>) -> u8 {
    let settings = match crate::settings_or_report(set) {
        Ok(s) => s,
        Err(code) => return code,
    };
    let mut status = 0;
    for f in files {
        if !f.exists() {
            eprintln!("error: `{}` does not exist", f.display());
            status = EXIT_USAGE;
            continue;
        }
        let graph = tidegraph::compile::sniff_file(f) == Some(tidegraph::compile::FileKind::Graph);
        let result = if graph && all_configurations {
            tidegraph::compile::check_all_configurations_at(f, size).map(|r| {
                let how = match r.coverage {
                    tidegraph::compose::configs::Coverage::Every => "every combination",
                    tidegraph::compose::configs::Coverage::Pairs => "every pair of values of any two options",
                };
                let caps = match r.capabilities.as_slice() {
                    [] => "no capability defines tested by its shaders".to_owned(),
                    c => format!("each with and without {}", c.join(" and ")),
                };
                let detail = format!(
                    " ({} configuration(s) checked: {how} of {} option(s); {caps}: {} validation(s))",
                    r.checked, r.options, r.validations
                );
                (r.warnings, detail)
            })
        } else {
            tidegraph::compile::check_file_at(f, &settings, size).map(|w| (w, String::new()))
        };
        match result {
            Ok((warnings, detail)) => {
                eprint!("{warnings}");
                println!("{}: ok{detail}", f.display());
            }
            Err(errors) => {
                eprint!("{errors}");
                let code = crate::invalid_or_usage(&errors);
                if status == 0 || code == EXIT_USAGE {
                    status = if code == EXIT_USAGE { EXIT_USAGE } else { EXIT_INVALID };
                }
            }
        }
    }
    status
}
