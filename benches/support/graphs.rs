//! Generated graphs for the compile benchmarks: *chain* (pass i samples what pass i-1 wrote;
//! the last writes the output) and *wide* (n-1 independent passes each write a texture that one
//! final pass samples), as RON text with their shaders in a temporary folder.

const SHADER: &str = r#"
@group(0) @binding(0) var src: texture_2d<f32>;
struct VsOut { @builtin(position) p: vec4f }
@vertex fn vs_main(@builtin(vertex_index) i: u32) -> VsOut { return VsOut(tg_fullscreen(i)); }
@fragment fn fs_main(v: VsOut) -> @location(0) vec4f { return textureLoad(src, vec2i(v.p.xy), 0); }
"#;
const FIRST: &str = r#"
struct VsOut { @builtin(position) p: vec4f }
@vertex fn vs_main(@builtin(vertex_index) i: u32) -> VsOut { return VsOut(tg_fullscreen(i)); }
@fragment fn fs_main() -> @location(0) vec4f { return vec4f(0.5); }
"#;

/// The graph's RON text. Wide graphs bind every texture in the final pass, through one
/// binding per input of a generated shader, so the wide shader is generated too.
pub fn graph_text(shape: &str, n: usize) -> (String, String) {
    let mut t = String::from("Graph(\n    output: \"out\",\n    textures: [\n        (name: \"out\", format: Rgba8Unorm, size: Fixed(64, 64)),\n");
    for i in 0..n - 1 {
        t.push_str(&format!("        (name: \"t{i}\", format: Rgba8Unorm, size: Fixed(64, 64)),\n"));
    }
    t.push_str("    ],\n    pipelines: [\n");
    t.push_str("        Render(name: \"first\", shader: \"first.wgsl\", vertex_layout: None, targets: [(format: Rgba8Unorm)]),\n");
    t.push_str("        Render(name: \"copy\", shader: \"copy.wgsl\", vertex_layout: None, targets: [(format: Rgba8Unorm)]),\n");
    t.push_str("        Render(name: \"gather\", shader: \"gather.wgsl\", vertex_layout: None, targets: [(format: Rgba8Unorm)]),\n");
    t.push_str("    ],\n    passes: [\n");
    let mut gather = String::new();
    match shape {
        "chain" => {
            for i in 0..n {
                let out = if i == n - 1 { "out".to_string() } else { format!("t{i}") };
                if i == 0 {
                    t.push_str(&format!(
                        "        Render(name: \"p{i}\", pipeline: \"first\", color: [(texture: \"{out}\")]),\n"
                    ));
                } else {
                    t.push_str(&format!(
                        "        Render(name: \"p{i}\", pipeline: \"copy\", color: [(texture: \"{out}\")], inputs: [Texture(binding: 0, texture: \"t{}\")]),\n",
                        i - 1
                    ));
                }
            }
            gather.push_str(FIRST);
        }
        _ => {
            for i in 0..n - 1 {
                t.push_str(&format!(
                    "        Render(name: \"p{i}\", pipeline: \"first\", color: [(texture: \"t{i}\")]),\n"
                ));
            }
            let inputs: Vec<String> = (0..n - 1).map(|i| format!("Texture(binding: {i}, texture: \"t{i}\")")).collect();
            t.push_str(&format!(
                "        Render(name: \"final\", pipeline: \"gather\", color: [(texture: \"out\")], inputs: [{}]),\n",
                inputs.join(", ")
            ));
            for i in 0..n - 1 {
                gather.push_str(&format!("@group(0) @binding({i}) var t{i}: texture_2d<f32>;\n"));
            }
            gather.push_str(FIRST);
        }
    }
    t.push_str("    ],\n)\n");
    (t, gather)
}

pub fn project(shape: &str, n: usize) -> (tempfile::TempDir, std::path::PathBuf, String) {
    let dir = tempfile::tempdir().unwrap();
    let (text, gather) = graph_text(shape, n);
    std::fs::write(dir.path().join("first.wgsl"), FIRST).unwrap();
    std::fs::write(dir.path().join("copy.wgsl"), SHADER).unwrap();
    std::fs::write(dir.path().join("gather.wgsl"), gather).unwrap();
    let path = dir.path().join("graph.ron");
    std::fs::write(&path, &text).unwrap();
    (dir, path, text)
}
