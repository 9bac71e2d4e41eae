//! The house rule on function length: no function in the library crates (`crates/*/src`) is
//! longer than [`MAX_LINES`] lines, counted from the line of `fn` to the line of its closing
//! brace. A long function is split into named stages (see docs/architecture.md).
//!
//! The scanner reads Rust text as tokens enough to find function bodies: it skips comments
//! (nested block comments too), string, raw-string and char literals, tells lifetimes from char
//! literals, and counts a closure or nested item inside a function as part of it.

use std::path::{Path, PathBuf};

/// The longest function allowed, lines.
const MAX_LINES: usize = 120;

/// One function found: its name, the line of `fn` (1-based) and its length in lines.
#[derive(Debug, PartialEq)]
struct Function {
    name: String,
    line: usize,
    lines: usize,
}

/// The text with comments and literals blanked (newlines kept, so lines still count), as chars.
fn code_only(text: &str) -> Vec<char> {
    let c: Vec<char> = text.chars().collect();
    let mut out = Vec::with_capacity(c.len());
    let blank = |ch: char| if ch == '\n' { '\n' } else { ' ' };
    let mut i = 0;
    while i < c.len() {
        let ident_before = i > 0 && (c[i - 1].is_alphanumeric() || c[i - 1] == '_');
        if c[i] == '/' && c.get(i + 1) == Some(&'/') {
            while i < c.len() && c[i] != '\n' {
                out.push(' ');
                i += 1;
            }
        } else if c[i] == '/' && c.get(i + 1) == Some(&'*') {
            let mut depth = 0;
            loop {
                if i >= c.len() {
                    break;
                }
                if c[i] == '/' && c.get(i + 1) == Some(&'*') {
                    depth += 1;
                    out.extend([' ', ' ']);
                    i += 2;
                } else if c[i] == '*' && c.get(i + 1) == Some(&'/') {
                    depth -= 1;
                    out.extend([' ', ' ']);
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    out.push(blank(c[i]));
                    i += 1;
                }
            }
        } else if !ident_before && (c[i] == 'r' || (c[i] == 'b' && c.get(i + 1) == Some(&'r'))) {
            // A raw string r"…", r#"…"#, br"…": its end is the quote and as many hashes.
            let start = i + if c[i] == 'b' { 2 } else { 1 };
            let mut j = start;
            while c.get(j) == Some(&'#') {
                j += 1;
            }
            if c.get(j) == Some(&'"') {
                let hashes = j - start;
                out.extend((i..=j).map(|_| ' '));
                i = j + 1;
                while i < c.len() {
                    if c[i] == '"' && (1..=hashes).all(|h| c.get(i + h) == Some(&'#')) {
                        out.extend((0..=hashes).map(|_| ' '));
                        i += hashes + 1;
                        break;
                    }
                    out.push(blank(c[i]));
                    i += 1;
                }
            } else {
                out.push(c[i]);
                i += 1;
            }
        } else if c[i] == '"' {
            out.push(' ');
            i += 1;
            while i < c.len() && c[i] != '"' {
                if c[i] == '\\' {
                    out.push(' ');
                    i += 1;
                }
                if i < c.len() {
                    out.push(blank(c[i]));
                    i += 1;
                }
            }
            out.push(' ');
            i += 1;
        } else if c[i] == '\'' {
            // A char literal ('{', '\'', '\u{7b}') or a lifetime ('a, 'static).
            let end = if c.get(i + 1) == Some(&'\\') {
                (i + 3..c.len()).find(|&j| c[j] == '\'')
            } else if c.get(i + 2) == Some(&'\'') {
                Some(i + 2)
            } else {
                None
            };
            match end {
                Some(end) => {
                    out.extend((i..=end).map(|_| ' '));
                    i = end + 1;
                }
                None => {
                    out.push(' ');
                    i += 1;
                }
            }
        } else {
            out.push(c[i]);
            i += 1;
        }
    }
    out
}

/// Every function with a body in `text`, with its length in lines.
fn functions(text: &str) -> Vec<Function> {
    let c = code_only(text);
    let line_at = |i: usize| 1 + c[..i].iter().filter(|&&ch| ch == '\n').count();
    let is_ident = |ch: char| ch.is_alphanumeric() || ch == '_';
    let mut found = Vec::new();
    let mut i = 0;
    while i + 2 < c.len() {
        let keyword = c[i] == 'f'
            && c[i + 1] == 'n'
            && (i == 0 || !is_ident(c[i - 1]))
            && c[i + 2].is_whitespace();
        if !keyword {
            i += 1;
            continue;
        }
        let mut j = i + 2;
        while j < c.len() && c[j].is_whitespace() {
            j += 1;
        }
        let name: String = c[j..].iter().take_while(|&&ch| is_ident(ch)).collect();
        if name.is_empty() {
            i += 2;
            continue;
        }
        // The body opens at the first `{` outside the signature's parentheses and brackets; a
        // `;` there ends a declaration without a body.
        let mut depth = 0i32;
        let mut open = None;
        while j < c.len() {
            match c[j] {
                '(' | '[' => depth += 1,
                ')' | ']' => depth -= 1,
                '{' if depth == 0 => {
                    open = Some(j);
                    break;
                }
                ';' if depth == 0 => break,
                _ => {}
            }
            j += 1;
        }
        let Some(open) = open else {
            i = j;
            continue;
        };
        let mut braces = 0i32;
        let mut close = open;
        for (k, &ch) in c.iter().enumerate().skip(open) {
            match ch {
                '{' => braces += 1,
                '}' => braces -= 1,
                _ => {}
            }
            if braces == 0 {
                close = k;
                break;
            }
        }
        let line = line_at(i);
        found.push(Function {
            name,
            line,
            lines: line_at(close) - line + 1,
        });
        // Nested functions are counted inside this one and on their own.
        i = open + 1;
    }
    found
}

/// The `.rs` files under `dir`, recursively.
fn rust_files(dir: &Path, into: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let path = entry.path();
        if path.is_dir() {
            rust_files(&path, into);
        } else if path.extension().is_some_and(|e| e == "rs") {
            into.push(path);
        }
    }
}

#[test]
fn no_library_function_is_longer_than_the_limit() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    for krate in std::fs::read_dir(root.join("crates")).expect("the crates folder") {
        rust_files(
            &krate.expect("a crate folder").path().join("src"),
            &mut files,
        );
    }
    assert!(
        files.len() > 50,
        "found only {} source files under crates/*/src",
        files.len()
    );
    let mut long = Vec::new();
    let mut counted = 0;
    for file in &files {
        let text = std::fs::read_to_string(file).expect("a readable source file");
        for f in functions(&text) {
            counted += 1;
            if f.lines > MAX_LINES {
                let path = file.strip_prefix(root).unwrap_or(file).display();
                long.push(format!(
                    "{path}:{} `{}` has {} lines",
                    f.line, f.name, f.lines
                ));
            }
        }
    }
    assert!(counted > 500, "found only {counted} functions");
    assert!(
        long.is_empty(),
        "functions over {MAX_LINES} lines (split them into named stages):\n{}",
        long.join("\n")
    );
}

#[test]
fn the_scanner_skips_literals_and_comments_and_counts_closures() {
    let text = r##"
/// A doc comment with fn fake() { and a brace {
fn short(x: [f64; 2]) -> f64 {
    let s = "a } brace in a string \" and fn not_a_function() {";
    let r = r#"raw } "quoted" {"#;
    let c = '}';
    let q = '\'';
    /* block /* nested } */ still comment { */
    let f = |y: f64| {
        y + 1.0
    };
    x[0] + f(x[1])
}

trait T {
    fn declared(&self) -> u8;
}

fn generic<'a, T: Fn(&'a str) -> usize>(t: T) -> usize {
    t("}")
}
"##;
    let found = functions(text);
    assert_eq!(
        found,
        vec![
            Function {
                name: "short".into(),
                line: 3,
                lines: 11
            },
            Function {
                name: "generic".into(),
                line: 19,
                lines: 3
            },
        ]
    );
    // A function past the limit is found.
    let long = format!("fn long() {{\n{}}}\n", "    let _ = 1;\n".repeat(MAX_LINES));
    assert_eq!(functions(&long)[0].lines, MAX_LINES + 2);
}
