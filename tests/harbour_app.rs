//! `examples/harbour_app.rs`, run as a user runs it (headless): the buoys and the lamp it
//! adds from code are drawn, and without them the harbour has none of their colour.

mod common;

use std::path::PathBuf;
use std::process::Command;

/// The example's binary, which `cargo test` builds beside the tests.
fn example() -> PathBuf {
    let exe = std::env::current_exe().unwrap();
    let dir = exe.parent().and_then(|d| d.parent()).unwrap();
    dir.join("examples").join(format!("harbour_app{}", std::env::consts::EXE_SUFFIX))
}

/// Renders `buoys` buoys over `frames` frames, and counts the frame's buoy-coloured
/// pixels (magenta: red and blue well above green).
fn magenta_pixels(buoys: usize, frames: usize) -> (usize, String) {
    let out = tempfile::tempdir().unwrap();
    let png = out.path().join("app.png");
    let run = Command::new(example())
        .args(["--headless", "--frames", &frames.to_string(), "--time", "2.5", "--buoys", &buoys.to_string()])
        .arg("--out")
        .arg(&png)
        .output()
        .expect("the example runs (built by cargo test)");
    let stdout = String::from_utf8_lossy(&run.stdout).into_owned();
    assert!(run.status.success(), "harbour_app failed: {stdout}{}", String::from_utf8_lossy(&run.stderr));
    let img = image::open(&png).unwrap().to_rgba8();
    assert_eq!(img.dimensions(), (320, 180));
    let count = img
        .pixels()
        .filter(|p| {
            let [r, g, b, _] = p.0.map(i32::from);
            r > g + 60 && b > g + 60
        })
        .count();
    (count, stdout)
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn the_application_draws_what_it_adds_moves_and_swaps() {
    let _ = gpu_or_skip!();
    let (none, _) = magenta_pixels(0, 1);
    assert!(none < 20, "the harbour alone has {none} buoy-coloured pixels");
    let (some, said) = magenta_pixels(8, 4);
    assert!(said.contains("8 buoys, 2 swapped, 4 frames"), "{said}");
    // Eight spheres of radius 0.35 a few metres from the camera: hundreds of pixels.
    assert!(some > 200, "the buoys cover only {some} pixels");
}
