//! The part of its target a render pass draws into (viewport) or keeps (scissor).

use serde::Deserialize;

/// A rectangle of a pass's target, from its top-left corner.
#[derive(Clone, Copy, Debug, PartialEq, Deserialize)]
pub enum Region {
    /// In pixels.
    Pixels {
        /// Left edge.
        x: u32,
        /// Top edge.
        y: u32,
        /// Width.
        width: u32,
        /// Height.
        height: u32,
    },
    /// In fractions of the target's width and height, 0 to 1.
    Fraction {
        /// Left edge.
        x: f32,
        /// Top edge.
        y: f32,
        /// Width.
        width: f32,
        /// Height.
        height: f32,
    },
}

impl Region {
    /// The rectangle in pixels (x, y, width, height) for a target of `size`: fractions are
    /// rounded to the nearest pixel edge.
    pub fn pixels(&self, size: (u32, u32)) -> [u32; 4] {
        match *self {
            Region::Pixels { x, y, width, height } => [x, y, width, height],
            Region::Fraction { x, y, width, height } => {
                let edge = |f: f32, n: u32| ((f * n as f32).round().max(0.0) as u32).min(n);
                let (x0, y0) = (edge(x, size.0), edge(y, size.1));
                let (x1, y1) = (edge(x + width, size.0), edge(y + height, size.1));
                [x0, y0, x1.saturating_sub(x0), y1.saturating_sub(y0)]
            }
        }
    }

    /// Why it cannot be drawn into on a target of `size`, if it cannot.
    pub fn problem(&self, size: Option<(u32, u32)>) -> Option<(bool, String)> {
        if let Region::Fraction { x, y, width, height } = *self {
            if ![x, y, width, height].iter().all(|v| v.is_finite()) {
                return Some((false, "its fractions must be finite numbers".into()));
            }
            if width <= 0.0 || height <= 0.0 {
                return Some((true, format!("it is {width} x {height} of the target: nothing would be drawn")));
            }
            if x < 0.0 || y < 0.0 || x + width > 1.0 + 1e-6 || y + height > 1.0 + 1e-6 {
                return Some((
                    false,
                    format!("from ({x}, {y}), {width} x {height} of the target reaches outside it (0 to 1)"),
                ));
            }
        }
        if let Region::Pixels { width: 0, .. } | Region::Pixels { height: 0, .. } = self {
            return Some((true, "it is zero pixels wide or tall: nothing would be drawn".into()));
        }
        let size = size?;
        let [x, y, w, h] = self.pixels(size);
        if w == 0 || h == 0 {
            return Some((true, format!("on a {}x{} target it covers no pixel", size.0, size.1)));
        }
        if u64::from(x) + u64::from(w) > u64::from(size.0) || u64::from(y) + u64::from(h) > u64::from(size.1) {
            return Some((false, format!("({x}, {y}) {w}x{h} reaches outside the {}x{} target", size.0, size.1)));
        }
        None
    }
}
