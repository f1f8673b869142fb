//! A real editor as the client: Neovim, headless, opens a graph, a typo is typed into its
//! buffer, and the diagnostic Neovim received is read back at the line and column
//! `tidegraph validate` gives. Neovim is a prerequisite (tools/prerequisites.sh); set
//! TIDEGRAPH_SKIP_EDITOR_TESTS to run without it.

use std::process::Command;

use super::root;

#[test]
fn neovim_receives_the_diagnostic_of_a_typo_at_its_line_and_column() {
    if Command::new("nvim").arg("--version").output().is_err() {
        assert!(
            std::env::var_os("TIDEGRAPH_SKIP_EDITOR_TESTS").is_some(),
            "nvim is not installed (tools/prerequisites.sh installs it)"
        );
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("diagnostics.txt");
    let script = root().join("tests/lsp_support/neovim.lua");
    let file = root().join("graphs/ponds.ron");
    let status = Command::new("nvim")
        .args(["--headless", "-n", "-i", "NONE", "-u", "NONE", "-c"])
        .arg(format!("luafile {}", script.display()))
        .current_dir(root())
        .env("TG_OUT", &out)
        .env("TG_FILE", &file)
        .env("TG_ROOT", root())
        .env("TG_BIN", env!("CARGO_BIN_EXE_tidegraph"))
        .env("XDG_STATE_HOME", dir.path())
        .env("XDG_DATA_HOME", dir.path())
        .status()
        .unwrap();
    assert!(status.success());
    let got = std::fs::read_to_string(&out).unwrap();
    println!("Neovim received:\n{got}");
    let text = std::fs::read_to_string(&file).unwrap();
    let line = text.lines().position(|l| l.contains("output: \"frame\"")).unwrap() + 1;
    let col = text.lines().nth(line - 1).unwrap().find("\"frame\"").unwrap() + 1;
    let first = got.lines().next().unwrap_or_default();
    assert!(first.starts_with(&format!("{line}:{col}: tidegraph [E")), "{got}");
    assert!(first.contains("frme"), "{got}");
}
