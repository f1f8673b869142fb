//! `#ifdef NAME` / `#ifndef NAME` / `#else` / `#endif`, resolved line by line. `#import` lines
//! (read by [`super::modules`]) are left out too.
//!
//! Directive lines and the lines they leave out become empty lines, so every line keeps its
//! number and naga's errors point at the user's own file.

/// A preprocessing error: the 1-based line and a message.
#[derive(Debug, PartialEq)]
pub struct PreprocessError {
    /// 1-based line.
    pub line: usize,
    /// What is wrong.
    pub message: String,
}

/// Resolves the conditionals of `text` for the names in `defines`.
pub fn preprocess(text: &str, defines: &[&str]) -> Result<String, PreprocessError> {
    // Each open block: (its line, whether its branch is active, whether `#else` was seen).
    let mut stack: Vec<(usize, bool, bool)> = Vec::new();
    let mut out = String::with_capacity(text.len());
    for (i, line) in text.split('\n').enumerate() {
        let n = i + 1;
        let trimmed = line.trim();
        let active = stack.iter().all(|&(_, on, _)| on);
        let mut words = trimmed.split_whitespace();
        let directive = words.next().filter(|w| w.starts_with('#'));
        match directive {
            Some(d @ ("#ifdef" | "#ifndef")) => {
                let Some(name) = words.next() else {
                    return Err(PreprocessError { line: n, message: format!("`{d}` needs a name") });
                };
                let defined = defines.contains(&name);
                stack.push((n, if d == "#ifdef" { defined } else { !defined }, false));
            }
            Some("#else") => match stack.last_mut() {
                Some(top) if !top.2 => {
                    top.1 = !top.1;
                    top.2 = true;
                }
                Some(_) => return Err(PreprocessError { line: n, message: "a second `#else` in one block".into() }),
                None => return Err(PreprocessError { line: n, message: "`#else` without `#ifdef`".into() }),
            },
            Some("#import") => {}
            Some("#endif") => {
                stack.pop().ok_or_else(|| PreprocessError { line: n, message: "`#endif` without `#ifdef`".into() })?;
            }
            _ if active => out.push_str(line),
            _ => {}
        }
        out.push('\n');
    }
    out.pop();
    if let Some(&(line, _, _)) = stack.last() {
        return Err(PreprocessError { line, message: "`#ifdef` without `#endif`".into() });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keeps_line_numbers() {
        let src = "a\n#ifdef X\nb\n#else\nc\n#endif\nd";
        assert_eq!(preprocess(src, &["X"]).unwrap(), "a\n\nb\n\n\n\nd");
        assert_eq!(preprocess(src, &[]).unwrap(), "a\n\n\n\nc\n\nd");
    }

    #[test]
    fn reports_unbalanced() {
        assert_eq!(preprocess("#ifdef X\n", &[]).unwrap_err().line, 1);
        assert_eq!(preprocess("x\n#endif", &[]).unwrap_err().line, 2);
    }
}
