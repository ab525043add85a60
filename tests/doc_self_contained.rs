//! `doc_*`: the repository explains itself. Comments, doc comments, READMEs, CHANGELOGs, the
//! documents under `docs/` and the data and script files cite the thesis by its own numbers
//! (equation, table, figure, section, appendix) or a section of the project's documents
//! (`docs/model.md`, e.g. "docs/model.md#i4"), never notes kept outside the repository: their
//! folder, their file names, or their section labels (a letter and a number, as in "reference"
//! followed by a letter, or a bare letter-dot-number label).
//!
//! The forbidden forms are assembled from pieces below, so that this file does not match them.

use std::fs;
use std::path::{Path, PathBuf};

/// What is scanned, relative to the workspace root.
const ROOTS: [&str; 8] = [
    "crates",
    "src",
    "examples",
    "tests",
    "docs",
    "README.md",
    "CONTRIBUTING.md",
    ".ci",
];
/// The file types that carry prose (and data files, whose comment headers do).
const EXTENSIONS: [&str; 6] = ["rs", "md", "toml", "py", "txt", "csv"];
/// Directories never scanned (build output, fuzz build output, proptest's failure seeds).
const SKIPPED_DIRS: [&str; 3] = ["target", "proptest-regressions", ".git"];

fn is_word(c: char) -> bool {
    c.is_alphanumeric() || c == '_'
}

/// Substrings that only ever appear in a citation of the outside notes (lower case).
fn plain_forms() -> Vec<String> {
    vec![
        ["shared", "/"].concat(),
        ["thesis", "-mav"].concat(),
        ["protocols", ".md"].concat(),
        ["vtol", "-notes"].concat(),
        ["reference", " (a)"].concat(),
        ["reference", " (b)"].concat(),
        ["reference", " (c)"].concat(),
    ]
}

/// `reference` + space + a section letter a-c that is not the start of a word: "a" must be
/// followed by punctuation or the end of the line (the English verb followed by the article
/// is allowed),
/// "b" and "c" by any non-word character or the end.
fn reference_letter(lower: &str) -> bool {
    let key = ["refer", "ence "].concat();
    lower.match_indices(&key).any(|(i, _)| {
        let rest = &lower[i + key.len()..];
        let mut chars = rest.chars();
        match (chars.next(), chars.next()) {
            (Some('a'), None) => true,
            (Some('a'), Some(n)) => matches!(n, '.' | ',' | ';' | ':' | ')'),
            (Some('b' | 'c'), None) => true,
            (Some('b' | 'c'), Some(n)) => !is_word(n),
            _ => false,
        }
    })
}

/// `prefix` + `.` + digits where the prefix letter starts a word, the digits are `1..=max_digits`
/// long and end the word; `digit_ok` restricts the first digit.
fn label(text: &str, letter: char, max_digits: usize, digit_ok: impl Fn(char) -> bool) -> bool {
    let chars: Vec<char> = text.chars().collect();
    (0..chars.len()).any(|i| {
        if chars[i] != letter || chars.get(i + 1) != Some(&'.') {
            return false;
        }
        if i > 0 && is_word(chars[i - 1]) {
            return false;
        }
        let digits = chars[i + 2..]
            .iter()
            .take_while(|c| c.is_ascii_digit())
            .count();
        let first_ok = chars.get(i + 2).is_some_and(|&c| digit_ok(c));
        let ends_word = chars.get(i + 2 + digits).is_none_or(|&c| !is_word(c));
        first_ok && (1..=max_digits).contains(&digits) && ends_word
    })
}

/// `(c.` + a digit, and `c.` + a digit + ` item`.
fn item_label(text: &str) -> bool {
    let chars: Vec<char> = text.chars().collect();
    let open = ["(", "c."].concat();
    let item = " item";
    text.match_indices(&open).any(|(i, _)| {
        text[i + open.len()..]
            .chars()
            .next()
            .is_some_and(|c| c.is_ascii_digit())
    }) || (0..chars.len()).any(|i| {
        chars[i] == 'c'
            && chars.get(i + 1) == Some(&'.')
            && chars.get(i + 2).is_some_and(|c| c.is_ascii_digit())
            && chars[i + 3..].iter().collect::<String>().starts_with(item)
    })
}

/// `thesis a.` + a digit (lower case).
fn thesis_letter(lower: &str) -> bool {
    let key = ["thesis", " a."].concat();
    lower.match_indices(&key).any(|(i, _)| {
        lower[i + key.len()..]
            .chars()
            .next()
            .is_some_and(|c| c.is_ascii_digit())
    })
}

/// Whether a line cites the outside notes. In Rust files the bare labels (a letter, a dot,
/// a number), which tuple fields also spell, are looked for in the comment part only.
fn cites_outside(line: &str, rust: bool) -> bool {
    let lower = line.to_lowercase();
    if plain_forms().iter().any(|f| lower.contains(f.as_str()))
        || reference_letter(&lower)
        || thesis_letter(&lower)
    {
        return true;
    }
    let prose = if rust {
        match line.find("//") {
            Some(k) => &line[k..],
            None => return false,
        }
    } else {
        line
    };
    label(prose, 'c', 1, |d| d == '1' || d == '2')
        || label(prose, 'a', 2, |d| d.is_ascii_digit())
        || item_label(prose)
}

fn collect(path: &Path, out: &mut Vec<PathBuf>) {
    let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
    if path.is_dir() {
        if SKIPPED_DIRS.contains(&name) {
            return;
        }
        let mut entries: Vec<PathBuf> = fs::read_dir(path)
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
            .map(|e| e.expect("a directory entry").path())
            .collect();
        entries.sort();
        for entry in entries {
            collect(&entry, out);
        }
    } else if path
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| EXTENSIONS.contains(&e))
        // the CI scripts have no extension
        || path.parent().and_then(Path::file_name).is_some_and(|n| n == ".ci")
    {
        out.push(path.to_path_buf());
    }
}

/// Every `file:line: text` that cites the outside notes under the scanned roots of `root`.
fn offending_lines(root: &Path) -> (usize, Vec<String>) {
    let mut files = Vec::new();
    for r in ROOTS {
        let p = root.join(r);
        if p.exists() {
            collect(&p, &mut files);
        }
    }
    let mut bad = Vec::new();
    for file in &files {
        let bytes = fs::read(file).unwrap_or_else(|e| panic!("{}: {e}", file.display()));
        let text = String::from_utf8_lossy(&bytes);
        let rust = file.extension().is_some_and(|e| e == "rs");
        for (n, line) in text.lines().enumerate() {
            if cites_outside(line, rust) {
                let shown = file.strip_prefix(root).unwrap_or(file).display();
                bad.push(format!("{shown}:{}: {}", n + 1, line.trim()));
            }
        }
    }
    (files.len(), bad)
}

#[test]
fn doc_no_citation_outside_the_repository() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let (scanned, bad) = offending_lines(root);
    assert!(
        scanned > 100,
        "only {scanned} files scanned under {}",
        root.display()
    );
    assert!(
        bad.is_empty(),
        "{} line(s) cite notes kept outside the repository; cite the thesis's own numbers or a \
         section of docs/model.md instead:\n{}",
        bad.len(),
        bad.join("\n")
    );
}

/// The matcher itself: each forbidden form is caught, in prose and in comments, and the
/// look-alikes that are not citations (thesis numbers, tuple fields, English) are not.
#[test]
fn doc_citation_matcher_recognises_every_form() {
    let r = "refer".to_owned() + "ence";
    let caught = [
        format!("// ({r} {}.12)", "a"),
        format!("see {r} {}", "b"),
        format!("{r} {}, so", "b"),
        format!("Tolerances: {r} {}.2", "c"),
        format!("// {r} ({})", "b"),
        format!("/// ({}.1 item 4)", "c"),
        format!("/// tolerance ({}.2)", "c"),
        format!("// (thesis {}.8)", "a"),
        format!("Source: `{}/reference`", "shared"),
        format!("// {}-mav a", "thesis"),
        format!("(protocols{} §2.3)", ".md"),
        format!("see {}-notes", "vtol"),
        format!("Reference {}.10: the sign", "a"),
    ];
    for line in &caught {
        assert!(cites_outside(line, true), "not caught: {line}");
        assert!(cites_outside(line, false), "not caught in prose: {line}");
    }
    let t = "a";
    let allowed = [
        format!("let m = ({t}.0 + p.0 / n, {t}.1 + p.1 / n);"),
        format!(".min_by(|{t}, b| {t}.1.total_cmp(&b.1))"),
        "| A.1 wing-body | Table A.1 | App. C1.1 | eq 4.42 | ch.4 §7 | Fig 5.4 |".to_owned(),
        "// docs/model.md#i4, docs/model.md#tolerances".to_owned(),
        format!("// the {r} condition; to {r} {t} section of the docs"),
        "// data.1 and delta.12 and ca.2 are not labels".to_owned(),
        "python-control 0.10.2, numpy 2.4.6".to_owned(),
    ];
    for line in &allowed {
        assert!(!cites_outside(line, true), "false positive: {line}");
    }
}
