//! `TIDEGRAPH_SKIP_GPU_TESTS=1` turns on the `tidegraph_skip_gpu` cfg, under which every GPU
//! test is `#[ignore]`d with its reason, and `TIDEGRAPH_SKIP_BROWSER_TESTS=1` the
//! `tidegraph_skip_browser` cfg for the browser tests, so that cargo reports them as skipped
//! rather than passed.

fn main() {
    println!("cargo::rustc-check-cfg=cfg(tidegraph_skip_gpu)");
    println!("cargo::rustc-check-cfg=cfg(tidegraph_skip_browser)");
    println!("cargo::rerun-if-env-changed=TIDEGRAPH_SKIP_GPU_TESTS");
    println!("cargo::rerun-if-env-changed=TIDEGRAPH_SKIP_BROWSER_TESTS");
    println!("cargo::rerun-if-changed=build.rs");
    if std::env::var("TIDEGRAPH_SKIP_GPU_TESTS").as_deref() == Ok("1") {
        println!("cargo::rustc-cfg=tidegraph_skip_gpu");
    }
    if std::env::var("TIDEGRAPH_SKIP_BROWSER_TESTS").as_deref() == Ok("1") {
        println!("cargo::rustc-cfg=tidegraph_skip_browser");
    }
}
