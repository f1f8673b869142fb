//! The overlay's timeline, as data: the passes in schedule order with their last GPU times,
//! and each texture's lifetime as a bar over them (what `plan` prints), so the drawing only
//! lays out what is tested here.

use tidegraph::gpu::PassTiming;
use tidegraph::Compiled;

/// One pass, in schedule order.
#[derive(Debug, PartialEq)]
pub struct Column {
    pub name: String,
    /// GPU milliseconds of the last timed frame, where the adapter has timestamps.
    pub gpu_ms: Option<f64>,
}

/// A texture alive from column `first` to `last`, touched at `used`.
#[derive(Debug, PartialEq)]
pub struct Bar {
    pub texture: String,
    pub first: usize,
    pub last: usize,
    pub used: Vec<usize>,
}

#[derive(Debug, PartialEq)]
pub struct Timeline {
    pub passes: Vec<Column>,
    /// Textures the schedule touches, in declaration order.
    pub bars: Vec<Bar>,
}

/// The timeline of `c`'s schedule with `timings` (matched by pass name).
pub fn timeline(c: &Compiled, timings: &[PassTiming]) -> Timeline {
    let g = &c.graph;
    let order = &c.plan.order;
    let passes = order
        .iter()
        .map(|&p| {
            let name = g.desc.passes[p].name().to_owned();
            let gpu_ms = timings.iter().find(|t| t.name == name).and_then(|t| t.gpu_ms);
            Column { name, gpu_ms }
        })
        .collect();
    let bars = g
        .desc
        .textures
        .iter()
        .enumerate()
        .filter_map(|(t, desc)| {
            let l = c.plan.lifetimes[t]?;
            let used = (0..order.len())
                .filter(|&pos| {
                    let node = &g.pass_nodes[order[pos]];
                    node.reads.iter().any(|r| r.texture == t) || node.writes.iter().any(|w| w.0.texture == t)
                })
                .collect();
            Some(Bar { texture: desc.name.clone(), first: l.first, last: l.last, used })
        })
        .collect();
    Timeline { passes, bars }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn passes_in_order_with_their_times_and_textures_as_bars() {
        let graph = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("graphs/mirror_floor.ron");
        let c = tidegraph::compile(&graph, None).unwrap_or_else(|e| panic!("{e}"));
        let timings = [PassTiming { name: "floor".into(), gpu_ms: Some(0.25), cpu_us: 3.0 }];
        let t = timeline(&c, &timings);
        // The floor draws the reflection that the reflection pass makes, over the main pass's
        // picture: it comes last.
        let names: Vec<&str> = t.passes.iter().map(|p| p.name.as_str()).collect();
        let at = |n: &str| names.iter().position(|p| *p == n).unwrap_or_else(|| panic!("{n} in {names:?}"));
        assert_eq!(names.len(), 3);
        assert_eq!(at("floor"), 2);
        assert_eq!(t.passes[2].gpu_ms, Some(0.25));
        assert!(t.passes[..2].iter().all(|p| p.gpu_ms.is_none()));
        let bar = |n: &str| t.bars.iter().find(|b| b.texture == n).unwrap_or_else(|| panic!("no bar {n}"));
        let reflection = bar("reflection");
        assert_eq!(reflection.used, [at("reflection"), 2]);
        assert_eq!((reflection.first, reflection.last), (at("reflection"), 2));
        // Its depth lives in its own pass only.
        let depth = bar("reflection_depth");
        assert_eq!(
            (depth.first, depth.last, depth.used.clone()),
            (at("reflection"), at("reflection"), vec![at("reflection")])
        );
        assert_eq!(bar("frame").used, [at("main"), 2]);
    }
}
