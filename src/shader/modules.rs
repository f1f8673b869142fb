//! WGSL modules: `#import "file.wgsl"` (relative to the importing file) and
//! `#import tidegraph::prelude`, resolved before naga sees the text.
//!
//! A shader's text comes first, unmoved (its `#import` lines become empty lines, as the
//! preprocessor's directives do), then every module it imports, directly or through others,
//! once each, in the order they are first imported, then the prelude. WGSL declarations may
//! come in any order, so nothing needs to be inlined where it is imported, and a [`SourceMap`]
//! of whole lines takes a place in the joined text back to its file's own line and column.
//!
//! Not the WESL crate (`wesl`): its releases that build with this toolchain (0.4.0; later ones
//! need a newer Rust) print the joined module from their own syntax tree, and their source map
//! names declarations only, so naga's errors inside a function could not be taken back to the
//! line and column written; its `@if` would also sit beside the `#ifdef` that graphs' options
//! and the capability defines already use, and `--all-configurations` enumerates.

use std::path::{Path, PathBuf};

use super::preprocess::{preprocess, PreprocessError};
use super::PRELUDE;
use crate::diag::{Code, Diagnostic, Diagnostics, Location, Source};

/// The built-in module every shader gets: `TgFrame`, `TgObject`, `TgLight` and the `tg_`
/// helpers. It is appended whether it is imported or not; importing it says so.
pub const PRELUDE_MODULE: &str = "tidegraph::prelude";

/// The most modules one shader may import, through all of its imports: a bound on a chain of
/// files that each import a new one.
const MAX_MODULES: usize = 256;

/// One `#import` line.
#[derive(Clone, Debug, PartialEq)]
enum Target {
    /// A file, as written (relative to the importing file, or absolute).
    File(String),
    /// A `tidegraph::` name.
    BuiltIn(String),
}

/// An `#import` line of a text: its 1-based line, the column and length of what it names (in
/// characters), and what it names.
#[derive(Clone, Debug, PartialEq)]
struct Import {
    line: usize,
    col: usize,
    len: usize,
    target: Target,
}

/// A mistake in an `#import` line: its line, column and length, and what is wrong.
#[derive(Debug, PartialEq)]
struct ImportError {
    line: usize,
    col: usize,
    len: usize,
    message: String,
}

/// The `#import` lines of `text`. An import inside `#ifdef` is refused: modules are the same
/// in every variant (a module tests the defines itself).
fn imports(text: &str) -> Result<Vec<Import>, ImportError> {
    let mut out = Vec::new();
    let mut depth = 0usize;
    for (i, line) in text.split('\n').enumerate() {
        let line = line.trim_end_matches('\r');
        let n = i + 1;
        let first = line.split_whitespace().next().unwrap_or("");
        match first {
            "#ifdef" | "#ifndef" => depth += 1,
            "#endif" => depth = depth.saturating_sub(1),
            _ => {}
        }
        if first != "#import" {
            continue;
        }
        let start = line.find("#import").unwrap_or(0) + "#import".len();
        let rest = &line[start..];
        let rest = rest.split("//").next().unwrap_or("");
        let lead = rest.len() - rest.trim_start().len();
        let written = rest.trim();
        let byte_col = start + lead;
        let col = line[..byte_col].chars().count() + 1;
        let len = written.chars().count().max(1);
        let error = |message: String| ImportError { line: n, col, len, message };
        if depth > 0 {
            return Err(error(
                "`#import` inside `#ifdef`: a module is imported in every variant; test the define inside the module"
                    .into(),
            ));
        }
        let target = if let Some(quoted) = written.strip_prefix('"') {
            match quoted.strip_suffix('"') {
                Some(path) if !path.is_empty() && !path.contains('"') => Target::File(path.to_owned()),
                _ => {
                    return Err(error(format!(
                        "`#import {written}`: expected one quoted path, as in `#import \"shadow.wgsl\"`"
                    )))
                }
            }
        } else if written.starts_with("tidegraph::") && !written.contains(char::is_whitespace) {
            Target::BuiltIn(written.to_owned())
        } else if written.is_empty() {
            return Err(error(
                "`#import` needs a quoted path (`#import \"shadow.wgsl\"`) or `tidegraph::prelude`".into(),
            ));
        } else {
            return Err(error(format!(
                "`#import {written}`: expected a quoted path (`#import \"{written}\"`) or `tidegraph::prelude`"
            )));
        };
        out.push(Import { line: n, col, len, target });
    }
    Ok(out)
}

fn located(code: Code, source: &Source, line: usize, col: usize, len: usize, message: String) -> Diagnostic {
    Diagnostic::at(code, source, Location { line, col, len }, message)
}

/// Every module `root` imports, directly or through others, once each, in the order they are
/// first imported, read through the current source. A missing or unreadable module, an
/// import cycle, an unknown `tidegraph::` name and a malformed `#import` are errors located
/// at the `#import` line that names them.
pub fn resolve(root: &Source) -> Result<Vec<Source>, Diagnostics> {
    let mut modules: Vec<Source> = Vec::new();
    // Depth first: the chain of files being read, from the root, and each one's next import.
    let root_path = crate::source::normalize(&root.path);
    let root_imports = imports(&root.text).map_err(|e| one(root, e))?;
    let mut stack: Vec<(Option<usize>, PathBuf, Vec<Import>, usize)> = vec![(None, root_path, root_imports, 0)];
    while let Some(top) = stack.last_mut() {
        let (which, _, list, next) = top;
        let Some(import) = list.get(*next).cloned() else {
            stack.pop();
            continue;
        };
        *next += 1;
        let which = *which;
        let from = which.map_or(root, |m| &modules[m]);
        let path = match &import.target {
            Target::BuiltIn(name) if name == PRELUDE_MODULE => continue,
            Target::BuiltIn(name) => {
                return Err(Diagnostics(vec![located(
                    Code::MissingFile,
                    from,
                    import.line,
                    import.col,
                    import.len,
                    format!("no built-in module `{name}`; tidegraph has `{PRELUDE_MODULE}`"),
                )]));
            }
            Target::File(written) => crate::load::resolve(&from.path, written),
        };
        if let Some(first) = stack.iter().position(|(_, p, _, _)| *p == path) {
            let chain: Vec<String> = stack[first..]
                .iter()
                .map(|(_, p, _, _)| p.display().to_string())
                .chain([path.display().to_string()])
                .collect();
            let d = located(
                Code::IncludeCycle,
                from,
                import.line,
                import.col,
                import.len,
                format!("`{}` imports itself", path.display()),
            )
            .with_note(format!("the import chain: {}", chain.join(" -> ")));
            return Err(Diagnostics(vec![d]));
        }
        if modules.iter().any(|m| m.path == path) {
            continue;
        }
        if modules.len() >= MAX_MODULES {
            return Err(Diagnostics(vec![located(
                Code::BadValue,
                from,
                import.line,
                import.col,
                import.len,
                format!("more than {MAX_MODULES} modules imported by `{}`", root.path.display()),
            )]));
        }
        let text = read(&path)
            .map_err(|(code, why)| Diagnostics(vec![located(code, from, import.line, import.col, import.len, why)]))?;
        let module = Source::new(path.clone(), text);
        let list = imports(&module.text).map_err(|e| one(&module, e))?;
        modules.push(module);
        stack.push((Some(modules.len() - 1), path, list, 0));
    }
    Ok(modules)
}

fn one(source: &Source, e: ImportError) -> Diagnostics {
    Diagnostics(vec![located(Code::WgslParse, source, e.line, e.col, e.len, e.message)])
}

fn read(path: &Path) -> Result<String, (Code, String)> {
    if crate::source::is_dir(path) {
        return Err((Code::MissingFile, format!("module `{}` is a directory, expected a WGSL file", path.display())));
    }
    match crate::source::read(path) {
        Ok(bytes) => String::from_utf8(bytes)
            .map_err(|_| (Code::BadFile, format!("module `{}` is not UTF-8 text; expected WGSL", path.display()))),
        // The file system's "not found" says less than this; a fetch's reason (its URL and
        // status) says more.
        Err(e) if e.kind() == std::io::ErrorKind::NotFound && e.raw_os_error().is_some() => {
            Err((Code::MissingFile, format!("module `{}` does not exist", path.display())))
        }
        Err(e) => Err((Code::MissingFile, format!("cannot read module `{}`: {e}", path.display()))),
    }
}

/// Which text a line of the joined text came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Origin {
    /// The shader's own file.
    Root,
    /// The imported module of this index.
    Module(usize),
    /// The prelude.
    Prelude,
}

/// The joined text's lines, by the text they came from: each text keeps its lines, one after
/// another.
#[derive(Clone, Debug, Default)]
pub struct SourceMap {
    /// (the text's first line in the joined text, 1-based; where it came from).
    starts: Vec<(usize, Origin)>,
}

impl SourceMap {
    /// Where a 1-based line of the joined text came from, and its line there.
    pub fn line(&self, line: usize) -> (Origin, usize) {
        let i = self.starts.partition_point(|&(s, _)| s <= line).saturating_sub(1);
        match self.starts.get(i) {
            Some(&(start, origin)) if line >= start => (origin, line - start + 1),
            _ => (Origin::Root, line),
        }
    }
}

/// One variant's text as naga sees it: the shader, its modules and the prelude, each
/// preprocessed for `defines`, with the map of where each line came from. A preprocessing
/// error names the text it is in.
pub fn join(
    root: &str,
    modules: &[Source],
    defines: &[&str],
) -> Result<(String, SourceMap), (Origin, PreprocessError)> {
    let mut text = preprocess(root, defines).map_err(|e| (Origin::Root, e))?;
    let mut starts = vec![(1, Origin::Root)];
    let mut lines = text.split('\n').count();
    for (i, m) in modules.iter().enumerate() {
        let body = preprocess(&m.text, defines).map_err(|e| (Origin::Module(i), e))?;
        starts.push((lines + 1, Origin::Module(i)));
        lines += body.split('\n').count();
        text.push('\n');
        text.push_str(&body);
    }
    starts.push((lines + 1, Origin::Prelude));
    text.push('\n');
    text.push_str(PRELUDE);
    Ok((text, SourceMap { starts }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_import_lines() {
        let text = "// a\n#import \"shadow.wgsl\"\n  #import tidegraph::prelude // the prelude\nfn f() {}";
        let found = imports(text).unwrap();
        assert_eq!(
            found,
            [
                Import { line: 2, col: 9, len: 13, target: Target::File("shadow.wgsl".into()) },
                Import { line: 3, col: 11, len: 18, target: Target::BuiltIn("tidegraph::prelude".into()) },
            ]
        );
    }

    #[test]
    fn refuses_malformed_and_conditional_imports() {
        assert_eq!(imports("x\n#import shadow.wgsl").unwrap_err().line, 2);
        assert_eq!(imports("#import \"a.wgsl").unwrap_err().col, 9);
        assert_eq!(imports("#import").unwrap_err().line, 1);
        let e = imports("#ifdef X\n#import \"a.wgsl\"\n#endif").unwrap_err();
        assert_eq!((e.line, e.col), (2, 9));
    }

    #[test]
    fn maps_lines_back_to_their_texts() {
        let m = Source::new("m.wgsl", "fn m() {}\n#import \"n.wgsl\"\nfn n() {}".into());
        let (text, map) = join("#import \"m.wgsl\"\nfn a() {}", &[m], &[]).unwrap();
        assert!(text.starts_with("\nfn a() {}\nfn m() {}\n\nfn n() {}\n"), "{text}");
        assert_eq!(map.line(2), (Origin::Root, 2));
        assert_eq!(map.line(3), (Origin::Module(0), 1));
        assert_eq!(map.line(5), (Origin::Module(0), 3));
        assert_eq!(map.line(6), (Origin::Prelude, 1));
    }
}
