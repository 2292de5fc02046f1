//! ARCHITECTURE.md names only what exists: every `src/…` and `docs/…` path
//! it mentions is a file or folder, and every module path (`crate::ground::
//! earliest`, `executive::validate_round`, `Engine::dump` after a module…)
//! resolves to a module of `src/` and items defined there.

use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn architecture() -> String {
    std::fs::read_to_string(root().join("ARCHITECTURE.md")).unwrap()
}

/// The text of every `` `…` `` span.
fn code_spans(text: &str) -> Vec<&str> {
    text.split('`').skip(1).step_by(2).collect()
}

/// Every `src/…` or `docs/…` path in the text, up to the first character
/// no path of this repository has.
fn paths(text: &str) -> Vec<String> {
    let mut found = Vec::new();
    for prefix in ["src/", "docs/"] {
        for (at, _) in text.match_indices(prefix) {
            let before = text[..at].chars().next_back();
            if before.is_some_and(|c| c.is_alphanumeric() || c == '/' || c == '_') {
                continue;
            }
            let path: String = text[at..]
                .chars()
                .take_while(|c| c.is_alphanumeric() || matches!(c, '/' | '_' | '.' | '-'))
                .collect();
            found.push(path.trim_end_matches('.').to_string());
        }
    }
    found
}

#[test]
fn every_path_it_names_exists() {
    let missing: Vec<String> = paths(&architecture())
        .into_iter()
        .filter(|p| !root().join(p).exists())
        .collect();
    assert!(
        missing.is_empty(),
        "ARCHITECTURE.md names missing paths: {missing:?}"
    );
}

/// The file of module `segments` under `src/` (`a/b.rs` or `a/b/mod.rs`)
/// and its folder when it has one.
fn module(segments: &[&str]) -> Option<(PathBuf, Option<PathBuf>)> {
    let base = segments.iter().fold(root().join("src"), |p, s| p.join(s));
    let dir = base.is_dir().then(|| base.clone());
    let file = if base.with_extension("rs").is_file() {
        base.with_extension("rs")
    } else if base.join("mod.rs").is_file() {
        base.join("mod.rs")
    } else {
        return None;
    };
    Some((file, dir))
}

fn rust_texts(file: &Path, dir: Option<&Path>) -> String {
    let mut text = std::fs::read_to_string(file).unwrap();
    let mut stack: Vec<PathBuf> = dir.into_iter().map(Path::to_path_buf).collect();
    while let Some(d) = stack.pop() {
        for entry in std::fs::read_dir(&d).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|e| e == "rs") {
                text.push_str(&std::fs::read_to_string(&path).unwrap());
            }
        }
    }
    text
}

fn is_word_char(c: char) -> bool {
    c.is_alphanumeric() || c == '_'
}

/// Whether `word` occurs in `text` as a whole word right after one of
/// `before` (a defining keyword and a space), or anywhere when `before` is
/// empty.
fn has_word(text: &str, word: &str, before: &[&str]) -> bool {
    text.match_indices(word).any(|(at, _)| {
        let end_ok = !text[at + word.len()..].starts_with(is_word_char);
        let preceding = &text[..at];
        let start_ok = !preceding.ends_with(is_word_char);
        end_ok && start_ok && (before.is_empty() || before.iter().any(|b| preceding.ends_with(b)))
    })
}

const DEFINERS: &[&str] = &[
    "fn ", "struct ", "enum ", "trait ", "type ", "const ", "static ", "mod ", "use ", "::", "{",
    ", ",
];

/// Why `path` (`crate::a::b::Item::member`) does not resolve, if it does not.
fn unresolved(path: &str) -> Option<String> {
    let path = path.strip_prefix("crate::").unwrap_or(path);
    let path = path
        .split(['(', '<', ' ', ',', '{', '['])
        .next()
        .unwrap_or(path);
    let segments: Vec<&str> = path.split("::").filter(|s| !s.is_empty()).collect();
    let mut depth = 1;
    while depth < segments.len() && module(&segments[..=depth]).is_some() {
        depth += 1;
    }
    let (file, dir) = module(&segments[..depth])?;
    let text = rust_texts(&file, dir.as_deref());
    let mut items = segments[depth..].iter();
    if let Some(item) = items.next()
        && !has_word(&text, item, DEFINERS)
    {
        return Some(format!("`{path}`: no item `{item}` in {}", file.display()));
    }
    for member in items {
        if !has_word(&text, member, &[]) {
            return Some(format!("`{path}`: no `{member}` in {}", file.display()));
        }
    }
    None
}

#[test]
fn every_module_path_it_names_exists() {
    let text = architecture();
    let top: Vec<String> = std::fs::read_dir(root().join("src"))
        .unwrap()
        .map(|e| {
            let name = e.unwrap().file_name().to_string_lossy().into_owned();
            name.trim_end_matches(".rs").to_string()
        })
        .collect();
    let mut checked = 0;
    let mut wrong = Vec::new();
    for span in code_spans(&text) {
        let path = span.trim();
        let first = path.strip_prefix("crate::").unwrap_or(path);
        let Some((head, _)) = first.split_once("::") else {
            continue;
        };
        if !top.iter().any(|t| t == head) {
            continue;
        }
        checked += 1;
        if let Some(why) = unresolved(path) {
            wrong.push(why);
        }
    }
    assert!(checked > 20, "only {checked} module paths found");
    assert!(
        wrong.is_empty(),
        "ARCHITECTURE.md names what does not exist:\n{}",
        wrong.join("\n")
    );
}
