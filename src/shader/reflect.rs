//! What a naga module declares: its bindings, their kinds, uniform struct members, and entry
//! points.

use std::collections::BTreeMap;

use naga::{AddressSpace, ImageClass, ImageDimension, Module, ScalarKind, TypeInner};

/// The kind of a WGSL resource binding.
#[derive(Clone, Debug, PartialEq)]
pub enum BindingKind {
    /// `var<uniform>` of a struct type.
    Uniform {
        /// The struct's name (`TgFrame`, `TgObject`, or the shader's own).
        type_name: Option<String>,
        /// Its size in bytes.
        size: u32,
        /// Its members, for parameter blocks.
        members: Vec<Member>,
    },
    /// `var<storage>`.
    StorageBuffer {
        /// The type's name, where it has one.
        type_name: Option<String>,
        /// `read_write` (else `read`).
        read_write: bool,
        /// Bytes before a runtime-sized array, or the whole size of a sized type.
        size: u32,
        /// The runtime-sized array's element stride; 0 for a sized type.
        stride: u32,
    },
    /// A sampled texture.
    Texture {
        /// What it returns.
        sample: SampleKind,
        /// 2D, cube, ...
        dim: ImageDimension,
        /// Whether it is an array.
        arrayed: bool,
        /// `texture_multisampled_2d`.
        multisampled: bool,
    },
    /// A storage texture.
    StorageTexture {
        /// Its declared format.
        format: naga::StorageFormat,
        /// Read, write or both.
        access: naga::StorageAccess,
        /// 2D or 3D.
        dim: ImageDimension,
        /// Whether it is an array.
        arrayed: bool,
    },
    /// A sampler.
    Sampler {
        /// `sampler_comparison`.
        comparison: bool,
    },
}

impl BindingKind {
    /// A short description for messages.
    pub fn describe(&self) -> String {
        match self {
            BindingKind::Uniform { type_name, .. } => {
                format!("a uniform buffer ({})", type_name.as_deref().unwrap_or("unnamed type"))
            }
            BindingKind::StorageBuffer { read_write, type_name, .. } => format!(
                "a {} storage buffer ({})",
                if *read_write { "read_write" } else { "read-only" },
                type_name.as_deref().unwrap_or("unnamed type")
            ),
            BindingKind::Texture { sample, multisampled, dim, arrayed } => {
                let ms = if *multisampled { "multisampled " } else { "" };
                let shape = match (dim, arrayed) {
                    (ImageDimension::D2, false) => "",
                    (ImageDimension::D2, true) => " 2D array",
                    (ImageDimension::Cube, false) => " cube",
                    (ImageDimension::Cube, true) => " cube array",
                    (ImageDimension::D3, _) => " 3D",
                    (ImageDimension::D1, _) => " 1D",
                };
                format!("a {ms}{}{shape} texture", sample.describe())
            }
            BindingKind::StorageTexture { format, dim, arrayed, .. } => {
                let shape = match (dim, arrayed) {
                    (ImageDimension::D2, false) => "",
                    (ImageDimension::D2, true) => " 2D array",
                    (ImageDimension::D3, _) => " 3D",
                    _ => " 1D",
                };
                format!("a{shape} storage texture ({format:?})")
            }
            BindingKind::Sampler { comparison: true } => "a comparison sampler".into(),
            BindingKind::Sampler { comparison: false } => "a sampler".into(),
        }
    }
}

/// What a sampled texture returns.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SampleKind {
    /// `texture_2d<f32>`.
    Float,
    /// `texture_2d<i32>`.
    Sint,
    /// `texture_2d<u32>`.
    Uint,
    /// `texture_depth_2d`.
    Depth,
}

impl SampleKind {
    fn describe(self) -> &'static str {
        match self {
            SampleKind::Float => "float",
            SampleKind::Sint => "signed integer",
            SampleKind::Uint => "unsigned integer",
            SampleKind::Depth => "depth",
        }
    }
}

/// A member of a uniform struct.
#[derive(Clone, Debug, PartialEq)]
pub struct Member {
    /// Its name.
    pub name: String,
    /// Byte offset in the struct.
    pub offset: u32,
    /// Its scalar kind and component count, when it is a scalar or vector.
    pub shape: Option<(ScalarKind, u8)>,
}

/// One resource binding of a shader.
#[derive(Clone, Debug, PartialEq)]
pub struct ShaderBinding {
    /// The variable's name.
    pub name: String,
    /// What it is.
    pub kind: BindingKind,
    /// Byte offset of its declaration in the shader text.
    pub offset: usize,
    /// The entry points that use it: a file may hold several (a fragment and a compute
    /// version of one effect), and a pipeline binds only what its own entry points use.
    pub used_by: Vec<String>,
}

/// An entry point.
#[derive(Clone, Debug, PartialEq)]
pub struct EntryPoint {
    /// Its name.
    pub name: String,
    /// Vertex, fragment or compute.
    pub stage: naga::ShaderStage,
    /// Workgroup size, for compute.
    pub workgroup_size: [u32; 3],
    /// Its `@location` inputs (vertex attributes, or what a fragment stage reads).
    pub inputs: Vec<StageIo>,
    /// Its `@location` outputs (what a vertex stage passes on, or colour targets).
    pub outputs: Vec<StageIo>,
    /// Byte offset of `fn name` in the shader text, for messages.
    pub offset: usize,
}

/// One `@location` value crossing a stage boundary.
#[derive(Clone, Debug, PartialEq)]
pub struct StageIo {
    /// The argument's or member's name.
    pub name: String,
    /// Its `@location`.
    pub location: u32,
    /// Scalar kind and component count; `None` for types that cannot cross (matrices).
    pub shape: Option<(ScalarKind, u8)>,
    /// Interpolation with WGSL's defaults applied: perspective for floats, flat otherwise.
    pub interpolation: naga::Interpolation,
    /// Sampling with WGSL's default (centre) applied.
    pub sampling: naga::Sampling,
    /// Byte offset of its declaration (the struct or the function), for messages.
    pub offset: usize,
}

/// The `@location` values of one argument or result type, looking into structs.
fn stage_io(
    module: &Module,
    ty: naga::Handle<naga::Type>,
    binding: Option<&naga::Binding>,
    name: &str,
    offset: usize,
) -> Vec<StageIo> {
    let shape = |t: naga::Handle<naga::Type>| match &module.types[t].inner {
        TypeInner::Scalar(s) => Some((s.kind, 1)),
        TypeInner::Vector { size, scalar } => Some((scalar.kind, *size as u8)),
        _ => None,
    };
    let one = |b: &naga::Binding, t, name: &str, offset| match b {
        naga::Binding::Location { location, interpolation, sampling, .. } => {
            let shape = shape(t);
            let float = matches!(shape, Some((ScalarKind::Float, _)));
            Some(StageIo {
                name: name.to_owned(),
                location: *location,
                shape,
                interpolation: interpolation.unwrap_or(if float {
                    naga::Interpolation::Perspective
                } else {
                    naga::Interpolation::Flat
                }),
                sampling: sampling.unwrap_or(naga::Sampling::Center),
                offset,
            })
        }
        naga::Binding::BuiltIn(_) => None,
    };
    match (binding, &module.types[ty].inner) {
        (Some(b), _) => one(b, ty, name, offset).into_iter().collect(),
        (None, TypeInner::Struct { members, .. }) => {
            let at = module.types.get_span(ty).to_range().map_or(offset, |r| r.start);
            members.iter().filter_map(|m| one(m.binding.as_ref()?, m.ty, m.name.as_deref().unwrap_or(""), at)).collect()
        }
        _ => Vec::new(),
    }
}

/// Bindings by (group, binding), and entry points; `text` is the shader's own text, to
/// locate entry points in.
pub fn reflect(
    module: &Module,
    info: &naga::valid::ModuleInfo,
    text: &str,
) -> (BTreeMap<(u32, u32), ShaderBinding>, Vec<EntryPoint>) {
    let mut layouter = naga::proc::Layouter::default();
    let sizes_ok = layouter.update(module.to_ctx()).is_ok();
    let mut bindings = BTreeMap::new();
    let mut users_of = users(module, info);
    for (handle, var) in module.global_variables.iter() {
        let Some(rb) = &var.binding else { continue };
        let ty = &module.types[var.ty];
        let kind = match &ty.inner {
            TypeInner::Image { dim, arrayed, class } => match class {
                ImageClass::Sampled { kind, multi } => BindingKind::Texture {
                    sample: match kind {
                        ScalarKind::Sint => SampleKind::Sint,
                        ScalarKind::Uint => SampleKind::Uint,
                        _ => SampleKind::Float,
                    },
                    dim: *dim,
                    arrayed: *arrayed,
                    multisampled: *multi,
                },
                ImageClass::Depth { multi } => BindingKind::Texture {
                    sample: SampleKind::Depth,
                    dim: *dim,
                    arrayed: *arrayed,
                    multisampled: *multi,
                },
                ImageClass::Storage { format, access } => {
                    BindingKind::StorageTexture { format: *format, access: *access, dim: *dim, arrayed: *arrayed }
                }
                ImageClass::External => continue,
            },
            TypeInner::Sampler { comparison } => BindingKind::Sampler { comparison: *comparison },
            inner => match var.space {
                AddressSpace::Uniform => BindingKind::Uniform {
                    type_name: ty.name.clone(),
                    size: if sizes_ok { layouter[var.ty].size } else { 0 },
                    members: members(module, inner),
                },
                AddressSpace::Storage { access } => {
                    let (size, stride) = storage_extent(module, &layouter, sizes_ok, var.ty);
                    BindingKind::StorageBuffer {
                        type_name: type_label(module, var.ty),
                        read_write: access.contains(naga::StorageAccess::STORE),
                        size,
                        stride,
                    }
                }
                _ => continue,
            },
        };
        let offset = module.global_variables.get_span(handle).to_range().map_or(0, |r| r.start);
        let used_by = users_of.remove(&(rb.group, rb.binding)).unwrap_or_default();
        let name = var.name.clone().unwrap_or_default();
        bindings.insert((rb.group, rb.binding), ShaderBinding { name, kind, offset, used_by });
    }
    let entries = module
        .entry_points
        .iter()
        .map(|e| {
            let offset = text.find(&format!("fn {}", e.name)).map_or(0, |i| i + 3);
            let inputs = e
                .function
                .arguments
                .iter()
                .flat_map(|a| stage_io(module, a.ty, a.binding.as_ref(), a.name.as_deref().unwrap_or(""), offset))
                .collect();
            let outputs = e
                .function
                .result
                .as_ref()
                .map(|r| stage_io(module, r.ty, r.binding.as_ref(), "", offset))
                .unwrap_or_default();
            EntryPoint {
                name: e.name.clone(),
                stage: e.stage,
                workgroup_size: e.workgroup_size,
                inputs,
                outputs,
                offset,
            }
        })
        .collect();
    (bindings, entries)
}

/// The entry points that use each binding of one compiled variant.
pub fn users(module: &Module, info: &naga::valid::ModuleInfo) -> BTreeMap<(u32, u32), Vec<String>> {
    let mut users: BTreeMap<(u32, u32), Vec<String>> = BTreeMap::new();
    for (handle, var) in module.global_variables.iter() {
        let Some(rb) = &var.binding else { continue };
        let by = users.entry((rb.group, rb.binding)).or_default();
        for (i, e) in module.entry_points.iter().enumerate() {
            if !info.get_entry_point(i)[handle].is_empty() {
                by.push(e.name.clone());
            }
        }
    }
    users
}

/// A storage type's fixed bytes and its runtime-sized array's stride (0 when sized).
fn storage_extent(
    module: &Module,
    layouter: &naga::proc::Layouter,
    sizes_ok: bool,
    ty: naga::Handle<naga::Type>,
) -> (u32, u32) {
    if !sizes_ok {
        return (0, 0);
    }
    let dynamic = |t: naga::Handle<naga::Type>| match module.types[t].inner {
        TypeInner::Array { size: naga::ArraySize::Dynamic, stride, .. } => Some(stride),
        _ => None,
    };
    match &module.types[ty].inner {
        TypeInner::Array { size: naga::ArraySize::Dynamic, stride, .. } => (0, *stride),
        TypeInner::Struct { members, .. } => match members.last().and_then(|m| Some((m.offset, dynamic(m.ty)?))) {
            Some((offset, stride)) => (offset, stride),
            None => (layouter[ty].size, 0),
        },
        _ => (layouter[ty].size, 0),
    }
}

/// A type's name for messages: its own, or `array<Name>` for an array of a named type.
fn type_label(module: &Module, ty: naga::Handle<naga::Type>) -> Option<String> {
    let t = &module.types[ty];
    match (&t.name, &t.inner) {
        (Some(n), _) => Some(n.clone()),
        (None, TypeInner::Array { base, .. }) => Some(format!(
            "array<{}>",
            module.types[*base].name.clone().unwrap_or_else(|| format!("{:?}", module.types[*base].inner))
        )),
        _ => None,
    }
}

/// Every named struct's size (its array stride, as WGSL rounds it to its alignment).
pub fn struct_sizes(module: &Module) -> BTreeMap<String, u32> {
    let mut layouter = naga::proc::Layouter::default();
    if layouter.update(module.to_ctx()).is_err() {
        return BTreeMap::new();
    }
    module
        .types
        .iter()
        .filter(|(_, t)| matches!(t.inner, TypeInner::Struct { .. }))
        .filter_map(|(h, t)| Some((t.name.clone()?, layouter[h].to_stride())))
        .collect()
}

fn members(module: &Module, inner: &TypeInner) -> Vec<Member> {
    let TypeInner::Struct { members, .. } = inner else { return Vec::new() };
    members
        .iter()
        .map(|m| Member {
            name: m.name.clone().unwrap_or_default(),
            offset: m.offset,
            shape: match &module.types[m.ty].inner {
                TypeInner::Scalar(s) => Some((s.kind, 1)),
                TypeInner::Vector { size, scalar } => Some((scalar.kind, *size as u8)),
                _ => None,
            },
        })
        .collect()
}

/// (texture, sampler) bindings of every sampling call in the module's functions, where both
/// are global variables used directly (as WGSL requires of handles passed nowhere else).
pub fn sampled_with(module: &Module) -> Vec<((u32, u32), (u32, u32))> {
    let binding = |f: &naga::Function, e: naga::Handle<naga::Expression>| match f.expressions[e] {
        naga::Expression::GlobalVariable(g) => {
            module.global_variables[g].binding.as_ref().map(|b| (b.group, b.binding))
        }
        _ => None,
    };
    let functions = module.functions.iter().map(|(_, f)| f).chain(module.entry_points.iter().map(|e| &e.function));
    let mut pairs = Vec::new();
    for f in functions {
        for (_, e) in f.expressions.iter() {
            if let naga::Expression::ImageSample { image, sampler, .. } = *e {
                if let (Some(t), Some(s)) = (binding(f, image), binding(f, sampler)) {
                    pairs.push((t, s));
                }
            }
        }
    }
    pairs.sort_unstable();
    pairs.dedup();
    pairs
}
