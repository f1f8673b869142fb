//! WGSL files: modules (`#import`), preprocessing, the framework prelude, naga parsing and
//! validation with the locations of the files written, and reflection of bindings and entry
//! points.

mod modules;
mod preprocess;
mod reflect;

pub use modules::PRELUDE_MODULE;
pub use preprocess::{preprocess, PreprocessError};
pub use reflect::{BindingKind, EntryPoint, Member, SampleKind, ShaderBinding, StageIo};

use std::collections::BTreeMap;
use std::path::Path;

use crate::diag::{Code, Diagnostic, Diagnostics, Location, Source};
use crate::source::{memo_key, Memo};
use modules::{Origin, SourceMap};

/// The WGSL the framework appends to every shader: `TgFrame`, `TgObject`, `TgLight` and helpers
/// (the module [`PRELUDE_MODULE`]).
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
    /// The modules it imports (`#import`), directly or through others, as written, in the
    /// order they follow its text; the prelude is not among them.
    pub modules: Vec<Source>,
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
    /// The plain variant's text as naga saw it, and where its lines came from: the offsets
    /// above are into it.
    joined: (Source, SourceMap),
}

impl ShaderInfo {
    /// Reads, preprocesses, parses and validates a WGSL file and the modules it imports, with
    /// every combination of the capability names they test (`CLIP_DISTANCES`, `DEPTH_LOAD`),
    /// so that every variant is known to compile.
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

    /// [`ShaderInfo::load_with`] for WGSL text in memory (its modules are read relative to
    /// its path).
    pub fn from_source_with(source: Source, extra: &[&str]) -> Result<ShaderInfo, Diagnostics> {
        let modules = modules::resolve(&source)?;
        // Parsing and validating every variant is most of a graph's validation: the same
        // text, with the same modules, is compiled once per process.
        static MADE: Memo<ShaderInfo> = Memo::new(64);
        let texts: Vec<(&Path, &str)> = modules.iter().map(|m| (m.path.as_path(), m.text.as_str())).collect();
        let key = memo_key((&source.path, &source.text, extra, texts));
        if let Some(info) = MADE.get(key) {
            return Ok((*info).clone());
        }
        let info = Self::compile_variants(source, modules, extra)?;
        Ok((*MADE.put(key, info)).clone())
    }

    fn compile_variants(source: Source, modules: Vec<Source>, extra: &[&str]) -> Result<ShaderInfo, Diagnostics> {
        // Every combination of the capability names the shader and its modules test must
        // compile. (Those `extra` fixes are not varied.)
        let mentioned = |d: &str| source.text.contains(d) || modules.iter().any(|m| m.text.contains(d));
        let used: Vec<&str> = CAPABILITIES.into_iter().filter(|d| mentioned(d) && !extra.contains(d)).collect();
        let (plain, info, joined) = compile(&source, &modules, extra)?;
        let (mut bindings, entry_points) = reflect::reflect(&plain, &info, &joined.0.text);
        for mask in 1..(1u32 << used.len()) {
            let mut defines: Vec<&str> = extra.to_vec();
            defines.extend(used.iter().enumerate().filter(|(i, _)| mask & (1 << i) != 0).map(|(_, d)| *d));
            let (module, info, _) = compile(&source, &modules, &defines)?;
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
        Ok(ShaderInfo { source, modules, bindings, entry_points, sampled_with, structs, joined })
    }

    /// Whether the shader or one of its modules mentions `name` (a define it may test).
    pub fn mentions(&self, name: &str) -> bool {
        self.files().any(|f| f.text.contains(name))
    }

    /// The shader's own file, then each module it imports.
    pub fn files(&self) -> impl Iterator<Item = &Source> {
        std::iter::once(&self.source).chain(&self.modules)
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

    /// The full WGSL handed to the device: the shader, its modules and the prelude, each
    /// preprocessed for `defines`.
    pub fn gpu_source(&self, defines: &[&str]) -> String {
        modules::join(&self.source.text, &self.modules, defines).map(|(text, _)| text).unwrap_or_default()
    }

    /// The file and location of a byte offset in the text naga saw (the offsets of
    /// [`ShaderBinding`], [`EntryPoint`] and [`StageIo`]): the shader's own file or the module
    /// it was written in, underlined to the end of its line.
    pub fn place(&self, offset: usize) -> (&Source, Location) {
        let (joined, map) = &self.joined;
        let at = joined.locate(offset, 1);
        let (origin, line) = map.line(at.line);
        let source = match origin {
            Origin::Root => &self.source,
            Origin::Module(i) => &self.modules[i],
            Origin::Prelude => return (&self.source, Location { line: 1, col: 1, len: 0 }),
        };
        let len = source.line(line).map_or(1, |l| l.chars().count().saturating_sub(at.col - 1));
        (source, Location { line, col: at.col, len: len.max(1) })
    }

    /// [`ShaderInfo::place`] without the file: the location of a byte offset in the file it
    /// was written in.
    pub fn locate(&self, offset: usize) -> Location {
        self.place(offset).1
    }
}

/// One variant's module, its validation and the text naga saw, with where its lines came from.
type Compiled = (naga::Module, naga::valid::ModuleInfo, (Source, SourceMap));

/// Preprocesses, parses and validates one variant.
fn compile(source: &Source, modules: &[Source], defines: &[&str]) -> Result<Compiled, Diagnostics> {
    let (full, map) = modules::join(&source.text, modules, defines).map_err(|(origin, e)| {
        let file = match origin {
            Origin::Module(i) => &modules[i],
            _ => source,
        };
        let loc = Location { line: e.line, col: 1, len: file.line(e.line).map_or(1, str::len) };
        Diagnostics(vec![Diagnostic::at(Code::WgslParse, file, loc, e.message)])
    })?;
    let texts = Texts { source, modules, full: &full, map: &map };
    let variant = if defines.is_empty() {
        String::new()
    } else {
        format!(" (in the variant with {} defined)", defines.join(", "))
    };
    let module = naga::front::wgsl::parse_str(&full).map_err(|e| {
        let loc = e.location(&full);
        Diagnostics(vec![texts.diagnostic(
            Code::WgslParse,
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
            Diagnostics(vec![texts.diagnostic(Code::WgslValidation, loc, format!("{message}{variant}"), labels)])
        })?;
    Ok((module, info, (Source::new(source.path.clone(), full), map)))
}

/// The texts of one variant: the shader, its modules, and what naga saw of them joined.
struct Texts<'a> {
    source: &'a Source,
    modules: &'a [Source],
    full: &'a str,
    map: &'a SourceMap,
}

impl Texts<'_> {
    /// Turns a naga location in the joined text into one in the file it was written in: the
    /// shader's own, or the module's (with a note naming the shader that imports it).
    fn diagnostic(
        &self,
        code: Code,
        loc: Option<naga::SourceLocation>,
        message: String,
        labels: Vec<String>,
    ) -> Diagnostic {
        let source = self.source;
        let mut d = match loc {
            Some(l) => {
                let at = l.line_number as usize;
                let text = self.full.split('\n').nth(at.saturating_sub(1)).unwrap_or("");
                let byte_col = (l.line_position as usize).saturating_sub(1).min(text.len());
                let col = text.get(..byte_col).map_or(byte_col, |s| s.chars().count()) + 1;
                let len = text.get(byte_col..byte_col + l.length as usize).map_or(1, |s| s.chars().count());
                let (origin, line) = self.map.line(at);
                let location = Location { line, col, len: len.max(1) };
                match origin {
                    Origin::Root => Diagnostic::at(code, source, location, message),
                    Origin::Module(i) => Diagnostic::at(code, &self.modules[i], location, message)
                        .with_note(format!("in a module imported by `{}`", source.path.display())),
                    Origin::Prelude => Diagnostic::file(code, &source.path, message)
                        .with_note("the error is in the tidegraph prelude appended to this shader: a name of yours may clash with `TgFrame`, `TgObject`, `TgLight` or a `tg_` function"),
                }
            }
            None => Diagnostic::file(code, &source.path, message),
        };
        if let Some(first) = labels.into_iter().find(|l| !l.starts_with("naga::")) {
            d.help = Some(first);
        }
        d
    }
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
