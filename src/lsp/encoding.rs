//! Positions in the protocol's units. LSP counts columns in UTF-16 code units unless the
//! client offers another encoding; tidegraph counts them in characters and its trees in
//! bytes. Every conversion goes through [`LineIndex`], so no answer mixes units.

use lsp_types::{Position, PositionEncodingKind, Range};

use crate::diag::Location;

/// The unit a position's `character` counts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Encoding {
    /// Bytes of UTF-8.
    Utf8,
    /// UTF-16 code units: the protocol's default.
    Utf16,
    /// Characters (Unicode scalar values), as tidegraph's own columns.
    Utf32,
}

impl Encoding {
    /// The encoding to speak, from what the client offers (none offered: UTF-16). UTF-8 is
    /// preferred, since trees know byte offsets; then characters.
    pub fn negotiate(offered: Option<&[PositionEncodingKind]>) -> Encoding {
        let offered = offered.unwrap_or(&[]);
        if offered.contains(&PositionEncodingKind::UTF8) {
            Encoding::Utf8
        } else if offered.contains(&PositionEncodingKind::UTF32) {
            Encoding::Utf32
        } else {
            Encoding::Utf16
        }
    }

    /// Its name in the protocol.
    pub fn kind(self) -> PositionEncodingKind {
        match self {
            Encoding::Utf8 => PositionEncodingKind::UTF8,
            Encoding::Utf16 => PositionEncodingKind::UTF16,
            Encoding::Utf32 => PositionEncodingKind::UTF32,
        }
    }

    /// How many units a character takes.
    fn units(self, c: char) -> u32 {
        match self {
            Encoding::Utf8 => c.len_utf8() as u32,
            Encoding::Utf16 => c.len_utf16() as u32,
            Encoding::Utf32 => 1,
        }
    }
}

/// A text's line starts, to turn byte offsets and character columns into positions and
/// back.
pub struct LineIndex<'a> {
    text: &'a str,
    starts: Vec<usize>,
    encoding: Encoding,
}

impl<'a> LineIndex<'a> {
    /// The index of `text`.
    pub fn new(text: &'a str, encoding: Encoding) -> LineIndex<'a> {
        let mut starts = vec![0];
        starts.extend(text.match_indices('\n').map(|(i, _)| i + 1));
        LineIndex { text, starts, encoding }
    }

    /// The text of a 0-based line, without its line break.
    fn line(&self, line: usize) -> &'a str {
        let Some(&start) = self.starts.get(line) else { return "" };
        let end = self.starts.get(line + 1).map_or(self.text.len(), |&e| e - 1);
        self.text[start..end].trim_end_matches('\r')
    }

    /// The position of a byte offset (clamped to the text, and back to a character
    /// boundary).
    pub fn position(&self, offset: usize) -> Position {
        let mut offset = offset.min(self.text.len());
        while !self.text.is_char_boundary(offset) {
            offset -= 1;
        }
        let line = self.starts.partition_point(|&s| s <= offset) - 1;
        let before = &self.text[self.starts[line]..offset];
        let character = before.chars().map(|c| self.encoding.units(c)).sum();
        Position { line: line as u32, character }
    }

    /// The byte offset of a position; a column past the line's end is its end, a line past
    /// the text's end the text's end.
    pub fn offset(&self, pos: Position) -> usize {
        let Some(&start) = self.starts.get(pos.line as usize) else { return self.text.len() };
        let line = self.line(pos.line as usize);
        let mut units = 0;
        for (i, c) in line.char_indices() {
            if units >= pos.character {
                return start + i;
            }
            units += self.encoding.units(c);
        }
        start + line.len()
    }

    /// The range of `len` bytes at `start`.
    pub fn range(&self, start: usize, len: usize) -> Range {
        Range { start: self.position(start), end: self.position(start + len) }
    }

    /// The range of a diagnostic's location: 1-based line, column and length in characters
    /// (line 0: the whole file, shown at its start).
    pub fn location(&self, loc: &Location) -> Range {
        location_range(loc, self.line(loc.line.saturating_sub(1)), self.encoding)
    }
}

/// The range of a location on its line, whose text is `line` (without its line break).
pub fn location_range(loc: &Location, line: &str, encoding: Encoding) -> Range {
    if loc.line == 0 {
        return Range::default();
    }
    let units = |chars: usize| -> u32 { line.chars().take(chars).map(|c| encoding.units(c)).sum() };
    let start = units(loc.col.saturating_sub(1));
    // A length past the line's end stops at its end: the protocol's ranges may span lines,
    // but tidegraph's underlines do not.
    let end = units(loc.col.saturating_sub(1) + loc.len);
    let line = (loc.line - 1) as u32;
    Range { start: Position { line, character: start }, end: Position { line, character: end.max(start) } }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = "(a: \"é😀\", b: 1)\nzweite Zeile\r\nlast";

    #[test]
    fn columns_count_in_the_negotiated_unit() {
        // `b` is at byte 14: `(a: "` is 5 bytes, é 2, 😀 4, `", ` 3.
        let b = TEXT.find('b').unwrap();
        assert_eq!(b, 14);
        let at = |e| LineIndex::new(TEXT, e).position(b);
        assert_eq!(at(Encoding::Utf8), Position::new(0, 14));
        // é is one UTF-16 unit, 😀 two: 5 + 1 + 2 + 3.
        assert_eq!(at(Encoding::Utf16), Position::new(0, 11));
        assert_eq!(at(Encoding::Utf32), Position::new(0, 10));
        for e in [Encoding::Utf8, Encoding::Utf16, Encoding::Utf32] {
            let index = LineIndex::new(TEXT, e);
            assert_eq!(index.offset(index.position(b)), b, "{e:?}");
            let last = TEXT.find("last").unwrap();
            assert_eq!(index.position(last), Position::new(2, 0));
            assert_eq!(index.offset(Position::new(2, 99)), TEXT.len());
            assert_eq!(index.offset(Position::new(9, 0)), TEXT.len());
        }
    }

    #[test]
    fn a_location_in_characters_becomes_a_range_in_units() {
        // Column 11 (characters) is `b`; two characters long.
        let loc = Location { line: 1, col: 11, len: 2 };
        let r = LineIndex::new(TEXT, Encoding::Utf16).location(&loc);
        assert_eq!(r, Range::new(Position::new(0, 11), Position::new(0, 13)));
        let r = LineIndex::new(TEXT, Encoding::Utf8).location(&loc);
        assert_eq!(r, Range::new(Position::new(0, 14), Position::new(0, 16)));
        // The carriage return is not part of the line.
        let r = LineIndex::new(TEXT, Encoding::Utf16).location(&Location { line: 2, col: 8, len: 40 });
        assert_eq!(r, Range::new(Position::new(1, 7), Position::new(1, 12)));
        assert_eq!(LineIndex::new(TEXT, Encoding::Utf16).location(&Location::default()), Range::default());
    }

    #[test]
    fn negotiation_prefers_bytes_then_characters() {
        use PositionEncodingKind as K;
        assert_eq!(Encoding::negotiate(None), Encoding::Utf16);
        assert_eq!(Encoding::negotiate(Some(&[K::UTF16, K::UTF32])), Encoding::Utf32);
        assert_eq!(Encoding::negotiate(Some(&[K::UTF16, K::UTF8])), Encoding::Utf8);
    }
}
