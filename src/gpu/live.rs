//! Changes between frames: a pass's named parameter, written into the uniform arena without
//! a rebuild; the graph's options, by a rebuild that reuses unchanged pipelines and the
//! contents of persistent textures whose descriptions did not change.

use std::fmt;

use super::params::write_params;
use super::renderer::Renderer;
use crate::compose::Settings;
use crate::desc::{Input, ParamValue, PassDesc};
use crate::diag::Diagnostics;
use crate::names::did_you_mean;
use crate::shader::BindingKind;

/// Why a parameter or option could not be changed.
#[derive(Debug)]
pub enum LiveError {
    /// The pass, the member or the value does not fit (the message names them).
    Param(String),
    /// The graph is invalid in the configuration asked for.
    Invalid(Diagnostics),
    /// Building the new configuration failed on the device.
    Gpu(super::GpuError),
}

impl fmt::Display for LiveError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            LiveError::Param(m) => f.write_str(m),
            LiveError::Invalid(d) => write!(f, "{d}"),
            LiveError::Gpu(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for LiveError {}

impl Renderer {
    /// Sets a named parameter of a scheduled pass for the following frames, checked against
    /// the member of the shader's parameter struct: a number for `f32`, `u32` and `i32`
    /// (whole for the integers), `true`/`false` for the integers, n numbers for `vecNf`.
    pub fn set_param(&mut self, pass: &str, name: &str, value: ParamValue) -> Result<(), LiveError> {
        let err = |m: String| Err(LiveError::Param(m));
        let c = &self.compiled;
        let Some(&p) = c.graph.passes.get(pass) else {
            let names: Vec<&str> = c.graph.desc.passes.iter().map(PassDesc::name).collect();
            let hint =
                did_you_mean(pass, names.iter().copied()).map_or(String::new(), |n| format!("; did you mean `{n}`?"));
            return err(format!("no pass `{pass}` in this configuration{hint}"));
        };
        let Some(k) = c.plan.order.iter().position(|&q| q == p) else {
            return err(format!("pass `{pass}` is culled: it does not run"));
        };
        let desc = &c.graph.desc.passes[p];
        let binding = desc.inputs().iter().find_map(|i| match i {
            Input::Params { binding } => Some(*binding),
            _ => None,
        });
        let shader = desc
            .pipeline()
            .and_then(|n| c.graph.pipelines.get(n))
            .and_then(|&pi| c.shaders.get(c.graph.shader_paths.get(pi)?));
        let members = match (binding, shader) {
            (Some(b), Some(s)) => match s.bindings.get(&(0, b)).map(|b| &b.kind) {
                Some(BindingKind::Uniform { members, .. }) => members,
                _ => return err(format!("pass `{pass}` has no parameter block")),
            },
            _ => return err(format!("pass `{pass}` has no `Params` input")),
        };
        let Some(member) = members.iter().find(|m| m.name == name) else {
            let names: Vec<&str> = members.iter().map(|m| m.name.as_str()).collect();
            let hint =
                did_you_mean(name, names.iter().copied()).map_or(String::new(), |n| format!("did you mean `{n}`? "));
            return err(format!(
                "the parameter struct of pass `{pass}` has no member `{name}`; {hint}its members: {}",
                names.join(", ")
            ));
        };
        let fits = match (member.shape, &value) {
            (Some((naga::ScalarKind::Float, 1)), ParamValue::Number(_)) => true,
            (Some((naga::ScalarKind::Uint | naga::ScalarKind::Sint, 1)), ParamValue::Bool(_)) => true,
            (Some((naga::ScalarKind::Uint, 1)), ParamValue::Number(n)) => n.fract() == 0.0 && *n >= 0.0,
            (Some((naga::ScalarKind::Sint, 1)), ParamValue::Number(n)) => n.fract() == 0.0,
            (Some((naga::ScalarKind::Float, n)), ParamValue::Vector(v)) => v.len() == usize::from(n),
            _ => false,
        };
        if !fits {
            return err(format!(
                "{value:?} does not fit member `{name}` ({:?}) of pass `{pass}`'s parameters",
                member.shape
            ));
        }
        let Some((at, len)) = self.slots[k].params else {
            return err(format!("pass `{pass}` has no parameter block"));
        };
        let params = match &mut self.compiled.graph.desc.passes[p] {
            PassDesc::Render(r) => &mut r.params,
            PassDesc::Compute(c) => &mut c.params,
            PassDesc::Copy(_) | PassDesc::GenerateMips(_) => {
                return err(format!("pass `{pass}` is built in: it has no parameters"))
            }
        };
        params.insert(name.to_owned(), value);
        // The arena is uploaded whole with the next frame.
        write_params(&self.compiled, p, &mut self.arena_cpu[at as usize..(at + len) as usize]);
        // A pass that runs on change makes what it makes again with the new value.
        self.on_change.mark(k);
        Ok(())
    }

    /// The same graph in another configuration of its options: compiled again and built
    /// beside this renderer, reusing its unchanged pipelines and persistent textures. On
    /// failure this renderer is untouched.
    pub fn reconfigure(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        settings: &Settings,
    ) -> Result<Renderer, LiveError> {
        let c = &self.compiled;
        let scene = (!c.scene.path.as_os_str().is_empty()).then_some(c.scene.path.as_path());
        let compiled = crate::compile::compile_with(&c.graph.path, scene, settings).map_err(LiveError::Invalid)?;
        self.rebuild(device, queue, compiled).map_err(LiveError::Gpu)
    }
}
