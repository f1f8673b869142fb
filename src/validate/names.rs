//! Names: duplicates, references that resolve to nothing, and the scheduler's view of passes.

use std::path::{Path, PathBuf};

use super::Names;

use crate::desc::{
    CopyPassDesc, Draw, GenerateMipsDesc, GraphDesc, Input, LoadColor, LoadDepth, PassDesc, PipelineDesc,
    RenderPassDesc, TextureKind, ViewDesc, ViewUse,
};
use crate::diag::{Code, Diagnostics};
use crate::load::{resolve as resolve_path, Parsed};
use crate::names::did_you_mean;
use crate::plan::{NameOrder, PassNode, Residency, Sub, TextureNode, Use, WriteMode};
use crate::scene::Scene;

use super::storage_modes::StorageModes;
use super::Graph;

/// The graph's name tables.
struct Tables {
    textures: Names,
    samplers: Names,
    pipelines: Names,
    passes: Names,
}

/// Looks a graph's names up in its tables, reporting those that name nothing.
struct Resolver<'a> {
    parsed: &'a Parsed<GraphDesc>,
    /// How much of its view each storage write covers (see [`resolve`]).
    storage: Option<&'a StorageModes<'a>>,
    tables: &'a Tables,
}

/// Builds the look-up tables, reporting duplicates and unknown names.
/// `storage` judges how much of its view each storage write covers; without it (a graph
/// built without its shaders), every storage write is whole.
pub(super) fn resolve(parsed: &Parsed<GraphDesc>, storage: Option<&StorageModes>, diags: &mut Diagnostics) -> Graph {
    let g = &parsed.value;
    let tables = Tables {
        textures: table(parsed, diags, "textures", g.textures.iter().map(|t| t.name.as_str())),
        samplers: table(parsed, diags, "samplers", g.samplers.iter().map(|t| t.name.as_str())),
        pipelines: table(parsed, diags, "pipelines", g.pipelines.iter().map(|t| t.name())),
        passes: table(parsed, diags, "passes", g.passes.iter().map(|t| t.name())),
    };
    check_duplicate_keys(parsed, diags);

    let r = Resolver { parsed, storage, tables: &tables };
    let output = r.texture(diags, &g.output, &|| "output".into()).unwrap_or(0);
    r.check_material_samplers(diags);
    let pass_nodes = g.passes.iter().enumerate().map(|(i, pass)| r.pass_node(i, pass, diags)).collect();

    let (buffers, buffer_nodes, buffer_uses) = super::buffers::resolve(parsed, diags);
    let path = &parsed.source.path;
    let Tables { textures, samplers, pipelines, passes } = tables;
    // From the index's one buffer of names: a cache-friendly walk.
    let name_order = NameOrder::new(passes.keys());
    Graph {
        path: path.clone(),
        // The description itself is moved in at the end of validation, not copied.
        desc: GraphDesc::default(),
        shader_paths: Vec::new(),
        image_paths: image_paths(path, g),
        textures,
        samplers,
        pipelines,
        passes,
        output,
        texture_nodes: texture_nodes(g),
        name_order,
        pass_nodes,
        buffers,
        buffer_nodes,
        buffer_uses,
    }
}

/// A key given twice in one map of the file (the parser keeps the later one).
fn check_duplicate_keys(parsed: &Parsed<GraphDesc>, diags: &mut Diagnostics) {
    for key in &parsed.duplicate_keys {
        diags.push(parsed.error(
            Code::DuplicateName,
            &format!("{key}@"),
            format!("`{}` is given twice", key.rsplit('.').next().unwrap_or(key)),
        ));
    }
}

/// Each texture's residency, for the scheduler.
fn texture_nodes(g: &GraphDesc) -> Vec<TextureNode> {
    g.textures
        .iter()
        .map(|t| TextureNode {
            residency: match t.kind {
                TextureKind::Transient => Residency::Transient,
                TextureKind::Persistent => Residency::Persistent,
                TextureKind::Image(_) => Residency::Image,
                TextureKind::History { .. } => Residency::History,
            },
        })
        .collect()
}

/// Each `Image` texture's file, resolved against the graph file's folder.
fn image_paths(path: &Path, g: &GraphDesc) -> Vec<Option<PathBuf>> {
    g.textures
        .iter()
        .map(|t| match &t.kind {
            TextureKind::Image(file) => Some(resolve_path(path, file)),
            _ => None,
        })
        .collect()
}

impl Resolver<'_> {
    /// The index of `name` in `map`, or an unknown-name error at `at()` suggesting the
    /// nearest name there is.
    fn lookup(
        &self,
        diags: &mut Diagnostics,
        map: &Names,
        what: &str,
        name: &str,
        at: &dyn Fn() -> String,
    ) -> Option<usize> {
        let found = map.get(name).copied();
        if found.is_none() {
            let d = self.parsed.error(Code::UnknownName, &at(), format!("unknown {what} `{name}`"));
            let d = match did_you_mean(name, map.keys()) {
                Some(best) => d.with_help(format!("did you mean `{best}`?")),
                None if map.is_empty() => d.with_help(format!("the graph declares no {what}s")),
                None => d,
            };
            diags.push(d);
        }
        found
    }

    /// A texture by name.
    fn texture(&self, diags: &mut Diagnostics, name: &str, at: &dyn Fn() -> String) -> Option<usize> {
        self.lookup(diags, &self.tables.textures, "texture", name, at)
    }

    /// A sampler by name.
    fn sampler(&self, diags: &mut Diagnostics, name: &str, at: &dyn Fn() -> String) -> Option<usize> {
        self.lookup(diags, &self.tables.samplers, "sampler", name, at)
    }

    /// The samplers render pipelines' materials name.
    fn check_material_samplers(&self, diags: &mut Diagnostics) {
        for (i, p) in self.parsed.value.pipelines.iter().enumerate() {
            let PipelineDesc::Render(r) = p else { continue };
            for (j, m) in r.material.iter().enumerate() {
                if let crate::desc::MaterialBinding::Sampler { sampler, .. } = m {
                    self.sampler(diags, sampler, &|| format!("pipelines[{i}].material[{j}].sampler"));
                }
            }
        }
    }

    /// The scheduler's view of pass `i`: what it comes after, reads and writes, with every
    /// name it gives looked up.
    fn pass_node(&self, i: usize, pass: &PassDesc, diags: &mut Diagnostics) -> PassNode {
        let at = move |f: &str| format!("passes[{i}].{f}");
        let mut node = PassNode::default();
        if let Some(pipeline) = pass.pipeline() {
            self.lookup(diags, &self.tables.pipelines, "pipeline", pipeline, &|| at("pipeline"));
        }
        for (j, a) in pass.after().iter().enumerate() {
            if let Some(p) = self.lookup(diags, &self.tables.passes, "pass", a, &|| format!("passes[{i}].after[{j}]")) {
                node.after.push(p);
            }
        }
        self.input_uses(i, pass, &mut node, diags);
        match pass {
            PassDesc::Render(r) => self.attachment_uses(i, r, &mut node, diags),
            PassDesc::Compute(c) => {
                if let crate::desc::Dispatch::Cover { texture, .. } = &c.dispatch {
                    self.texture(diags, texture, &|| at("dispatch.texture"));
                }
            }
            PassDesc::Copy(c) => self.copy_uses(i, c, &mut node, diags),
            PassDesc::GenerateMips(m) => self.mip_uses(i, m, &mut node, diags),
        }
        node
    }

    /// What a pass's inputs read (textures) and write (storage textures); samplers and last
    /// frame's copies are looked up but order nothing this frame.
    fn input_uses(&self, i: usize, pass: &PassDesc, node: &mut PassNode, diags: &mut Diagnostics) {
        let (parsed, g) = (self.parsed, &self.parsed.value);
        for (j, input) in pass.inputs().iter().enumerate() {
            let at = || format!("passes[{i}].inputs[{j}]");
            match input {
                Input::Texture { texture, view, .. } => {
                    if let Some(t) = self.texture(diags, texture, &|| format!("{}.texture", at())) {
                        node.reads.push(use_of(parsed, t, view, ViewUse::Sampled, &at, diags));
                    }
                }
                Input::Storage { binding, texture, view } => {
                    if let Some(t) = self.texture(diags, texture, &|| format!("{}.texture", at())) {
                        let mode = self.storage.map_or(WriteMode::Clear, |s| s.mode(i, *binding, &g.textures[t], view));
                        node.writes.push((use_of(parsed, t, view, ViewUse::Storage, &at, diags), mode));
                    }
                }
                Input::Sampler { sampler, .. } => {
                    self.sampler(diags, sampler, &|| format!("{}.sampler", at()));
                }
                // Last frame's copy: it orders nothing this frame.
                Input::Previous { texture, .. } => {
                    self.texture(diags, texture, &|| format!("{}.texture", at()));
                }
                // Buffers: see `buffers::resolve`; scene inputs name nothing.
                _ => {}
            }
        }
    }

    /// What a render pass's color, resolve and depth attachments write.
    fn attachment_uses(&self, i: usize, r: &RenderPassDesc, node: &mut PassNode, diags: &mut Diagnostics) {
        let parsed = self.parsed;
        let at = move |f: &str| format!("passes[{i}].{f}");
        for (j, c) in r.color.iter().enumerate() {
            let mode = if c.load == LoadColor::Load { WriteMode::Load } else { WriteMode::Clear };
            let here = || format!("passes[{i}].color[{j}]");
            if let Some(t) = self.texture(diags, &c.texture, &|| format!("{}.texture", here())) {
                node.writes.push((use_of(parsed, t, &c.view, ViewUse::Attachment, &here, diags), mode));
            }
            if let Some(res) = &c.resolve {
                if let Some(t) = self.texture(diags, res, &|| format!("{}.resolve", here())) {
                    node.writes.push((t.into(), WriteMode::Clear));
                }
            }
        }
        if let Some(d) = &r.depth {
            let mode = if d.load == LoadDepth::Load { WriteMode::Load } else { WriteMode::Clear };
            if let Some(t) = self.texture(diags, &d.texture, &|| at("depth.texture")) {
                node.writes.push((use_of(parsed, t, &d.view, ViewUse::Attachment, &|| at("depth"), diags), mode));
            }
        }
    }

    /// A copy reads its source part and writes its destination part; a region leaves the
    /// rest of the destination as it was, so it loads.
    fn copy_uses(&self, i: usize, c: &CopyPassDesc, node: &mut PassNode, diags: &mut Diagnostics) {
        let mode = if c.writes_whole() { WriteMode::Clear } else { WriteMode::Load };
        for (end, field, write) in [(&c.from, "from", false), (&c.to, "to", true)] {
            let here = || format!("passes[{i}].{field}");
            // Buffer ends are resolved with the other buffer uses.
            let Some(name) = end.texture() else { continue };
            let Some(t) = self.texture(diags, name, &|| format!("{}.texture", here())) else {
                continue;
            };
            let u = use_of(self.parsed, t, end.view(), ViewUse::Copy, &here, diags);
            if write {
                node.writes.push((u, mode));
            } else {
                node.reads.push(u);
            }
        }
    }

    /// Mip generation reads level 0 of every layer and defines every level below.
    fn mip_uses(&self, i: usize, m: &GenerateMipsDesc, node: &mut PassNode, diags: &mut Diagnostics) {
        if let Some(t) = self.texture(diags, &m.texture, &|| format!("passes[{i}].texture")) {
            let layers = (0, self.parsed.value.textures[t].array_layers());
            node.reads.push(Use { texture: t, sub: Sub::new((0, 1), layers) });
            node.writes.push((Use { texture: t, sub: Sub::new((1, u32::MAX), layers) }, WriteMode::Clear));
        }
    }
}

/// The part of texture `t` a view names, for the scheduler; a view that cannot be made is
/// reported at `at.view` and stands for the whole texture.
fn use_of(
    parsed: &Parsed<GraphDesc>,
    t: usize,
    view: &ViewDesc,
    usage: ViewUse,
    at: &dyn Fn() -> String,
    diags: &mut Diagnostics,
) -> Use {
    match view.resolve(&parsed.value.textures[t], usage) {
        Ok(v) => Use { texture: t, sub: Sub::new(v.mips, v.layers) },
        Err(e) => {
            let code = if e.out_of_range { Code::ViewOutOfRange } else { Code::BadView };
            diags.push(parsed.error(code, &format!("{}.view.{}", at(), e.field), e.message));
            t.into()
        }
    }
}

/// Cameras and planes that passes name must exist in the scene.
pub(super) fn check_scene_names(parsed: &Parsed<GraphDesc>, scene: &Scene, diags: &mut Diagnostics) {
    let cameras: Vec<&str> = scene.cameras.iter().map(|c| c.name.as_str()).collect();
    let planes: Vec<&str> = scene.planes.keys().map(String::as_str).collect();
    let check = |diags: &mut Diagnostics, what: &str, list: &[&str], name: &str, at: String| {
        if !list.contains(&name) {
            let d = parsed.error(
                Code::UnknownName,
                &at,
                format!("unknown {what} `{name}` (the scene `{}` has no such {what})", scene.path.display()),
            );
            diags.push(match did_you_mean(name, list.iter().copied()) {
                Some(best) => d.with_help(format!("did you mean `{best}`?")),
                None => d,
            });
        }
    };
    for (i, pass) in parsed.value.passes.iter().enumerate() {
        if let Some(c) = pass.camera() {
            check(diags, "camera", &cameras, c, format!("passes[{i}].camera"));
        }
        let PassDesc::Render(r) = pass else { continue };
        for (field, plane) in [
            ("mirror_world", &r.mirror_world),
            ("mirror_camera", &r.mirror_camera),
            ("mirror_lights", &r.mirror_lights),
        ] {
            if let Some(p) = plane {
                check(diags, "plane", &planes, p, format!("passes[{i}].{field}"));
            }
        }
        if let Some(clip) = &r.clip {
            check(diags, "plane", &planes, &clip.plane, format!("passes[{i}].clip.plane"));
        }
        if let Draw::Objects(sel) = &r.draw {
            if let Some(side) = &sel.touches {
                check(diags, "plane", &planes, side.plane(), format!("passes[{i}].draw.touches"));
            }
        }
    }
}

/// Name to index, reporting duplicates at the later one.
fn table<'a>(
    parsed: &Parsed<GraphDesc>,
    diags: &mut Diagnostics,
    list: &str,
    names: impl ExactSizeIterator<Item = &'a str>,
) -> Names {
    let mut map = Names::with_capacity(names.len());
    for (i, name) in names.enumerate() {
        if let Some(first) = map.push(name) {
            diags.push(
                parsed
                    .error(
                        Code::DuplicateName,
                        &format!("{list}[{i}].name"),
                        format!("`{name}` is defined twice in `{list}`"),
                    )
                    .with_note(format!("the first definition is {list}[{first}]")),
            );
        }
    }
    map
}
