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
    pub shadows: crate::gpu::shadow::ShadowUniforms,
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

impl MaterialUniforms {
    /// A scene material's block.
    pub fn of(m: &crate::scene::Material) -> MaterialUniforms {
        let p = &m.pbr;
        let mut textures = [TextureRefUniform::default(); 5];
        for (t, slot) in textures.iter_mut().zip(MATERIAL_SLOTS) {
            let info = m.texture_info.get(slot).copied().unwrap_or_default();
            let [a, b] = info.transform;
            let has = if m.textures.contains_key(slot) { 1.0 } else { 0.0 };
            *t = TextureRefUniform { u: [a[0], a[1], a[2], info.texcoord as f32], v: [b[0], b[1], b[2], has] };
        }
        let mode = match p.alpha {
            crate::desc::AlphaMode::Opaque => 0.0,
            crate::desc::AlphaMode::Mask => 1.0,
            crate::desc::AlphaMode::Blend => 2.0,
        };
        MaterialUniforms {
            base_color: p.base_color,
            emissive: [p.emissive[0], p.emissive[1], p.emissive[2], 0.0],
            params: [p.metallic, p.roughness, p.normal_scale, p.occlusion_strength],
            alpha: [p.alpha_cutoff, mode, if p.double_sided { 1.0 } else { 0.0 }, if p.unlit { 1.0 } else { 0.0 }],
            textures,
        }
    }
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
        assert_eq!(wgsl_size("TgShadows") as usize, std::mem::size_of::<crate::gpu::shadow::ShadowUniforms>());
        assert_eq!(wgsl_size("TgMaterial") as usize, std::mem::size_of::<MaterialUniforms>());
    }
}
