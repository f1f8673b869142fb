//! The uniform blocks the framework fills, laid out as the prelude's `TgFrame` and `TgObject`.
//! A test checks these sizes against naga's layout of the WGSL structs.

use bytemuck::{Pod, Zeroable};

/// How many lights `TgFrame` carries.
pub const MAX_LIGHTS: usize = 8;

/// `TgLight`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct LightUniform {
    /// w = 0: direction towards the light; w = 1: position.
    pub position: [f32; 4],
    /// rgb: colour times intensity; a: range.
    pub color: [f32; 4],
}

/// `TgFrame`: one per pass.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct FrameUniforms {
    /// World to view.
    pub view: [[f32; 4]; 4],
    /// View to clip.
    pub proj: [[f32; 4]; 4],
    /// World to clip.
    pub view_proj: [[f32; 4]; 4],
    /// Clip to world.
    pub inv_view_proj: [[f32; 4]; 4],
    /// Camera position.
    pub camera_pos: [f32; 4],
    /// The clip plane; (0, 0, 0, 1) keeps everything.
    pub clip_plane: [f32; 4],
    /// Target size and its reciprocal.
    pub target_size: [f32; 4],
    /// x: seconds; y: near; z: far.
    pub time: [f32; 4],
    /// x: light count.
    pub light_count: [u32; 4],
    /// The lights.
    pub lights: [LightUniform; MAX_LIGHTS],
}

/// `TgObject`: one per drawn object and pass.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct ObjectUniforms {
    /// Object to world, after the pass's world transform.
    pub world: [[f32; 4]; 4],
    /// Inverse transpose of `world`.
    pub normal_world: [[f32; 4]; 4],
    /// Base colour.
    pub color: [f32; 4],
    /// x: shininess; y: specular strength; z: uv scale; w: emissive.
    pub material: [f32; 4],
}

#[cfg(test)]
mod tests {
    use super::*;

    fn wgsl_size(name: &str) -> u32 {
        let module = naga::front::wgsl::parse_str(crate::shader::PRELUDE).unwrap();
        let mut layouter = naga::proc::Layouter::default();
        layouter.update(module.to_ctx()).unwrap();
        let (handle, _) = module.types.iter().find(|(_, t)| t.name.as_deref() == Some(name)).unwrap();
        layouter[handle].size
    }

    #[test]
    fn rust_layout_matches_wgsl() {
        assert_eq!(wgsl_size("TgFrame") as usize, std::mem::size_of::<FrameUniforms>());
        assert_eq!(wgsl_size("TgObject") as usize, std::mem::size_of::<ObjectUniforms>());
        assert_eq!(wgsl_size("TgLight") as usize, std::mem::size_of::<LightUniform>());
    }
}
