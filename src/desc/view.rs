//! Views: the part of a texture a pass uses (a mip level or a range of them, a layer or a
//! range, a cube face) and the dimension it is seen as. One description for attachments,
//! inputs and copies, resolved by one function, so validation, scheduling and the GPU agree.

use serde::Deserialize;

use super::{Dimension, Mips, SizeDesc, TextureDesc, MAX_MIPS};

/// Which part of a texture a pass uses; everything, seen as the texture's own dimension, by
/// default.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(rename = "View")]
pub struct ViewDesc {
    /// One mip level.
    #[serde(default)]
    pub mip: Option<u32>,
    /// Mip levels `first` to `last`, both included.
    #[serde(default)]
    pub mips: Option<(u32, u32)>,
    /// One array layer.
    #[serde(default)]
    pub layer: Option<u32>,
    /// Layers `first` to `last`, both included.
    #[serde(default)]
    pub layers: Option<(u32, u32)>,
    /// One face of a cube (its layer).
    #[serde(default)]
    pub face: Option<Face>,
    /// The dimension the view is seen as.
    #[serde(default)]
    pub dimension: Option<Dimension>,
}

/// A cube face, in layer order.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Deserialize)]
#[allow(missing_docs)]
pub enum Face {
    PosX,
    NegX,
    PosY,
    NegY,
    PosZ,
    NegZ,
}

/// A resolved view: mip levels and layers as (first, count), and a dimension. A count of
/// `u32::MAX` mips means "to the end of the chain", for full chains whose length is known
/// only at an output size.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct View {
    /// First mip level and count.
    pub mips: (u32, u32),
    /// First layer and count.
    pub layers: (u32, u32),
    /// The dimension it is seen as.
    pub dimension: Dimension,
}

/// How a pass uses a view: what it may be.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ViewUse {
    /// A colour or depth attachment: one mip of one layer.
    Attachment,
    /// A storage texture: one mip level.
    Storage,
    /// A sampled texture.
    Sampled,
    /// A copy's source or destination: one mip level.
    Copy,
}

/// Why a view cannot be made: a diagnostic code's kind, the field at fault, and words.
#[derive(Clone, Debug, PartialEq)]
pub struct ViewError {
    /// Out of range (E0703) rather than impossible (E0704).
    pub out_of_range: bool,
    /// The view's field the message is about.
    pub field: &'static str,
    /// What is wrong.
    pub message: String,
}

fn bad(field: &'static str, message: String) -> ViewError {
    ViewError { out_of_range: false, field, message }
}

fn out_of_range(field: &'static str, message: String) -> ViewError {
    ViewError { out_of_range: true, field, message }
}

impl TextureDesc {
    /// Mip levels when known without an output size: a count, or the full chain of a fixed
    /// size.
    pub fn known_mips(&self) -> Option<u32> {
        match (self.mips, self.size) {
            (Mips::Levels(n), _) => Some(n),
            (Mips::Full, SizeDesc::Fixed(w, h)) => Some(self.mip_count((w, h))),
            (Mips::Full, _) => None,
        }
    }

    /// The view of the whole texture, as its own dimension.
    pub fn whole_view(&self) -> View {
        View {
            mips: (0, self.known_mips().unwrap_or(u32::MAX)),
            layers: (0, self.array_layers()),
            dimension: self.dimension,
        }
    }
}

impl ViewDesc {
    /// The view of `tex` this describes, for a use; checks ranges against what is known
    /// without an output size (full chains of relative sizes are checked on the device).
    pub fn resolve(&self, tex: &TextureDesc, usage: ViewUse) -> Result<View, ViewError> {
        let mips_total = tex.known_mips();
        let mips = self.mip_range(tex)?;
        let layers = self.layer_range(tex)?;
        let dimension = self.dimension_of(tex, layers)?;
        let one_mip = mips.1 == 1 || mips_total == Some(1) && mips.1 == u32::MAX;
        let mips = if one_mip { (mips.0, 1) } else { mips };
        check_use(tex, usage, one_mip, layers, dimension)?;
        Ok(View { mips, layers, dimension })
    }

    /// The first mip level and count the view names (`u32::MAX` for the rest of a chain not
    /// known yet), within the levels `tex` has where they are known.
    fn mip_range(&self, tex: &TextureDesc) -> Result<(u32, u32), ViewError> {
        let mips_total = tex.known_mips();
        // No texture has a level past 31: refused first, so the arithmetic below stays small.
        if let Some(m) = self.mip.or(self.mips.map(|(_, last)| last)).filter(|&m| m >= MAX_MIPS) {
            let field = if self.mip.is_some() { "mip" } else { "mips" };
            return Err(out_of_range(
                field,
                format!("`{}` cannot have mip level {m}: no texture has more than {MAX_MIPS} levels", tex.name),
            ));
        }
        let mips = match (self.mip, self.mips) {
            (Some(_), Some(_)) => return Err(bad("mips", "give `mip` or `mips`, not both".into())),
            (Some(m), None) => (m, 1),
            (None, Some((a, b))) if b < a => {
                return Err(bad("mips", format!("mips ({a}, {b}) run backwards; give (first, last)")))
            }
            (None, Some((a, b))) => (a, b - a + 1),
            (None, None) => (0, mips_total.unwrap_or(u32::MAX)),
        };
        // A count of 0 is refused with the texture (E0702), not once per view.
        if let (Some(total @ 1..), true) = (mips_total, mips.1 != u32::MAX) {
            let last = (mips.0 + mips.1).saturating_sub(1);
            if last >= total {
                let field = if self.mip.is_some() { "mip" } else { "mips" };
                return Err(out_of_range(
                    field,
                    format!(
                        "`{}` has {total} mip level(s) (0 to {}); the view reaches level {last}",
                        tex.name,
                        total - 1
                    ),
                ));
            }
        }
        Ok(mips)
    }

    /// The first layer and count the view names: by one of `layer`, `layers` and `face`
    /// (none for a 3D texture, a face only of a cube), within the layers `tex` has.
    fn layer_range(&self, tex: &TextureDesc) -> Result<(u32, u32), ViewError> {
        let layers_total = tex.array_layers();
        let is_cube = matches!(tex.dimension, Dimension::Cube | Dimension::CubeArray);
        let picks = [self.layer.is_some(), self.layers.is_some(), self.face.is_some()];
        if picks.iter().filter(|&&p| p).count() > 1 {
            return Err(bad("layers", "give one of `layer`, `layers` and `face`".into()));
        }
        if tex.dimension == Dimension::D3 && picks.iter().any(|&p| p) {
            return Err(bad("layers", format!("`{}` is 3D: a view sees its whole depth, it has no layers", tex.name)));
        }
        if self.face.is_some() && tex.dimension != Dimension::Cube {
            let hint = if is_cube { "; for a cube array, name `layer: 6 * cube + face`" } else { "" };
            return Err(bad("face", format!("`{}` is {:?}, not a Cube{hint}", tex.name, tex.dimension)));
        }
        let layers = match (self.layer, self.layers, self.face) {
            (Some(l), _, _) => (l, 1),
            (_, Some((a, b)), _) if b < a => {
                return Err(bad("layers", format!("layers ({a}, {b}) run backwards; give (first, last)")))
            }
            // Saturated: a count past `layers_total` is refused just below, by its last layer.
            (_, Some((a, b)), _) => (a, (b - a).saturating_add(1)),
            (_, _, Some(f)) => (f as u32, 1),
            _ => (0, layers_total),
        };
        // In 64 bits: `layer: 4294967295` reaches past any count.
        let last = match self.layers {
            Some((_, b)) => u64::from(b),
            None => (u64::from(layers.0) + u64::from(layers.1)).saturating_sub(1),
        };
        if layers_total > 0 && last >= u64::from(layers_total) {
            let field = if self.layer.is_some() { "layer" } else { "layers" };
            return Err(out_of_range(
                field,
                format!(
                    "`{}` has {layers_total} layer(s) (0 to {}); the view reaches layer {}",
                    tex.name,
                    layers_total.saturating_sub(1),
                    last
                ),
            ));
        }
        Ok(layers)
    }

    /// The dimension the view is seen as (given, or that of what it names), where it can
    /// be made of `layers` of `tex`.
    fn dimension_of(&self, tex: &TextureDesc, layers: (u32, u32)) -> Result<Dimension, ViewError> {
        let whole_layers = layers == (0, tex.array_layers());
        let dimension = match self.dimension {
            Some(d) => d,
            None if tex.dimension == Dimension::D3 => Dimension::D3,
            None if whole_layers && self.layer.is_none() && self.face.is_none() => tex.dimension,
            None if layers.1 == 1 && self.layers.is_none() => Dimension::D2,
            None => Dimension::D2Array,
        };
        let fits = match dimension {
            Dimension::D2 => layers.1 == 1 && tex.dimension != Dimension::D3,
            Dimension::D2Array => tex.dimension != Dimension::D3,
            Dimension::Cube => layers.1 == 6 && square(tex),
            Dimension::CubeArray => layers.1.is_multiple_of(6) && square(tex),
            Dimension::D3 => tex.dimension == Dimension::D3,
        };
        if !fits {
            return Err(bad(
                "dimension",
                format!(
                    "a {dimension:?} view cannot be made of {} layer(s) of `{}` ({:?})",
                    layers.1, tex.name, tex.dimension
                ),
            ));
        }
        Ok(dimension)
    }
}

/// A view fits its use: an attachment is one mip level of one layer (not of a 3D texture),
/// a storage or copy view one mip level.
fn check_use(
    tex: &TextureDesc,
    usage: ViewUse,
    one_mip: bool,
    layers: (u32, u32),
    dimension: Dimension,
) -> Result<(), ViewError> {
    match usage {
        ViewUse::Attachment if !one_mip || layers.1 != 1 || dimension == Dimension::D3 => Err(bad(
            "mip",
            format!(
                "an attachment is one mip level of one layer of a 2D texture, array or cube; name one with `view: (mip: M, layer: L)` (`{}` is {:?} with {} mip level(s) and {} layer(s))",
                tex.name,
                tex.dimension,
                tex.known_mips().map_or("a full chain of".into(), |m| m.to_string()),
                tex.array_layers()
            ),
        )),
        ViewUse::Storage | ViewUse::Copy if !one_mip => Err(bad(
            "mip",
            format!("a storage or copy view is one mip level; name it with `view: (mip: M)` (`{}` has several)", tex.name),
        )),
        _ => Ok(()),
    }
}

/// Whether a texture's layers are square (cubes are, and so are `Fixed(n, n)` sizes).
fn square(tex: &TextureDesc) -> bool {
    matches!(tex.dimension, Dimension::Cube | Dimension::CubeArray)
        || matches!(tex.size, SizeDesc::Fixed(w, h) if w == h)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::desc::Format;

    fn tex(dimension: Dimension, layers: Option<u32>, mips: Mips) -> TextureDesc {
        TextureDesc {
            name: "t".into(),
            format: Format::Rgba8Unorm,
            size: SizeDesc::Output,
            samples: 1,
            kind: Default::default(),
            dimension,
            layers,
            mips,
        }
    }

    #[test]
    fn the_largest_indices_are_out_of_range_not_overflows() {
        let array = tex(Dimension::D2Array, Some(4), Mips::Full);
        let cases = [
            ViewDesc { mip: Some(u32::MAX), ..Default::default() },
            ViewDesc { mips: Some((0, u32::MAX)), ..Default::default() },
            ViewDesc { layer: Some(u32::MAX), ..Default::default() },
            ViewDesc { layers: Some((0, u32::MAX)), ..Default::default() },
            ViewDesc { layers: Some((u32::MAX, u32::MAX)), ..Default::default() },
        ];
        for v in cases {
            let e = v.resolve(&array, ViewUse::Sampled).expect_err("out of range");
            assert!(e.out_of_range, "{v:?}: {e:?}");
            assert!(e.message.contains("4294967295"), "{v:?}: {}", e.message);
        }
        // Known counts still give their ranges.
        let four = tex(Dimension::D2Array, Some(4), Mips::Levels(3));
        let e = ViewDesc { layers: Some((2, 4)), ..Default::default() }.resolve(&four, ViewUse::Sampled).unwrap_err();
        assert!(e.message.contains("reaches layer 4"), "{}", e.message);
        let e = ViewDesc { mip: Some(3), ..Default::default() }.resolve(&four, ViewUse::Sampled).unwrap_err();
        assert!(e.message.contains("reaches level 3"), "{}", e.message);
    }

    #[test]
    fn zero_counts_leave_their_error_to_the_texture() {
        let none = tex(Dimension::D2Array, Some(0), Mips::Levels(0));
        assert!(ViewDesc::default().resolve(&none, ViewUse::Sampled).is_ok());
    }
}
