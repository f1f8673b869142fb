//! WGSL files: preprocessing, the framework prelude, naga parsing and validation with the
//! shader's own locations, and reflection of bindings and entry points.

mod preprocess;
mod reflect;

pub use preprocess::{preprocess, PreprocessError};
pub use reflect::{BindingKind, EntryPoint, Member, SampleKind, ShaderBinding, StageIo};

use std::collections::BTreeMap;
use std::path::Path;

use crate::diag::{Code, Diagnostic, Diagnostics, Location, Source};
use crate::source::{memo_key, Memo};

/// The WGSL the framework appends to every shader: `TgFrame`, `TgObject`, `TgLight` and helpers.
pub const PRELUDE: &str = include_str!("prelude.wgsl");

/// The name a shader tests with `#ifdef` to use hardware clip distances.
pub const CLIP_DISTANCES: &str = "CLIP_DISTANCES";

/// Defined where shaders may read depth textures (`textureLoad` from `texture_depth_2d`):
/// every backend but GL.
pub const DEPTH_LOAD: &str = "DEPTH_LOAD";

/// Every define the adapter decides (none of the graph's options sets them).
pub const CAPABILITIES: [&str; 2] = [CLIP_DISTANCES, DEPTH_LOAD];

/// A loaded, validated shader.
#[derive(Clone, Debug)]
pub struct ShaderInfo {
    /// The file's text, as written.
    pub source: Source,
    /// Bindings by (group, binding).
    pub bindings: BTreeMap<(u32, u32), ShaderBinding>,
    /// Its entry points.
    pub entry_points: Vec<EntryPoint>,
    /// (texture binding, sampler binding) of every `textureSample*` call: which samplers
    /// sample which textures, for the filtering checks and layouts.
    pub sampled_with: Vec<((u32, u32), (u32, u32))>,
    /// Every named struct's size in bytes (its stride in an array), the framework's
    /// included: for buffers sized by `Struct`, `PerObject` and `PerLight`.
    pub structs: BTreeMap<String, u32>,
}

impl ShaderInfo {
    /// Reads, preprocesses, parses and validates a WGSL file, with every combination of the
    /// capability names it tests (`CLIP_DISTANCES`, `DEPTH_LOAD`), so that every variant is
    /// known to compile.
    pub fn load(path: &Path) -> Result<ShaderInfo, Diagnostics> {
        Self::load_with(path, &[])
    }

    /// [`ShaderInfo::load`] with `extra` defined in every variant (the defines a graph's
    /// options make).
    pub fn load_with(path: &Path, extra: &[&str]) -> Result<ShaderInfo, Diagnostics> {
        let text = match crate::source::read(path) {
            Ok(bytes) => match String::from_utf8(bytes) {
                Ok(t) => t,
                Err(_) => {
                    return Err(Diagnostics(vec![Diagnostic::file(
                        Code::BadFile,
                        path,
                        "the shader is not UTF-8 text; expected WGSL",
                    )]))
                }
            },
            Err(e) => {
                return Err(Diagnostics(vec![Diagnostic::file(
                    Code::MissingFile,
                    path,
                    format!("cannot read shader `{}`: {e}", path.display()),
                )]))
            }
        };
        Self::from_source_with(Source::new(path, text), extra)
    }

    /// [`ShaderInfo::load`] for WGSL text in memory.
    pub fn from_source(source: Source) -> Result<ShaderInfo, Diagnostics> {
        Self::from_source_with(source, &[])
    }

    /// [`ShaderInfo::load_with`] for WGSL text in memory.
    pub fn from_source_with(source: Source, extra: &[&str]) -> Result<ShaderInfo, Diagnostics> {
        // Parsing and validating every variant is most of a graph's validation: the same
        // text is compiled once per process.
        static MADE: Memo<ShaderInfo> = Memo::new(64);
        let key = memo_key((&source.path, &source.text, extra));
        if let Some(info) = MADE.get(key) {
            return Ok((*info).clone());
        }
        let info = Self::compile_variants(source, extra)?;
        Ok((*MADE.put(key, info)).clone())
    }

    fn compile_variants(source: Source, extra: &[&str]) -> Result<ShaderInfo, Diagnostics> {
        // Every combination of the capability names the shader tests must compile.
        // (Those `extra` fixes are not varied.)
        let used: Vec<&str> =
            CAPABILITIES.into_iter().filter(|d| source.text.contains(d) && !extra.contains(d)).collect();
        let (plain, info) = compile(&source, extra)?;
        let (mut bindings, entry_points) = reflect::reflect(&plain, &info, &source.text);
        for mask in 1..(1u32 << used.len()) {
            let mut defines: Vec<&str> = extra.to_vec();
            defines.extend(used.iter().enumerate().filter(|(i, _)| mask & (1 << i) != 0).map(|(_, d)| *d));
            let (module, info) = compile(&source, &defines)?;
            // A binding an entry point uses in some variant (a depth texture read only where
            // the backend can) is that entry point's in all.
            for (slot, by) in reflect::users(&module, &info) {
                if let Some(b) = bindings.get_mut(&slot) {
                    for e in by {
                        if !b.used_by.contains(&e) {
                            b.used_by.push(e);
                        }
                    }
                }
            }
        }
        let sampled_with = reflect::sampled_with(&plain);
        let structs = reflect::struct_sizes(&plain);
        Ok(ShaderInfo { source, bindings, entry_points, sampled_with, structs })
    }

    /// This shader as a pipeline with these entry points sees it: without the bindings only
    /// other entry points use.
    /// Borrowed where every binding is used by one of them (a file with one entry point per
    /// stage, the common case), and where an entry point is missing: that is its own error,
    /// and the whole file's bindings then say more about the pass than none would.
    pub fn for_entries(&self, entries: &[&str]) -> std::borrow::Cow<'_, ShaderInfo> {
        // A binding no entry point uses stays everyone's: declared is what the pass provides.
        let used = |b: &ShaderBinding| b.used_by.is_empty() || b.used_by.iter().any(|e| entries.contains(&e.as_str()));
        let missing = entries.iter().any(|e| !self.entry_points.iter().any(|p| p.name == *e));
        if missing || self.bindings.values().all(used) {
            return std::borrow::Cow::Borrowed(self);
        }
        let mut restricted = self.clone();
        restricted.bindings.retain(|_, b| used(b));
        let kept = |slot: &(u32, u32)| restricted.bindings.contains_key(slot);
        restricted.sampled_with = self.sampled_with.iter().copied().filter(|(t, s)| kept(t) && kept(s)).collect();
        std::borrow::Cow::Owned(restricted)
    }

    /// The full WGSL handed to the device: preprocessed for `defines`, with the prelude.
    pub fn gpu_source(&self, defines: &[&str]) -> String {
        let body = preprocess(&self.source.text, defines).unwrap_or_default();
        format!("{body}\n{PRELUDE}")
    }

    /// The location of a byte offset in the shader's own text.
    pub fn locate(&self, offset: usize) -> Location {
        let loc = self.source.locate(offset, 1);
        let len = self.source.line(loc.line).map_or(1, |l| l.chars().count().saturating_sub(loc.col - 1));
        Location { len: len.max(1), ..loc }
    }
}

/// Preprocesses, parses and validates one variant.
fn compile(source: &Source, defines: &[&str]) -> Result<(naga::Module, naga::valid::ModuleInfo), Diagnostics> {
    let body = preprocess(&source.text, defines).map_err(|e| {
        let loc = Location { line: e.line, col: 1, len: source.line(e.line).map_or(1, str::len) };
        Diagnostics(vec![Diagnostic::at(Code::WgslParse, source, loc, e.message)])
    })?;
    let full = format!("{body}\n{PRELUDE}");
    let variant = if defines.is_empty() {
        String::new()
    } else {
        format!(" (in the variant with {} defined)", defines.join(", "))
    };
    let module = naga::front::wgsl::parse_str(&full).map_err(|e| {
        let loc = e.location(&full);
        Diagnostics(vec![naga_diagnostic(
            Code::WgslParse,
            source,
            &body,
            loc,
            format!("{}{variant}", e.message()),
            e.labels().filter(|(_, l)| !l.is_empty()).map(|(_, l)| l.to_string()).collect(),
        )])
    })?;
    let mut caps = naga::valid::Capabilities::default();
    if defines.contains(&CLIP_DISTANCES) {
        caps |= naga::valid::Capabilities::CLIP_DISTANCES;
    }
    let info =
        naga::valid::Validator::new(naga::valid::ValidationFlags::all(), caps).validate(&module).map_err(|e| {
            let loc = e.location(&full);
            let mut message = e.as_inner().to_string();
            let mut cause = std::error::Error::source(e.as_inner());
            while let Some(c) = cause {
                message.push_str(": ");
                message.push_str(&c.to_string());
                cause = c.source();
            }
            let labels = e.spans().filter(|(_, l)| !l.is_empty()).map(|(_, l)| l.clone()).collect();
            Diagnostics(vec![naga_diagnostic(
                Code::WgslValidation,
                source,
                &body,
                loc,
                format!("{message}{variant}"),
                labels,
            )])
        })?;
    Ok((module, info))
}

/// Turns a naga location in the full text into one in the user's file.
fn naga_diagnostic(
    code: Code,
    source: &Source,
    body: &str,
    loc: Option<naga::SourceLocation>,
    message: String,
    labels: Vec<String>,
) -> Diagnostic {
    let body_lines = body.split('\n').count();
    let mut d = match loc {
        Some(l) if (l.line_number as usize) <= body_lines => {
            let line = l.line_number as usize;
            let text = body.split('\n').nth(line - 1).unwrap_or("");
            let byte_col = (l.line_position as usize).saturating_sub(1).min(text.len());
            let col = text.get(..byte_col).map_or(byte_col, |s| s.chars().count()) + 1;
            let len = text.get(byte_col..byte_col + l.length as usize).map_or(1, |s| s.chars().count());
            Diagnostic::at(code, source, Location { line, col, len: len.max(1) }, message)
        }
        Some(_) => Diagnostic::file(code, &source.path, message)
            .with_note("the error is in the tidegraph prelude appended to this shader: a name of yours may clash with `TgFrame`, `TgObject`, `TgLight` or a `tg_` function"),
        None => Diagnostic::file(code, &source.path, message),
    };
    if let Some(first) = labels.into_iter().find(|l| !l.starts_with("naga::")) {
        d.help = Some(first);
    }
    d
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_pipeline_sees_only_the_bindings_its_entry_points_use() {
        let text = "@group(0) @binding(1) var a: texture_2d<f32>;\n\
                    @group(0) @binding(2) var b: texture_storage_2d<rgba8unorm, write>;\n\
                    @group(0) @binding(3) var c: texture_2d<f32>;\n\
                    @group(0) @binding(4) var unused: texture_2d<f32>;\n\
                    @vertex fn vs_main() -> @builtin(position) vec4f { return vec4f(0.0); }\n\
                    @fragment fn fs_main() -> @location(0) vec4f { return textureLoad(a, vec2i(0), 0); }\n\
                    @compute @workgroup_size(1) fn cs_main() {\n\
                    #ifdef DEPTH_LOAD\n\
                        textureStore(b, vec2i(0), textureLoad(c, vec2i(0), 0));\n\
                    #endif\n\
                        textureStore(b, vec2i(1), vec4f(1.0));\n\
                    }\n";
        let shader = ShaderInfo::from_source(Source::new(Path::new("two.wgsl"), text.to_string())).unwrap();
        let slots = |entries: &[&str]| shader.for_entries(entries).bindings.keys().map(|s| s.1).collect::<Vec<_>>();
        // `unused` is no entry point's, so everyone's.
        assert_eq!(slots(&["vs_main", "fs_main"]), [1, 4]);
        // `c` is used by cs_main only where DEPTH_LOAD is defined: it is cs_main's in every variant.
        assert_eq!(slots(&["cs_main"]), [2, 3, 4]);
        assert_eq!(slots(&["vs_main", "fs_main", "cs_main"]), [1, 2, 3, 4]);
    }

    #[test]
    fn prelude_validates_alone() {
        let module = naga::front::wgsl::parse_str(PRELUDE).expect("prelude parses");
        naga::valid::Validator::new(naga::valid::ValidationFlags::all(), Default::default())
            .validate(&module)
            .expect("prelude validates");
    }
}
