// The vertex stage of the passes that look a picture of the scene up where each fragment
// falls on the screen (a reflection, a refraction): shaders/mirror.wgsl, shaders/wet.wgsl and
// shaders/water.wgsl. `projected` is the clip position again, for `tg_screen_uv`.
//
// The importing shader declares `frame: TgFrame` and `object: TgObject`.
#import tidegraph::prelude

struct VsIn {
    @location(0) position: vec3f,
    @location(1) normal: vec3f,
    @location(2) uv: vec2f,
}

struct VsOut {
    @builtin(position) position: vec4f,
    @location(0) world: vec3f,
    @location(1) normal: vec3f,
    @location(2) uv: vec2f,
    @location(3) projected: vec4f,
}

@vertex
fn vs_main(v: VsIn) -> VsOut {
    let world = object.world * vec4f(v.position, 1.0);
    let clip = frame.view_proj * world;
    return VsOut(clip, world.xyz, (object.normal_world * vec4f(v.normal, 0.0)).xyz, v.uv * object.material.z, clip);
}
