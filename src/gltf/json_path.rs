//! Where a JSON path (`meshes[0].primitives[1].attributes.NORMAL`) stands in a glTF file's
//! text: serde_json keeps no positions, so a small scanner walks the (already parsed) text.

/// The byte offset and length of the value at `path`, or of its deepest existing parent.
pub fn locate(text: &str, path: &str) -> (usize, usize) {
    let steps = parse_path(path);
    let mut s = Scanner { b: text.as_bytes(), i: 0 };
    s.ws();
    let mut best = (s.i, 1);
    for step in &steps {
        let found = match step {
            Step::Key(k) => s.find_key(k),
            Step::Index(n) => s.find_index(*n),
        };
        if !found {
            break;
        }
        best = (s.i, s.value_len());
    }
    best
}

enum Step {
    Key(String),
    Index(usize),
}

/// `a.b[2]["c"]` and `a.b[2].c` both become [a, b, 2, c].
fn parse_path(path: &str) -> Vec<Step> {
    let mut steps = Vec::new();
    let mut cur = String::new();
    let mut chars = path.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '.' => {
                if !cur.is_empty() {
                    steps.push(Step::Key(std::mem::take(&mut cur)));
                }
            }
            '[' => {
                if !cur.is_empty() {
                    steps.push(Step::Key(std::mem::take(&mut cur)));
                }
                let mut inner = String::new();
                for c in chars.by_ref() {
                    if c == ']' {
                        break;
                    }
                    inner.push(c);
                }
                let inner = inner.trim_matches('"');
                match inner.parse() {
                    Ok(n) => steps.push(Step::Index(n)),
                    Err(_) => steps.push(Step::Key(inner.to_owned())),
                }
            }
            _ => cur.push(c),
        }
    }
    if !cur.is_empty() {
        steps.push(Step::Key(cur));
    }
    steps
}

struct Scanner<'a> {
    b: &'a [u8],
    i: usize,
}

impl Scanner<'_> {
    fn ws(&mut self) {
        while self.i < self.b.len() && self.b[self.i].is_ascii_whitespace() {
            self.i += 1;
        }
    }

    fn peek(&self) -> Option<u8> {
        self.b.get(self.i).copied()
    }

    /// Skips a string starting at `i`, returning its raw contents.
    fn string(&mut self) -> &[u8] {
        let start = self.i + 1;
        self.i += 1;
        while self.i < self.b.len() {
            match self.b[self.i] {
                b'\\' => self.i += 2,
                b'"' => {
                    self.i += 1;
                    return &self.b[start..self.i - 1];
                }
                _ => self.i += 1,
            }
        }
        &self.b[start.min(self.b.len())..]
    }

    /// Skips one value of any kind, iteratively (no recursion on deep input).
    fn skip_value(&mut self) {
        let mut depth = 0usize;
        loop {
            self.ws();
            match self.peek() {
                None => return,
                Some(b'"') => {
                    self.string();
                }
                Some(b'{' | b'[') => {
                    depth += 1;
                    self.i += 1;
                    continue;
                }
                Some(b'}' | b']') => {
                    depth = depth.saturating_sub(1);
                    self.i += 1;
                }
                Some(b',' | b':') if depth > 0 => {
                    self.i += 1;
                    continue;
                }
                Some(_) => {
                    while self.i < self.b.len() && !b",}] \t\r\n:".contains(&self.b[self.i]) {
                        self.i += 1;
                    }
                }
            }
            if depth == 0 {
                return;
            }
        }
    }

    fn value_len(&self) -> usize {
        let mut s = Scanner { b: self.b, i: self.i };
        s.skip_value();
        // Containers are underlined by their first character only.
        match self.peek() {
            Some(b'{' | b'[') => 1,
            _ => (s.i - self.i).max(1),
        }
    }

    /// At an object: moves to the value of `key`.
    fn find_key(&mut self, key: &str) -> bool {
        self.ws();
        if self.peek() != Some(b'{') {
            return false;
        }
        self.i += 1;
        loop {
            self.ws();
            match self.peek() {
                Some(b'"') => {
                    let name = self.string() == key.as_bytes();
                    self.ws();
                    if self.peek() == Some(b':') {
                        self.i += 1;
                    }
                    self.ws();
                    if name {
                        return true;
                    }
                    self.skip_value();
                    self.ws();
                    if self.peek() == Some(b',') {
                        self.i += 1;
                    }
                }
                _ => return false,
            }
        }
    }

    /// At an array: moves to element `n`.
    fn find_index(&mut self, n: usize) -> bool {
        self.ws();
        if self.peek() != Some(b'[') {
            return false;
        }
        self.i += 1;
        for _ in 0..n {
            self.ws();
            if matches!(self.peek(), Some(b']') | None) {
                return false;
            }
            self.skip_value();
            self.ws();
            if self.peek() != Some(b',') {
                return false;
            }
            self.i += 1;
        }
        self.ws();
        !matches!(self.peek(), Some(b']') | None)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_nested_values() {
        let text = r#"{"meshes": [{"primitives": [{"attributes": {"POSITION": 0}}, {"attributes": {"POSITION": 1, "NORMAL": 7}}]}]}"#;
        let (at, len) = locate(text, "meshes[0].primitives[1].attributes.NORMAL");
        assert_eq!(&text[at..at + len], "7");
        let (at, _) = locate(text, r#"meshes[0].primitives[1].attributes["POSITION"]"#);
        assert_eq!(&text[at..at + 1], "1");
        // A missing step stops at the deepest parent found.
        let (at, _) = locate(text, "meshes[0].primitives[5]");
        assert_eq!(&text[at..at + 1], "[");
    }
}
