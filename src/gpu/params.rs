//! Named parameters: the size of a pass's parameter block and its bytes, from the shader's
//! reflected struct layout.

use crate::compile::Compiled;
use crate::desc::{Input, PassDesc};
use crate::shader::{BindingKind, ShaderInfo};

/// The shader of a pass's pipeline, where the compiled graph has it.
fn shader_of<'c>(c: &'c Compiled, desc: &PassDesc) -> Option<&'c ShaderInfo> {
    let pi = *c.graph.pipelines.get(desc.pipeline()?)?;
    c.shaders.get(c.graph.shader_paths.get(pi)?)
}

/// The size of a pass's parameter block, from its shader's declaration.
pub(super) fn params_size(c: &Compiled, pass: usize) -> Option<u64> {
    let desc = &c.graph.desc.passes[pass];
    let binding = desc.inputs().iter().find_map(|i| match i {
        Input::Params { binding } => Some(*binding),
        _ => None,
    })?;
    let shader = shader_of(c, desc)?;
    match &shader.bindings.get(&(0, binding))?.kind {
        BindingKind::Uniform { size, .. } => Some(u64::from(*size)),
        _ => None,
    }
}

/// Writes a pass's named parameters at their members' offsets.
pub(super) fn write_params(c: &Compiled, pass: usize, out: &mut [u8]) {
    use crate::desc::ParamValue;
    let desc = &c.graph.desc.passes[pass];
    let Some(binding) = desc.inputs().iter().find_map(|i| match i {
        Input::Params { binding } => Some(*binding),
        _ => None,
    }) else {
        return;
    };
    let Some(shader) = shader_of(c, desc) else { return };
    let Some(BindingKind::Uniform { members, .. }) = shader.bindings.get(&(0, binding)).map(|b| &b.kind) else {
        return;
    };
    for m in members {
        let (Some(value), Some((kind, _))) = (desc.params().get(&m.name), m.shape) else { continue };
        let words: Vec<[u8; 4]> = match (value, kind) {
            (ParamValue::Bool(b), _) => vec![u32::from(*b).to_le_bytes()],
            (ParamValue::Number(n), naga::ScalarKind::Uint) => vec![(*n as u32).to_le_bytes()],
            (ParamValue::Number(n), naga::ScalarKind::Sint) => vec![(*n as i32).to_le_bytes()],
            (ParamValue::Number(n), _) => vec![(*n as f32).to_le_bytes()],
            (ParamValue::Vector(v), _) => v.iter().map(|x| (*x as f32).to_le_bytes()).collect(),
        };
        for (i, w) in words.iter().enumerate() {
            let at = m.offset as usize + i * 4;
            if let Some(dst) = out.get_mut(at..at + 4) {
                dst.copy_from_slice(w);
            }
        }
    }
}
