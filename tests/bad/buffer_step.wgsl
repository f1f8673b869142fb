// Moves particles and paints one texel per particle.
struct Particle {
    position: vec4f,
    velocity: vec4f,
}

struct Settings {
    dt: vec4f,
}

@group(0) @binding(0) var<storage, read> particles: array<Particle>;
@group(0) @binding(1) var<storage, read_write> moved: array<Particle>;
@group(0) @binding(2) var<uniform> settings: Settings;
@group(0) @binding(3) var out_tex: texture_storage_2d<rgba8unorm, write>;

@compute @workgroup_size(8, 8)
fn cs_main(@builtin(global_invocation_id) id: vec3u) {
    let i = id.y * 8u + id.x;
    if i >= arrayLength(&particles) {
        return;
    }
    let p = particles[i];
    moved[i] = Particle(p.position + p.velocity * settings.dt.x, p.velocity);
    textureStore(out_tex, vec2i(id.xy), vec4f(p.position.x / 64.0, 0.0, 0.0, 1.0));
}
