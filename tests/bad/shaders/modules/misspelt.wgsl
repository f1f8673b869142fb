// The colour the pass fills with.

fn tint() -> vec4f { return vec4f(0.2, 0.4, 0.8, 1.0) * scale; }
