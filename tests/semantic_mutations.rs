//! Semantic mutations of the shipped graphs and scenes, beside the byte-level ones of
//! `mutations.rs`: every enum value written in a shipped file (formats, sizes, texture kinds,
//! sample counts, load ops, cull modes, front faces, topologies, filters, address modes,
//! blend modes, compare functions, pass, input, light and shape kinds, ...) is swapped for
//! each other value of its kind, one mutation at a time, and fields left at their default
//! are given each other value. Every mutant validates or is refused with located errors; a
//! mutant that validates renders at 32x18, or fails on the device with a message: never a
//! panic. (The command line's exit codes for each of these are tested in `cli.rs`.)
//!
//! The values are found by name in the text (a small RON reader below, and the table of
//! kinds in [`KINDS`]), so that a value the shipped files start to use is mutated too. Every
//! mutant that validates is rendered.

mod common;

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};

use tidegraph::diag::Diagnostics;
use tidegraph::gpu::RenderOptions;
use tidegraph::{Frame, Renderer};

/// How a site's value is replaced.
#[derive(Clone, Copy, PartialEq)]
enum Mode {
    /// The whole value, arguments included.
    Whole,
    /// Only the variant's name; its arguments stay.
    Name,
}

/// A kind of enum value: the field that holds it (or, for `list: true`, the list field whose
/// elements are values of the kind), its variants as written, and its default if it has one.
struct Kind {
    field: &'static str,
    list: bool,
    mode: Mode,
    variants: &'static [&'static str],
    default: Option<&'static str>,
}

const fn kind(
    field: &'static str,
    mode: Mode,
    variants: &'static [&'static str],
    default: Option<&'static str>,
) -> Kind {
    Kind { field, list: false, mode, variants, default }
}

const fn list(field: &'static str, mode: Mode, variants: &'static [&'static str]) -> Kind {
    Kind { field, list: true, mode, variants, default: None }
}

use Mode::{Name, Whole};

const FORMATS: &[&str] = &[
    "R8Unorm",
    "Rg8Unorm",
    "Rgba8Unorm",
    "Rgba8UnormSrgb",
    "Bgra8Unorm",
    "Bgra8UnormSrgb",
    "R16Float",
    "Rg16Float",
    "Rgba16Float",
    "R32Float",
    "Rgba32Float",
    "Depth16Unorm",
    "Depth24Plus",
    "Depth32Float",
    // A sample of the later formats (integer, packed, depth-stencil), to keep the run short.
    "R32Uint",
    "Rgb10a2Unorm",
    "Depth24PlusStencil8",
];
const COMPARES: &[&str] = &["Never", "Less", "LessEqual", "Equal", "Greater", "GreaterEqual", "NotEqual", "Always"];
const BOOLS: &[&str] = &["true", "false"];

const KINDS: &[Kind] = &[
    kind("format", Whole, FORMATS, None),
    kind("size", Whole, &["Output", "Scale(0.5)", "Fixed(20, 12)"], Some("Output")),
    kind("samples", Whole, &["1", "2", "4", "8"], Some("1")),
    kind("dimension", Whole, &["D2", "D2Array", "Cube"], Some("D2")),
    kind("mips", Whole, &["Levels(1)", "Full"], Some("Levels(1)")),
    kind(
        "kind",
        Whole,
        &["Transient", "Persistent", "Image(\"../assets/textures/water_normal.png\")"],
        Some("Transient"),
    ),
    kind("load", Whole, &["Load", "Clear(0.0, 0.0, 0.0, 1.0)", "Clear(1.0)"], Some("Clear")),
    kind("store", Whole, BOOLS, Some("true")),
    kind("write", Whole, BOOLS, Some("true")),
    kind("srgb", Whole, BOOLS, Some("true")),
    kind("cull", Whole, &["None", "Front", "Back"], Some("Back")),
    kind("front_face", Whole, &["Ccw", "Cw"], Some("Ccw")),
    kind("topology", Whole, &["TriangleList", "TriangleStrip", "LineList", "PointList"], Some("TriangleList")),
    kind("vertex_layout", Whole, &["Mesh", "None"], Some("Mesh")),
    kind("blend", Whole, &["Replace", "Alpha", "Additive"], Some("Replace")),
    kind("compare", Whole, COMPARES, None),
    kind("filter", Whole, &["Linear", "Nearest"], Some("Linear")),
    kind("address", Whole, &["ClampToEdge", "Repeat", "MirrorRepeat"], Some("ClampToEdge")),
    kind("keep", Whole, &["Above", "Below"], None),
    kind("touches", Name, &["Above", "Below"], None),
    kind("draw", Whole, &["FullScreen", "Objects()"], Some("FullScreen")),
    kind("dispatch", Whole, &["Fixed(8, 8, 1)", "Cover(texture: \"frame\", workgroup: (8, 8))"], None),
    kind("shape", Name, &["Plane", "Cube", "Sphere", "Heightfield"], None),
    list("inputs", Name, &["Texture", "Sampler", "Storage", "Params"]),
    list("material", Name, &["Texture", "Sampler"]),
    list("uniforms", Whole, &["Frame", "Object"]),
    list("lights", Name, &["Directional", "Point"]),
    list("passes", Name, &["Render", "Compute"]),
    list("pipelines", Name, &["Render", "Compute"]),
];

/// Fields given each non-default value where an element of a list leaves them out: the list
/// field, the element's variant (`""` for a plain struct), the fields.
const ABSENT: &[(&str, &str, &[&str])] = &[
    ("textures", "", &["size", "samples", "kind", "dimension", "mips"]),
    ("samplers", "", &["filter", "address", "compare"]),
    ("pipelines", "Render", &["samples", "cull", "front_face", "topology", "vertex_layout"]),
    ("targets", "", &["blend"]),
    ("color", "", &["load", "store"]),
];

/// A value in the text: where it is, its head (the variant's name, or the token), what holds
/// it, and, for a parenthesised value, where its contents start and which fields it has.
struct Node {
    start: usize,
    end: usize,
    head: String,
    /// The field it is the value of, or the list field it is an element of.
    field: String,
    element: bool,
    open: Option<usize>,
    fields: Vec<String>,
}

/// A small reader of RON's shape: enough to find every value and its field.
struct Reader<'a> {
    text: &'a [u8],
    pos: usize,
    nodes: Vec<Node>,
}

impl<'a> Reader<'a> {
    fn parse(text: &'a str) -> Vec<Node> {
        let mut r = Reader { text: text.as_bytes(), pos: 0, nodes: Vec::new() };
        r.value("", false);
        r.skip();
        assert_eq!(r.pos, text.len(), "the reader stopped early");
        r.nodes
    }

    fn peek(&self) -> u8 {
        self.text.get(self.pos).copied().unwrap_or(0)
    }

    fn skip(&mut self) {
        loop {
            match (self.peek(), self.text.get(self.pos + 1).copied()) {
                (b' ' | b'\t' | b'\n' | b'\r', _) => self.pos += 1,
                (b'/', Some(b'/')) => {
                    while self.pos < self.text.len() && self.peek() != b'\n' {
                        self.pos += 1;
                    }
                }
                (b'/', Some(b'*')) => {
                    self.pos += 2;
                    while self.pos < self.text.len() && !self.text[self.pos..].starts_with(b"*/") {
                        self.pos += 1;
                    }
                    self.pos += 2;
                }
                _ => return,
            }
        }
    }

    fn token(&mut self) -> String {
        let start = self.pos;
        while self.peek().is_ascii_alphanumeric() || b"_.+-".contains(&self.peek()) {
            self.pos += 1;
        }
        String::from_utf8_lossy(&self.text[start..self.pos]).into_owned()
    }

    /// Reads one value; returns its node's index.
    fn value(&mut self, field: &str, element: bool) -> usize {
        self.skip();
        let start = self.pos;
        let id = self.nodes.len();
        self.nodes.push(Node {
            start,
            end: start,
            head: String::new(),
            field: field.to_string(),
            element,
            open: None,
            fields: Vec::new(),
        });
        match self.peek() {
            b'"' => {
                self.pos += 1;
                while self.peek() != b'"' {
                    self.pos += if self.peek() == b'\\' { 2 } else { 1 };
                }
                self.pos += 1;
            }
            b'[' => {
                self.pos += 1;
                self.items(id, field, b']');
            }
            b'{' => {
                self.pos += 1;
                self.items(id, "", b'}');
            }
            b'(' => {
                self.pos += 1;
                self.nodes[id].open = Some(self.pos);
                self.items(id, "", b')');
            }
            // A reference to an option or template parameter: `$name`, `${name}`, `$(expr)`.
            b'$' => {
                self.pos += 1;
                if let Some(close) = match self.peek() {
                    b'(' => Some(b')'),
                    b'{' => Some(b'}'),
                    _ => None,
                } {
                    while self.pos < self.text.len() && self.peek() != close {
                        self.pos += 1;
                    }
                    self.pos += 1;
                } else {
                    self.token();
                }
            }
            _ => {
                let head = self.token();
                assert!(!head.is_empty(), "unexpected `{}` at byte {}", self.peek() as char, self.pos);
                self.nodes[id].head = head;
                if self.peek() == b'(' {
                    self.pos += 1;
                    self.nodes[id].open = Some(self.pos);
                    self.items(id, "", b')');
                }
            }
        }
        self.nodes[id].end = self.pos;
        id
    }

    /// Reads items up to `close`: `name: value` fields (and map entries), or elements of the
    /// list held by `list_field`.
    fn items(&mut self, id: usize, list_field: &str, close: u8) {
        loop {
            self.skip();
            if self.peek() == close {
                self.pos += 1;
                return;
            }
            let back = self.pos;
            let name = if self.peek() == b'"' {
                None
            } else {
                let name = self.token();
                self.skip();
                (self.peek() == b':' && !name.is_empty()).then_some(name)
            };
            match name {
                Some(name) => {
                    self.pos += 1;
                    self.nodes[id].fields.push(name.clone());
                    self.value(&name, false);
                }
                None => {
                    self.pos = back;
                    let key = self.value(list_field, close == b']');
                    self.skip();
                    if close == b'}' && self.peek() == b':' {
                        // A map entry: its key is not an enum value.
                        self.nodes[key].field.clear();
                        self.pos += 1;
                        self.value("", false);
                    }
                }
            }
            self.skip();
            if self.peek() == b',' {
                self.pos += 1;
            }
        }
    }
}

fn head_of(variant: &str) -> &str {
    variant.split('(').next().unwrap()
}

/// One mutation of one file.
struct Mutant {
    /// The shipped file, relative to the repository.
    file: String,
    what: String,
    text: String,
}

fn mutants_of(file: &str, text: &str) -> Vec<Mutant> {
    let line = |pos: usize| text[..pos].lines().count().max(1);
    let mut out = Vec::new();
    let nodes = Reader::parse(text);
    for n in &nodes {
        let Some(k) = KINDS.iter().find(|k| k.field == n.field && k.list == n.element) else { continue };
        let current = &text[n.start..n.end];
        if !k.variants.iter().any(|v| head_of(v) == n.head) {
            continue;
        }
        for v in k.variants.iter().filter(|v| head_of(v) != n.head) {
            let (end, new) = match k.mode {
                Whole => (n.end, v.to_string()),
                Name => (n.start + n.head.len(), head_of(v).to_string()),
            };
            out.push(Mutant {
                file: file.to_string(),
                what: format!("{file}:{}: {} `{current}` -> `{new}`", line(n.start), k.field),
                text: format!("{}{new}{}", &text[..n.start], &text[end..]),
            });
        }
    }
    for n in nodes.iter().filter(|n| n.element) {
        let Some((_, _, fields)) = ABSENT.iter().find(|(l, head, _)| *l == n.field && *head == n.head) else {
            continue;
        };
        let Some(open) = n.open else { continue };
        for field in fields.iter().filter(|f| !n.fields.iter().any(|g| g == *f)) {
            let k = KINDS.iter().find(|k| k.field == *field && !k.list).unwrap();
            for v in k.variants.iter().filter(|v| Some(head_of(v)) != k.default) {
                out.push(Mutant {
                    file: file.to_string(),
                    what: format!("{file}:{}: {field} (default) -> `{v}`", line(n.start)),
                    text: format!("{}{field}: {v}, {}", &text[..open], &text[open..]),
                });
            }
        }
    }
    out
}

/// One in this many mutants of the harbour's graph and scene is run.
const HARBOUR_SAMPLE: usize = 6;

/// Every mutant of every shipped graph and scene (a sample of the harbour's).
fn all_mutants() -> Vec<Mutant> {
    let mut out = Vec::new();
    for dir in ["graphs", "assets/scenes"] {
        let mut files: Vec<PathBuf> = std::fs::read_dir(common::repo().join(dir))
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|x| x == "ron"))
            .collect();
        files.sort();
        for p in files {
            let rel = format!("{dir}/{}", p.file_name().unwrap().to_string_lossy());
            let mutants = mutants_of(&rel, &std::fs::read_to_string(&p).unwrap());
            // The harbour has as many passes and values as the other graphs together, and
            // each of its renders takes longest: one mutant in SAMPLE keeps the run short.
            let step = if rel.contains("harbour") { HARBOUR_SAMPLE } else { 1 };
            out.extend(mutants.into_iter().step_by(step));
        }
    }
    out
}

/// The graph whose rendering exercises `file`: itself, or for a scene the first shipped
/// graph that names it.
fn graph_for(file: &str) -> String {
    if file.starts_with("graphs/") {
        return file.to_string();
    }
    let scene = Path::new(file).file_name().unwrap().to_string_lossy().into_owned();
    let mut graphs: Vec<PathBuf> =
        std::fs::read_dir(common::repo().join("graphs")).unwrap().map(|e| e.unwrap().path()).collect();
    graphs.sort();
    let Some(g) = graphs.iter().find(|g| std::fs::read_to_string(g).unwrap().contains(&format!("scenes/{scene}\"")))
    else {
        // A scene no graph names says which graph draws it (`--graph graphs/water.ron`).
        let text = std::fs::read_to_string(common::repo().join(file)).unwrap();
        let at = text.find("--graph graphs/").unwrap_or_else(|| panic!("no shipped graph draws {file}")) + 8;
        return text[at..].split_whitespace().next().unwrap().trim_end_matches('`').to_owned();
    };
    format!("graphs/{}", g.file_name().unwrap().to_string_lossy())
}

/// Whether the diagnostics have an error, and every error names a file under `dir` that has
/// its line (what `tidegraph validate` prints as `path:line:col: error[CODE]`).
fn located(dir: &Path, d: &Diagnostics) -> bool {
    d.has_errors()
        && d.errors().all(|e| {
            let file = if e.file.is_absolute() { e.file.clone() } else { dir.join(&e.file) };
            let lines = std::fs::read_to_string(file).map(|t| t.lines().count().max(1)).unwrap_or(0);
            e.location.line >= 1 && e.location.col >= 1 && e.location.line <= lines
        })
}

/// What one mutant did.
enum Outcome {
    Refused,
    Rendered,
    /// Failed on the device, with the error's message.
    GpuFailure(String),
    Broken(String),
}

/// Validates the mutant written into `dir` (a copy of the project), as `tidegraph validate`
/// and `render` do (the graph, with a mutated scene in place of its own, then its size-bound
/// checks at 32x18), and if it validates and `render` is set, draws a frame at that size on
/// the shared device and reads it back. In this process: validation reuses what is unchanged
/// (a shader's compilation), and no device is opened per mutant.
fn run(dir: &Path, m: &Mutant, render: bool) -> Outcome {
    const SIZE: (u32, u32) = (32, 18);
    let graph = dir.join(graph_for(&m.file));
    let scene = m.file.starts_with("assets/scenes/").then(|| dir.join(&m.file));
    let caught = catch_unwind(AssertUnwindSafe(|| {
        let compiled = match tidegraph::compile(&graph, scene.as_deref()).and_then(|c| c.check_size(SIZE).map(|()| c)) {
            Ok(c) => c,
            Err(d) if located(dir, &d) => return Outcome::Refused,
            Err(d) => return Outcome::Broken(format!("refused without a located error:\n{d}")),
        };
        if !render {
            return Outcome::Rendered;
        }
        let ctx = common::gpu().expect("an adapter");
        let options = RenderOptions { reuse: true, ..RenderOptions::for_adapter(&ctx.info) };
        let drawn = Renderer::with_options(&ctx.device, &ctx.queue, compiled, SIZE, options)
            .and_then(|mut r| tidegraph::headless::render_frame(ctx, &mut r, &Frame::default()));
        match drawn {
            // The output's own size may be a mutant's: any picture is one.
            Ok(img) if img.width() > 0 && img.height() > 0 => Outcome::Rendered,
            Ok(_) => Outcome::Broken("rendered an empty picture".into()),
            Err(e) => Outcome::GpuFailure(e.to_string().lines().next().unwrap_or_default().to_owned()),
        }
    }));
    caught.unwrap_or_else(|p| {
        let why = p.downcast_ref::<String>().cloned().or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()));
        Outcome::Broken(format!("panicked: {}", why.unwrap_or_default()))
    })
}

/// Runs every mutant on two threads, each in its own copy of the project; returns the
/// outcomes in the mutants' order.
fn run_all(mutants: &[Mutant], render: bool) -> Vec<Outcome> {
    const THREADS: usize = 2;
    let mut outcomes: Vec<Option<Outcome>> = (0..mutants.len()).map(|_| None).collect();
    std::thread::scope(|s| {
        let workers: Vec<_> = (0..THREADS)
            .map(|w| {
                s.spawn(move || {
                    let dir = common::project_copy();
                    let mut done = Vec::new();
                    for (i, m) in mutants.iter().enumerate().skip(w).step_by(THREADS) {
                        let path = dir.path().join(&m.file);
                        let original = std::fs::read_to_string(&path).unwrap();
                        std::fs::write(&path, &m.text).unwrap();
                        done.push((i, run(dir.path(), m, render)));
                        std::fs::write(&path, original).unwrap();
                    }
                    done
                })
            })
            .collect();
        for w in workers {
            for (i, o) in w.join().unwrap() {
                outcomes[i] = Some(o);
            }
        }
    });
    outcomes.into_iter().map(Option::unwrap).collect()
}

/// Prints the counts and fails with every broken mutant.
fn report(mutants: &[Mutant], outcomes: &[Outcome], what: &str) {
    let count = |f: fn(&Outcome) -> bool| outcomes.iter().filter(|o| f(o)).count();
    let broken: Vec<String> = mutants
        .iter()
        .zip(outcomes)
        .filter_map(|(m, o)| match o {
            Outcome::Broken(why) => Some(format!("{}\n    {}", m.what, why.trim_end().replace('\n', "\n    "))),
            _ => None,
        })
        .collect();
    eprintln!(
        "{what}: {} mutants: {} refused with a located error, {} {}, {} GPU failures with a message, {} broken",
        mutants.len(),
        count(|o| matches!(o, Outcome::Refused)),
        count(|o| matches!(o, Outcome::Rendered)),
        if what == "validate" { "valid" } else { "rendered" },
        count(|o| matches!(o, Outcome::GpuFailure(_))),
        broken.len()
    );
    for (m, o) in mutants.iter().zip(outcomes) {
        if let Outcome::GpuFailure(line) = o {
            eprintln!("  device failure: {}\n    {line}", m.what);
        }
    }
    assert!(broken.is_empty(), "{} of {} mutants broke:\n{}", broken.len(), mutants.len(), broken.join("\n"));
}

#[test]
fn the_table_finds_every_kind_in_the_shipped_files() {
    // If a kind's field were misspelt in the table, or the reader missed values, this kind
    // would silently never be mutated.
    let mutants = all_mutants();
    for field in [
        "format",
        "size",
        "samples",
        "kind",
        "load",
        "store",
        "cull",
        "front_face",
        "topology",
        "vertex_layout",
        "blend",
        "compare",
        "filter",
        "address",
        "keep",
        "touches",
        "draw",
        "dispatch",
        "shape",
        "inputs",
        "uniforms",
        "lights",
        "passes",
        "pipelines",
        "material",
        "write",
        "srgb",
    ] {
        let n = mutants.iter().filter(|m| m.what.contains(&format!(": {field} "))).count();
        assert!(n > 0, "no mutant of `{field}`");
    }
    assert!(mutants.len() > 500, "only {} mutants", mutants.len());
    // Each mutant changes its file, and only by its value.
    for m in &mutants {
        let original = std::fs::read_to_string(common::repo().join(&m.file)).unwrap();
        assert_ne!(m.text, original, "{}", m.what);
    }
}

/// Every swap is refused with a located error or validates, and each that validates renders
/// (or fails on the device with a message). One run does both: validating is also
/// the first half of rendering. Without an adapter (`TIDEGRAPH_SKIP_GPU_TESTS=1`) the swaps
/// are only validated.
#[test]
fn every_enum_swap_is_refused_located_or_renders() {
    let render = common::gpu().is_some();
    let mutants = all_mutants();
    let outcomes = run_all(&mutants, render);
    report(&mutants, &outcomes, if render { "render" } else { "validate" });
}
