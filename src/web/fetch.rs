//! Files fetched over HTTP into a [`MemorySource`], by the paths the loaders ask for.

use std::path::{Path, PathBuf};
use std::rc::Rc;

use wasm_bindgen::{JsCast, JsValue};
use wasm_bindgen_futures::JsFuture;

use crate::source::{with_source, MemorySource};

/// How many rounds of "compile, fetch what it missed" before giving up: each round fetches at
/// least one new file, and a graph's files are named in chains (graph, include, scene, glTF,
/// buffer) only a few deep.
const MAX_ROUNDS: usize = 64;

/// Runs `step` with `source` answering reads, fetching the files it asked for and did not
/// find, until it asks for nothing new; returns its last result.
pub async fn until_complete<T>(source: &Rc<MemorySource>, base: &str, mut step: impl FnMut() -> T) -> T {
    let mut result = with_source(source.clone(), &mut step);
    for _ in 0..MAX_ROUNDS {
        let misses = source.take_misses();
        if misses.is_empty() {
            break;
        }
        fetch_all(source, base, &misses).await;
        result = with_source(source.clone(), &mut step);
    }
    result
}

/// Fetches every path (all requests in flight at once) into `source`; a failure is held as
/// the reason, naming the URL, so the loader's message names it.
pub async fn fetch_all(source: &MemorySource, base: &str, paths: &[PathBuf]) {
    let started: Vec<_> = paths.iter().map(|p| (p, start(base, p))).collect();
    for (path, request) in started {
        match finish(request).await {
            Ok(bytes) => source.insert(path, bytes),
            Err(why) => source.insert_missing(path, why),
        }
    }
}

/// The absolute URL of a path, resolved against the base URL.
pub fn url_of(base: &str, path: &Path) -> String {
    let rel = path.to_string_lossy().replace('\\', "/");
    web_sys::Url::new_with_base(&rel, base).map(|u| u.href()).unwrap_or(rel)
}

struct Started {
    url: String,
    response: Result<js_sys::Promise, String>,
}

fn start(base: &str, path: &Path) -> Started {
    let url = url_of(base, path);
    let response = (|| {
        let window = web_sys::window().ok_or("no window")?;
        let init = web_sys::RequestInit::new();
        // Reloads must see edits: never answered from the browser's cache.
        init.set_cache(web_sys::RequestCache::NoStore);
        Ok(window.fetch_with_str_and_init(&url, &init))
    })()
    .map_err(|e: &str| e.to_owned());
    Started { url, response }
}

async fn finish(started: Started) -> Result<Vec<u8>, String> {
    let url = &started.url;
    let response =
        JsFuture::from(started.response?).await.map_err(|e| format!("fetching {url} failed: {}", js_text(&e)))?;
    let response: web_sys::Response = response.dyn_into().map_err(|_| format!("fetching {url} gave no response"))?;
    if !response.ok() {
        return Err(format!("HTTP {} {} from {url}", response.status(), response.status_text()));
    }
    let buffer = response.array_buffer().map_err(|e| format!("reading {url} failed: {}", js_text(&e)))?;
    let buffer = JsFuture::from(buffer).await.map_err(|e| format!("reading {url} failed: {}", js_text(&e)))?;
    Ok(js_sys::Uint8Array::new(&buffer).to_vec())
}

/// A JavaScript value (an exception, usually) as text.
pub fn js_text(v: &JsValue) -> String {
    v.as_string()
        .or_else(|| v.dyn_ref::<js_sys::Error>().map(|e| String::from(e.message())))
        .unwrap_or_else(|| format!("{v:?}"))
}
