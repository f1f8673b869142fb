//! Texture shapes: dimension, layers and mip levels that can exist, and that fit the
//! texture's size where the size is known without an output (`Fixed`).

use crate::desc::{full_chain, Dimension, GraphDesc, Mips, SizeDesc, TextureDesc, TextureKind, MAX_MIPS};
use crate::diag::{Code, Diagnostics};
use crate::load::Parsed;

/// WebGPU's default limits, which every adapter offers.
const MAX_LAYERS: u32 = 256;
const MAX_EDGE_3D: u32 = 2048;

/// A texture's layers, samples, dimension, cube faces and mip levels can exist together.
pub(super) fn check_shape(parsed: &Parsed<GraphDesc>, i: usize, t: &TextureDesc, diags: &mut Diagnostics) {
    let at = |f: &str| format!("textures[{i}].{f}");
    let name = &t.name;
    check_layers(parsed, i, t, diags);
    let shaped = t.dimension != Dimension::D2 || t.mips != Mips::Levels(1);
    if shaped && t.samples > 1 {
        diags.push(parsed.error(
            Code::TextureShape,
            &at("samples"),
            format!("texture `{name}` has {} samples; multisampled textures are 2D, with one mip level", t.samples),
        ));
    }
    // An image's mip levels are generated from its file on upload.
    if t.dimension != Dimension::D2 && matches!(t.kind, TextureKind::Image(_)) {
        diags.push(parsed.error(
            Code::TextureShape,
            &at("dimension"),
            format!("image texture `{name}` is one 2D image (with its mip levels), as its file is"),
        ));
    }
    if matches!(t.dimension, Dimension::Cube | Dimension::CubeArray) {
        check_cube_square(parsed, i, t, diags);
    }
    if t.dimension == Dimension::D3 && t.format.is_depth() {
        diags.push(parsed.error(
            Code::TextureShape,
            &at("dimension"),
            format!("texture `{name}` is a 3D depth texture; depth formats are 2D, arrays or cubes"),
        ));
    }
    check_mips(parsed, i, t, diags);
}

/// The layer count fits the dimension (one for D2, six per cube) and WebGPU's limits.
fn check_layers(parsed: &Parsed<GraphDesc>, i: usize, t: &TextureDesc, diags: &mut Diagnostics) {
    let name = &t.name;
    let layers = t.layer_count();
    let layers_problem = match (t.dimension, layers) {
        (_, 0) => Some("has 0 layers".to_string()),
        (Dimension::D2, l) if l != 1 => Some(format!("is D2 with {l} layers; use D2Array for layers")),
        (Dimension::Cube, l) if l != 6 => {
            Some(format!("is a Cube with {l} layers; a cube has 6 (use CubeArray for more)"))
        }
        (Dimension::CubeArray, l) if l % 6 != 0 => {
            Some(format!("is a CubeArray with {l} layers; a cube array has a multiple of 6"))
        }
        (Dimension::D3, l) if l > MAX_EDGE_3D => {
            Some(format!("is 3D with depth {l}; at most {MAX_EDGE_3D} is allowed"))
        }
        (d, l) if d != Dimension::D3 && l > MAX_LAYERS => {
            Some(format!("has {l} layers; at most {MAX_LAYERS} are allowed"))
        }
        _ => None,
    };
    if let Some(p) = layers_problem {
        let field = if t.layers.is_some() { "layers" } else { "dimension" };
        diags.push(parsed.error(
            Code::TextureShape,
            &format!("textures[{i}].{field}"),
            format!("texture `{name}` {p}"),
        ));
    }
}

/// A cube's faces are square: its size is a square `Fixed` one.
fn check_cube_square(parsed: &Parsed<GraphDesc>, i: usize, t: &TextureDesc, diags: &mut Diagnostics) {
    let at = |f: &str| format!("textures[{i}].{f}");
    let name = &t.name;
    match t.size {
        SizeDesc::Fixed(w, h) if w == h => {}
        SizeDesc::Fixed(w, h) => diags.push(parsed.error(
            Code::CubeNotSquare,
            &at("size"),
            format!("cube texture `{name}` is {w}x{h}; cube faces are square"),
        )),
        other => diags.push(
            parsed
                .error(
                    Code::CubeNotSquare,
                    &at("dimension"),
                    format!("cube texture `{name}` has size {other:?}, which is square only for square outputs"),
                )
                .with_help("give cubes a `Fixed(n, n)` size"),
        ),
    }
}

/// The mip count is at least one, at most any texture's, and within a fixed size's chain.
fn check_mips(parsed: &Parsed<GraphDesc>, i: usize, t: &TextureDesc, diags: &mut Diagnostics) {
    let at = |f: &str| format!("textures[{i}].{f}");
    let name = &t.name;
    match t.mips {
        Mips::Levels(0) => {
            diags.push(parsed.error(Code::BadValue, &at("mips"), format!("texture `{name}` has 0 mip levels")))
        }
        Mips::Levels(n) if n > MAX_MIPS => diags.push(parsed.error(
            Code::MipsBeyondChain,
            &at("mips"),
            format!("texture `{name}` asks for {n} mip levels; no texture has more than {MAX_MIPS}"),
        )),
        Mips::Levels(n) => {
            if let SizeDesc::Fixed(w, h) = t.size {
                let chain = full_chain(t.max_edge((w, h)));
                if n > chain {
                    diags.push(parsed.error(
                        Code::MipsBeyondChain,
                        &at("mips"),
                        format!("texture `{name}` asks for {n} mip levels, but at {w}x{h} its full chain has {chain}"),
                    ));
                }
            }
        }
        Mips::Full => {}
    }
}
