//! Keyframed motion, evaluated at a frame's time: tracks of translation, rotation and scale
//! on the nodes of a rig (a RON scene's animated things have a node each, glTF nodes keep
//! their hierarchy), and which objects, cameras and lights follow which node. Whatever does
//! not follow a node costs nothing per frame.

use glam::{Mat4, Quat, Vec3, Vec4};

use crate::desc::Interpolation;

/// A value a track can hold.
pub trait Key: Copy {
    /// Straight between `a` and `b` at `u` in 0..1.
    fn lerp(a: Self, b: Self, u: f32) -> Self;
    /// `a * x + b * y + c * z + d * w`, for Hermite splines; then made valid (unit rotations).
    fn combine(v: [Self; 4], w: [f32; 4]) -> Self;
    /// `(b - a) * s`, a rate of change (not made valid).
    fn rate(a: Self, b: Self, s: f32) -> Self;
    /// No change.
    fn zero() -> Self;
}

impl Key for Vec3 {
    fn lerp(a: Vec3, b: Vec3, u: f32) -> Vec3 {
        a.lerp(b, u)
    }
    fn combine(v: [Vec3; 4], w: [f32; 4]) -> Vec3 {
        v[0] * w[0] + v[1] * w[1] + v[2] * w[2] + v[3] * w[3]
    }
    fn rate(a: Vec3, b: Vec3, s: f32) -> Vec3 {
        (b - a) * s
    }
    fn zero() -> Vec3 {
        Vec3::ZERO
    }
}

impl Key for Quat {
    fn lerp(a: Quat, b: Quat, u: f32) -> Quat {
        a.slerp(b, u)
    }
    fn combine(v: [Quat; 4], w: [f32; 4]) -> Quat {
        let s: Vec4 = v.iter().zip(w).map(|(q, w)| Vec4::from(*q) * w).sum();
        Quat::from_vec4(s).normalize()
    }
    fn rate(a: Quat, b: Quat, s: f32) -> Quat {
        Quat::from_vec4((Vec4::from(b) - Vec4::from(a)) * s)
    }
    fn zero() -> Quat {
        Quat::from_vec4(Vec4::ZERO)
    }
}

/// Keys of one value over time.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Track<T> {
    /// Strictly increasing seconds.
    pub times: Vec<f32>,
    /// One per time.
    pub values: Vec<T>,
    /// For `Cubic`: each key's in- and out-tangent (per second).
    pub tangents: Vec<[T; 2]>,
    /// How values between keys are found.
    pub interpolation: Interpolation,
    /// Seconds after which it repeats; 0 holds the last key instead.
    pub period: f32,
}

impl<T: Key> Track<T> {
    /// The value at `time` seconds.
    pub fn sample(&self, time: f32) -> T {
        let n = self.times.len().min(self.values.len());
        let t = if self.period > 0.0 { f64::from(time).rem_euclid(f64::from(self.period)) as f32 } else { time };
        if n == 1 || t <= self.times[0] {
            return self.values[0];
        }
        if t >= self.times[n - 1] {
            return self.values[n - 1];
        }
        // times[i] <= t < times[i + 1]
        let i = self.times[..n].partition_point(|&x| x <= t) - 1;
        let (t0, t1) = (self.times[i], self.times[i + 1]);
        let dt = t1 - t0;
        let u = (t - t0) / dt;
        let (a, b) = (self.values[i], self.values[i + 1]);
        match self.interpolation {
            Interpolation::Step => a,
            Interpolation::Linear => T::lerp(a, b, u),
            Interpolation::Cubic => {
                let (u2, u3) = (u * u, u * u * u);
                let w = [2.0 * u3 - 3.0 * u2 + 1.0, (u3 - 2.0 * u2 + u) * dt, -2.0 * u3 + 3.0 * u2, (u3 - u2) * dt];
                T::combine([a, self.tangents[i][1], b, self.tangents[i + 1][0]], w)
            }
        }
    }

    /// Catmull-Rom tangents for `Cubic` tracks written without any: from the neighbouring
    /// keys (one-sided at the ends).
    pub fn with_catmull_rom(mut self) -> Track<T> {
        let n = self.values.len();
        self.tangents = (0..n)
            .map(|i| {
                let (p, q) = (i.saturating_sub(1), (i + 1).min(n - 1));
                let dt = self.times[q] - self.times[p];
                let t = if dt > 0.0 { T::rate(self.values[p], self.values[q], 1.0 / dt) } else { T::zero() };
                [t, t]
            })
            .collect();
        self
    }
}

/// Translation, rotation and scale.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Trs {
    /// Translation.
    pub translation: Vec3,
    /// Rotation.
    pub rotation: Quat,
    /// Scale.
    pub scale: Vec3,
}

impl Trs {
    /// As a matrix: scale, then rotation, then translation.
    pub fn matrix(&self) -> Mat4 {
        Mat4::from_scale_rotation_translation(self.scale, self.rotation, self.translation)
    }
}

/// Tracks that replace a node's translation, rotation or scale.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Channels {
    /// Translation keys.
    pub translation: Option<Track<Vec3>>,
    /// Rotation keys.
    pub rotation: Option<Track<Quat>>,
    /// Scale keys.
    pub scale: Option<Track<Vec3>>,
}

impl Channels {
    /// `rest` with the animated parts replaced by their values at `time`.
    pub fn apply(&self, rest: Trs, time: f32) -> Trs {
        Trs {
            translation: self.translation.as_ref().map_or(rest.translation, |t| t.sample(time)),
            rotation: self.rotation.as_ref().map_or(rest.rotation, |t| t.sample(time)),
            scale: self.scale.as_ref().map_or(rest.scale, |t| t.sample(time)),
        }
    }

    /// Whether it has no track.
    pub fn is_empty(&self) -> bool {
        self.translation.is_none() && self.rotation.is_none() && self.scale.is_none()
    }
}

/// A node of the rig.
#[derive(Clone, Debug, PartialEq)]
pub struct Node {
    /// Its parent node, whose world transform its own is relative to.
    pub parent: Option<usize>,
    /// Its transform when not animated, in parts (what channels replace)...
    pub rest: Trs,
    /// ...and whole (glTF nodes may give a matrix that parts cannot hold).
    pub rest_matrix: Mat4,
    /// Its keys, if it moves by itself.
    pub channels: Channels,
}

/// Transform nodes that animated things follow.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Rig {
    /// The nodes; loaders make sure parents form no cycle.
    pub nodes: Vec<Node>,
}

impl Rig {
    /// Node `n`'s transform relative to the rig's root at `time`; `None` for the rest pose.
    pub fn world(&self, n: usize, time: Option<f32>) -> Mat4 {
        let mut m = Mat4::IDENTITY;
        let mut at = Some(n);
        // Without cycles, a chain ends within `nodes.len()` steps.
        for _ in 0..self.nodes.len() {
            let Some(i) = at else { break };
            let node = &self.nodes[i];
            let local = match time {
                Some(t) if !node.channels.is_empty() => node.channels.apply(node.rest, t).matrix(),
                _ => node.rest_matrix,
            };
            m = local * m;
            at = node.parent;
        }
        m
    }
}

/// How one object, camera or light follows a rig node.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Motion {
    /// The node.
    pub node: usize,
    /// Applied after the node's transform (a placed model's transform).
    pub pre: Mat4,
    /// The inverse of `pre` times the node's rest transform: cameras and lights are stored
    /// posed at rest and moved by the change from there.
    pub rest_inverse: Mat4,
    /// For a camera that looks at a target: the target stays where it is.
    pub keep_target: bool,
}

impl Motion {
    /// Follows `node` of `rig`, after `pre`.
    pub fn new(rig: &Rig, node: usize, pre: Mat4) -> Motion {
        Motion { node, pre, rest_inverse: (pre * rig.world(node, None)).inverse(), keep_target: false }
    }

    /// Its world transform at `time`.
    pub fn world(&self, rig: &Rig, time: f32) -> Mat4 {
        self.pre * rig.world(self.node, Some(time))
    }

    /// The change from its rest pose to its pose at `time`.
    pub fn delta(&self, rig: &Rig, time: f32) -> Mat4 {
        self.world(rig, time) * self.rest_inverse
    }
}

/// A scene's motion: the rig, and per object, camera and light the node it follows (none
/// where the lists are shorter or hold `None`).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Animation {
    /// The nodes.
    pub rig: Rig,
    /// Per object.
    pub objects: Vec<Option<Motion>>,
    /// Per camera.
    pub cameras: Vec<Option<Motion>>,
    /// Per light.
    pub lights: Vec<Option<Motion>>,
    /// Objects whose meshes deform (skins, animated morph weights), posed on the GPU.
    pub deformers: Vec<super::deform::Deformer>,
}

impl Animation {
    /// The motion of object `o`, if it moves.
    pub fn object(&self, o: usize) -> Option<&Motion> {
        self.objects.get(o).and_then(Option::as_ref)
    }
    /// The motion of camera `c`, if it moves.
    pub fn camera(&self, c: usize) -> Option<&Motion> {
        self.cameras.get(c).and_then(Option::as_ref)
    }
    /// The motion of light `l`, if it moves.
    pub fn light(&self, l: usize) -> Option<&Motion> {
        self.lights.get(l).and_then(Option::as_ref)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn track(interpolation: Interpolation, period: f32) -> Track<Vec3> {
        Track {
            times: vec![0.0, 1.0, 3.0],
            values: vec![Vec3::ZERO, Vec3::X, Vec3::new(3.0, 0.0, 0.0)],
            tangents: Vec::new(),
            interpolation,
            period,
        }
    }

    #[test]
    fn tracks_interpolate_hold_and_loop() {
        let t = track(Interpolation::Linear, 0.0);
        assert_eq!(t.sample(-1.0), Vec3::ZERO);
        assert_eq!(t.sample(0.5), Vec3::new(0.5, 0.0, 0.0));
        assert_eq!(t.sample(2.0), Vec3::new(2.0, 0.0, 0.0));
        assert_eq!(t.sample(9.0), Vec3::new(3.0, 0.0, 0.0));
        let s = track(Interpolation::Step, 0.0);
        assert_eq!(s.sample(0.99), Vec3::ZERO);
        assert_eq!(s.sample(1.0), Vec3::X);
        let l = track(Interpolation::Linear, 4.0);
        assert_eq!(l.sample(4.5), l.sample(0.5));
        assert_eq!(l.sample(-3.5), l.sample(0.5));
    }

    #[test]
    fn cubic_passes_through_its_keys_with_its_tangents() {
        let c = track(Interpolation::Cubic, 0.0).with_catmull_rom();
        // Catmull-Rom tangent at the middle key: (3 - 0) / (3 - 0) = 1 per second.
        assert_eq!(c.tangents[1], [Vec3::X, Vec3::X]);
        assert!((c.sample(1.0) - Vec3::X).length() < 1e-6);
        // These keys lie on x = t: the spline gives back that line between them.
        assert!((c.sample(0.5).x - 0.5).abs() < 1e-5, "{}", c.sample(0.5));
        assert!((c.sample(2.0).x - 2.0).abs() < 1e-5, "{}", c.sample(2.0));
    }

    #[test]
    fn children_follow_their_parents() {
        let rest = Trs { translation: Vec3::ZERO, rotation: Quat::IDENTITY, scale: Vec3::ONE };
        let mut parent = Node { parent: None, rest, rest_matrix: rest.matrix(), channels: Channels::default() };
        parent.channels.translation = Some(track(Interpolation::Linear, 0.0));
        let rest1 = Trs { translation: Vec3::Y, ..rest };
        let child = Node { parent: Some(0), rest: rest1, rest_matrix: rest1.matrix(), channels: Channels::default() };
        let rig = Rig { nodes: vec![parent, child] };
        assert_eq!(rig.world(1, Some(2.0)).transform_point3(Vec3::ZERO), Vec3::new(2.0, 1.0, 0.0));
        assert_eq!(rig.world(1, None).transform_point3(Vec3::ZERO), Vec3::Y);
    }
}
