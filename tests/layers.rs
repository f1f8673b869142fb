//! The house keeps its shape: every reference from one module of `src/` to another (`use
//! crate::...`, `use super::...`, grouped uses, `pub use`, and paths such as `crate::x::y`
//! written inline) is read from the source, and
//!
//! - every edge between top-level modules goes to the same layer or a lower one, in the order
//!   the `layers` block of `docs/architecture.md` writes (lowest first);
//! - no top-level modules use each other in a loop;
//! - no files use each other in a loop, except files of one folder among themselves.
//!
//! The reader is a small lexer of its own: comments, strings and character literals are
//! blanked first (keeping lines), then `use` trees and `crate::`, `super::`, `self::` paths
//! are followed, with inline modules (`mod tests { use super::*; }`) tracked for `super`.
//! The CLI (`src/bin/tidegraph/`) is a crate of its own: its `crate::` paths stay inside it,
//! its `tidegraph::` paths go into the library, and it is the top layer.

use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use petgraph::algo::tarjan_scc;
use petgraph::graph::{DiGraph, NodeIndex};

/// The library's crate and the CLI's, each file's module path inside its crate.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Debug)]
enum Crate {
    Lib,
    Bin,
}

/// A module: its crate and its path from the crate root (empty for the root).
type ModPath = (Crate, Vec<String>);

/// One reference from a file to a module.
#[derive(Clone, Debug)]
struct Edge {
    /// The file it is written in, relative to the repository (`src/gpu/frame.rs`).
    file: String,
    line: usize,
    /// The path as resolved from the crate root, as written after `crate::` (with the
    /// crate's name first for the CLI's paths into the library).
    path: String,
    /// The module it names: the longest prefix of the path that is a module (for a name
    /// the library's root brings in with `pub use`, the module it comes from).
    target: ModPath,
    /// Written in a `#[cfg(test)]` module: a unit test may use any layer, to check its
    /// module against those that use it.
    test: bool,
    /// `crate::Name` for a name of the root's `pub use` (the API for users, which hides
    /// where a name lives).
    via_root: bool,
}

/// A file of `src/` and the module it is.
struct SourceFile {
    rel: String,
    module: ModPath,
    text: String,
}

// ---------------------------------------------------------------------------------------
// Lexing

/// `text` with comments, strings and character literals replaced by spaces; newlines kept,
/// so byte offsets and lines stay those of the source.
fn blank(text: &str) -> String {
    let b = text.as_bytes();
    let mut out = b.to_vec();
    let mut i = 0;
    let wipe = |out: &mut Vec<u8>, from: usize, to: usize| {
        for c in &mut out[from..to] {
            if *c != b'\n' {
                *c = b' ';
            }
        }
    };
    while i < b.len() {
        let c = b[i];
        let ident_before = i > 0 && (b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_');
        if c == b'/' && b.get(i + 1) == Some(&b'/') {
            let end = b[i..].iter().position(|&c| c == b'\n').map_or(b.len(), |p| i + p);
            wipe(&mut out, i, end);
            i = end;
        } else if c == b'/' && b.get(i + 1) == Some(&b'*') {
            let (mut j, mut depth) = (i + 2, 1);
            while j < b.len() && depth > 0 {
                if b[j] == b'/' && b.get(j + 1) == Some(&b'*') {
                    depth += 1;
                    j += 2;
                } else if b[j] == b'*' && b.get(j + 1) == Some(&b'/') {
                    depth -= 1;
                    j += 2;
                } else {
                    j += 1;
                }
            }
            wipe(&mut out, i, j);
            i = j;
        } else if !ident_before && raw_string_start(b, i).is_some() {
            let (hashes, open) = raw_string_start(b, i).unwrap();
            let mut j = open + 1;
            loop {
                if j >= b.len() {
                    break;
                }
                if b[j] == b'"' && b[j + 1..].iter().take(hashes).filter(|&&h| h == b'#').count() == hashes {
                    j += 1 + hashes;
                    break;
                }
                j += 1;
            }
            wipe(&mut out, i, j.min(b.len()));
            i = j;
        } else if c == b'"' {
            let mut j = i + 1;
            while j < b.len() && b[j] != b'"' {
                j += if b[j] == b'\\' { 2 } else { 1 };
            }
            wipe(&mut out, i, (j + 1).min(b.len()));
            i = j + 1;
        } else if c == b'\'' {
            // A character literal ('a', '\n', '\u{..}', 'é'), or a lifetime ('a), left as is.
            let end = if b.get(i + 1) == Some(&b'\\') {
                b.get(i + 3..).and_then(|r| r.iter().position(|&c| c == b'\'')).map(|p| i + 3 + p)
            } else {
                let ch_len = text[i + 1..].chars().next().map_or(1, char::len_utf8);
                (b.get(i + 1 + ch_len) == Some(&b'\'')).then_some(i + 1 + ch_len)
            };
            match end {
                Some(end) => {
                    wipe(&mut out, i, end + 1);
                    i = end + 1;
                }
                None => i += 1,
            }
        } else {
            i += 1;
        }
    }
    String::from_utf8(out).expect("only ASCII was written over whole characters")
}

/// Where a raw string (`r"`, `r#"`, `br"`, `cr#"`) starts at `i`: its number of `#` and the
/// offset of its opening quote.
fn raw_string_start(b: &[u8], i: usize) -> Option<(usize, usize)> {
    let mut j = i;
    if matches!(b.get(j), Some(b'b' | b'c')) {
        j += 1;
    }
    if b.get(j) != Some(&b'r') {
        return None;
    }
    j += 1;
    let hashes = b[j..].iter().take_while(|&&c| c == b'#').count();
    (b.get(j + hashes) == Some(&b'"')).then_some((hashes, j + hashes))
}

#[derive(Clone, Debug, PartialEq)]
enum Tok {
    Ident(String),
    /// `::`
    Path,
    Punct(char),
}

/// Tokens of blanked text, each with its line (1-based).
fn tokens(text: &str) -> Vec<(Tok, usize)> {
    let mut out = Vec::new();
    let mut line = 1;
    let mut chars = text.char_indices().peekable();
    while let Some((i, c)) = chars.next() {
        if c == '\n' {
            line += 1;
        } else if c.is_whitespace() {
        } else if c.is_alphabetic() || c == '_' {
            let mut end = i + c.len_utf8();
            while let Some(&(j, d)) = chars.peek() {
                if d.is_alphanumeric() || d == '_' {
                    end = j + d.len_utf8();
                    chars.next();
                } else {
                    break;
                }
            }
            let word = &text[i..end];
            // `r#ident` is the identifier.
            if word == "r" && chars.peek().map(|&(_, d)| d) == Some('#') {
                chars.next();
                continue;
            }
            out.push((Tok::Ident(word.to_string()), line));
        } else if c.is_ascii_digit() {
            while chars.peek().is_some_and(|&(_, d)| d.is_alphanumeric() || d == '_') {
                chars.next();
            }
        } else if c == ':' && chars.peek().map(|&(_, d)| d) == Some(':') {
            chars.next();
            out.push((Tok::Path, line));
        } else {
            out.push((Tok::Punct(c), line));
        }
    }
    out
}

// ---------------------------------------------------------------------------------------
// Reading references

/// A path as written: its segments (`crate`, `super`, names, `*`) and its line.
struct Written {
    segments: Vec<String>,
    line: usize,
    in_use: bool,
}

/// What a file says of modules, each module as a path below the file's module.
struct Read {
    /// Every `use` tree's leaf and every inline path, with the inline module it is in.
    paths: Vec<(Vec<String>, Written)>,
    /// The inline modules (`mod name { .. }`).
    inline: Vec<Vec<String>>,
    /// The modules declared under `#[cfg(test)]`, inline or in files of their own.
    tests: Vec<Vec<String>>,
}

/// Reads a file's references and modules.
fn written_paths(text: &str) -> Read {
    let toks = tokens(&blank(text));
    let mut out = Vec::new();
    let mut inline_mods = Vec::new();
    let mut test_mods = Vec::new();
    // After `#[cfg(test)]`, until the item it marks.
    let mut cfg_test = false;
    // The inline modules open at each point, with the brace depth inside each.
    let mut stack: Vec<(String, usize)> = Vec::new();
    let mut depth = 0usize;
    let mut i = 0;
    let ident = |i: usize| match toks.get(i) {
        Some((Tok::Ident(s), _)) => Some(s.as_str()),
        _ => None,
    };
    while i < toks.len() {
        let scope: Vec<String> = stack.iter().map(|(n, _)| n.clone()).collect();
        let attr = ["#", "[", "cfg", "(", "test", ")", "]"];
        let is_attr = attr.iter().enumerate().all(|(k, want)| match toks.get(i + k).map(|t| &t.0) {
            Some(Tok::Ident(s)) => s == want,
            Some(Tok::Punct(c)) => want.len() == 1 && want.starts_with(*c),
            _ => false,
        });
        if is_attr {
            cfg_test = true;
            i += attr.len();
            continue;
        }
        if matches!(toks[i].0, Tok::Punct(';' | '{' | '}')) {
            cfg_test = false;
        }
        match &toks[i].0 {
            Tok::Punct('{') => {
                depth += 1;
                i += 1;
            }
            Tok::Punct('}') => {
                if stack.last().is_some_and(|&(_, d)| d == depth) {
                    stack.pop();
                }
                depth = depth.saturating_sub(1);
                i += 1;
            }
            Tok::Ident(w) if w == "mod" => {
                if let (Some(name), true) = (ident(i + 1), std::mem::take(&mut cfg_test)) {
                    let mut path = scope.clone();
                    path.push(name.to_string());
                    test_mods.push(path);
                }
                if let (Some(name), Some((Tok::Punct('{'), _))) = (ident(i + 1), toks.get(i + 2)) {
                    let mut path = scope.clone();
                    path.push(name.to_string());
                    inline_mods.push(path);
                    depth += 1;
                    stack.push((name.to_string(), depth));
                    i += 3;
                } else {
                    i += 1;
                }
            }
            Tok::Ident(w) if w == "use" => {
                let line = toks[i].1;
                let mut j = i + 1;
                let mut leaves = Vec::new();
                use_tree(&toks, &mut j, Vec::new(), &mut leaves);
                for segments in leaves {
                    out.push((scope.clone(), Written { segments, line, in_use: true }));
                }
                i = j;
            }
            Tok::Ident(w)
                if toks.get(i + 1).map(|t| &t.0) == Some(&Tok::Path)
                    && i.checked_sub(1).map(|p| &toks[p].0) != Some(&Tok::Path) =>
            {
                let line = toks[i].1;
                let mut segments = vec![w.clone()];
                let mut j = i + 1;
                while toks.get(j).map(|t| &t.0) == Some(&Tok::Path) {
                    match ident(j + 1) {
                        Some(s) => segments.push(s.to_string()),
                        None => break,
                    }
                    j += 2;
                }
                out.push((scope.clone(), Written { segments, line, in_use: false }));
                i = j;
            }
            _ => i += 1,
        }
    }
    Read { paths: out, inline: inline_mods, tests: test_mods }
}

/// A `use` tree from `toks[*j]` on, its leaves appended to `leaves` with `prefix` before
/// each; `*j` left after the tree (and after the `;` at the top).
fn use_tree(toks: &[(Tok, usize)], j: &mut usize, prefix: Vec<String>, leaves: &mut Vec<Vec<String>>) {
    let mut path = prefix;
    loop {
        match toks.get(*j).map(|t| &t.0) {
            Some(Tok::Path) => *j += 1,
            Some(Tok::Ident(s)) if s == "as" => {
                *j += 2;
            }
            Some(Tok::Ident(s)) => {
                if s != "self" || path.is_empty() {
                    path.push(s.clone());
                }
                *j += 1;
            }
            Some(Tok::Punct('*')) => {
                path.push("*".to_string());
                *j += 1;
            }
            Some(Tok::Punct('{')) => {
                *j += 1;
                loop {
                    match toks.get(*j).map(|t| &t.0) {
                        Some(Tok::Punct('}')) => {
                            *j += 1;
                            break;
                        }
                        Some(Tok::Punct(',')) => *j += 1,
                        None => return,
                        Some(_) => use_tree(toks, j, path.clone(), leaves),
                    }
                }
                return;
            }
            Some(Tok::Punct(';')) => {
                *j += 1;
                leaves.push(path);
                return;
            }
            Some(Tok::Punct(',' | '}')) | None => {
                leaves.push(path);
                return;
            }
            Some(Tok::Punct(_)) => {
                *j += 1;
            }
        }
    }
}

/// The module a file is: `src/lib.rs` the library's root, `src/a/mod.rs` and `src/a.rs`
/// `a`, `src/bin/tidegraph/main.rs` the CLI's root.
fn module_of(rel: &Path) -> ModPath {
    let parts: Vec<String> = rel.iter().skip(1).map(|p| p.to_string_lossy().into_owned()).collect();
    let (krate, mut parts) =
        if parts.len() >= 2 && parts[0] == "bin" { (Crate::Bin, parts[2..].to_vec()) } else { (Crate::Lib, parts) };
    let last = parts.pop().expect("a file name");
    let stem = last.strip_suffix(".rs").expect("a Rust file").to_string();
    if !(stem == "mod" || stem == "lib" || stem == "main" && krate == Crate::Bin) {
        parts.push(stem);
    }
    (krate, parts)
}

/// The house as read: files, modules (each file's and inline ones, mapped to their file), and
/// every reference from a file to another module.
struct House {
    files: Vec<SourceFile>,
    /// Every module and the file it is written in.
    modules: BTreeMap<ModPath, String>,
    /// The library root's `pub use` names and the modules they come from.
    root_exports: BTreeMap<String, ModPath>,
    edges: Vec<Edge>,
}

fn read_house(files: Vec<SourceFile>) -> House {
    let mut modules = BTreeMap::new();
    let mut tests = BTreeSet::new();
    let mut per_file = Vec::new();
    for f in &files {
        modules.insert(f.module.clone(), f.rel.clone());
        let read = written_paths(&f.text);
        let below = |m: &Vec<String>| (f.module.0, f.module.1.iter().chain(m).cloned().collect::<Vec<_>>());
        for m in &read.inline {
            modules.insert(below(m), f.rel.clone());
        }
        tests.extend(read.tests.iter().map(below));
        per_file.push(read.paths);
    }
    let mut house = House { files, modules, root_exports: BTreeMap::new(), edges: Vec::new() };
    // The root's exports first, so that `crate::Name` finds the module it comes from.
    for pass in 0..2 {
        for (f, paths) in house.files.iter().zip(&per_file) {
            let is_root = f.module == (Crate::Lib, vec![]);
            if (pass == 0) != is_root {
                continue;
            }
            for (scope, w) in paths {
                let mut here = f.module.clone();
                here.1.extend(scope.iter().cloned());
                let test = (0..=here.1.len()).any(|n| tests.contains(&(here.0, here.1[..n].to_vec())));
                if let Some((path, target, via_root)) = resolve(&house, &here, w) {
                    if is_root && w.in_use {
                        if let Some(name) = path.split("::").last() {
                            house.root_exports.insert(name.to_string(), target.clone());
                        }
                    }
                    house.edges.push(Edge { file: f.rel.clone(), line: w.line, path, target, test, via_root });
                }
            }
        }
    }
    house
}

/// The module a written path names, from module `here`, the path from its crate's root, and
/// whether it goes through the library root's re-exports; `None` for a path into another
/// crate, or one that names no module of ours.
fn resolve(house: &House, here: &ModPath, w: &Written) -> Option<(String, ModPath, bool)> {
    let segs = &w.segments;
    let first = segs.first()?.as_str();
    let (krate, mut abs, rest): (Crate, Vec<String>, &[String]) = match first {
        "crate" => (here.0, vec![], &segs[1..]),
        "tidegraph" if here.0 == Crate::Bin => (Crate::Lib, vec![], &segs[1..]),
        "self" => (here.0, here.1.clone(), &segs[1..]),
        "super" => {
            let mut abs = here.1.clone();
            let mut k = 0;
            while segs.get(k).map(String::as_str) == Some("super") {
                abs.pop()?;
                k += 1;
            }
            (here.0, abs, &segs[k..])
        }
        _ => {
            // A child module of this one, written without `self::` (in a `use` or a path).
            let mut child = here.1.clone();
            child.push(first.to_string());
            if !house.modules.contains_key(&(here.0, child)) {
                return None;
            }
            (here.0, here.1.clone(), &segs[..])
        }
    };
    abs.extend(rest.iter().cloned());
    // The longest prefix that is a module.
    let mut n = abs.len();
    while n > 0 && !house.modules.contains_key(&(krate, abs[..n].to_vec())) {
        n -= 1;
    }
    let mut target = (krate, abs[..n].to_vec());
    let mut via_root = false;
    if n == 0 && krate == Crate::Lib {
        // `crate::Name`: the module the root's `pub use` brings it from.
        if let Some(m) = abs.first().and_then(|name| house.root_exports.get(name)) {
            target = m.clone();
            via_root = true;
        }
    }
    let shown = match (krate, here.0) {
        (Crate::Lib, Crate::Bin) => format!("tidegraph::{}", abs.join("::")),
        _ => format!("crate::{}", abs.join("::")),
    };
    Some((shown, target, via_root))
}

fn walk(dir: &Path, root: &Path, out: &mut Vec<SourceFile>) {
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().path()).collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            walk(&p, root, out);
        } else if p.extension().is_some_and(|e| e == "rs") {
            let rel = p.strip_prefix(root).unwrap().to_path_buf();
            let text = std::fs::read_to_string(&p).unwrap();
            out.push(SourceFile { rel: rel.to_string_lossy().replace('\\', "/"), module: module_of(&rel), text });
        }
    }
}

fn read_src() -> House {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    walk(&root.join("src"), root, &mut files);
    read_house(files)
}

// ---------------------------------------------------------------------------------------
// The layers

/// The top-level module a module belongs to: its first segment, `bin` for the CLI, `None`
/// for the library's root (the table of contents, above every layer).
fn top(m: &ModPath) -> Option<String> {
    match m.0 {
        Crate::Bin => Some("bin".to_string()),
        Crate::Lib => m.1.first().cloned(),
    }
}

/// The `layers` block of `docs/architecture.md`: each line `modules: what they hold`, lowest
/// first; each module's layer number.
fn layers(doc: &str) -> Result<BTreeMap<String, usize>, String> {
    let start = doc.find("```layers\n").ok_or("docs/architecture.md has no ```layers block")?;
    let body = &doc[start + "```layers\n".len()..];
    let end = body.find("```").ok_or("the layers block is not closed")?;
    let mut out = BTreeMap::new();
    for (n, line) in body[..end].lines().filter(|l| !l.trim().is_empty()).enumerate() {
        let (mods, _) = line.split_once(':').ok_or_else(|| format!("layer line without a ':': {line}"))?;
        for m in mods.split([',', ' ']).filter(|m| !m.is_empty()) {
            let m = m.trim_end_matches('/').trim_end_matches(".rs");
            if out.insert(m.to_string(), n).is_some() {
                return Err(format!("`{m}` is in two layers"));
            }
        }
    }
    Ok(out)
}

fn read_layers() -> BTreeMap<String, usize> {
    let doc = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/architecture.md")).unwrap();
    layers(&doc).unwrap_or_else(|e| panic!("{e}"))
}

fn source_line(house: &House, e: &Edge) -> String {
    let f = house.files.iter().find(|f| f.rel == e.file).unwrap();
    f.text.lines().nth(e.line - 1).unwrap_or("").trim().to_string()
}

/// The edges the checks hold to: those outside unit tests.
fn counted(house: &House) -> impl Iterator<Item = &Edge> {
    house.edges.iter().filter(|e| !e.test)
}

/// Edges that run upward.
fn upward(house: &House, layers: &BTreeMap<String, usize>) -> Vec<String> {
    let mut out = Vec::new();
    for e in counted(house) {
        let from = house.files.iter().find(|f| f.rel == e.file).unwrap();
        let (Some(a), Some(b)) = (top(&from.module), top(&e.target)) else { continue };
        let (Some(&la), Some(&lb)) = (layers.get(&a), layers.get(&b)) else { continue };
        if lb > la {
            out.push(format!(
                "{}:{}: `{}` runs upward: {a} (layer {}) uses {b} (layer {}), in `{}`",
                e.file,
                e.line,
                e.path,
                la + 1,
                lb + 1,
                source_line(house, e)
            ));
        }
    }
    out
}

/// Modules (or files) that use each other in a loop: a strongly connected component of more
/// than one node.
struct Loop<'a> {
    members: Vec<String>,
    /// How many references run between its members.
    edges: usize,
    /// One shortest way round it from its first member, a reference for each step.
    cycle: Vec<(String, String, &'a Edge)>,
}

/// The loops of a graph given as references between named nodes.
fn loops<'a>(nodes: &BTreeSet<String>, edges: impl Iterator<Item = (String, String, &'a Edge)>) -> Vec<Loop<'a>> {
    let mut g = DiGraph::<String, ()>::new();
    let index: BTreeMap<&String, NodeIndex> = nodes.iter().map(|n| (n, g.add_node(n.clone()))).collect();
    let edges: Vec<_> = edges.filter(|(a, b, _)| a != b).collect();
    for (a, b, _) in &edges {
        g.update_edge(index[a], index[b], ());
    }
    let mut out = Vec::new();
    for scc in tarjan_scc(&g) {
        if scc.len() < 2 {
            continue;
        }
        let members: BTreeSet<String> = scc.iter().map(|&i| g[i].clone()).collect();
        let inside: Vec<&(String, String, &Edge)> =
            edges.iter().filter(|(a, b, _)| members.contains(a) && members.contains(b)).collect();
        // Breadth first from the first member until a step returns to it.
        let first = members.first().unwrap().clone();
        let mut came: BTreeMap<String, &(String, String, &Edge)> = BTreeMap::new();
        let mut queue = std::collections::VecDeque::from([first.clone()]);
        'search: while let Some(n) = queue.pop_front() {
            for step in inside.iter().filter(|(a, _, _)| *a == n) {
                if step.1 == first {
                    came.insert(first.clone(), step);
                    break 'search;
                }
                if !came.contains_key(&step.1) {
                    came.insert(step.1.clone(), step);
                    queue.push_back(step.1.clone());
                }
            }
        }
        let mut cycle = Vec::new();
        let mut at = first.clone();
        while let Some(&step) = came.get(&at) {
            cycle.push(step.clone());
            at = step.0.clone();
            if at == first {
                break;
            }
        }
        cycle.reverse();
        out.push(Loop { members: members.into_iter().collect(), edges: inside.len(), cycle });
    }
    out.sort_by(|a, b| a.members.cmp(&b.members));
    out
}

fn top_level_loops(house: &House) -> Vec<Loop<'_>> {
    let mut nodes = BTreeSet::new();
    let mut edges = Vec::new();
    for e in counted(house) {
        let from = house.files.iter().find(|f| f.rel == e.file).unwrap();
        if let (Some(a), Some(b)) = (top(&from.module), top(&e.target)) {
            nodes.insert(a.clone());
            nodes.insert(b.clone());
            edges.push((a, b, e));
        }
    }
    loops(&nodes, edges.into_iter())
}

fn folder(file: &str) -> &str {
    file.rsplit_once('/').map_or("", |(d, _)| d)
}

/// Loops among files that are not all in one folder.
fn file_loops(house: &House) -> Vec<Loop<'_>> {
    let nodes: BTreeSet<String> = house.files.iter().map(|f| f.rel.clone()).collect();
    let edges = counted(house).map(|e| (e.file.clone(), house.modules[&e.target].clone(), e));
    loops(&nodes, edges).into_iter().filter(|l| l.members.iter().any(|m| folder(m) != folder(&l.members[0]))).collect()
}

fn describe_loop(house: &House, kind: &str, l: &Loop) -> String {
    let mut s =
        format!("{kind} loop of {} ({} references among them): {}\n", l.members.len(), l.edges, l.members.join(", "));
    let _ = writeln!(s, "  one way round:");
    for (a, b, e) in &l.cycle {
        let _ = writeln!(s, "    {a} -> {b}: {}:{}: `{}`  ({})", e.file, e.line, e.path, source_line(house, e));
    }
    s
}

// ---------------------------------------------------------------------------------------
// The checks

#[test]
fn every_edge_runs_down_the_layers() {
    let house = read_src();
    let layers = read_layers();
    let mut errors = Vec::new();
    // Every top-level module is in one layer, and every layer names modules that exist.
    let tops: BTreeSet<String> = house.files.iter().filter_map(|f| top(&f.module)).collect();
    for t in &tops {
        if !layers.contains_key(t) {
            errors.push(format!("`{t}` is in no layer of docs/architecture.md"));
        }
    }
    for l in layers.keys() {
        if !tops.contains(l) {
            errors.push(format!("the layers name `{l}`, which is no module of src/"));
        }
    }
    errors.extend(upward(&house, &layers));
    // Inside the library a name is used from its module, not through the root's re-exports
    // (the API for users), which would hide which layer it comes from.
    let lib_file = |e: &&Edge| house.files.iter().any(|f| f.rel == e.file && f.module.0 == Crate::Lib);
    for e in counted(&house).filter(|e| e.via_root).filter(lib_file) {
        let module = e.target.1.join("::");
        errors.push(format!(
            "{}:{}: `{}` goes through the library's root; name it from `crate::{module}`",
            e.file, e.line, e.path
        ));
    }
    assert!(errors.is_empty(), "{} problems with the layers:\n{}", errors.len(), errors.join("\n"));
}

#[test]
fn no_loop_among_top_level_modules() {
    let house = read_src();
    let loops = top_level_loops(&house);
    let text: String = loops.iter().map(|l| describe_loop(&house, "top-level", l)).collect();
    assert!(loops.is_empty(), "{} loops among top-level modules:\n{text}", loops.len());
}

#[test]
fn no_loop_among_files_of_different_folders() {
    let house = read_src();
    let loops = file_loops(&house);
    let text: String = loops.iter().map(|l| describe_loop(&house, "file", l)).collect();
    assert!(loops.is_empty(), "{} loops among files of more than one folder:\n{text}", loops.len());
}

/// The byte layouts validation and the GPU side share stand on nothing else of the crate.
#[test]
fn layouts_use_nothing_of_the_crate() {
    let house = read_src();
    let outside: Vec<String> = counted(&house)
        .filter(|e| e.file == "src/layouts.rs" && top(&e.target).as_deref() != Some("layouts"))
        .map(|e| format!("{}:{}: `{}`", e.file, e.line, e.path))
        .collect();
    assert!(outside.is_empty(), "layouts.rs uses other modules:\n{}", outside.join("\n"));
}

/// `src/lib.rs` is the table of contents: its modules in the order of their layers.
#[test]
fn the_root_lists_the_modules_by_layer() {
    let layers = read_layers();
    let lib = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("src/lib.rs")).unwrap();
    let toks = tokens(&blank(&lib));
    let declared: Vec<&str> = toks
        .windows(3)
        .filter_map(|w| match w {
            [(Tok::Ident(m), _), (Tok::Ident(name), _), (Tok::Punct(';'), _)] if m == "mod" => Some(name.as_str()),
            _ => None,
        })
        .collect();
    let mut errors = Vec::new();
    for pair in declared.windows(2) {
        let (a, b) = (pair[0], pair[1]);
        if let (Some(la), Some(lb)) = (layers.get(a), layers.get(b)) {
            if lb < la {
                errors.push(format!("src/lib.rs declares `{b}` (layer {}) after `{a}` (layer {})", lb + 1, la + 1));
            }
        }
    }
    for m in layers.keys().filter(|m| *m != "bin") {
        if !declared.contains(&m.as_str()) {
            errors.push(format!("src/lib.rs does not declare `{m}`"));
        }
    }
    assert!(errors.is_empty(), "{}", errors.join("\n"));
}

/// The reader reads: a plausible number of files and edges, and edges from files known to
/// import.
#[test]
fn the_reader_reads_the_source() {
    let house = read_src();
    assert!(house.files.len() > 150, "only {} files read", house.files.len());
    assert!(house.edges.len() > 1000, "only {} edges read", house.edges.len());
    let from = |file: &str| house.edges.iter().filter(|e| e.file == file).count();
    assert!(from("src/lib.rs") > 5 && from("src/compile.rs") > 5 && from("src/bin/tidegraph/main.rs") > 5);
}

fn sample(files: &[(&str, &str)]) -> House {
    read_house(
        files
            .iter()
            .map(|(rel, text)| SourceFile {
                rel: rel.to_string(),
                module: module_of(Path::new(rel)),
                text: text.to_string(),
            })
            .collect(),
    )
}

fn edges_of(house: &House, file: &str) -> Vec<(usize, String, String)> {
    house
        .edges
        .iter()
        .filter(|e| e.file == file)
        .map(|e| (e.line, e.path.clone(), house.modules[&e.target].clone()))
        .collect()
}

#[test]
fn the_reader_finds_every_kind_of_reference() {
    let house = sample(&[
        ("src/lib.rs", "pub mod a;\npub mod b;\npub mod c;\npub use a::Thing;\n"),
        ("src/a/mod.rs", "pub mod x;\npub mod y;\npub use x::Thing;\n#[cfg(test)]\n#[allow(unused)]\nmod checks;\n"),
        ("src/a/checks.rs", "use crate::c::call;\n"),
        ("src/a/x.rs", "pub struct Thing;\n"),
        (
            "src/a/y.rs",
            "use super::x::Thing;\n\
             use crate::{b::{self, inner::Deep as D}, c};\n\
             // use crate::c::Commented;\n\
             const S: &str = \"crate::c::InString\"; const R: &str = r#\"use crate::c;\"#;\n\
             fn f<'a>(s: &'a str) -> char { let _ = crate::c::call(); '{' }\n\
             pub(super) fn g() -> super::x::Thing { super::x::Thing }\n\
             #[cfg(test)]\nmod tests {\n    use super::*;\n    use super::super::x;\n}\n\
             fn h() -> crate::Thing { todo!() }\n",
        ),
        ("src/b/mod.rs", "pub mod inner;\npub use self::inner::*;\n"),
        ("src/b/inner.rs", "pub struct Deep;\n"),
        ("src/c.rs", "pub fn call() {}\n"),
        ("src/bin/tool/main.rs", "mod cmd;\nuse tidegraph::a::x::Thing;\n"),
        ("src/bin/tool/cmd.rs", "use crate::cmd as _; pub fn run(_: &crate::Args) {}\n"),
    ]);
    let y = edges_of(&house, "src/a/y.rs");
    let want = [
        (1, "crate::a::x::Thing", "src/a/x.rs"),
        (2, "crate::b", "src/b/mod.rs"),
        (2, "crate::b::inner::Deep", "src/b/inner.rs"),
        (2, "crate::c", "src/c.rs"),
        (5, "crate::c::call", "src/c.rs"),
        (6, "crate::a::x::Thing", "src/a/x.rs"),
        (6, "crate::a::x::Thing", "src/a/x.rs"),
        (9, "crate::a::y::*", "src/a/y.rs"),
        (10, "crate::a::x", "src/a/x.rs"),
        (12, "crate::Thing", "src/a/mod.rs"),
    ];
    let want: Vec<(usize, String, String)> = want.iter().map(|&(l, p, t)| (l, p.to_string(), t.to_string())).collect();
    assert_eq!(y, want);
    let flagged = |f: fn(&Edge) -> bool| {
        house.edges.iter().filter(|e| f(e)).map(|e| (e.file.as_str(), e.line)).collect::<Vec<_>>()
    };
    assert_eq!(flagged(|e| e.test), [("src/a/checks.rs", 1), ("src/a/y.rs", 9), ("src/a/y.rs", 10)]);
    assert_eq!(flagged(|e| e.via_root), [("src/a/y.rs", 12)]);
    assert_eq!(
        edges_of(&house, "src/b/mod.rs"),
        vec![(2, "crate::b::inner::*".to_string(), "src/b/inner.rs".to_string())]
    );
    assert_eq!(
        edges_of(&house, "src/bin/tool/main.rs"),
        vec![(2, "tidegraph::a::x::Thing".to_string(), "src/a/x.rs".to_string())]
    );
    assert_eq!(house.modules[&(Crate::Bin, vec!["cmd".to_string()])], "src/bin/tool/cmd.rs");
    assert_eq!(edges_of(&house, "src/bin/tool/cmd.rs").len(), 2);
}

#[test]
fn the_checks_catch_a_loop_and_an_upward_edge() {
    let house = sample(&[
        ("src/lib.rs", "pub mod low;\npub mod high;\n"),
        ("src/low/mod.rs", "pub mod one;\n"),
        ("src/low/one.rs", "use crate::high::Up;\n"),
        ("src/high.rs", "pub struct Up; use crate::low::one;\n"),
    ]);
    let layers = layers("```layers\nlow: below\nhigh: above\n```\n").unwrap();
    let up = upward(&house, &layers);
    assert_eq!(up.len(), 1, "{up:?}");
    assert!(
        up[0].starts_with("src/low/one.rs:1: `crate::high::Up` runs upward: low (layer 1) uses high (layer 2)"),
        "{}",
        up[0]
    );
    assert_eq!(top_level_loops(&house).len(), 1);
    let files = file_loops(&house);
    assert_eq!(files.len(), 1);
    assert_eq!(files[0].members, ["src/high.rs", "src/low/one.rs"]);
    assert_eq!(
        files[0].cycle.iter().map(|(a, b, _)| (a.as_str(), b.as_str())).collect::<Vec<_>>(),
        [("src/high.rs", "src/low/one.rs"), ("src/low/one.rs", "src/high.rs")]
    );
}
