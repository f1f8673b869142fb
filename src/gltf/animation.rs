//! glTF animations: node translation, rotation and scale channels as rig tracks. Every
//! animation plays at once, each looping over its own duration; morph target weights are
//! skipped with a warning.

use glam::{Quat, Vec3};
use gltf::accessor::{DataType, Dimensions};
use gltf::animation::{Interpolation as GltfInterpolation, Property};

use super::accessors::read_floats;
use super::Fault;
use crate::desc::Interpolation;
use crate::diag::Code;
use crate::scene::animation::{Channels, Key, Node, Rig, Track, Trs};

/// The file's nodes as a rig with their animation channels, and per node whether it or an
/// ancestor moves.
pub type Animated = (Rig, Vec<bool>);

/// Reads every animation; `None` where the file has none. Skipped channels are pushed to
/// `skipped`, to be reported as warnings.
pub fn rig(doc: &gltf::Document, buffers: &[Vec<u8>], skipped: &mut Vec<Fault>) -> Result<Option<Animated>, Fault> {
    if doc.animations().len() == 0 {
        return Ok(None);
    }
    let mut nodes: Vec<Node> = doc
        .nodes()
        .map(|n| {
            let (t, r, s) = n.transform().decomposed();
            let rest = Trs { translation: t.into(), rotation: Quat::from_array(r), scale: s.into() };
            Node {
                parent: None,
                rest,
                rest_matrix: glam::Mat4::from_cols_array_2d(&n.transform().matrix()),
                channels: Channels::default(),
            }
        })
        .collect();
    for n in doc.nodes() {
        for c in n.children() {
            if let Some(child) = nodes.get_mut(c.index()) {
                child.parent = Some(n.index());
            }
        }
    }
    let json = doc.as_json();
    for (a, anim) in json.animations.iter().enumerate() {
        // Read every sampler this animation's channels use, then its duration.
        let mut tracks: Vec<(usize, Property, Sampled)> = Vec::new();
        for (c, channel) in anim.channels.iter().enumerate() {
            let at = format!("animations[{a}].channels[{c}]");
            let s = channel.sampler.value();
            let Some(sampler) = anim.samplers.get(s) else {
                return Err(Fault::new(
                    Code::GltfAnimation,
                    &format!("{at}.sampler"),
                    format!("sampler {s} does not exist: the animation has {}", anim.samplers.len()),
                ));
            };
            let node = channel.target.node.value();
            if node >= nodes.len() {
                return Err(Fault::new(
                    Code::GltfAnimation,
                    &format!("{at}.target.node"),
                    format!("node {node} does not exist"),
                ));
            }
            let property = match channel.target.path {
                gltf::json::validation::Checked::Valid(p) => p,
                gltf::json::validation::Checked::Invalid => {
                    return Err(Fault::new(
                        Code::GltfAnimation,
                        &format!("{at}.target.path"),
                        "an unknown target path",
                    ));
                }
            };
            if property == Property::MorphTargetWeights {
                skipped.push(Fault::new(
                    Code::GltfAnimationSkipped,
                    &format!("{at}.target.path"),
                    "morph target weights are not animated (tidegraph has no morph targets); this channel is skipped",
                ));
                continue;
            }
            let interpolation = match sampler.interpolation {
                gltf::json::validation::Checked::Valid(i) => i,
                gltf::json::validation::Checked::Invalid => GltfInterpolation::Linear,
            };
            let sampled =
                sample(doc, buffers, &format!("animations[{a}].samplers[{s}]"), sampler, interpolation, property)?;
            tracks.push((node, property, sampled));
        }
        let period = tracks.iter().filter_map(|t| t.2.times.last()).fold(0.0f32, |m, &t| m.max(t));
        for (node, property, s) in tracks {
            let ch = &mut nodes[node].channels;
            match property {
                Property::Translation => ch.translation = Some(s.track(period, |v| Vec3::new(v[0], v[1], v[2]))),
                Property::Scale => ch.scale = Some(s.track(period, |v| Vec3::new(v[0], v[1], v[2]))),
                Property::Rotation => {
                    let mut t = s.track(period, Quat::from_array);
                    // Keys are unit quaternions (normalized integers only nearly so); tangents
                    // are rates and stay as they are.
                    for q in &mut t.values {
                        *q = if q.length() > 1e-6 { q.normalize() } else { Quat::IDENTITY };
                    }
                    ch.rotation = Some(t);
                }
                Property::MorphTargetWeights => {}
            }
        }
    }
    // Which nodes move: by their own channels or a moving ancestor's (the hierarchy was
    // checked for cycles before; the walk is bounded anyway).
    let moving = (0..nodes.len())
        .map(|n| {
            let mut at = Some(n);
            for _ in 0..nodes.len() {
                let Some(i) = at else { break };
                if !nodes[i].channels.is_empty() {
                    return true;
                }
                at = nodes[i].parent;
            }
            false
        })
        .collect();
    Ok(Some((Rig { nodes }, moving)))
}

/// A sampler's keys as read: times, values and (cubic) tangents, four components each.
struct Sampled {
    times: Vec<f32>,
    values: Vec<[f32; 4]>,
    tangents: Vec<[[f32; 4]; 2]>,
    interpolation: Interpolation,
}

impl Sampled {
    fn track<T: Key>(self, period: f32, f: impl Fn([f32; 4]) -> T) -> Track<T> {
        Track {
            times: self.times,
            values: self.values.into_iter().map(&f).collect(),
            tangents: self.tangents.into_iter().map(|[a, b]| [f(a), f(b)]).collect(),
            interpolation: self.interpolation,
            period,
        }
    }
}

fn sample(
    doc: &gltf::Document,
    buffers: &[Vec<u8>],
    at: &str,
    sampler: &gltf::json::animation::Sampler,
    interpolation: GltfInterpolation,
    property: Property,
) -> Result<Sampled, Fault> {
    let (input, output) = (sampler.input.value(), sampler.output.value());
    let times: Vec<f32> =
        read_floats::<1>(doc, buffers, input, &format!("{at}.input"), &[Dimensions::Scalar], &[DataType::F32])?
            .into_iter()
            .map(|[t]| t)
            .collect();
    if times.is_empty() {
        return Err(Fault::new(Code::GltfAnimation, &format!("{at}.input"), "an animation sampler without key times"));
    }
    if let Some(k) =
        (0..times.len()).find(|&k| !times[k].is_finite() || times[k] < 0.0 || (k > 0 && times[k] <= times[k - 1]))
    {
        return Err(Fault::new(
            Code::GltfAnimation,
            &format!("{at}.input"),
            format!("key time {k} ({}) is not after the one before it: times must increase from 0 on", times[k]),
        ));
    }
    let values = match property {
        Property::Rotation => read_floats::<4>(
            doc,
            buffers,
            output,
            &format!("{at}.output"),
            &[Dimensions::Vec4],
            &[DataType::F32, DataType::I8, DataType::U8, DataType::I16, DataType::U16],
        )?,
        _ => read_floats::<3>(doc, buffers, output, &format!("{at}.output"), &[Dimensions::Vec3], &[DataType::F32])?
            .into_iter()
            .map(|[x, y, z]| [x, y, z, 0.0])
            .collect(),
    };
    let cubic = interpolation == GltfInterpolation::CubicSpline;
    let per_key = if cubic { 3 } else { 1 };
    if values.len() != times.len() * per_key {
        return Err(Fault::new(
            Code::GltfAnimation,
            &format!("{at}.output"),
            format!(
                "{} values for {} key times: {:?} interpolation needs {}",
                values.len(),
                times.len(),
                interpolation,
                if cubic { "three per key (in-tangent, value, out-tangent)" } else { "one per key" }
            ),
        ));
    }
    if values.iter().flatten().any(|v| !v.is_finite()) {
        return Err(Fault::new(Code::GltfAnimation, &format!("{at}.output"), "a key value that is not finite"));
    }
    let (values, tangents) = if cubic {
        let v = values.chunks_exact(3).map(|c| c[1]).collect();
        let t = values.chunks_exact(3).map(|c| [c[0], c[2]]).collect();
        (v, t)
    } else {
        (values, Vec::new())
    };
    let interpolation = match interpolation {
        GltfInterpolation::Linear => Interpolation::Linear,
        GltfInterpolation::Step => Interpolation::Step,
        GltfInterpolation::CubicSpline => Interpolation::Cubic,
    };
    Ok(Sampled { times, values, tangents, interpolation })
}
