//! Where the cursor stands in a RON text being typed, read by brackets rather than by a tree
//! (the text is rarely whole while it is typed): the fields whose values the open brackets
//! are, the field whose value the cursor writes, and the word typed so far.

/// What is open at the cursor.
#[derive(Debug, Default, PartialEq, Eq)]
pub struct Context {
    /// The open brackets, outermost first: each the bracket and the field (or list) it
    /// stands in.
    pub open: Vec<(char, Option<String>)>,
    /// The field whose value the cursor is in (`format: Rg|`), if any.
    pub field: Option<String>,
    /// Whether the cursor is inside a string.
    pub in_string: bool,
    /// The word typed before the cursor.
    pub prefix: String,
}

impl Context {
    /// The list whose item the cursor is in (`textures` in `textures: [(name: "a", |`);
    /// `None` at the graph's own level.
    pub fn list(&self) -> Option<&str> {
        self.open.iter().rev().find(|(b, _)| *b == '(').and_then(|(_, f)| f.as_deref())
    }

    /// Whether the cursor is where a field's name goes.
    pub fn at_field_name(&self) -> bool {
        self.field.is_none() && !self.in_string && self.open.last().is_some_and(|(b, _)| *b == '(')
    }
}

#[derive(Default)]
struct Frame {
    bracket: char,
    field: Option<String>,
    current: Option<String>,
}

/// The context at byte `offset` of `text`.
pub fn context(text: &str, offset: usize) -> Context {
    let mut end = offset.min(text.len());
    while !text.is_char_boundary(end) {
        end -= 1;
    }
    let before = &text[..end];
    let mut stack: Vec<Frame> = Vec::new();
    let mut word = String::new();
    let mut last_word = String::new();
    let mut chars = before.chars().peekable();
    let mut in_string = false;
    while let Some(c) = chars.next() {
        if in_string {
            match c {
                '\\' => {
                    chars.next();
                }
                '"' => in_string = false,
                _ => word.push(c),
            }
            continue;
        }
        if c == '/' && chars.peek() == Some(&'/') {
            for d in chars.by_ref() {
                if d == '\n' {
                    break;
                }
            }
            continue;
        }
        if c.is_alphanumeric() || c == '_' {
            word.push(c);
            continue;
        }
        if !word.is_empty() {
            last_word = std::mem::take(&mut word);
        }
        step(c, &mut stack, &last_word, &mut in_string, &mut word);
    }
    let field = stack.last().and_then(|f| f.current.clone());
    let open = stack.into_iter().map(|f| (f.bracket, f.field)).collect();
    Context { open, field, in_string, prefix: word }
}

/// One punctuation character.
fn step(c: char, stack: &mut Vec<Frame>, last_word: &str, in_string: &mut bool, word: &mut String) {
    match c {
        '"' => {
            *in_string = true;
            word.clear();
        }
        '(' | '[' | '{' => {
            let field = stack.last().and_then(|top| top.current.clone().or_else(|| inherit(top)));
            stack.push(Frame { bracket: c, field, current: None });
        }
        ')' | ']' | '}' => {
            stack.pop();
        }
        ':' => {
            if let Some(top) = stack.last_mut() {
                top.current = Some(last_word.to_owned());
            }
        }
        ',' => {
            if let Some(top) = stack.last_mut() {
                top.current = None;
            }
        }
        _ => {}
    }
}

/// An item of a list stands in the list's field, as does the value of a variant in a
/// field's value (`kind: Image(`).
fn inherit(top: &Frame) -> Option<String> {
    (top.bracket == '[').then(|| top.field.clone()).flatten()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn brackets_give_the_field_and_the_list() {
        let text = "Graph(\n textures: [(name: \"a\", format: Rg";
        let c = context(text, text.len());
        assert_eq!(
            (c.list(), c.field.as_deref(), c.prefix.as_str(), c.in_string),
            (Some("textures"), Some("format"), "Rg", false)
        );
        let text = "Graph(passes: [Render(name: \"p\", color: [(texture: \"fr";
        let c = context(text, text.len());
        assert_eq!((c.field.as_deref(), c.prefix.as_str(), c.in_string), (Some("texture"), "fr", true));
        let text = "Graph(textures: [(name: \"a\", fo";
        let c = context(text, text.len());
        assert!(c.at_field_name() && c.list() == Some("textures") && c.prefix == "fo");
        let c = context("Graph(\n  ", 9);
        assert!(c.at_field_name() && c.list().is_none());
        // A comment's brackets and colons count for nothing.
        let c = context("Graph( // a: (b\n x", 17);
        assert!(c.at_field_name());
    }
}
