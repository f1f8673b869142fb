// Fills particles: one thread each.
struct Particle {
    position: vec4f,
    velocity: vec4f,
}

@group(0) @binding(0) var<storage, read_write> particles: array<Particle>;

@compute @workgroup_size(64)
fn cs_main(@builtin(global_invocation_id) id: vec3u) {
    if id.x < arrayLength(&particles) {
        particles[id.x] = Particle(vec4f(f32(id.x), 0.0, 0.0, 1.0), vec4f(0.0, 1.0, 0.0, 0.0));
    }
}
