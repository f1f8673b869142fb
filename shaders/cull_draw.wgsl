// Lit, untextured objects, drawn three ways: from the per-object uniforms (SELECTION_CPU),
// or from the scene's objects buffer through a list of object indices, one instance each
// (the culled visible list, or an instanced pass's SceneInstances). The shading is the same
// code, so the three pictures agree pixel for pixel.

@group(0) @binding(0) var<uniform> frame: TgFrame;
#ifdef SELECTION_CPU
@group(1) @binding(0) var<uniform> object: TgObject;
#else
@group(0) @binding(1) var<storage, read> objects: array<TgInstance>;
@group(0) @binding(2) var<storage, read> drawn: array<u32>;
#endif

struct VsOut {
    @builtin(position) clip: vec4f,
    @location(0) normal: vec3f,
    @location(1) world: vec3f,
    @location(2) color: vec4f,
}

fn place(world: mat4x4f, normal_world: mat4x4f, color: vec4f, position: vec3f, normal: vec3f) -> VsOut {
    let w = world * vec4f(position, 1.0);
    var out: VsOut;
    out.clip = frame.view_proj * w;
    out.normal = (normal_world * vec4f(normal, 0.0)).xyz;
    out.world = w.xyz;
    out.color = color;
    return out;
}

@vertex
fn vs_main(@location(0) position: vec3f, @location(1) normal: vec3f, @builtin(instance_index) instance: u32) -> VsOut {
#ifdef SELECTION_CPU
    return place(object.world, object.normal_world, object.color, position, normal);
#else
    let o = objects[drawn[instance]];
    return place(o.world, o.normal_world, o.color, position, normal);
#endif
}

@fragment
fn fs_main(in: VsOut) -> @location(0) vec4f {
    let n = normalize(in.normal);
    var color = in.color.rgb * 0.18;
    for (var i = 0u; i < frame.light_count.x; i++) {
        let light = frame.lights[i];
        let l = tg_light_dir(light, in.world);
        color += in.color.rgb * max(dot(n, l.xyz), 0.0) * light.color.rgb * l.w;
    }
    return vec4f(color, 1.0);
}
