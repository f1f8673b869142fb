//! A RON scene's `animations`: checked, and turned into rig nodes that its objects, cameras
//! and lights follow.

use std::collections::HashMap;

use glam::{EulerRot, Mat4, Quat, Vec3};

use crate::desc::{AnimationTarget, Interpolation, KeysDesc, LightDesc, SceneDesc};
use crate::diag::{Code, Diagnostics};
use crate::load::Parsed;
use crate::names::did_you_mean;
use crate::scene::animation::{Animation, Channels, Key, Motion, Node, Track, Trs};

/// Checks every animation of a scene file.
pub fn check(parsed: &Parsed<SceneDesc>, diags: &mut Diagnostics) {
    let desc = &parsed.value;
    let mut seen: HashMap<&AnimationTarget, usize> = HashMap::new();
    for (i, a) in desc.animations.iter().enumerate() {
        let at = |p: &str| format!("animations[{i}].{p}");
        if let Some(first) = seen.insert(&a.target, i) {
            diags.push(parsed.error(
                Code::AnimationTarget,
                &at("target"),
                format!("{} is animated twice (first by animations[{first}])", describe(&a.target)),
            ));
        }
        // Why each track (translation, rotation, scale) cannot move this target, where it
        // cannot.
        const NO_SCALE: &str = "only objects scale";
        let refused: [Option<&str>; 3] = match &a.target {
            AnimationTarget::Object(name) => {
                if !desc.objects.iter().any(|o| &o.name == name) {
                    let d = parsed.error(Code::UnknownName, &at("target"), format!("unknown object `{name}`"));
                    let best = did_you_mean(name, desc.objects.iter().map(|o| o.name.as_str()));
                    diags.push(match best {
                        Some(b) => d.with_help(format!("did you mean `{b}`?")),
                        None => d,
                    });
                }
                [None; 3]
            }
            AnimationTarget::Camera(name) => match desc.cameras.iter().find(|c| &c.name == name) {
                None => {
                    let d = parsed.error(Code::UnknownName, &at("target"), format!("unknown camera `{name}`"));
                    let best = did_you_mean(name, desc.cameras.iter().map(|c| c.name.as_str()));
                    diags.push(match best {
                        Some(b) => d.with_help(format!("did you mean `{b}`?")),
                        None => d,
                    });
                    [None; 3]
                }
                Some(c) if c.direction.is_none() => [
                    None,
                    Some("a camera that looks at a target turns to it by itself; give it a `direction` instead to turn it by keys"),
                    Some(NO_SCALE),
                ],
                Some(_) => [None, None, Some(NO_SCALE)],
            },
            AnimationTarget::Light(l) => match desc.lights.get(*l as usize) {
                None => {
                    diags.push(parsed.error(
                        Code::AnimationTarget,
                        &at("target"),
                        format!("there is no light {l}: the scene has {}", desc.lights.len()),
                    ));
                    [None; 3]
                }
                Some(LightDesc::Directional { .. }) => [Some("a directional light has no position"), None, Some(NO_SCALE)],
                Some(LightDesc::Point { .. }) => [None, Some("a point light has no direction to turn"), Some(NO_SCALE)],
                Some(LightDesc::Spot { .. }) => [None, None, Some(NO_SCALE)],
            },
        };
        let tracks = [("translation", &a.translation), ("rotation", &a.rotation), ("scale", &a.scale)];
        for ((name, track), refused) in tracks.into_iter().zip(refused) {
            let Some(keys) = track else { continue };
            if let Some(why) = refused {
                diags.push(parsed.error(
                    Code::AnimationTarget,
                    &at(name),
                    format!("{} cannot have {name} keys: {why}", describe(&a.target)),
                ));
            }
            check_keys(parsed, diags, &at(name), keys, name == "scale");
        }
        if a.translation.is_none() && a.rotation.is_none() && a.scale.is_none() {
            diags.push(parsed.error(Code::KeyframeCount, &at("target"), "an animation without any keys"));
        }
        if let Some(p) = a.period {
            if !(p.is_finite() && p > 0.0) {
                diags.push(parsed.error(
                    Code::BadValue,
                    &at("period"),
                    format!("a period must be > 0 seconds, not {p}"),
                ));
            }
        }
    }
}

fn describe(t: &AnimationTarget) -> String {
    match t {
        AnimationTarget::Object(n) => format!("object `{n}`"),
        AnimationTarget::Camera(n) => format!("camera `{n}`"),
        AnimationTarget::Light(l) => format!("light {l}"),
    }
}

fn check_keys(parsed: &Parsed<SceneDesc>, diags: &mut Diagnostics, at: &str, keys: &KeysDesc, scale: bool) {
    if keys.times.is_empty() || keys.times.len() != keys.values.len() {
        diags.push(parsed.error(
            Code::KeyframeCount,
            &format!("{at}.values"),
            format!(
                "{} key times but {} values: a track needs one value per time, and at least one",
                keys.times.len(),
                keys.values.len()
            ),
        ));
    }
    for (k, &t) in keys.times.iter().enumerate() {
        let before = k.checked_sub(1).map(|j| keys.times[j]);
        if !t.is_finite() || t < 0.0 || before.is_some_and(|b| t <= b) {
            let why = match before {
                Some(b) if t <= b => {
                    format!("key time {t} does not come after the one before it ({b}): times must increase")
                }
                _ => format!("key time {t} is not a number of seconds from 0 on"),
            };
            diags.push(parsed.error(Code::KeyframeOrder, &format!("{at}.times[{k}]"), why));
            break;
        }
    }
    for (k, v) in keys.values.iter().enumerate() {
        if v.iter().any(|x| !x.is_finite()) || (scale && v.contains(&0.0)) {
            diags.push(parsed.error(
                Code::BadValue,
                &format!("{at}.values[{k}]"),
                if scale { "a scale key must be finite and not zero" } else { "a key value must be finite" },
            ));
            break;
        }
    }
}

/// A checked track as rig keys; `f` turns written values into the track's.
fn track<T: Key>(keys: &KeysDesc, period: f32, f: impl Fn([f32; 3]) -> T) -> Track<T> {
    let t = Track {
        times: keys.times.clone(),
        values: keys.values.iter().map(|v| f(*v)).collect(),
        tangents: Vec::new(),
        interpolation: keys.interpolation,
        period,
    };
    if keys.interpolation == Interpolation::Cubic {
        t.with_catmull_rom()
    } else {
        t
    }
}

/// Euler degrees (x then y then z) as a rotation.
pub fn euler(r: [f32; 3]) -> Quat {
    let r = r.map(f32::to_radians);
    Quat::from_euler(EulerRot::ZYX, r[2], r[1], r[0])
}

/// The rig nodes of a checked scene file's animations (one each, at the written transform
/// of what it moves), and who follows them.
pub fn build(desc: &SceneDesc, animation: &mut Animation) {
    animation.objects.resize(desc.objects.len(), None);
    animation.cameras.resize(desc.cameras.len(), None);
    animation.lights.resize(desc.lights.len(), None);
    for a in &desc.animations {
        let ends = [&a.translation, &a.rotation, &a.scale].into_iter().flatten().filter_map(|k| k.times.last());
        let last = ends.fold(0.0f32, |m, &t| m.max(t));
        let period = if a.looping { a.period.unwrap_or(last) } else { 0.0 };
        let mut rotation = a.rotation.as_ref().map(|k| track(k, period, euler));
        // Neighbouring quaternions in one hemisphere, so that cubic splines take the short way.
        if let Some(r) = &mut rotation {
            for i in 1..r.values.len() {
                if r.values[i].dot(r.values[i - 1]) < 0.0 {
                    r.values[i] = -r.values[i];
                }
            }
            if r.interpolation == Interpolation::Cubic {
                *r = std::mem::take(r).with_catmull_rom();
            }
        }
        let channels = Channels {
            translation: a.translation.as_ref().map(|k| track(k, period, Vec3::from)),
            rotation,
            scale: a.scale.as_ref().map(|k| track(k, period, Vec3::from)),
        };
        let (rest, keep_target) = match &a.target {
            AnimationTarget::Object(n) => {
                let Some(o) = desc.objects.iter().find(|o| &o.name == n) else { continue };
                (Trs { translation: o.translation.into(), rotation: euler(o.rotation), scale: o.scale.into() }, false)
            }
            AnimationTarget::Camera(n) => {
                let Some(c) = desc.cameras.iter().find(|c| &c.name == n) else { continue };
                (Trs { translation: c.eye.into(), rotation: Quat::IDENTITY, scale: Vec3::ONE }, c.direction.is_none())
            }
            AnimationTarget::Light(l) => {
                let position = match desc.lights.get(*l as usize) {
                    Some(LightDesc::Point { position, .. }) => Vec3::from(*position),
                    Some(LightDesc::Spot { position, .. }) => Vec3::from(*position),
                    _ => Vec3::ZERO,
                };
                (Trs { translation: position, rotation: Quat::IDENTITY, scale: Vec3::ONE }, false)
            }
        };
        let node = animation.rig.nodes.len();
        animation.rig.nodes.push(Node { parent: None, rest, rest_matrix: rest.matrix(), channels });
        let motion = Motion { keep_target, ..Motion::new(&animation.rig, node, Mat4::IDENTITY) };
        match &a.target {
            AnimationTarget::Object(n) => {
                if let Some(o) = desc.objects.iter().position(|o| &o.name == n) {
                    animation.objects[o] = Some(motion);
                }
            }
            AnimationTarget::Camera(n) => {
                if let Some(c) = desc.cameras.iter().position(|c| &c.name == n) {
                    animation.cameras[c] = Some(motion);
                }
            }
            AnimationTarget::Light(l) => {
                if let Some(slot) = animation.lights.get_mut(*l as usize) {
                    *slot = Some(motion);
                }
            }
        }
    }
}
