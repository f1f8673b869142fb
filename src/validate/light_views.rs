//! Light views and depth-only pipelines: the light exists and can have the view asked of it,
//! the depth attachment has the layers its instances draw into, the numbers are in range,
//! and `TgShadows` has room for every light view.

use crate::desc::{
    Dimension, DirectionalFit, GraphDesc, LightViewKind, PassDesc, PassView, PipelineDesc, RenderPassDesc,
};
use crate::diag::{Code, Diagnostics};
use crate::layouts::{MAX_CASTERS, MAX_SHADOW_MATRICES};
use crate::load::Parsed;
use crate::names::did_you_mean;
use crate::scene::light_view::{can_view, find_light, MAX_CASCADES};
use crate::scene::{Light, Scene};

use super::Graph;

/// One light-view declaration (its first instance) and where its messages point.
struct LightViewCx<'a> {
    parsed: &'a Parsed<GraphDesc>,
    /// The pass's index.
    i: usize,
    r: &'a RenderPassDesc,
    view: &'a PassView,
    /// The declaration's name (without an instance's `[n]`).
    name: &'a str,
}

impl LightViewCx<'_> {
    /// The path of a field of the pass's `view`.
    fn at(&self, f: &str) -> String {
        format!("passes[{}].view.{f}", self.i)
    }
}

pub(super) fn check(parsed: &Parsed<GraphDesc>, graph: &Graph, scene: Option<&Scene>, diags: &mut Diagnostics) {
    let g = &parsed.value;
    check_depth_only_targets(parsed, diags);
    let (mut casters, mut matrices) = (0usize, 0u32);
    for (i, pass) in g.passes.iter().enumerate() {
        let PassDesc::Render(r) = pass else { continue };
        let Some(view) = &r.view else { continue };
        // The instances of one declaration share its mistakes: report them once.
        if r.instance.is_some_and(|inst| inst.index > 0) {
            continue;
        }
        // Messages name the declaration, not its first instance.
        let name = match r.instance {
            Some(inst) if inst.count > 1 => r.name.rsplit_once('[').map_or(r.name.as_str(), |(n, _)| n),
            _ => r.name.as_str(),
        };
        let cx = LightViewCx { parsed, i, r, view, name };
        casters += 1;
        matrices += match view.kind() {
            LightViewKind::Directional { fit: DirectionalFit::Cascades { count, .. } } => *count,
            _ => 1,
        };
        if casters == MAX_CASTERS + 1 {
            diags.push(parsed.error(
                Code::BadLightView,
                &format!("passes[{i}].view"),
                format!("more than {MAX_CASTERS} light views; `TgShadows` describes at most {MAX_CASTERS}"),
            ));
        }
        check_cascades(&cx, diags);
        check_not_mirrored(&cx, diags);
        check_shadow_depth(&cx, graph, diags);
        if let Some(scene) = scene {
            check_light(&cx, scene, diags);
        }
    }
    if matrices as usize > MAX_SHADOW_MATRICES {
        diags.push(parsed.error(
            Code::BadLightView,
            "passes",
            format!("the light views need {matrices} shadow matrices; `TgShadows` holds {MAX_SHADOW_MATRICES}"),
        ));
    }
}

/// A depth-only pipeline (no fragment stage) declares no colour targets.
fn check_depth_only_targets(parsed: &Parsed<GraphDesc>, diags: &mut Diagnostics) {
    for (i, p) in parsed.value.pipelines.iter().enumerate() {
        let PipelineDesc::Render(r) = p else { continue };
        if r.fragment.is_none() && !r.targets.is_empty() {
            diags.push(parsed.error(
                Code::DepthOnlyWithTargets,
                &format!("pipelines[{i}].targets"),
                format!(
                    "pipeline `{}` is depth-only (`fragment: None`) but declares {} colour target(s); a pipeline without a fragment stage writes no colour",
                    r.name,
                    r.targets.len()
                ),
            ));
        }
    }
}

/// A cascaded directional view's count, split and distance are in range.
fn check_cascades(cx: &LightViewCx, diags: &mut Diagnostics) {
    let LightViewKind::Directional { fit: DirectionalFit::Cascades { count, split_lambda, distance } } = cx.view.kind()
    else {
        return;
    };
    if *count == 0 || *count > MAX_CASCADES {
        diags.push(cx.parsed.error(
            Code::BadLightView,
            &cx.at("kind.fit.count"),
            format!("{count} cascades; give 1 to {MAX_CASCADES}"),
        ));
    }
    if !(0.0..=1.0).contains(split_lambda) {
        diags.push(cx.parsed.error(
            Code::BadLightView,
            &cx.at("kind.fit.split_lambda"),
            format!("split_lambda {split_lambda} is outside 0 (even splits) to 1 (logarithmic)"),
        ));
    }
    if distance.is_some_and(|d| d.is_nan() || d <= 0.0) {
        diags.push(cx.parsed.error(Code::BadLightView, &cx.at("kind.fit.distance"), "the distance must be above 0"));
    }
}

/// A light view does not mirror: the passes that read its shadows do.
fn check_not_mirrored(cx: &LightViewCx, diags: &mut Diagnostics) {
    let r = cx.r;
    if r.mirror_world.is_some() || r.mirror_camera.is_some() || r.mirror_lights.is_some() {
        diags.push(cx.parsed.error(
            Code::BadLightView,
            &format!("passes[{}].view", cx.i),
            format!("pass `{}` renders from a light and mirrors too; mirror the passes that read its shadows instead (their shadow look-ups follow their light transform)", cx.name),
        ));
    }
}

/// A light view has a depth attachment, a cube for cube faces, with a layer for each of
/// its instances.
fn check_shadow_depth(cx: &LightViewCx, graph: &Graph, diags: &mut Diagnostics) {
    let (parsed, i, name) = (cx.parsed, cx.i, cx.name);
    let Some(d) = &cx.r.depth else {
        diags.push(parsed.error(
            Code::LightViewWithoutDepth,
            &format!("passes[{i}].view"),
            format!("pass `{}` renders from a light but has no depth attachment to draw its shadow map into", name),
        ));
        return;
    };
    let Some(t) = graph.textures.get(&d.texture).map(|&t| &parsed.value.textures[t]) else { return };
    let kind = cx.view.kind();
    let base = d.view.layer.unwrap_or(0);
    let count = kind.instances();
    match kind {
        LightViewKind::CubeFaces if !matches!(t.dimension, Dimension::Cube | Dimension::CubeArray) => {
            diags.push(parsed.error(
                Code::CubeShadowNotCube,
                &format!("passes[{i}].depth.texture"),
                format!(
                    "pass `{}` renders six cube faces into `{}`, which is {:?}, not a Cube or CubeArray",
                    name, t.name, t.dimension
                ),
            ))
        }
        _ if base + count > t.array_layers() => diags.push(parsed.error(
            Code::CascadesBeyondLayers,
            &cx.at("kind"),
            format!(
                "pass `{}` renders {count} {} from layer {base} into `{}`, which has {} layer(s)",
                name,
                if matches!(kind, LightViewKind::CubeFaces) { "faces" } else { "cascades" },
                t.name,
                t.array_layers()
            ),
        )),
        _ => {}
    }
}

/// The light a view names exists in the scene and can have the view; a view naming none
/// needs a light of its kind there.
fn check_light(cx: &LightViewCx, scene: &Scene, diags: &mut Diagnostics) {
    let (parsed, kind) = (cx.parsed, cx.view.kind());
    let Some(light_name) = cx.view.light() else {
        if find_light(scene, None, kind).is_none() {
            diags.push(parsed.error(
                Code::LightViewKind,
                &cx.at("kind"),
                format!(
                    "pass `{}` names no light, and the scene `{}` has none that can have this view ({})",
                    cx.name,
                    scene.path.display(),
                    wanted(kind)
                ),
            ));
        }
        return;
    };
    let Some(&l) = scene.light_names.get(light_name) else {
        let d = parsed.error(
            Code::UnknownName,
            &cx.at("light"),
            format!(
                "unknown light `{light_name}` (the scene `{}` has no light of that name; lights are named with `name:`)",
                scene.path.display()
            ),
        );
        diags.push(match did_you_mean(light_name, scene.light_names.keys().map(String::as_str)) {
            Some(best) => d.with_help(format!("did you mean `{best}`?")),
            None => d,
        });
        return;
    };
    let light = &scene.lights[l];
    if !can_view(light, kind) {
        let what = match light {
            Light::Directional { .. } => "a directional light: give it `Directional(fit: ...)`",
            Light::Point { .. } => "a point light: give it `CubeFaces`",
            Light::Spot { .. } => "a spot light: give it `Spot`",
        };
        diags.push(parsed.error(
            Code::LightViewKind,
            &cx.at("kind"),
            format!("light `{light_name}` cannot have this view; it is {what}"),
        ));
    }
}

/// The light kind a view needs, in words.
fn wanted(kind: &LightViewKind) -> &'static str {
    match kind {
        LightViewKind::Directional { .. } => "a directional light",
        LightViewKind::Spot => "a spot light",
        LightViewKind::CubeFaces => "a point light",
    }
}
