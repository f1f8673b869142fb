//! `examples/harbour_app.rs`, run as a user runs it (headless): the buoys it adds from code
//! are drawn; with the graph's clock held, the same frame count at two times of the
//! application's clock differs where the buoys moved, and only there; without buoys, not at
//! all. (The same frame count: the harbour's temporal resolve jitters each frame.)

mod common;

use std::path::PathBuf;
use std::process::Command;

use image::RgbaImage;

/// The example's binary, which `cargo test` builds beside the tests (a run of this test
/// alone needs `cargo build --release --examples` first: cargo builds examples only for
/// the whole suite).
fn example() -> PathBuf {
    let exe = std::env::current_exe().unwrap();
    let dir = exe.parent().and_then(|d| d.parent()).unwrap();
    let bin = dir.join("examples").join(format!("harbour_app{}", std::env::consts::EXE_SUFFIX));
    let built = std::fs::metadata(&bin).and_then(|m| m.modified());
    let source = std::fs::metadata(common::repo().join("examples/harbour_app.rs")).and_then(|m| m.modified());
    match (built, source) {
        (Ok(b), Ok(s)) if b >= s => bin,
        _ => panic!("{} is missing or older than its source: cargo build --release --examples first", bin.display()),
    }
}

/// The last of `frames` frames with `buoys` buoys, the application's clock from `from`, and
/// what the example said.
fn run(buoys: usize, frames: usize, from: f32) -> (RgbaImage, String) {
    let out = tempfile::tempdir().unwrap();
    let png = out.path().join("app.png");
    let run = Command::new(example())
        .args(["--headless", "--frames", &frames.to_string(), "--time", "2.5", "--buoys", &buoys.to_string()])
        .args(["--app-time", &from.to_string()])
        .arg("--out")
        .arg(&png)
        .output()
        .expect("the example runs (built by cargo test)");
    let stdout = String::from_utf8_lossy(&run.stdout).into_owned();
    assert!(run.status.success(), "harbour_app failed: {stdout}{}", String::from_utf8_lossy(&run.stderr));
    let img = image::open(&png).unwrap().to_rgba8();
    assert_eq!(img.dimensions(), (320, 180));
    (img, stdout)
}

/// The buoys' paint: red and blue well above green.
fn buoy_coloured(p: &image::Rgba<u8>) -> bool {
    let [r, g, b, _] = p.0.map(i32::from);
    r > g + 60 && b > g + 60
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn the_application_moves_its_buoys_and_nothing_else_moves() {
    let _ = gpu_or_skip!();
    let (bare, _) = run(0, 4, 0.0);
    let (bare_later, _) = run(0, 4, 0.6);
    let none = bare.pixels().filter(|p| buoy_coloured(p)).count();
    assert!(none < 20, "the harbour alone has {none} buoy-coloured pixels");
    assert!(bare.as_raw() == bare_later.as_raw(), "with the graph's clock held and no buoys, the frames are equal");

    let (first, said) = run(8, 4, 0.0);
    let (later, said_later) = run(8, 4, 0.6);
    assert!(said.contains("8 buoys, 0 swapped, 4 frames at t = 2.5 s"), "{said}");
    assert!(said_later.contains("8 buoys, 0 swapped, 4 frames"), "{said_later}");
    let painted = later.pixels().filter(|p| buoy_coloured(p)).count();
    // Eight spheres of radius 0.35 a few metres from the camera: hundreds of pixels.
    assert!(painted > 200, "the buoys cover only {painted} pixels");

    // Near a buoy: within 12 pixels of a buoy-coloured pixel of either frame (the buoy, its
    // reflection, its shadow).
    let near = |x: u32, y: u32| {
        let (x0, y0, x1, y1) = (x.saturating_sub(12), y.saturating_sub(12), (x + 12).min(319), (y + 12).min(179));
        (y0..=y1)
            .any(|v| (x0..=x1).any(|u| buoy_coloured(first.get_pixel(u, v)) || buoy_coloured(later.get_pixel(u, v))))
    };
    let differing: Vec<(u32, u32)> =
        first.enumerate_pixels().filter(|&(x, y, p)| p != later.get_pixel(x, y)).map(|(x, y, _)| (x, y)).collect();
    assert!(differing.len() > 20, "the buoys moved, but only {} pixels changed", differing.len());
    let far = differing.iter().filter(|&&(x, y)| !near(x, y)).count();
    assert!(far * 20 <= differing.len(), "{far} of {} changed pixels are far from every buoy", differing.len());
}
