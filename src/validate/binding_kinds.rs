//! Whether what the graph puts at a binding fits the kind the shader declares there, and the
//! WGSL type names the help messages suggest.

use crate::desc::{Dimension, GraphDesc, SampleType};
use crate::diag::Code;
use crate::shader::{BindingKind, SampleKind};

use super::bindings::Provided;

/// Why a provided resource does not fit the declaration, if it does not.
pub(super) fn kind_problem(what: &Provided, kind: &BindingKind, g: &GraphDesc) -> Option<(Code, String)> {
    use BindingKind as K;
    match (what, kind) {
        (Provided::Frame, K::Uniform { type_name, .. }) if type_name.as_deref() == Some("TgFrame") => None,
        (Provided::Frame, _) => kind_err("declare it `var<uniform> frame: TgFrame`"),
        (Provided::Object, K::Uniform { type_name, .. }) if type_name.as_deref() == Some("TgObject") => None,
        (Provided::Object, _) => kind_err("declare it `var<uniform> object: TgObject`"),
        (Provided::Texture(t, view), K::Texture { sample, multisampled, dim, arrayed }) => {
            texture_problem(g, *t, *view, (*sample, *multisampled), wgsl_dimension(*dim, *arrayed))
        }
        (Provided::Texture(..), _) => kind_err("declare a texture there"),
        (Provided::Storage(t, view), K::StorageTexture { format, access, dim, arrayed }) => {
            storage_problem(g, *t, *view, (*format, *access), wgsl_dimension(*dim, *arrayed))
        }
        (Provided::Storage(..), _) => kind_err("declare a `texture_storage_2d` there"),
        (Provided::Sampler(s) | Provided::MaterialSampler(s), K::Sampler { comparison }) => {
            sampler_problem(g, *s, *comparison)
        }
        (Provided::Sampler(_) | Provided::MaterialSampler(_), _) => kind_err("declare a `sampler` there"),
        (Provided::Params, K::Uniform { type_name, .. })
            if !matches!(type_name.as_deref(), Some("TgFrame") | Some("TgObject")) =>
        {
            None
        }
        (Provided::Params, _) => kind_err("declare a `var<uniform>` of your own parameter struct"),
        (Provided::MaterialTexture(_), K::Texture { sample: SampleKind::Float, multisampled: false, .. }) => None,
        (Provided::MaterialTexture(_), _) => kind_err("declare it `texture_2d<f32>`"),
        (Provided::MaterialFactors, K::Uniform { type_name, .. }) if type_name.as_deref() == Some("TgMaterial") => None,
        (Provided::MaterialFactors, _) => kind_err("declare it `var<uniform> material: TgMaterial`"),
        (Provided::SlotSampler(_), K::Sampler { comparison: false }) => None,
        (Provided::SlotSampler(_), _) => kind_err("declare it `sampler`"),
        // Checked by `buffers::binding_problem`, which knows the buffers' sizes.
        (Provided::Buffer(_), _) => None,
    }
}

/// A binding of the wrong kind, with the help that says what to declare.
fn kind_err(help: impl Into<String>) -> Option<(Code, String)> {
    Some((Code::BindingKindMismatch, help.into()))
}

/// A sampled texture against a `texture_*` declaration (its sample kind and multisampling,
/// and the dimension `declared` there): the view's dimension first, then the sample type.
fn texture_problem(
    g: &GraphDesc,
    t: usize,
    view: Option<Dimension>,
    (sample, multisampled): (SampleKind, bool),
    declared: Option<Dimension>,
) -> Option<(Code, String)> {
    let tex = &g.textures[t];
    let want = match tex.format.sample_type() {
        SampleType::Depth => SampleKind::Depth,
        SampleType::Uint => SampleKind::Uint,
        SampleType::Sint => SampleKind::Sint,
        SampleType::Filterable | SampleType::Unfilterable => SampleKind::Float,
    };
    let ms = tex.samples > 1;
    if let Some(view) = view.filter(|v| Some(*v) != declared) {
        Some((
            Code::ViewDimensionMismatch,
            format!(
                "the view is {view:?}: declare it `{}`, or bind a view of the declared dimension with `view: (dimension: ..)`",
                texture_type(view, want)
            ),
        ))
    } else if sample != want || multisampled != ms {
        let decl = match (want, ms) {
            (SampleKind::Depth, true) => "texture_depth_multisampled_2d".to_string(),
            (w, true) => format!("texture_multisampled_2d<{}>", scalar_name(w)),
            (w, false) => texture_type(view.unwrap_or(Dimension::D2), w),
        };
        if sample != want {
            let words = sample_words(want);
            Some((Code::SampleTypeMismatch, format!("{:?} samples as {words}: declare it `{decl}`", tex.format)))
        } else {
            kind_err(format!("declare it `{decl}`"))
        }
    } else {
        None
    }
}

/// A storage texture against a `texture_storage_*` declaration (its format and access, and
/// the dimension `declared` there): storable at all, the view's dimension, the format, then
/// the access WebGPU allows.
fn storage_problem(
    g: &GraphDesc,
    t: usize,
    view: Option<Dimension>,
    (format, access): (naga::StorageFormat, naga::StorageAccess),
    declared: Option<Dimension>,
) -> Option<(Code, String)> {
    let tex = &g.textures[t];
    let Some(want) = tex.format.storage_format() else {
        return Some((Code::StorageMismatch, format!("{:?} cannot be a storage texture", tex.format)));
    };
    let read_write = access.contains(naga::StorageAccess::LOAD | naga::StorageAccess::STORE);
    if let Some(view) = view.filter(|v| Some(*v) != declared) {
        Some((
            Code::ViewDimensionMismatch,
            format!("the view is {view:?}: declare it `{}<{}, write>`", storage_type(view), storage_name(want)),
        ))
    } else if want != format {
        Some((
            Code::StorageMismatch,
            format!("declare it `{}<{}, write>`", storage_type(view.unwrap_or(Dimension::D2)), storage_name(want)),
        ))
    } else if !access.contains(naga::StorageAccess::STORE) {
        Some((Code::StorageMismatch, "a `Storage` input is written: declare it `write` or `read_write`".into()))
    } else if read_write
        && !matches!(want, naga::StorageFormat::R32Float | naga::StorageFormat::R32Uint | naga::StorageFormat::R32Sint)
    {
        Some((
            Code::StorageMismatch,
            format!(
                "WebGPU allows `read_write` storage only for r32float, r32uint and r32sint, not {}",
                storage_name(want)
            ),
        ))
    } else {
        None
    }
}

/// A graph sampler against a `sampler` or `sampler_comparison` declaration.
fn sampler_problem(g: &GraphDesc, s: usize, comparison: bool) -> Option<(Code, String)> {
    let cmp = g.samplers[s].compare.is_some();
    if cmp == comparison {
        None
    } else if cmp {
        kind_err("the graph's sampler compares: declare it `sampler_comparison`")
    } else {
        kind_err("the graph's sampler does not compare: declare it `sampler`")
    }
}

/// A WGSL declaration's dimension.
fn wgsl_dimension(dim: naga::ImageDimension, arrayed: bool) -> Option<Dimension> {
    use naga::ImageDimension as I;
    Some(match (dim, arrayed) {
        (I::D2, false) => Dimension::D2,
        (I::D2, true) => Dimension::D2Array,
        (I::Cube, false) => Dimension::Cube,
        (I::Cube, true) => Dimension::CubeArray,
        (I::D3, _) => Dimension::D3,
        (I::D1, _) => return None,
    })
}

fn scalar_name(k: SampleKind) -> &'static str {
    match k {
        SampleKind::Uint => "u32",
        SampleKind::Sint => "i32",
        _ => "f32",
    }
}

fn sample_words(k: SampleKind) -> &'static str {
    match k {
        SampleKind::Float => "floats",
        SampleKind::Uint => "unsigned integers",
        SampleKind::Sint => "signed integers",
        SampleKind::Depth => "depth",
    }
}

/// The WGSL type of a sampled texture of a view dimension.
fn texture_type(d: Dimension, sample: SampleKind) -> String {
    let base = match d {
        Dimension::D2 => "2d",
        Dimension::D2Array => "2d_array",
        Dimension::Cube => "cube",
        Dimension::CubeArray => "cube_array",
        Dimension::D3 => "3d",
    };
    match sample {
        SampleKind::Depth => format!("texture_depth_{base}"),
        SampleKind::Float => format!("texture_{base}<f32>"),
        SampleKind::Sint => format!("texture_{base}<i32>"),
        SampleKind::Uint => format!("texture_{base}<u32>"),
    }
}

/// The WGSL type of a storage texture of a view dimension.
fn storage_type(d: Dimension) -> &'static str {
    match d {
        Dimension::D2Array => "texture_storage_2d_array",
        Dimension::D3 => "texture_storage_3d",
        _ => "texture_storage_2d",
    }
}

fn storage_name(f: naga::StorageFormat) -> &'static str {
    match f {
        naga::StorageFormat::Rgba8Unorm => "rgba8unorm",
        naga::StorageFormat::Rgba16Float => "rgba16float",
        naga::StorageFormat::R32Float => "r32float",
        naga::StorageFormat::Rgba32Float => "rgba32float",
        naga::StorageFormat::R32Uint => "r32uint",
        naga::StorageFormat::Rg32Uint => "rg32uint",
        naga::StorageFormat::Rgba32Uint => "rgba32uint",
        naga::StorageFormat::R32Sint => "r32sint",
        naga::StorageFormat::Rgba16Uint => "rgba16uint",
        _ => "?",
    }
}
