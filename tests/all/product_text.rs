//! The repository's text describes the product: README, CHANGELOG, docs, src and crates carry
//! no account of how the work went (numbered sessions or rounds of work, people, who looked at
//! which seed, dated diaries, timestamps, commit hashes). Such an account belongs in commit
//! messages. The word list is focused so that product text ("rebound phase", "every effect
//! tried", "crash-test engineers") passes.

use crate::common::repo;
use std::path::{Path, PathBuf};

/// Words that name a period of work, a person of the project or a work log, whatever is around
/// them.
const ACCOUNT_WORDS: [&str; 5] = ["session", "sessions", "coordinator", "diary", "diaries"];

/// Two-word phrases of an account of the work.
const ACCOUNT_PHRASES: [(&str, &str); 16] = [
    ("we", "tried"),
    ("we", "looked"),
    ("we", "found"),
    ("i", "tried"),
    ("i", "looked"),
    ("looked", "at"),
    ("not", "kept"),
    ("other", "engineers"),
    ("an", "engineer"),
    ("the", "engineer"),
    ("engineer", "who"),
    ("tuning", "seed"),
    ("tuning", "seeds"),
    ("fresh", "seed"),
    ("fresh", "seeds"),
    ("seeds", "spent"),
];

/// Words that, before "round", number a period of work ("the first round").
const ORDINALS: [&str; 14] = [
    "first", "second", "third", "fourth", "fifth", "sixth", "seventh", "eighth", "ninth", "tenth",
    "previous", "next", "last", "earlier",
];

/// Month names, separated by spaces: before a year they make a date.
const MONTHS: &str = "jan january feb february mar march apr april may jun june jul july aug \
                      august sep sept september oct october nov november dec december";

/// The generator READMEs state the validation protocol, seeds included.
const PROTOCOL_FILES: [&str; 1] = ["crates/fender-synthetic/README.md"];

/// Every text file under `dir` (Markdown, Rust, TOML), skipping build output.
fn text_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let path = entry.path();
        if path.is_dir() {
            if path.file_name().is_some_and(|n| n == "target") {
                continue;
            }
            text_files(&path, out);
        } else if path
            .extension()
            .is_some_and(|e| e == "md" || e == "rs" || e == "toml")
        {
            out.push(path);
        }
    }
}

/// The words of a line, lower case, split at anything but letters, digits, `-` and `:`.
fn words(line: &str) -> Vec<String> {
    line.to_lowercase()
        .split(|c: char| !(c.is_alphanumeric() || c == '-' || c == ':'))
        .filter(|w| !w.is_empty())
        .map(|w| w.trim_matches(|c| c == '-' || c == ':').to_string())
        .filter(|w| !w.is_empty())
        .collect()
}

/// A date, `yyyy-mm-dd` or `yyyy-mm` (not a paper number such as SAE 2012-01-0598).
fn is_date(word: &str) -> bool {
    let b = word.as_bytes();
    let digits = |r: std::ops::Range<usize>| b[r].iter().all(u8::is_ascii_digit);
    let year_month = b.len() >= 7 && digits(0..4) && b[4] == b'-' && digits(5..7);
    match b.len() {
        7 => year_month,
        10 => year_month && b[7] == b'-' && digits(8..10),
        _ => false,
    }
}

/// A year of this century, e.g. `2026`.
fn is_year(word: &str) -> bool {
    word.len() == 4 && word.starts_with("20") && word.bytes().all(|b| b.is_ascii_digit())
}

/// `hh:mm`.
fn is_clock_time(word: &str) -> bool {
    let b = word.as_bytes();
    b.len() == 5 && b[2] == b':' && [0, 1, 3, 4].iter().all(|&i| b[i].is_ascii_digit())
}

/// A token that reads as an abbreviated commit hash: 7 to 40 hexadecimal digits with both
/// letters and digits, and not a number in exponent notation (`969683028665376e1`).
fn is_hash(token: &str) -> bool {
    let hex = (7..=40).contains(&token.len())
        && token
            .bytes()
            .all(|b| b.is_ascii_digit() || (b'a'..=b'f').contains(&b));
    let letters: Vec<u8> = token.bytes().filter(u8::is_ascii_alphabetic).collect();
    hex && !letters.is_empty()
        && letters.iter().any(|&b| b != b'e')
        && token.bytes().any(|b| b.is_ascii_digit())
}

/// What in `line` reads as an account of the work, if anything.
fn account_in(line: &str, prose: bool, protocol: bool) -> Option<String> {
    let w = words(line);
    for (i, word) in w.iter().enumerate() {
        let next = w.get(i + 1).map(String::as_str).unwrap_or("");
        if ACCOUNT_WORDS.contains(&word.as_str()) {
            return Some(format!("the word `{word}`"));
        }
        if !protocol && ACCOUNT_PHRASES.contains(&(word.as_str(), next)) {
            return Some(format!("`{word} {next}`"));
        }
        if ORDINALS.contains(&word.as_str()) && (next == "round" || next == "rounds") {
            return Some(format!("`{word} {next}`"));
        }
        let numbered = next.len() == 1 || next.bytes().all(|b| b.is_ascii_digit());
        if (word == "round" || word == "phase") && !next.is_empty() && numbered {
            return Some(format!("`{word} {next}`"));
        }
        if is_date(word) {
            return Some(format!("the date {word}"));
        }
        if MONTHS.split_whitespace().any(|m| m == word) && is_year(next) {
            return Some(format!("the date `{word} {next}`"));
        }
        if is_clock_time(word) && next == "utc" {
            return Some(format!("the time `{word} {next}`"));
        }
    }
    if prose {
        let tokens = line.split(|c: char| !c.is_ascii_alphanumeric());
        if let Some(hash) = tokens.into_iter().find(|t| is_hash(t)) {
            return Some(format!("what reads as a commit hash, {hash}"));
        }
    }
    None
}

/// The lines of `text` that are prose: all of a Markdown file, the comments of a Rust file.
fn prose_lines(path: &Path, text: &str) -> Vec<(usize, bool, String)> {
    let markdown = path.extension().is_some_and(|e| e == "md");
    text.lines()
        .enumerate()
        .map(|(i, line)| {
            let comment = line.trim_start().starts_with("//");
            (i + 1, markdown || comment, line.to_string())
        })
        .collect()
}

#[test]
fn the_repository_text_carries_no_account_of_the_work() {
    let root = repo();
    let mut files = vec![root.join("README.md"), root.join("CHANGELOG.md")];
    for dir in ["docs", "src", "crates"] {
        text_files(&root.join(dir), &mut files);
    }
    assert!(
        files.len() > 100,
        "found only {} files to check",
        files.len()
    );
    let mut found = Vec::new();
    for path in &files {
        let text = std::fs::read_to_string(path).unwrap();
        let relative = path.strip_prefix(&root).unwrap();
        let protocol = PROTOCOL_FILES.iter().any(|p| relative == Path::new(p));
        for (number, prose, line) in prose_lines(path, &text) {
            if let Some(what) = account_in(&line, prose, protocol) {
                found.push(format!("{}:{number}: {what}", relative.display()));
            }
        }
    }
    assert!(
        found.is_empty(),
        "text that tells how the work went (write it in the commit message instead):\n{}",
        found.join("\n")
    );
}

#[test]
fn the_account_check_finds_what_it_looks_for_and_passes_product_text() {
    let account = [
        "Measured results, ninth session (17 Dec 2026, 03:47 UTC–)",
        "Until the fourth session it was `unexplained`.",
        "measured by the coordinator on the merged main",
        "After seeds 43–44 I looked at the two false positives",
        "Tried on the tuning seeds and not kept: a stricter held-out bar.",
        "the figures below were measured in the first round (2026-11)",
        "Checked on 2026-12-16 with two other builds running",
        "commits fbf0efe…f84f6a3 for the CPU figures",
        "work of phase B",
        "with four other engineers' builds running",
    ];
    for line in account {
        assert!(
            account_in(line, true, false).is_some(),
            "not flagged: {line}"
        );
    }
    let product = [
        "Every effect tried, best first (by BIC), `none` included.",
        "for accident reconstructionists and crash-test engineers.",
        "no restitution is given and the curve has no rebound phase",
        "the step phase of a 3-D crash; the model is fitted round the peak",
        "-3.969683028665376e1, 2.209460984245205e2,",
        "rounds to 0.1 mm; the curve's scatter 1.4826 × the median",
        "The same seed gives the same output; seed 2026 in the test.",
        "the method of SAE 2012-01-0598 (Scott, Bonugli, Guzman)",
    ];
    for line in product {
        assert_eq!(account_in(line, true, false), None, "flagged: {line}");
    }
}
