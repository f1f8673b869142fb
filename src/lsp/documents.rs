//! The documents the editor has open: their texts as typed (unsaved), and versions.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use lsp_types::TextDocumentContentChangeEvent;

use super::encoding::{Encoding, LineIndex};
use super::overlay::Buffers;

/// One open document.
pub struct Document {
    /// Its text.
    pub text: Arc<str>,
    /// The editor's version of it.
    pub version: i32,
}

/// Every open document, by key.
#[derive(Default)]
pub struct Documents {
    open: BTreeMap<PathBuf, Document>,
}

impl Documents {
    /// Opens (or reopens) a document.
    pub fn open(&mut self, key: PathBuf, text: String, version: i32) {
        self.open.insert(key, Document { text: text.into(), version });
    }

    /// Closes one.
    pub fn close(&mut self, key: &Path) {
        self.open.remove(key);
    }

    /// Applies edits in order: a change with a range replaces that range (in the
    /// negotiated unit), one without replaces the whole text. `false` when the document is
    /// not open.
    pub fn change(
        &mut self,
        key: &Path,
        version: i32,
        changes: Vec<TextDocumentContentChangeEvent>,
        e: Encoding,
    ) -> bool {
        let Some(doc) = self.open.get_mut(key) else { return false };
        let mut text = doc.text.to_string();
        for change in changes {
            match change.range {
                Some(range) => {
                    let index = LineIndex::new(&text, e);
                    let (start, end) = (index.offset(range.start), index.offset(range.end));
                    let (start, end) = (start.min(end), end.max(start));
                    text.replace_range(start..end, &change.text);
                }
                None => text = change.text,
            }
        }
        doc.text = text.into();
        doc.version = version;
        true
    }

    /// A document's text.
    pub fn text(&self, key: &Path) -> Option<Arc<str>> {
        self.open.get(key).map(|d| d.text.clone())
    }

    /// Whether a document is open.
    pub fn is_open(&self, key: &Path) -> bool {
        self.open.contains_key(key)
    }

    /// Every open document's key.
    pub fn keys(&self) -> impl Iterator<Item = &PathBuf> {
        self.open.keys()
    }

    /// The texts, for a job.
    pub fn buffers(&self) -> Buffers {
        Arc::new(self.open.iter().map(|(k, d)| (k.clone(), d.text.clone())).collect())
    }

    /// The versions, for a job.
    pub fn versions(&self) -> Arc<BTreeMap<PathBuf, i32>> {
        Arc::new(self.open.iter().map(|(k, d)| (k.clone(), d.version)).collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use lsp_types::{Position, Range};

    #[test]
    fn ranged_changes_apply_in_the_negotiated_unit() {
        let mut docs = Documents::default();
        let key = PathBuf::from("a.ron");
        docs.open(key.clone(), "(a: \"é😀\", b: 1)\n".into(), 1);
        // Replace `b` (UTF-16 column 11) with `cc`, then the whole text's end.
        let change = |r: Option<Range>, t: &str| TextDocumentContentChangeEvent {
            range: r,
            range_length: None,
            text: t.to_owned(),
        };
        let b = Range::new(Position::new(0, 11), Position::new(0, 12));
        assert!(docs.change(&key, 2, vec![change(Some(b), "cc")], Encoding::Utf16));
        assert_eq!(&*docs.text(&key).unwrap(), "(a: \"é😀\", cc: 1)\n");
        let end = Range::new(Position::new(1, 0), Position::new(1, 0));
        assert!(docs.change(&key, 3, vec![change(Some(end), "x")], Encoding::Utf16));
        assert_eq!(&*docs.text(&key).unwrap(), "(a: \"é😀\", cc: 1)\nx");
        assert!(docs.change(&key, 4, vec![change(None, "whole")], Encoding::Utf16));
        assert_eq!(&*docs.text(&key).unwrap(), "whole");
        assert!(!docs.change(Path::new("b.ron"), 1, vec![], Encoding::Utf16));
    }
}
