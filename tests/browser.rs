//! The web viewer in a real browser: the library built for wasm32 (once per run), served on
//! the loopback address, loaded in headless Chromium on WebGPU. Every shipped graph's output
//! is read back in the page and compared with the native frame on lavapipe with FLIP; broken
//! input must show its located diagnostics in the page and the console.
//!
//! Needs `chromium` (or `TIDEGRAPH_CHROMIUM=path`), the `wasm32-unknown-unknown` target and
//! `wasm-bindgen-cli` of the lock file's version; without them the tests fail and say what
//! to install. `TIDEGRAPH_SKIP_BROWSER_TESTS=1` when building the tests reports them as ignored, with
//! that reason (`build.rs`), as `TIDEGRAPH_SKIP_GPU_TESTS=1` does for the GPU tests.

mod common;

use std::collections::HashMap;
use std::io::{BufRead, BufReader, Read, Write};
use std::net::{TcpListener, TcpStream};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::{Arc, Mutex, OnceLock};
use std::time::{Duration, Instant};

use image::RgbaImage;
use tidegraph::gpu::RenderOptions;

const SKIP_ENV: &str = "TIDEGRAPH_SKIP_BROWSER_TESTS";
/// Small: SwiftShader and lavapipe both render on the CPU.
const SIZE: (u32, u32) = (128, 72);
const TIME: f32 = 1.5;
/// Mean FLIP error allowed between Chromium's frame (SwiftShader) and lavapipe's. Two CPU
/// rasterizers differ at edges and in the last bit of filtering; a wrong pass, texture or
/// time shows as a mean well above this.
const MEAN_FLIP_THRESHOLD: f32 = 0.02;
/// The harbour's threshold. Its sun is an HDR disc spread through a four-level bloom pyramid,
/// which carries the rasterizers' edge differences at the disc and the pier into their
/// neighbourhood: measured 0.028, with no 16x9 region's mean difference above 4/255 and the
/// frame's mean within 0.6/255 per channel. Still far below a wrong frame (the check below
/// wants other graphs 0.08 apart).
const HARBOUR_MEAN_FLIP_THRESHOLD: f32 = 0.035;

fn threshold(graph: &str) -> f32 {
    if graph.ends_with("harbour.ron") {
        HARBOUR_MEAN_FLIP_THRESHOLD
    } else {
        MEAN_FLIP_THRESHOLD
    }
}
/// How long one page may take, from Chromium's start to the page's report.
const PAGE_TIMEOUT: Duration = Duration::from_secs(240);

// --- tools -------------------------------------------------------------------------------

fn chromium() -> PathBuf {
    if let Some(p) = std::env::var_os("TIDEGRAPH_CHROMIUM") {
        return PathBuf::from(p);
    }
    for name in ["chromium", "chromium-browser", "google-chrome"] {
        if let Some(dir) =
            std::env::var_os("PATH").and_then(|p| std::env::split_paths(&p).find(|d| d.join(name).is_file()))
        {
            return dir.join(name);
        }
    }
    panic!(
        "no Chromium for the browser tests: tools/prerequisites.sh installs it (or set TIDEGRAPH_CHROMIUM=path; \
         {SKIP_ENV}=1 skips them)"
    );
}

/// The wasm build and its bindings, made once per test run (`web/build.sh`, with its own
/// target folder so that it does not wait on the outer cargo's lock).
fn web_build() -> &'static Path {
    static BUILD: OnceLock<Result<PathBuf, String>> = OnceLock::new();
    let built = BUILD.get_or_init(|| {
        let repo = common::repo();
        let out = repo.join("target/wasm/pkg");
        let start = Instant::now();
        let result = Command::new("bash")
            .arg(repo.join("web/build.sh"))
            .arg(&out)
            .current_dir(&repo)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .output()
            .map_err(|e| format!("cannot run web/build.sh: {e}"))?;
        if !result.status.success() {
            return Err(format!(
                "web/build.sh failed ({}):\n{}{}",
                result.status,
                String::from_utf8_lossy(&result.stdout),
                String::from_utf8_lossy(&result.stderr)
            ));
        }
        eprintln!("wasm build and bindgen: {:.1} s", start.elapsed().as_secs_f64());
        Ok(out)
    });
    match built {
        Ok(p) => p,
        Err(e) => panic!("{e}"),
    }
}

// --- a loopback server -------------------------------------------------------------------

/// Serves the repository (and the wasm build under `/web/pkg/`, and `overlay` files before
/// either), and takes the pages' reports posted to `/__report/<id>`.
struct Server {
    port: u16,
    reports: Arc<Mutex<HashMap<String, String>>>,
    /// Pages waiting at `/__report/<id>/continue` are answered once their id is here.
    released: Arc<Mutex<Vec<String>>>,
}

fn server() -> &'static Server {
    static SERVER: OnceLock<Server> = OnceLock::new();
    SERVER.get_or_init(|| {
        let listener = TcpListener::bind("127.0.0.1:0").expect("bind a loopback port");
        let port = listener.local_addr().unwrap().port();
        let reports = Arc::new(Mutex::new(HashMap::new()));
        let released = Arc::new(Mutex::new(Vec::new()));
        let (root, pkg) = (common::repo(), web_build().to_path_buf());
        let (posted, go) = (reports.clone(), released.clone());
        std::thread::spawn(move || {
            for stream in listener.incoming().flatten() {
                let (root, pkg, posted, go) = (root.clone(), pkg.clone(), posted.clone(), go.clone());
                std::thread::spawn(move || {
                    let _ = answer(stream, &root, &pkg, &posted, &go);
                });
            }
        });
        Server { port, reports, released }
    })
}

/// Files the broken-input tests serve beside the repository's, by URL path.
fn overlay() -> &'static Mutex<HashMap<String, Vec<u8>>> {
    static OVERLAY: OnceLock<Mutex<HashMap<String, Vec<u8>>>> = OnceLock::new();
    OVERLAY.get_or_init(Default::default)
}

fn answer(
    mut stream: TcpStream,
    root: &Path,
    pkg: &Path,
    posted: &Mutex<HashMap<String, String>>,
    released: &Mutex<Vec<String>>,
) -> std::io::Result<()> {
    let mut reader = BufReader::new(stream.try_clone()?);
    let mut line = String::new();
    reader.read_line(&mut line)?;
    let mut parts = line.split_whitespace();
    let (method, target) = (parts.next().unwrap_or(""), parts.next().unwrap_or("/"));
    let mut length = 0;
    loop {
        let mut header = String::new();
        if reader.read_line(&mut header)? == 0 || header.trim().is_empty() {
            break;
        }
        if let Some((k, v)) = header.split_once(':') {
            if k.eq_ignore_ascii_case("content-length") {
                length = v.trim().parse().unwrap_or(0);
            }
        }
    }
    let path = target.split('?').next().unwrap_or("/").trim_start_matches('/').to_owned();
    if method == "POST" {
        let mut body = vec![0; length];
        reader.read_exact(&mut body)?;
        let id = path.strip_prefix("__report/").unwrap_or(&path).to_owned();
        posted.lock().unwrap().insert(id, String::from_utf8_lossy(&body).into_owned());
        return stream.write_all(b"HTTP/1.1 204 No Content\r\nConnection: close\r\n\r\n");
    }
    if let Some(id) = path.strip_prefix("__report/").and_then(|p| p.strip_suffix("/continue")) {
        let start = Instant::now();
        while !released.lock().unwrap().iter().any(|r| r == id) && start.elapsed() < PAGE_TIMEOUT {
            std::thread::sleep(Duration::from_millis(20));
        }
        return stream.write_all(b"HTTP/1.1 200 OK\r\nContent-Length: 0\r\nConnection: close\r\n\r\n");
    }
    let served = if path.split('/').any(|c| c == "..") {
        None
    } else if let Some(bytes) = overlay().lock().unwrap().get(&path) {
        Some(bytes.clone())
    } else if let Some(rest) = path.strip_prefix("web/pkg/") {
        std::fs::read(pkg.join(rest)).ok()
    } else {
        let file = if path.is_empty() || path.ends_with('/') { format!("{path}index.html") } else { path.clone() };
        std::fs::read(root.join(file)).ok()
    };
    match served {
        Some(body) => {
            let kind = match Path::new(&path).extension().and_then(|e| e.to_str()) {
                Some("wasm") => "application/wasm",
                Some("js") => "text/javascript",
                Some("png") => "image/png",
                Some("jpg" | "jpeg") => "image/jpeg",
                Some("bin" | "glb") => "application/octet-stream",
                _ if path.is_empty() || path.ends_with('/') || path.ends_with(".html") => "text/html",
                _ => "text/plain; charset=utf-8",
            };
            let head = format!(
                "HTTP/1.1 200 OK\r\nContent-Type: {kind}\r\nContent-Length: {}\r\nConnection: close\r\n\r\n",
                body.len()
            );
            stream.write_all(head.as_bytes())?;
            stream.write_all(&body)
        }
        None => stream.write_all(b"HTTP/1.1 404 Not Found\r\nContent-Length: 0\r\nConnection: close\r\n\r\n"),
    }
}

// --- pages -------------------------------------------------------------------------------

/// What a page reported (see web/main.js).
#[derive(Debug)]
struct Report {
    json: serde_json::Value,
}

impl Report {
    fn text(&self, key: &str) -> &str {
        self.json[key].as_str().unwrap_or("")
    }
    fn ok(&self) -> bool {
        self.json["ok"].as_bool() == Some(true)
    }
    /// The console's lines at a level.
    fn console(&self, level: &str) -> Vec<&str> {
        let lines = self.json["console"].as_array().map(Vec::as_slice).unwrap_or(&[]);
        lines.iter().filter(|l| l["level"] == level).filter_map(|l| l["text"].as_str()).collect()
    }
    fn image(&self) -> RgbaImage {
        let (w, h) = (self.json["width"].as_u64().unwrap() as u32, self.json["height"].as_u64().unwrap() as u32);
        let bytes = base64::decode(self.text("rgba")).expect("the page's pixels are base64");
        RgbaImage::from_raw(w, h, bytes).expect("the page's pixels fill its size")
    }
}

/// Loads the viewer with `query` in headless Chromium and waits for its report. Pages run one
/// at a time: the machine's cores are shared with the native renders.
fn run_page(query: &str) -> Report {
    run_page_then(query, None).0
}

/// [`run_page`]; with `edit`, the page (given `then=reload`) waits after its report until
/// `edit` has run, reloads, and reports again.
fn run_page_then(query: &str, edit: Option<&dyn Fn()>) -> (Report, Option<Report>) {
    static ONE_AT_A_TIME: Mutex<()> = Mutex::new(());
    static NEXT: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let chromium = chromium();
    let server = server();
    let _turn = ONE_AT_A_TIME.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
    let id = NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed).to_string();
    let url = format!("http://127.0.0.1:{}/web/index.html?{query}&report=/__report/{id}", server.port);
    let profile = tempfile::tempdir().unwrap();
    let log = tempfile::NamedTempFile::new().unwrap();
    let start = Instant::now();
    let mut child = Command::new(&chromium)
        .args(["--headless=new", "--no-sandbox", "--enable-unsafe-webgpu", "--no-first-run", "--disable-extensions"])
        .arg(format!("--user-data-dir={}", profile.path().display()))
        .arg(&url)
        .stdout(Stdio::null())
        .stderr(log.reopen().unwrap())
        .spawn()
        .unwrap_or_else(|e| panic!("cannot start {}: {e}", chromium.display()));
    let wait = |key: &str, child: &mut std::process::Child| loop {
        if let Some(b) = server.reports.lock().unwrap().remove(key) {
            break Some(b);
        }
        if start.elapsed() > PAGE_TIMEOUT || child.try_wait().ok().flatten().is_some() {
            break None;
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    let mut bodies = vec![wait(&id, &mut child)];
    if let (Some(edit), Some(Some(_))) = (edit, bodies.first()) {
        edit();
        server.released.lock().unwrap().push(id.clone());
        bodies.push(wait(&format!("{id}/after"), &mut child));
    }
    let _ = child.kill();
    let _ = child.wait();
    if bodies.iter().any(Option::is_none) {
        let mut stderr = String::new();
        let _ = std::fs::File::open(log.path()).and_then(|mut f| f.read_to_string(&mut stderr));
        let tail: Vec<&str> = stderr.lines().rev().take(30).collect();
        panic!(
            "{url}: no report from the page within {:.0} s; Chromium's last lines:\n{}",
            start.elapsed().as_secs_f64(),
            tail.into_iter().rev().collect::<Vec<_>>().join("\n")
        );
    }
    eprintln!("{query}: page reported in {:.1} s", start.elapsed().as_secs_f64());
    let mut reports = bodies.into_iter().flatten().map(|body| Report {
        json: serde_json::from_str(&body).unwrap_or_else(|e| panic!("{url}: the report is not JSON ({e}): {body}")),
    });
    (reports.next().unwrap(), reports.next())
}

/// Mean FLIP error between two images of one size.
fn mean_flip(expected: &RgbaImage, actual: &RgbaImage) -> f32 {
    let (w, h) = expected.dimensions();
    let to_flip = |i: &RgbaImage| {
        let rgb = image::DynamicImage::ImageRgba8(i.clone()).to_rgb8();
        nv_flip::FlipImageRgb8::with_data(w, h, rgb.as_raw())
    };
    let error = nv_flip::flip(to_flip(expected), to_flip(actual), nv_flip::DEFAULT_PIXELS_PER_DEGREE);
    nv_flip::FlipPool::from_image(&error).mean()
}

fn shipped_graphs() -> Vec<String> {
    let mut graphs: Vec<String> = std::fs::read_dir(common::repo().join("graphs"))
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.file_name().to_string_lossy().into_owned()))
        .filter(|n| n.ends_with(".ron"))
        .map(|n| format!("graphs/{n}"))
        .collect();
    graphs.sort();
    graphs
}

// --- the tests ---------------------------------------------------------------------------

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
fn the_flip_comparison_can_fail() {
    // The threshold must separate a right frame from a wrong one: a frame against the same
    // frame half a second later (the water moves, the temporal graph's jitter too) is not
    // enough, but a frame against another graph's is far above.
    let ctx = gpu_or_skip!();
    let native = |graph: &str| {
        let compiled = common::compile(&common::repo().join(graph), None);
        common::render_with(ctx, compiled, SIZE, TIME, RenderOptions::for_adapter(&ctx.info)).1
    };
    let (water, mirror) = (native("graphs/water.ron"), native("graphs/mirror_floor.ron"));
    let mean = mean_flip(&water, &mirror);
    assert!(mean > 4.0 * MEAN_FLIP_THRESHOLD, "two different graphs differ by a mean FLIP of only {mean}");
    assert_eq!(mean_flip(&water, &water), 0.0);
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
#[cfg_attr(tidegraph_skip_browser, ignore = "TIDEGRAPH_SKIP_BROWSER_TESTS=1: browser test skipped")]
fn every_shipped_graph_renders_in_chromium_as_on_lavapipe() {
    let ctx = gpu_or_skip!();
    let graphs = shipped_graphs();
    assert!(graphs.iter().any(|g| g == "graphs/water.ron"), "graphs/ lists {graphs:?}");
    let mut failures = Vec::new();
    let dir = common::repo().join("target/browser");
    std::fs::create_dir_all(&dir).unwrap();
    for graph in &graphs {
        let report = run_page(&format!("graph={graph}&size={}x{}&time={TIME}", SIZE.0, SIZE.1));
        let name = Path::new(graph).file_stem().unwrap().to_string_lossy().into_owned();
        if !report.ok() {
            failures.push(format!(
                "{graph}: the page failed: {}{}\n{:?}",
                report.text("fatal"),
                report.text("diagnostics"),
                report.json["gpu_errors"]
            ));
            continue;
        }
        assert!(report.text("adapter").contains("BrowserWebGpu"), "{graph}: adapter {}", report.text("adapter"));
        let web = report.image();
        let compiled = common::compile(&common::repo().join(graph), None);
        let options = RenderOptions { reuse: false, inspectable: true, ..RenderOptions::for_adapter(&ctx.info) };
        let (_, native) = common::render_with(ctx, compiled, SIZE, TIME, options);
        let mean = mean_flip(&native, &web);
        eprintln!("{graph}: mean FLIP {mean:.4} between Chromium ({}) and {}", report.text("adapter"), ctx.describe());
        web.save(dir.join(format!("{name}-web.png"))).unwrap();
        native.save(dir.join(format!("{name}-native.png"))).unwrap();
        if mean > threshold(graph) {
            failures.push(format!(
                "{graph}: mean FLIP {mean:.4} above {}; see {name}-web.png and {name}-native.png in {}",
                threshold(graph),
                dir.display()
            ));
        }
    }
    assert!(failures.is_empty(), "graphs that do not render in the browser as natively:\n{}", failures.join("\n"));
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
#[cfg_attr(tidegraph_skip_browser, ignore = "TIDEGRAPH_SKIP_BROWSER_TESTS=1: browser test skipped")]
fn a_missing_graph_url_is_named_in_the_page_and_the_console() {
    let report = run_page("graph=graphs/no_such_graph.ron&size=32x32");
    assert!(!report.ok());
    let url = format!("http://127.0.0.1:{}/graphs/no_such_graph.ron", server().port);
    let shown = report.text("diagnostics");
    // The path as the graph's files name it, the native code for a missing file, the URL and
    // the server's answer.
    for part in ["graphs/no_such_graph.ron:1:1: error[E0500]", "HTTP 404", url.as_str()] {
        assert!(shown.contains(part), "the page shows {shown:?}, without {part:?}");
        assert!(
            report.console("error").iter().any(|l| l.contains(part)),
            "the console lacks {part:?}: {:?}",
            report.json["console"]
        );
    }
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
#[cfg_attr(tidegraph_skip_browser, ignore = "TIDEGRAPH_SKIP_BROWSER_TESTS=1: browser test skipped")]
fn a_wgsl_error_is_shown_located_in_the_page_and_the_console() {
    // mirror_floor.ron with its floor shader swapped for a copy with a misspelt type on a
    // known line.
    let repo = common::repo();
    let graph = std::fs::read_to_string(repo.join("graphs/mirror_floor.ron")).unwrap();
    let shader_name = "mirror.wgsl";
    assert!(graph.contains(shader_name), "mirror_floor.ron no longer uses {shader_name}");
    let shader = std::fs::read_to_string(repo.join("shaders").join(shader_name)).unwrap();
    let line = shader.lines().position(|l| l.contains("<f32>")).expect("an <f32> in the shader") + 1;
    let broken: String = shader
        .lines()
        .enumerate()
        .map(|(i, l)| if i + 1 == line { l.replacen("<f32>", "<f23>", 1) } else { l.to_owned() } + "\n")
        .collect();
    let path = "shaders/browser_wgsl_error.wgsl";
    // What the native loader says about the same text, at the same path.
    let native = tidegraph::shader::ShaderInfo::from_source(tidegraph::diag::Source::new(path, broken.clone()))
        .expect_err("the broken shader is refused natively")
        .to_string();
    {
        let mut files = overlay().lock().unwrap();
        files.insert(
            "graphs/browser_wgsl_error.ron".into(),
            graph.replace(shader_name, "browser_wgsl_error.wgsl").into_bytes(),
        );
        files.insert(path.into(), broken.into_bytes());
    }
    let report = run_page("graph=graphs/browser_wgsl_error.ron&size=32x32");
    assert!(!report.ok());
    let shown = report.text("diagnostics");
    let at = format!("{path}:{line}:");
    assert!(shown.contains(&at), "the page shows {shown:?}, not located at {at}");
    assert!(shown.contains("error[E"), "no error code in {shown:?}");
    assert!(shown.contains("f23"), "the source line is not shown: {shown:?}");
    assert!(shown.contains(native.trim()), "the page shows {shown:?}, not the native diagnostics {native:?}");
    assert!(
        report.console("error").iter().any(|l| l.contains(&at)),
        "the console lacks {at}: {:?}",
        report.json["console"]
    );
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
#[cfg_attr(tidegraph_skip_browser, ignore = "TIDEGRAPH_SKIP_BROWSER_TESTS=1: browser test skipped")]
fn an_error_in_an_imported_module_is_shown_at_the_modules_line() {
    // mirror_floor.ron's floor shader importing a copy of its vertex stage module with a
    // misspelt type: the page fetches the module and locates the error in it.
    let repo = common::repo();
    let graph = std::fs::read_to_string(repo.join("graphs/mirror_floor.ron")).unwrap();
    let shader = std::fs::read_to_string(repo.join("shaders/mirror.wgsl")).unwrap();
    let module = std::fs::read_to_string(repo.join("shaders/modules/projected.wgsl")).unwrap();
    let import = "#import \"modules/projected.wgsl\"";
    assert!(shader.contains(import), "mirror.wgsl no longer imports its vertex stage");
    let line = module.lines().position(|l| l.contains("vec4f")).expect("a vec4f in the module") + 1;
    let broken: String = module
        .lines()
        .enumerate()
        .map(|(i, l)| if i + 1 == line { l.replacen("vec4f", "vec4g", 1) } else { l.to_owned() } + "\n")
        .collect();
    let path = "shaders/modules/browser_module_error.wgsl";
    {
        let mut files = overlay().lock().unwrap();
        files.insert(
            "graphs/browser_module_error.ron".into(),
            graph.replace("mirror.wgsl", "browser_module_error.wgsl").into_bytes(),
        );
        files.insert(
            "shaders/browser_module_error.wgsl".into(),
            shader.replace(import, "#import \"modules/browser_module_error.wgsl\"").into_bytes(),
        );
        files.insert(path.into(), broken.into_bytes());
    }
    let report = run_page("graph=graphs/browser_module_error.ron&size=32x32");
    assert!(!report.ok());
    let shown = report.text("diagnostics");
    let at = format!("{path}:{line}:");
    assert!(shown.contains(&at), "the page shows {shown:?}, not located at {at}");
    assert!(shown.contains("vec4g") && shown.contains("imported by"), "{shown:?}");
}

#[test]
#[cfg_attr(tidegraph_skip_gpu, ignore = "TIDEGRAPH_SKIP_GPU_TESTS=1: GPU test skipped")]
#[cfg_attr(tidegraph_skip_browser, ignore = "TIDEGRAPH_SKIP_BROWSER_TESTS=1: browser test skipped")]
fn a_broken_reload_keeps_the_last_good_frame_and_shows_why() {
    let repo = common::repo();
    let graph = std::fs::read_to_string(repo.join("graphs/mirror_floor.ron")).unwrap();
    let shader = std::fs::read_to_string(repo.join("shaders/mirror.wgsl")).unwrap();
    let path = "shaders/browser_reload.wgsl";
    {
        let mut files = overlay().lock().unwrap();
        files.insert(
            "graphs/browser_reload.ron".into(),
            graph.replace("mirror.wgsl", "browser_reload.wgsl").into_bytes(),
        );
        files.insert(path.into(), shader.clone().into_bytes());
    }
    // The edit: a stray token after the file's first line.
    let edit = || {
        let broken = shader.replacen('\n', "\n@@@\n", 1);
        overlay().lock().unwrap().insert(path.into(), broken.into_bytes());
    };
    let (before, after) = run_page_then(
        &format!("graph=graphs/browser_reload.ron&size={}x{}&time={TIME}&then=reload", SIZE.0, SIZE.1),
        Some(&edit),
    );
    let after = after.expect("a report after the reload");
    assert!(before.ok(), "the first load failed: {}", before.text("diagnostics"));
    assert!(!after.ok(), "the broken reload was swapped in");
    let shown = after.text("diagnostics");
    assert!(shown.contains(&format!("{path}:2:")), "the page shows {shown:?}, not the error at line 2");
    assert!(after.console("error").iter().any(|l| l.contains(&format!("{path}:2:"))), "the console lacks it");
    // The clock is paused: the last good state draws the same frame, pixel for pixel.
    assert!(before.image() == after.image(), "the frame after the failed reload differs from the last good one");
}
