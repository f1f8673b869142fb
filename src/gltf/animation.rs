//! glTF animations: node translation, rotation and scale channels as rig tracks, and morph
//! target weight channels as weight tracks (for the deforming meshes of `gpu/deform.rs`).
//! Every animation plays at once, each looping over its own duration; weights of a mesh
//! with more targets than a deforming mesh takes are skipped with a warning.

use glam::{Quat, Vec3};
use gltf::accessor::{DataType, Dimensions};
use gltf::animation::{Interpolation as GltfInterpolation, Property};

use super::accessors::read_floats;
use super::Fault;
use crate::desc::Interpolation;
use crate::diag::Code;
use crate::scene::animation::{Channels, Key, Node, Rig, Track, Trs};
use crate::scene::deform::{Weights, MAX_MORPH_TARGETS};

/// The file's nodes as a rig with their animation channels, per node whether it or an
/// ancestor moves, and the nodes whose morph weights are animated, with their tracks.
pub type Animated = (Rig, Vec<bool>, Vec<(usize, Track<Weights>)>);

/// Reads every animation; `None` where the file has none. Skipped channels are pushed to
/// `skipped`, to be reported as warnings.
pub fn rig(doc: &gltf::Document, buffers: &[Vec<u8>], skipped: &mut Vec<Fault>) -> Result<Option<Animated>, Fault> {
    if doc.animations().len() == 0 {
        return Ok(None);
    }
    let mut nodes = rest_nodes(doc);
    let reader = ChannelReader { doc, buffers, nodes: nodes.len() };
    let mut weights = Vec::new();
    for (a, anim) in doc.as_json().animations.iter().enumerate() {
        // Read every sampler this animation's channels use, then its duration.
        let mut tracks: Vec<(usize, Property, Sampled)> = Vec::new();
        for (c, channel) in anim.channels.iter().enumerate() {
            tracks.extend(reader.channel(a, anim, c, channel, skipped)?);
        }
        add_tracks(&mut nodes, &mut weights, tracks);
    }
    let moving = moving_nodes(&nodes);
    Ok(Some((Rig { nodes }, moving, weights)))
}

/// The file's nodes at rest, each with its parent and no channels yet.
fn rest_nodes(doc: &gltf::Document) -> Vec<Node> {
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
    nodes
}

/// Reads animation channels from a file with `nodes` nodes.
struct ChannelReader<'a> {
    doc: &'a gltf::Document,
    buffers: &'a [Vec<u8>],
    nodes: usize,
}

impl ChannelReader<'_> {
    /// Channel `c` of animation `a`: its node, property and sampled keys; `None` where it
    /// animates morph weights of a mesh tidegraph cannot deform (pushed to `skipped`).
    fn channel(
        &self,
        a: usize,
        anim: &gltf::json::Animation,
        c: usize,
        channel: &gltf::json::animation::Channel,
        skipped: &mut Vec<Fault>,
    ) -> Result<Option<(usize, Property, Sampled)>, Fault> {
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
        if node >= self.nodes {
            return Err(Fault::new(
                Code::GltfAnimation,
                &format!("{at}.target.node"),
                format!("node {node} does not exist"),
            ));
        }
        let property = match channel.target.path {
            gltf::json::validation::Checked::Valid(p) => p,
            gltf::json::validation::Checked::Invalid => {
                return Err(Fault::new(Code::GltfAnimation, &format!("{at}.target.path"), "an unknown target path"));
            }
        };
        let targets = morph_targets(self.doc, node);
        if property == Property::MorphTargetWeights && (targets == 0 || targets > MAX_MORPH_TARGETS) {
            skipped.push(Fault::new(
                Code::GltfAnimationSkipped,
                &format!("{at}.target.path"),
                format!("morph weights of {targets} targets; tidegraph animates 1 to {MAX_MORPH_TARGETS}: this channel is skipped"),
            ));
            return Ok(None);
        }
        let interpolation = match sampler.interpolation {
            gltf::json::validation::Checked::Valid(i) => i,
            gltf::json::validation::Checked::Invalid => GltfInterpolation::Linear,
        };
        let at = format!("animations[{a}].samplers[{s}]");
        let sampled = if property == Property::MorphTargetWeights {
            sample_weights(self.doc, self.buffers, &at, sampler, interpolation, targets)?
        } else {
            sample(self.doc, self.buffers, &at, sampler, interpolation, property)?
        };
        Ok(Some((node, property, sampled)))
    }
}

/// One animation's tracks, each looping over the animation's duration, given to their nodes
/// (morph weights to `weights`).
fn add_tracks(nodes: &mut [Node], weights: &mut Vec<(usize, Track<Weights>)>, tracks: Vec<(usize, Property, Sampled)>) {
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
            Property::MorphTargetWeights => weights.push((node, s.weights_track(period))),
        }
    }
}

/// Which nodes move: by their own channels or a moving ancestor's (the hierarchy was
/// checked for cycles before; the walk is bounded anyway).
fn moving_nodes(nodes: &[Node]) -> Vec<bool> {
    (0..nodes.len())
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
        .collect()
}

/// A sampler's keys as read: times, values and (cubic) tangents, four components each, or,
/// for morph weights, as many as the mesh has targets (in `weights`).
struct Sampled {
    times: Vec<f32>,
    values: Vec<[f32; 4]>,
    tangents: Vec<[[f32; 4]; 2]>,
    weights: Vec<Weights>,
    weight_tangents: Vec<[Weights; 2]>,
    interpolation: Interpolation,
}

/// How many morph targets node `node`'s mesh has (its primitives' most).
fn morph_targets(doc: &gltf::Document, node: usize) -> usize {
    let mesh = doc.nodes().nth(node).and_then(|n| n.mesh());
    mesh.map_or(0, |m| m.primitives().map(|p| p.morph_targets().len()).max().unwrap_or(0))
}

impl Sampled {
    fn weights_track(self, period: f32) -> Track<Weights> {
        Track {
            times: self.times,
            values: self.weights,
            tangents: self.weight_tangents,
            interpolation: self.interpolation,
            period,
        }
    }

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
    let output = sampler.output.value();
    let times = key_times(doc, buffers, at, sampler)?;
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
    Ok(Sampled { times, values, tangents, weights: Vec::new(), weight_tangents: Vec::new(), interpolation })
}

/// A sampler's key times, checked to increase from 0 on.
fn key_times(
    doc: &gltf::Document,
    buffers: &[Vec<u8>],
    at: &str,
    sampler: &gltf::json::animation::Sampler,
) -> Result<Vec<f32>, Fault> {
    let input = sampler.input.value();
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
    Ok(times)
}

/// A morph weights sampler: `targets` scalars per key (three times that for cubic keys).
fn sample_weights(
    doc: &gltf::Document,
    buffers: &[Vec<u8>],
    at: &str,
    sampler: &gltf::json::animation::Sampler,
    interpolation: GltfInterpolation,
    targets: usize,
) -> Result<Sampled, Fault> {
    let times = key_times(doc, buffers, at, sampler)?;
    let scalars: Vec<f32> = read_floats::<1>(
        doc,
        buffers,
        sampler.output.value(),
        &format!("{at}.output"),
        &[Dimensions::Scalar],
        &[DataType::F32, DataType::I8, DataType::U8, DataType::I16, DataType::U16],
    )?
    .into_iter()
    .map(|[w]| w)
    .collect();
    let cubic = interpolation == GltfInterpolation::CubicSpline;
    let per_key = targets * if cubic { 3 } else { 1 };
    if scalars.len() != times.len() * per_key || scalars.iter().any(|w| !w.is_finite()) {
        return Err(Fault::new(
            Code::GltfAnimation,
            &format!("{at}.output"),
            format!("{} weights for {} key times of {targets} targets: {per_key} per key", scalars.len(), times.len()),
        ));
    }
    let key = |c: &[f32]| Weights(std::array::from_fn(|i| c.get(i).copied().unwrap_or(0.0)));
    let keys: Vec<Weights> = scalars.chunks_exact(targets).map(key).collect();
    let (weights, weight_tangents, interpolation) = match interpolation {
        GltfInterpolation::CubicSpline => (
            keys.chunks_exact(3).map(|k| k[1]).collect(),
            keys.chunks_exact(3).map(|k| [k[0], k[2]]).collect(),
            Interpolation::Cubic,
        ),
        GltfInterpolation::Step => (keys, Vec::new(), Interpolation::Step),
        GltfInterpolation::Linear => (keys, Vec::new(), Interpolation::Linear),
    };
    Ok(Sampled { times, values: Vec::new(), tangents: Vec::new(), weights, weight_tangents, interpolation })
}
