//! Light views and depth-only pipelines: the light exists and can have the view asked of it,
//! the depth attachment has the layers its instances draw into, the numbers are in range,
//! and `TgShadows` has room for every light view.

use crate::desc::{Dimension, DirectionalFit, GraphDesc, LightViewKind, PassDesc, PipelineDesc};
use crate::diag::{Code, Diagnostics};
use crate::layouts::{MAX_CASTERS, MAX_SHADOW_MATRICES};
use crate::load::Parsed;
use crate::names::did_you_mean;
use crate::scene::light_view::{can_view, find_light, MAX_CASCADES};
use crate::scene::{Light, Scene};

use super::Graph;

pub(super) fn check(parsed: &Parsed<GraphDesc>, graph: &Graph, scene: Option<&Scene>, diags: &mut Diagnostics) {
    let g = &parsed.value;
    for (i, p) in g.pipelines.iter().enumerate() {
        if let PipelineDesc::Render(r) = p {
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
    let (mut casters, mut matrices) = (0usize, 0u32);
    for (i, pass) in g.passes.iter().enumerate() {
        let PassDesc::Render(r) = pass else { continue };
        let Some(view) = &r.view else { continue };
        // The instances of one declaration share its mistakes: report them once.
        if r.instance.is_some_and(|inst| inst.index > 0) {
            continue;
        }
        let at = |f: &str| format!("passes[{i}].view.{f}");
        let kind = view.kind();
        // Messages name the declaration, not its first instance.
        let name = match r.instance {
            Some(inst) if inst.count > 1 => r.name.rsplit_once('[').map_or(r.name.as_str(), |(n, _)| n),
            _ => r.name.as_str(),
        };
        casters += 1;
        matrices += match kind {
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
        if let LightViewKind::Directional { fit: DirectionalFit::Cascades { count, split_lambda, distance } } = kind {
            if *count == 0 || *count > MAX_CASCADES {
                diags.push(parsed.error(
                    Code::BadLightView,
                    &at("kind.fit.count"),
                    format!("{count} cascades; give 1 to {MAX_CASCADES}"),
                ));
            }
            if !(0.0..=1.0).contains(split_lambda) {
                diags.push(parsed.error(
                    Code::BadLightView,
                    &at("kind.fit.split_lambda"),
                    format!("split_lambda {split_lambda} is outside 0 (even splits) to 1 (logarithmic)"),
                ));
            }
            if distance.is_some_and(|d| d.is_nan() || d <= 0.0) {
                diags.push(parsed.error(Code::BadLightView, &at("kind.fit.distance"), "the distance must be above 0"));
            }
        }
        if r.mirror_world.is_some() || r.mirror_camera.is_some() || r.mirror_lights.is_some() {
            diags.push(parsed.error(
                Code::BadLightView,
                &format!("passes[{i}].view"),
                format!("pass `{}` renders from a light and mirrors too; mirror the passes that read its shadows instead (their shadow look-ups follow their light transform)", name),
            ));
        }
        match &r.depth {
            None => diags.push(parsed.error(
                Code::LightViewWithoutDepth,
                &format!("passes[{i}].view"),
                format!("pass `{}` renders from a light but has no depth attachment to draw its shadow map into", name),
            )),
            Some(d) => {
                if let Some(t) = graph.textures.get(&d.texture).map(|&t| &g.textures[t]) {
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
                            &at("kind"),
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
            }
        }
        let Some(scene) = scene else { continue };
        let Some(light_name) = view.light() else {
            if find_light(scene, None, kind).is_none() {
                diags.push(parsed.error(
                    Code::LightViewKind,
                    &at("kind"),
                    format!(
                        "pass `{}` names no light, and the scene `{}` has none that can have this view ({})",
                        name,
                        scene.path.display(),
                        wanted(kind)
                    ),
                ));
            }
            continue;
        };
        match scene.light_names.get(light_name) {
            None => {
                let d = parsed.error(
                    Code::UnknownName,
                    &at("light"),
                    format!(
                        "unknown light `{light_name}` (the scene `{}` has no light of that name; lights are named with `name:`)",
                        scene.path.display()
                    ),
                );
                diags.push(match did_you_mean(light_name, scene.light_names.keys().map(String::as_str)) {
                    Some(best) => d.with_help(format!("did you mean `{best}`?")),
                    None => d,
                });
            }
            Some(&l) => {
                let light = &scene.lights[l];
                if !can_view(light, kind) {
                    let what = match light {
                        Light::Directional { .. } => "a directional light: give it `Directional(fit: ...)`",
                        Light::Point { .. } => "a point light: give it `CubeFaces`",
                        Light::Spot { .. } => "a spot light: give it `Spot`",
                    };
                    diags.push(parsed.error(
                        Code::LightViewKind,
                        &at("kind"),
                        format!("light `{light_name}` cannot have this view; it is {what}"),
                    ));
                }
            }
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

/// The light kind a view needs, in words.
fn wanted(kind: &LightViewKind) -> &'static str {
    match kind {
        LightViewKind::Directional { .. } => "a directional light",
        LightViewKind::Spot => "a spot light",
        LightViewKind::CubeFaces => "a point light",
    }
}
