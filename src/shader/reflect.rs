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
    StorageBuffer,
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
            BindingKind::StorageBuffer => "a storage buffer".into(),
            BindingKind::Texture { sample, multisampled, .. } => {
                let ms = if *multisampled { "multisampled " } else { "" };
                format!("a {ms}{} texture", sample.describe())
            }
            BindingKind::StorageTexture { format, .. } => format!("a storage texture ({format:?})"),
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
}

/// Bindings by (group, binding), and entry points.
pub fn reflect(module: &Module) -> (BTreeMap<(u32, u32), ShaderBinding>, Vec<EntryPoint>) {
    let mut layouter = naga::proc::Layouter::default();
    let sizes_ok = layouter.update(module.to_ctx()).is_ok();
    let mut bindings = BTreeMap::new();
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
                    BindingKind::StorageTexture { format: *format, access: *access }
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
                _ => BindingKind::StorageBuffer,
            },
        };
        let offset = module.global_variables.get_span(handle).to_range().map_or(0, |r| r.start);
        bindings
            .insert((rb.group, rb.binding), ShaderBinding { name: var.name.clone().unwrap_or_default(), kind, offset });
    }
    let entries = module
        .entry_points
        .iter()
        .map(|e| EntryPoint { name: e.name.clone(), stage: e.stage, workgroup_size: e.workgroup_size })
        .collect();
    (bindings, entries)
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
