//! Names: duplicates, references that resolve to nothing, and the scheduler's view of passes.

use super::Names;

use crate::desc::{
    Draw, GraphDesc, Input, LoadColor, LoadDepth, PassDesc, PipelineDesc, TextureKind, ViewDesc, ViewUse,
};
use crate::diag::{Code, Diagnostics};
use crate::load::{resolve as resolve_path, Parsed};
use crate::names::did_you_mean;
use crate::plan::{NameOrder, PassNode, Residency, Sub, TextureNode, Use, WriteMode};
use crate::scene::Scene;

use super::storage_modes::StorageModes;
use super::Graph;

/// Builds the look-up tables, reporting duplicates and unknown names.
/// `storage` judges how much of its view each storage write covers; without it (a graph
/// built without its shaders), every storage write is whole.
pub(super) fn resolve(parsed: &Parsed<GraphDesc>, storage: Option<&StorageModes>, diags: &mut Diagnostics) -> Graph {
    let g = &parsed.value;
    let textures = table(parsed, diags, "textures", g.textures.iter().map(|t| t.name.as_str()));
    let samplers = table(parsed, diags, "samplers", g.samplers.iter().map(|t| t.name.as_str()));
    let pipelines = table(parsed, diags, "pipelines", g.pipelines.iter().map(|t| t.name()));
    let passes = table(parsed, diags, "passes", g.passes.iter().map(|t| t.name()));
    for key in &parsed.duplicate_keys {
        diags.push(parsed.error(
            Code::DuplicateName,
            &format!("{key}@"),
            format!("`{}` is given twice", key.rsplit('.').next().unwrap_or(key)),
        ));
    }

    let lookup = |diags: &mut Diagnostics, map: &Names, what: &str, name: &str, at: &dyn Fn() -> String| {
        let found = map.get(name).copied();
        if found.is_none() {
            let d = parsed.error(Code::UnknownName, &at(), format!("unknown {what} `{name}`"));
            let d = match did_you_mean(name, map.keys()) {
                Some(best) => d.with_help(format!("did you mean `{best}`?")),
                None if map.is_empty() => d.with_help(format!("the graph declares no {what}s")),
                None => d,
            };
            diags.push(d);
        }
        found
    };

    let output = lookup(diags, &textures, "texture", &g.output, &|| "output".into()).unwrap_or(0);
    for (i, p) in g.pipelines.iter().enumerate() {
        if let PipelineDesc::Render(r) = p {
            for (j, m) in r.material.iter().enumerate() {
                if let crate::desc::MaterialBinding::Sampler { sampler, .. } = m {
                    lookup(diags, &samplers, "sampler", sampler, &|| format!("pipelines[{i}].material[{j}].sampler"));
                }
            }
        }
    }

    let mut pass_nodes = Vec::with_capacity(g.passes.len());
    for (i, pass) in g.passes.iter().enumerate() {
        let at = move |f: &str| format!("passes[{i}].{f}");
        let mut node = PassNode::default();
        if let Some(pipeline) = pass.pipeline() {
            lookup(diags, &pipelines, "pipeline", pipeline, &|| at("pipeline"));
        }
        for (j, a) in pass.after().iter().enumerate() {
            if let Some(p) = lookup(diags, &passes, "pass", a, &|| format!("passes[{i}].after[{j}]")) {
                node.after.push(p);
            }
        }
        for (j, input) in pass.inputs().iter().enumerate() {
            let at = || format!("passes[{i}].inputs[{j}]");
            match input {
                Input::Texture { texture, view, .. } => {
                    if let Some(t) = lookup(diags, &textures, "texture", texture, &|| format!("{}.texture", at())) {
                        node.reads.push(use_of(parsed, t, view, ViewUse::Sampled, &at, diags));
                    }
                }
                Input::Storage { binding, texture, view } => {
                    if let Some(t) = lookup(diags, &textures, "texture", texture, &|| format!("{}.texture", at())) {
                        let mode = storage.map_or(WriteMode::Clear, |s| s.mode(i, *binding, &g.textures[t], view));
                        node.writes.push((use_of(parsed, t, view, ViewUse::Storage, &at, diags), mode));
                    }
                }
                Input::Sampler { sampler, .. } => {
                    lookup(diags, &samplers, "sampler", sampler, &|| format!("{}.sampler", at()));
                }
                // Last frame's copy: it orders nothing this frame.
                Input::Previous { texture, .. } => {
                    lookup(diags, &textures, "texture", texture, &|| format!("{}.texture", at()));
                }
                // Buffers: see `buffers::resolve`; scene inputs name nothing.
                _ => {}
            }
        }
        match pass {
            PassDesc::Render(r) => {
                for (j, c) in r.color.iter().enumerate() {
                    let mode = if c.load == LoadColor::Load { WriteMode::Load } else { WriteMode::Clear };
                    let here = || format!("passes[{i}].color[{j}]");
                    if let Some(t) = lookup(diags, &textures, "texture", &c.texture, &|| format!("{}.texture", here()))
                    {
                        node.writes.push((use_of(parsed, t, &c.view, ViewUse::Attachment, &here, diags), mode));
                    }
                    if let Some(res) = &c.resolve {
                        if let Some(t) = lookup(diags, &textures, "texture", res, &|| format!("{}.resolve", here())) {
                            node.writes.push((t.into(), WriteMode::Clear));
                        }
                    }
                }
                if let Some(d) = &r.depth {
                    let mode = if d.load == LoadDepth::Load { WriteMode::Load } else { WriteMode::Clear };
                    if let Some(t) = lookup(diags, &textures, "texture", &d.texture, &|| at("depth.texture")) {
                        node.writes
                            .push((use_of(parsed, t, &d.view, ViewUse::Attachment, &|| at("depth"), diags), mode));
                    }
                }
            }
            PassDesc::Compute(c) => {
                if let crate::desc::Dispatch::Cover { texture, .. } = &c.dispatch {
                    lookup(diags, &textures, "texture", texture, &|| at("dispatch.texture"));
                }
            }
            // A copy reads its source part and writes its destination part; a region leaves
            // the rest of the destination as it was, so it loads.
            PassDesc::Copy(c) => {
                let mode = if c.writes_whole() { WriteMode::Clear } else { WriteMode::Load };
                for (end, field, write) in [(&c.from, "from", false), (&c.to, "to", true)] {
                    let here = || at(field);
                    // Buffer ends are resolved with the other buffer uses.
                    let Some(name) = end.texture() else { continue };
                    let Some(t) = lookup(diags, &textures, "texture", name, &|| format!("{}.texture", here())) else {
                        continue;
                    };
                    let u = use_of(parsed, t, end.view(), ViewUse::Copy, &here, diags);
                    if write {
                        node.writes.push((u, mode));
                    } else {
                        node.reads.push(u);
                    }
                }
            }
            // Mip generation reads level 0 of every layer and defines every level below.
            PassDesc::GenerateMips(m) => {
                if let Some(t) = lookup(diags, &textures, "texture", &m.texture, &|| at("texture")) {
                    let layers = (0, g.textures[t].array_layers());
                    node.reads.push(Use { texture: t, sub: Sub::new((0, 1), layers) });
                    node.writes.push((Use { texture: t, sub: Sub::new((1, u32::MAX), layers) }, WriteMode::Clear));
                }
            }
        }
        pass_nodes.push(node);
    }

    let texture_nodes = g
        .textures
        .iter()
        .map(|t| TextureNode {
            residency: match t.kind {
                TextureKind::Transient => Residency::Transient,
                TextureKind::Persistent => Residency::Persistent,
                TextureKind::Image(_) => Residency::Image,
                TextureKind::History { .. } => Residency::History,
            },
        })
        .collect();
    let (buffers, buffer_nodes, buffer_uses) = super::buffers::resolve(parsed, diags);
    let path = &parsed.source.path;
    // From the index's one buffer of names: a cache-friendly walk.
    let name_order = NameOrder::new(passes.keys());
    Graph {
        path: path.clone(),
        // The description itself is moved in at the end of validation, not copied.
        desc: GraphDesc::default(),
        shader_paths: Vec::new(),
        image_paths: g
            .textures
            .iter()
            .map(|t| match &t.kind {
                TextureKind::Image(file) => Some(resolve_path(path, file)),
                _ => None,
            })
            .collect(),
        textures,
        samplers,
        pipelines,
        passes,
        output,
        texture_nodes,
        name_order,
        pass_nodes,
        buffers,
        buffer_nodes,
        buffer_uses,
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
