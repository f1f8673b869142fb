//! The GPU-free front half: load, validate and plan a graph with its scene and shaders.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use crate::buffers::{buffer_bytes, plan_buffer_memory, struct_size, BufferMemory, BufferNode};
use crate::compose::{compose, Composition, Settings};
use crate::desc::{BufferKind, PassDesc, TextureKind, Topology};
use crate::diag::{Code, Diagnostic, Diagnostics, Source};
use crate::drawn::topology_of;
use crate::load::{read_source, resolve};
use crate::plan::{plan_memory, CompatKey, FormatClass, MemoryNode, MemoryPlan, Plan};
use crate::scene::Scene;
use crate::scene_file::{load_scene, load_scene_source};
use crate::shader::ShaderInfo;
use crate::validate::{validate, Graph};

/// A graph that passed every check, with everything needed to realize it on a device.
#[derive(Clone, Debug)]
pub struct Compiled {
    /// The resolved graph.
    pub graph: Graph,
    /// Its schedule.
    pub plan: Plan,
    /// The scene it draws.
    pub scene: Scene,
    /// Its shaders, by resolved path.
    pub shaders: BTreeMap<PathBuf, ShaderInfo>,
    /// Warnings (never errors).
    pub warnings: Diagnostics,
    /// What includes, templates and options made of the file: the options' values, the
    /// passes they disabled, where each pass was written.
    pub composition: Composition,
    /// The settings it was compiled with, kept for rebuilds.
    pub settings: Settings,
    /// Where each value of the graph was written: what [`Compiled::check_size`] locates its
    /// errors with.
    pub located: std::sync::Arc<crate::load::Parsed<()>>,
}

impl Compiled {
    /// Every file this graph depends on: the graph, its scene, shaders and the modules they
    /// import, images and textures.
    pub fn files(&self) -> Vec<PathBuf> {
        let mut files = vec![self.graph.path.clone()];
        files.extend(self.composition.files.iter().cloned());
        if !self.scene.path.as_os_str().is_empty() {
            files.push(self.scene.path.clone());
        }
        files.extend(self.shaders.keys().cloned());
        files.extend(self.shaders.values().flat_map(|s| s.modules.iter().map(|m| m.path.clone())));
        files.extend(self.graph.image_paths.iter().flatten().cloned());
        for m in &self.scene.materials {
            // Images decoded from glTF files are watched through their files.
            files.extend(m.textures.values().filter(|p| !self.scene.images.contains_key(*p)).cloned());
        }
        files.extend(self.scene.files.iter().cloned());
        files.sort();
        files.dedup();
        files
    }
}

impl Compiled {
    /// The checks that need an output size: mip levels that a `Scale` or `Output` texture's
    /// chain has at this size, and the levels views reach in chains whose length depends on
    /// it. Each error is located where the user wrote the value, as validation's are.
    pub fn check_size(&self, size: (u32, u32)) -> Result<(), Diagnostics> {
        let diags = crate::validate::check_at_size(&self.located, &self.graph, size, &|t| self.texture_extent(t, size));
        if diags.has_errors() {
            Err(diags)
        } else {
            Ok(())
        }
    }

    /// What the graph's passes need of the objects and lights they draw: a world checks its
    /// changes against it (see [`crate::world::DrawNeeds`]).
    pub fn draw_needs(&self) -> crate::world::DrawNeeds {
        use crate::desc::{Draw, PassDesc, PipelineDesc, Selection};
        let g = &self.graph.desc;
        let passes = self
            .plan
            .order
            .iter()
            .filter_map(|&p| {
                let PassDesc::Render(r) = &g.passes[p] else { return None };
                let selection = match &r.draw {
                    Draw::Objects(s) => s.clone(),
                    // Indirect draws draw every batch, so every object.
                    Draw::Indirect { .. } => Selection::default(),
                    Draw::FullScreen => return None,
                };
                let PipelineDesc::Render(pipe) = &g.pipelines[*self.graph.pipelines.get(&r.pipeline)?] else {
                    return None;
                };
                Some(crate::world::PassNeeds {
                    pass: r.name.clone(),
                    pipeline: pipe.name.clone(),
                    selection,
                    attributes: pipe.vertex_layout.attributes().iter().map(|a| a.semantic).collect(),
                })
            })
            .collect();
        crate::world::DrawNeeds { passes, light_limit: crate::layouts::MAX_LIGHTS }
    }

    /// A texture's size at an output size: an image's own size, else its size description's.
    pub fn texture_extent(&self, t: usize, output: (u32, u32)) -> (u32, u32) {
        match &self.graph.image_paths[t] {
            Some(p) => crate::source::image_dimensions(p).unwrap_or((1, 1)),
            None => self.graph.desc.textures[t].size.resolve(output),
        }
    }

    /// Bytes a texture takes at an output size: every mip level, layer and sample, and both
    /// copies of a history texture.
    pub fn texture_bytes(&self, t: usize, output: (u32, u32)) -> u64 {
        let desc = &self.graph.desc.textures[t];
        desc.bytes_at(self.texture_extent(t, output)) * if desc.kind.is_history() { 2 } else { 1 }
    }

    /// Which textures share memory at an output size. Transient textures other than the
    /// output may share; persistent, image and output textures never do. Formats that differ
    /// only in sRGB-ness share, as views of one texture (see [`Compiled::memory_plan_for`]).
    pub fn memory_plan(&self, output: (u32, u32), reuse: bool) -> MemoryPlan {
        self.memory_plan_for(output, reuse, true)
    }

    /// [`Compiled::memory_plan`] for a device that can (`srgb_views`) or cannot (GL) view a
    /// texture in the other sRGB-ness of its format: without, only equal formats share.
    pub fn memory_plan_for(&self, output: (u32, u32), reuse: bool, srgb_views: bool) -> MemoryPlan {
        let partly = self.graph.partly_written();
        let nodes: Vec<MemoryNode> = self
            .graph
            .desc
            .textures
            .iter()
            .enumerate()
            .map(|(t, desc)| {
                // Texels no pass writes keep what the texture held: never another's.
                let shareable = desc.kind == TextureKind::Transient && t != self.graph.output && !partly[t];
                let (w, h) = self.texture_extent(t, output);
                MemoryNode {
                    key: shareable.then(|| CompatKey {
                        size: (w, h),
                        samples: desc.samples,
                        format: if srgb_views { FormatClass::of(desc.format) } else { FormatClass::exact(desc.format) },
                        shape: desc.shape((w, h)),
                    }),
                    // A history texture is two copies.
                    bytes: desc.bytes_at((w, h)) * if desc.kind.is_history() { 2 } else { 1 },
                    lifetime: self.plan.lifetimes[t],
                    always: t == self.graph.output || self.graph.image_paths[t].is_some(),
                }
            })
            .collect();
        plan_memory(&nodes, reuse)
    }
}

impl Compiled {
    /// Bytes of buffer `b` (0 where its struct is unknown, which validation refuses).
    pub fn buffer_bytes(&self, b: usize) -> u64 {
        let desc = &self.graph.desc.buffers[b];
        let size = |s: &str| struct_size(self.shaders.values(), s);
        buffer_bytes(desc, size, self.scene.objects.len() as u64, self.scene.lights.len() as u64).unwrap_or(0)
    }

    /// Which buffers share memory (`reuse: false`: none does).
    pub fn buffer_memory(&self, reuse: bool) -> BufferMemory {
        let nodes: Vec<BufferNode> = (0..self.graph.desc.buffers.len())
            .map(|b| BufferNode {
                bytes: self.buffer_bytes(b),
                lifetime: self.plan.buffer_lifetimes.get(b).copied().flatten(),
                shareable: self.graph.desc.buffers[b].kind == BufferKind::Transient,
            })
            .collect();
        let mut memory = plan_buffer_memory(&nodes, reuse);
        // A history buffer's second copy is memory of its own, beside its slot.
        let second: u64 = (0..nodes.len())
            .filter(|&b| self.graph.desc.buffers[b].kind == BufferKind::History && memory.slot_of[b].is_some())
            .map(|b| nodes[b].bytes)
            .sum();
        memory.naive_bytes += second;
        memory.planned_bytes += second;
        memory
    }

    /// Buffer `b`'s initial contents file, resolved, if it has one.
    pub fn buffer_init_path(&self, b: usize) -> Option<PathBuf> {
        match &self.graph.desc.buffers[b].init {
            crate::desc::BufferInit::File(f) => Some(crate::load::resolve(&self.graph.path, f)),
            crate::desc::BufferInit::Zero => None,
        }
    }
}

impl Compiled {
    /// The topology of the pipeline `pass` draws with.
    pub fn topology_of(&self, pass: &PassDesc) -> Topology {
        topology_of(&self.graph, pass)
    }
}

/// Loads, validates and plans `graph_path`, drawing `scene` (or the scene the graph names),
/// with every option at its default. Returns every error found, each located in its file.
pub fn compile(graph_path: &Path, scene: Option<&Path>) -> Result<Compiled, Diagnostics> {
    compile_with(graph_path, scene, &Settings::none())
}

/// [`compile`] with options set (`Settings::none().set("fresnel", false)`).
pub fn compile_with(graph_path: &Path, scene: Option<&Path>, settings: &Settings) -> Result<Compiled, Diagnostics> {
    compile_source_with(read_source(graph_path, "Graph")?, scene, settings)
}

/// [`compile`] for graph text already in memory; `source.path` still resolves the files it
/// names and is printed in messages.
pub fn compile_source(source: Source, scene: Option<&Path>) -> Result<Compiled, Diagnostics> {
    compile_source_with(source, scene, &Settings::none())
}

/// [`compile_source`] with options set.
pub fn compile_source_with(source: Source, scene: Option<&Path>, settings: &Settings) -> Result<Compiled, Diagnostics> {
    compile_cached(source, scene, settings, &[], &mut ShaderCache::default())
}

/// [`compile_source_with`] reusing the shaders `cache` holds (an editor compiles one graph
/// per keystroke; its shaders rarely change between two). Call
/// [`ShaderCache::forget_changed`] first where shader files may have changed.
pub fn compile_source_cached(
    source: Source,
    scene: Option<&Path>,
    settings: &Settings,
    cache: &mut ShaderCache,
) -> Result<Compiled, Diagnostics> {
    compile_cached(source, scene, settings, &[], cache)
}

/// Shaders already loaded, by file and defines: every configuration of one graph shares them.
#[derive(Default)]
pub struct ShaderCache(BTreeMap<(PathBuf, Vec<String>), Result<ShaderInfo, Diagnostics>>);

impl ShaderCache {
    /// Drops every shader whose file or one of whose modules (read through the current
    /// source) is no longer the text it was loaded from, and every failed load (its file may
    /// exist now).
    pub fn forget_changed(&mut self) {
        self.0.retain(|_, loaded| match loaded {
            Ok(info) => {
                info.files().all(|f| crate::source::read(&f.path).is_ok_and(|bytes| bytes == f.text.as_bytes()))
            }
            Err(_) => false,
        });
    }
}

/// Compiles with `capabilities` defined in every shader, so that the graph is validated
/// against that variant's bindings and stages (with none, against the plain variant, each
/// other combination only compiled).
fn compile_cached(
    source: Source,
    scene: Option<&Path>,
    settings: &Settings,
    capabilities: &[&str],
    cache: &mut ShaderCache,
) -> Result<Compiled, Diagnostics> {
    let graph_path = source.path.clone();
    let graph_path = graph_path.as_path();
    let composed = compose(source, settings)?;
    let (parsed, composition) = (composed.parsed, composed.composition);
    let mut defines: Vec<&str> = composition.defines.iter().map(String::as_str).collect();
    defines.extend(capabilities);
    let mut diags = Diagnostics::default();

    let scene_path = match scene {
        Some(p) => Some(p.to_path_buf()),
        None => parsed.value.scene.as_deref().map(|s| resolve(graph_path, s)),
    };
    let scene = match &scene_path {
        Some(p) => match load_scene(p) {
            Ok(s) => {
                diags.extend(s.warnings.clone());
                Some(s)
            }
            Err(e) => {
                diags.extend(e);
                None
            }
        },
        None => Some(Scene::empty()),
    };

    let mut shaders: BTreeMap<PathBuf, Result<ShaderInfo, Diagnostics>> = BTreeMap::new();
    let shader_paths: Vec<PathBuf> = parsed.value.pipelines.iter().map(|p| resolve(graph_path, p.shader())).collect();
    for (i, path) in shader_paths.iter().enumerate() {
        if shaders.contains_key(path) {
            continue;
        }
        let key = (path.clone(), defines.iter().map(|d| d.to_string()).collect());
        let result = if let Some(r) = cache.0.get(&key) {
            r.clone()
        } else if crate::source::is_file(path) {
            let r = ShaderInfo::load_with(path, &defines);
            cache.0.insert(key, r.clone());
            r
        } else {
            let why =
                if crate::source::is_dir(path) { "is a directory, expected a WGSL file" } else { "does not exist" };
            Err(Diagnostics(vec![parsed.error(
                Code::MissingFile,
                &format!("pipelines[{i}].shader"),
                format!("shader `{}` {why}", path.display()),
            )]))
        };
        if let Err(e) = &result {
            diags.extend(e.clone());
        }
        shaders.insert(path.clone(), result);
    }

    let (result, found) = validate(parsed, scene.as_ref(), shader_paths, &shaders);
    diags.extend(found);
    if let (Some(v), Some(scene)) = (&result, &scene) {
        diags.extend(crate::drawn::undrawn(&v.graph, &v.plan, scene));
    }
    match (result, scene) {
        (Some(v), Some(scene)) if !diags.has_errors() => Ok(Compiled {
            graph: v.graph,
            plan: v.plan,
            located: v.located,
            scene,
            shaders: shaders.into_iter().filter_map(|(k, v)| v.ok().map(|v| (k, v))).collect(),
            warnings: diags,
            composition,
            settings: settings.clone(),
        }),
        _ => Err(diags),
    }
}

/// What [`check_all_configurations`] checked.
#[derive(Clone, Debug)]
pub struct ConfigurationReport {
    /// How many configurations of the options.
    pub checked: usize,
    /// The capability defines the graph's shaders test: each configuration is validated
    /// once per combination of them.
    pub capabilities: Vec<String>,
    /// How many validations that made: configurations times capability combinations.
    pub validations: usize,
    /// Every combination, or every pair of values.
    pub coverage: crate::compose::configs::Coverage,
    /// How many options the graph declares.
    pub options: usize,
    /// Warnings of the default configuration.
    pub warnings: Diagnostics,
}

/// Validates every configuration of a graph's options (every combination where there are
/// few, else a covering set with every pair of values), each once per combination of the
/// capability defines its shaders test (`CLIP_DISTANCES`, `DEPTH_LOAD`: what the adapter
/// decides), against that variant's bindings and stages. A failure's errors carry a note
/// naming the configuration's option values and capability defines.
pub fn check_all_configurations(path: impl AsRef<Path>) -> Result<ConfigurationReport, Diagnostics> {
    check_all_configurations_at(path, None)
}

/// [`check_all_configurations`], each configuration also checked at an output size
/// ([`Compiled::check_size`]) where one is given.
pub fn check_all_configurations_at(
    path: impl AsRef<Path>,
    size: Option<(u32, u32)>,
) -> Result<ConfigurationReport, Diagnostics> {
    let path = path.as_ref();
    let source = read_source(path, "Graph")?;
    let mut cache = ShaderCache::default();
    let first = compile_cached(source.clone(), None, &Settings::none(), &[], &mut cache)?;
    let options = first.composition.options.clone();
    let (rows, coverage) = crate::compose::configs::configurations(&options);
    let capabilities: Vec<&str> =
        crate::shader::CAPABILITIES.into_iter().filter(|c| first.shaders.values().any(|s| s.mentions(c))).collect();
    let sets: Vec<Vec<&str>> = (0..1u32 << capabilities.len())
        .map(|mask| capabilities.iter().enumerate().filter(|(i, _)| mask & (1 << i) != 0).map(|(_, c)| *c).collect())
        .collect();
    let mut failures = Diagnostics::default();
    for row in &rows {
        let settings = crate::compose::configs::settings(&options, row);
        let before = failures.0.len();
        for set in &sets {
            let compiled = compile_cached(source.clone(), None, &settings, set, &mut cache);
            let Err(errors) = compiled.and_then(|c| size.map_or(Ok(()), |s| c.check_size(s))) else { continue };
            let states: Vec<_> = options
                .iter()
                .zip(row)
                .map(|(o, v)| crate::compose::OptionState { decl: o.decl.clone(), value: v.clone() })
                .collect();
            let name = crate::compose::options::describe(&states);
            let caps = capabilities
                .iter()
                .map(|c| format!("{c} {}", if set.contains(c) { "defined" } else { "undefined" }))
                .collect::<Vec<_>>();
            let caps = if caps.is_empty() { String::new() } else { format!(", with {}", caps.join(" and ")) };
            for mut d in errors.0 {
                let note = format!("in the configuration {name}{caps}");
                // One error found under several capability combinations is reported once.
                let seen = &failures.0[before..];
                if !seen.iter().any(|f| f.message == d.message && f.location == d.location && f.file == d.file) {
                    d.notes.push(note);
                    failures.push(d);
                }
            }
        }
    }
    if failures.has_errors() {
        return Err(failures);
    }
    Ok(ConfigurationReport {
        checked: rows.len(),
        capabilities: capabilities.iter().map(|c| c.to_string()).collect(),
        validations: rows.len() * sets.len(),
        coverage,
        options: options.len(),
        warnings: first.warnings,
    })
}

/// Checks a graph file and everything it uses, as `tidegraph validate` does, and returns its
/// warnings. Use it in your own tests:
///
/// ```no_run
/// let warnings = tidegraph::check("graphs/mirror_floor.ron").unwrap_or_else(|e| panic!("{e}"));
/// assert!(warnings.is_empty(), "{warnings}");
/// ```
pub fn check(path: impl AsRef<Path>) -> Result<Diagnostics, Diagnostics> {
    compile(path.as_ref(), None).map(|c| c.warnings)
}

/// [`check`] with options set.
pub fn check_with(path: impl AsRef<Path>, settings: &Settings) -> Result<Diagnostics, Diagnostics> {
    compile_with(path.as_ref(), None, settings).map(|c| c.warnings)
}

/// What a `.ron` file holds, judged from its top-level struct name or its fields.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FileKind {
    /// A graph file.
    Graph,
    /// A scene file.
    Scene,
}

/// Checks a graph or a scene file, whichever it is.
pub fn check_file(path: &Path) -> Result<Diagnostics, Diagnostics> {
    check_file_with(path, &Settings::none())
}

/// [`check_file`] with a graph's options set.
pub fn check_file_with(path: &Path, settings: &Settings) -> Result<Diagnostics, Diagnostics> {
    check_file_at(path, settings, None)
}

/// [`check_file_with`], a graph also checked at an output size ([`Compiled::check_size`])
/// where one is given.
pub fn check_file_at(path: &Path, settings: &Settings, size: Option<(u32, u32)>) -> Result<Diagnostics, Diagnostics> {
    let text = crate::source::read(path).map_err(|e| {
        Diagnostics(vec![Diagnostic::file(Code::MissingFile, path, format!("cannot read `{}`: {e}", path.display()))])
    })?;
    if crate::scene_file::is_gltf(path) {
        // Alone, a file's points and lines are drawn by no graph yet: each is said.
        return load_scene(path).map(|s| {
            let mut w = s.warnings.clone();
            w.extend(crate::drawn::all_of(&s, |_| true));
            w
        });
    }
    match sniff(&String::from_utf8_lossy(&text)) {
        FileKind::Scene => load_scene(path).map(|s| s.warnings),
        FileKind::Graph => {
            let c = compile_with(path, None, settings)?;
            size.map_or(Ok(()), |s| c.check_size(s))?;
            Ok(c.warnings)
        }
    }
}

/// [`check_file`] for text in memory, as if it were the file at `source.path`.
pub fn check_source(source: Source) -> Result<Diagnostics, Diagnostics> {
    match sniff(&source.text) {
        FileKind::Scene => load_scene_source(source).map(|_| Diagnostics::default()),
        FileKind::Graph => compile_source(source, None).map(|c| c.warnings),
    }
}

/// What a file holds, read from its text; `None` when it cannot be read.
pub fn sniff_file(path: &Path) -> Option<FileKind> {
    if crate::scene_file::is_gltf(path) {
        return Some(FileKind::Scene);
    }
    crate::source::read(path).ok().map(|t| sniff(&String::from_utf8_lossy(&t)))
}

/// What RON text holds: a scene or a graph, judged from its top-level struct name or its
/// fields.
pub fn sniff_text(text: &str) -> FileKind {
    sniff(text)
}

fn sniff(text: &str) -> FileKind {
    let body = text
        .lines()
        .map(str::trim_start)
        .filter(|l| !l.starts_with("//") && !l.starts_with("#!") && !l.is_empty())
        .collect::<Vec<_>>()
        .join("\n");
    if body.starts_with("Scene") {
        FileKind::Scene
    } else if body.starts_with("Graph") {
        FileKind::Graph
    } else if body.contains("cameras") && !body.contains("passes") {
        FileKind::Scene
    } else {
        FileKind::Graph
    }
}
