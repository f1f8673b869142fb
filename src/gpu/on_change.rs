//! Passes that run on change (`run: OnChange`): recorded only in frames where what they make
//! is out of date, their persistent outputs keeping it for the frames they skip.
//!
//! A pass is out of date (stale) when the renderer is built and any persistent texture or
//! buffer it writes was created rather than kept, or when a rebuild finds the pass itself
//! changed: its description, its pipeline's description or shader text, or the contents of
//! an image it reads (all in one hash, compared by pass name with the previous renderer's).
//! Running makes it current and makes every on-change pass reading what it wrote stale, so
//! a chain of them (a cube, its mips, the maps filtered from them) runs in one frame.

use std::collections::HashMap;
use std::hash::{Hash, Hasher};

use smallvec::SmallVec;

use crate::compile::Compiled;
use crate::desc::{PassDesc, Run, ViewUse};

/// Per scheduled pass: whether it runs on change, whether it is stale, what it was built
/// from, and how often it ran.
#[derive(Clone, Debug, Default)]
pub(super) struct OnChange {
    on_change: Vec<bool>,
    stale: Vec<bool>,
    /// A hash of everything the pass's results depend on but its inputs' contents.
    keys: Vec<u64>,
    names: Vec<String>,
    /// The on-change passes that read what each pass writes (later in the order).
    downstream: Vec<SmallVec<[usize; 4]>>,
    /// Frames each pass was recorded in.
    runs: Vec<u64>,
}

/// A hash of the pass as built: its description, its pipeline's and that pipeline's shader
/// text, and the contents of the images it samples.
fn key(compiled: &Compiled, pass: &PassDesc, defines: &[&str], image_hash: &[Option<u64>]) -> u64 {
    let g = &compiled.graph;
    let mut h = std::collections::hash_map::DefaultHasher::new();
    format!("{pass:?}").hash(&mut h);
    if let Some(&pi) = pass.pipeline().and_then(|p| g.pipelines.get(p)) {
        format!("{:?}", g.desc.pipelines[pi]).hash(&mut h);
        if let Some(shader) = g.shader_paths.get(pi).and_then(|path| compiled.shaders.get(path)) {
            shader.gpu_source(defines).hash(&mut h);
        }
    }
    for u in pass.view_uses() {
        if let (ViewUse::Sampled, Some(&t)) = (u.usage, g.textures.get(u.texture)) {
            image_hash.get(t).copied().flatten().hash(&mut h);
        }
    }
    h.finish()
}

impl OnChange {
    /// Every scheduled pass of `compiled`, each on-change one stale.
    pub(super) fn new(compiled: &Compiled, defines: &[&str], image_hash: &[Option<u64>]) -> OnChange {
        let g = &compiled.graph;
        let order = &compiled.plan.order;
        let on_change: Vec<bool> = order.iter().map(|&p| g.desc.passes[p].run() == Run::OnChange).collect();
        let mut downstream = vec![SmallVec::new(); order.len()];
        for (k, &p) in order.iter().enumerate() {
            let writes = &g.pass_nodes[p].writes;
            for (j, &q) in order.iter().enumerate().skip(k + 1) {
                let reads = &g.pass_nodes[q].reads;
                let loads = g.pass_nodes[q].writes.iter().map(|(w, _)| w);
                if on_change[j] && reads.iter().chain(loads).any(|r| writes.iter().any(|(w, _)| w.texture == r.texture))
                {
                    downstream[k].push(j);
                }
            }
        }
        let keys = order
            .iter()
            .zip(&on_change)
            .map(|(&p, &oc)| if oc { key(compiled, &g.desc.passes[p], defines, image_hash) } else { 0 })
            .collect();
        OnChange {
            stale: on_change.clone(),
            on_change,
            keys,
            names: order.iter().map(|&p| g.desc.passes[p].name().to_owned()).collect(),
            downstream,
            runs: vec![0; order.len()],
        }
    }

    /// After the resources were made: an on-change pass stays current only where the
    /// previous renderer had it current with the same key, and none of its outputs is new
    /// (`writes_new(k)`). Staleness then flows down to the passes that read it.
    pub(super) fn refresh(&mut self, previous: Option<&OnChange>, writes_new: impl Fn(usize) -> bool) {
        let before: HashMap<&str, usize> =
            previous.map(|p| p.names.iter().enumerate().map(|(k, n)| (n.as_str(), k)).collect()).unwrap_or_default();
        for k in 0..self.names.len() {
            if !self.on_change[k] {
                continue;
            }
            let current = previous
                .zip(before.get(self.names[k].as_str()))
                .is_some_and(|(p, &old)| p.on_change[old] && !p.stale[old] && p.keys[old] == self.keys[k]);
            self.stale[k] = !current || writes_new(k);
        }
        for k in 0..self.stale.len() {
            if self.stale[k] {
                for &j in &self.downstream[k].clone() {
                    self.stale[j] = true;
                }
            }
        }
    }

    /// Whether scheduled pass `k` is skipped this frame.
    pub(super) fn skips(&self, k: usize) -> bool {
        self.on_change[k] && !self.stale[k]
    }

    /// Pass `k` was recorded: it is current, and what reads it is stale.
    pub(super) fn ran(&mut self, k: usize) {
        self.runs[k] += 1;
        if self.on_change[k] {
            self.stale[k] = false;
            for j in self.downstream[k].clone() {
                self.stale[j] = true;
            }
        }
    }

    /// Pass `k` runs again in the next frame (its parameters changed).
    pub(super) fn mark(&mut self, k: usize) {
        if self.on_change[k] {
            self.stale[k] = true;
        }
    }

    /// Every on-change pass runs again in the next frame (its outputs were made anew).
    pub(super) fn mark_all(&mut self) {
        self.stale.clone_from(&self.on_change);
    }

    /// Frames each scheduled pass was recorded in.
    pub(super) fn runs(&self) -> &[u64] {
        &self.runs
    }
}

/// A hash of an image's decoded contents, to tell a rebuild whether a file changed.
pub(super) fn image_hash(img: &image::DynamicImage) -> u64 {
    let mut h = std::collections::hash_map::DefaultHasher::new();
    (img.width(), img.height()).hash(&mut h);
    img.as_bytes().hash(&mut h);
    h.finish()
}
