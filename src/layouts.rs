//! The Rust side of the prelude's structs, byte for byte: the uniform blocks the framework
//! fills (`TgFrame`, `TgObject`, `TgLight`, `TgMaterial`, `TgShadows`), the sizes of the
//! storage records and indirect arguments it writes (`TgInstance`, `TgBatch`), and the caps
//! their fixed arrays set. Validation checks graphs against these and the GPU side writes
//! them, so they stand below both and use nothing else of the crate. Tests check sizes and
//! offsets against naga's layout of the WGSL structs.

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
    /// xyz: the direction a spot light points in; w: 1 for spot lights, else 0.
    pub spot: [f32; 4],
    /// x: cosine of the spot's inner half-angle; y: of its outer half-angle.
    pub cone: [f32; 4],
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
    /// x: seconds; y: near; z: far; w: 1 for an orthographic projection.
    pub time: [f32; 4],
    /// x: light count.
    pub light_count: [u32; 4],
    /// The lights.
    pub lights: [LightUniform; MAX_LIGHTS],
    /// The previous frame's world to clip, without jitter.
    pub prev_view_proj: [[f32; 4]; 4],
    /// xy: this frame's jitter as a clip-space offset; zw: the previous frame's.
    pub jitter: [f32; 4],
    /// x: frames since the history was reset; y: 1 if history holds the previous frame;
    /// z: frames rendered.
    pub frame: [u32; 4],
    /// The shadow casters' matrices, after this pass's light transform.
    pub shadows: ShadowUniforms,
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
    /// The previous frame's `world`.
    pub prev_world: [[f32; 4]; 4],
}

/// `TgTextureRef`: a material texture's coordinate transform rows; `u[3]` is its set.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct TextureRefUniform {
    /// First row of the 2x3 transform; w: the coordinate set.
    pub u: [f32; 4],
    /// Second row; w: 1 where the material has a texture in this slot.
    pub v: [f32; 4],
}

/// `TgMaterial`: one per material, written once.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct MaterialUniforms {
    /// Linear RGBA base colour.
    pub base_color: [f32; 4],
    /// rgb: emitted linear colour.
    pub emissive: [f32; 4],
    /// x: metallic; y: roughness; z: normal scale; w: occlusion strength.
    pub params: [f32; 4],
    /// x: cut-off; y: mode (0 opaque, 1 mask, 2 blend); z: double-sided.
    pub alpha: [f32; 4],
    /// Per slot, in [`MATERIAL_SLOTS`] order.
    pub textures: [TextureRefUniform; 5],
}

/// The material texture slots `TgMaterial.textures` describes, in order.
pub const MATERIAL_SLOTS: [&str; 5] = ["base_color", "metallic_roughness", "normal", "occlusion", "emissive"];

/// How many matrices `TgShadows` carries.
pub const MAX_SHADOW_MATRICES: usize = 12;
/// How many light views (casters) `TgShadows` describes.
pub const MAX_CASTERS: usize = 4;

/// `TgShadowCaster`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub struct ShadowCasterUniform {
    /// x: first matrix; y: matrix count; z: light index; w: kind (1 directional, 2 spot, 3 cube).
    pub index: [u32; 4],
    /// Each cascade's far distance from the camera.
    pub splits: [f32; 4],
    /// x: near; y: far; z: 1 / the map's size; w: a texel's world size (at distance 1 for
    /// perspective views).
    pub params: [f32; 4],
}

/// `TgShadows`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct ShadowUniforms {
    /// World to shadow clip space per cascade (or the light-centred frame of a cube).
    pub matrices: [[[f32; 4]; 4]; MAX_SHADOW_MATRICES],
    /// The casters, in the graph's order of light-view passes.
    pub casters: [ShadowCasterUniform; MAX_CASTERS],
    /// x: how many casters are set.
    pub count: [u32; 4],
}

/// Bytes of one `TgInstance` (the prelude's; checked against naga in a test).
pub const INSTANCE_BYTES: u64 = 272;
/// Bytes of one `TgBatch`.
pub const BATCH_BYTES: u64 = 32;
/// Bytes of one `TgLight`: the renderer writes `LightUniform`s (a test checks naga agrees).
pub const LIGHT_BYTES: u64 = std::mem::size_of::<LightUniform>() as u64;
/// Bytes of one indexed indirect draw's arguments (five `u32`s).
pub const DRAW_ARGS_BYTES: u64 = 20;
/// Bytes of one indirect dispatch's arguments (three `u32`s).
pub const DISPATCH_ARGS_BYTES: u64 = 12;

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

    /// Member offsets of a prelude struct, by name.
    fn wgsl_offsets(name: &str) -> Vec<(String, u32)> {
        let module = naga::front::wgsl::parse_str(crate::shader::PRELUDE).unwrap();
        let (_, t) = module.types.iter().find(|(_, t)| t.name.as_deref() == Some(name)).unwrap();
        let naga::TypeInner::Struct { members, .. } = &t.inner else { panic!("{name} is not a struct") };
        members.iter().map(|m| (m.name.clone().unwrap(), m.offset)).collect()
    }

    #[test]
    fn every_member_sits_where_the_wgsl_puts_it() {
        use std::mem::offset_of;
        let frame = wgsl_offsets("TgFrame");
        let at = |list: &[(String, u32)], n: &str| list.iter().find(|m| m.0 == n).unwrap().1 as usize;
        for (n, o) in [
            ("view", offset_of!(FrameUniforms, view)),
            ("view_proj", offset_of!(FrameUniforms, view_proj)),
            ("time", offset_of!(FrameUniforms, time)),
            ("lights", offset_of!(FrameUniforms, lights)),
            ("prev_view_proj", offset_of!(FrameUniforms, prev_view_proj)),
            ("jitter", offset_of!(FrameUniforms, jitter)),
            ("frame", offset_of!(FrameUniforms, frame)),
            ("shadows", offset_of!(FrameUniforms, shadows)),
        ] {
            assert_eq!(at(&frame, n), o, "TgFrame.{n}");
        }
        let object = wgsl_offsets("TgObject");
        for (n, o) in [
            ("world", offset_of!(ObjectUniforms, world)),
            ("material", offset_of!(ObjectUniforms, material)),
            ("prev_world", offset_of!(ObjectUniforms, prev_world)),
        ] {
            assert_eq!(at(&object, n), o, "TgObject.{n}");
        }
    }

    #[test]
    fn rust_layout_matches_wgsl() {
        assert_eq!(wgsl_size("TgFrame") as usize, std::mem::size_of::<FrameUniforms>());
        assert_eq!(wgsl_size("TgObject") as usize, std::mem::size_of::<ObjectUniforms>());
        assert_eq!(wgsl_size("TgLight") as usize, std::mem::size_of::<LightUniform>());
        assert_eq!(wgsl_size("TgShadows") as usize, std::mem::size_of::<ShadowUniforms>());
        assert_eq!(wgsl_size("TgMaterial") as usize, std::mem::size_of::<MaterialUniforms>());
    }
}
