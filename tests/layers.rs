//! The crate's layers run one way: code in a layer imports only from the
//! layers below it. This test reads every `crate::` path in `src/` (each item
//! of a `use crate::{…}` group too) and fails on one that reaches up the
//! order, naming the file, the line and the path.
//!
//! The order is the one `src/lib.rs` documents. A `#[cfg(test)]` module (and
//! a file of tests) may use any layer: a test of the mechanics may build a
//! whole scene. The crate root's re-exports are for library users; code in
//! `src/` names the layer instead.

use std::fs;
use std::path::{Path, PathBuf};

/// The layers, bottom first.
const ORDER: &[&str] = &[
    "math", "config", "model", "physics", "plant", "output", "drive", "fmi", "serve", "gui",
];

/// One import that breaks the order.
#[derive(Debug, PartialEq)]
struct Violation {
    file: String,
    line: usize,
    path: String,
    why: String,
}

fn rank(layer: &str) -> Option<usize> {
    ORDER.iter().position(|l| *l == layer)
}

/// The layer a file of `src/` belongs to: its first folder, or its name for
/// a file at the top. `None` for the crate root and the binary (`main.rs`,
/// `cli/`), which sit above every layer.
fn layer_of(relative: &Path) -> Option<&str> {
    let first = relative.components().next()?.as_os_str().to_str()?;
    let name = first.strip_suffix(".rs").unwrap_or(first);
    rank(name).map(|k| ORDER[k])
}

/// `text` with every `#[cfg(test)]` item (a module or a function, to its
/// closing brace), every comment and every string literal blanked out, newlines
/// kept so that line numbers stay true.
fn production_code(text: &str) -> String {
    let bytes = text.as_bytes();
    let mut out: Vec<u8> = bytes.to_vec();
    let blank = |out: &mut Vec<u8>, from: usize, to: usize| {
        for b in &mut out[from..to] {
            if *b != b'\n' {
                *b = b' ';
            }
        }
    };
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i..].starts_with(b"//") {
            let end = text[i..].find('\n').map_or(bytes.len(), |k| i + k);
            blank(&mut out, i, end);
            i = end;
        } else if bytes[i..].starts_with(b"/*") {
            let end = text[i + 2..].find("*/").map_or(bytes.len(), |k| i + 2 + k + 2);
            blank(&mut out, i, end);
            i = end;
        } else if let Some(end) = raw_string_end(bytes, i) {
            blank(&mut out, i, end);
            i = end;
        } else if bytes[i] == b'\'' {
            // a char literal ('"', '\'', '\u{22}') is skipped whole; a
            // lifetime ('a) is one quote
            i += match (bytes.get(i + 1), bytes.get(i + 2)) {
                (Some(b'\\'), _) => bytes[i + 2..].iter().position(|b| *b == b'\'').map_or(1, |k| k + 3),
                (Some(_), Some(b'\'')) => 3,
                _ => 1,
            };
        } else if bytes[i] == b'"' {
            let mut k = i + 1;
            while k < bytes.len() && bytes[k] != b'"' {
                k += if bytes[k] == b'\\' { 2 } else { 1 };
            }
            blank(&mut out, i, (k + 1).min(bytes.len()));
            i = k + 1;
        } else if bytes[i..].starts_with(b"#[cfg(test)]") {
            // blank up to the item's matching closing brace (or its `;`)
            let mut k = i;
            let mut depth = 0usize;
            while k < bytes.len() {
                match bytes[k] {
                    b'{' => depth += 1,
                    b'}' => {
                        depth -= 1;
                        if depth == 0 {
                            k += 1;
                            break;
                        }
                    }
                    b';' if depth == 0 => {
                        k += 1;
                        break;
                    }
                    _ => {}
                }
                k += 1;
            }
            blank(&mut out, i, k.min(bytes.len()));
            i = k;
        } else {
            i += 1;
        }
    }
    String::from_utf8(out).expect("only ASCII bytes were replaced")
}

/// Where the raw string (`r"…"`, `r#"…"#`, `br"…"`) starting at `i` ends,
/// if one starts there.
fn raw_string_end(bytes: &[u8], i: usize) -> Option<usize> {
    let ident = |b: u8| b.is_ascii_alphanumeric() || b == b'_';
    if bytes[i] != b'r' || (i > 0 && ident(bytes[i - 1]) && bytes[i - 1] != b'b') {
        return None;
    }
    if i > 1 && bytes[i - 1] == b'b' && ident(bytes[i - 2]) {
        return None;
    }
    let hashes = bytes[i + 1..].iter().take_while(|b| **b == b'#').count();
    if bytes.get(i + 1 + hashes) != Some(&b'"') {
        return None;
    }
    let body = i + 2 + hashes;
    let close: Vec<u8> = std::iter::once(b'"').chain(std::iter::repeat_n(b'#', hashes)).collect();
    let end = bytes[body..]
        .windows(close.len())
        .position(|w| w == close.as_slice())
        .map_or(bytes.len(), |k| body + k + close.len());
    Some(end)
}

/// The first segment of each path that `crate::` starts at `text[at..]`:
/// one, or one per item of a `{…}` group.
fn first_segments(text: &str, at: usize) -> Vec<String> {
    let rest = &text[at..];
    let ident = |s: &str| {
        s.trim_start()
            .chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_')
            .collect::<String>()
    };
    let Some(group) = rest.strip_prefix('{') else {
        return vec![ident(rest)];
    };
    let mut items = Vec::new();
    let (mut depth, mut start) = (0usize, 0usize);
    for (k, c) in group.char_indices() {
        match c {
            '{' => depth += 1,
            '}' if depth == 0 => {
                items.push(ident(&group[start..k]));
                break;
            }
            '}' => depth -= 1,
            ',' if depth == 0 => {
                items.push(ident(&group[start..k]));
                start = k + 1;
            }
            _ => {}
        }
    }
    items.retain(|s| !s.is_empty());
    items
}

/// Every violation in the `.rs` files under `src`.
fn violations(src: &Path) -> Vec<Violation> {
    let mut files = Vec::new();
    collect(src, &mut files);
    files.sort();
    let mut found = Vec::new();
    for file in files {
        let relative = file.strip_prefix(src).expect("under src");
        let name = relative.file_name().and_then(|n| n.to_str()).unwrap_or("");
        if name == "tests.rs" || name.ends_with("_tests.rs") {
            continue;
        }
        let Some(layer) = layer_of(relative) else { continue };
        let here = rank(layer).expect("a layer");
        let text = production_code(&fs::read_to_string(&file).expect("readable source"));
        for (k, _) in text.match_indices("crate::") {
            if k > 0 && text.as_bytes()[k - 1].is_ascii_alphanumeric() {
                continue;
            }
            let line = text[..k].matches('\n').count() + 1;
            for first in first_segments(&text, k + "crate::".len()) {
                let why = match rank(&first) {
                    Some(there) if there > here => format!("{layer} is below {first}"),
                    Some(_) => continue,
                    None => format!("`crate::{first}` is not a layer (the root's re-exports are for library users)"),
                };
                found.push(Violation {
                    file: relative.display().to_string(),
                    line,
                    path: format!("crate::{first}"),
                    why,
                });
            }
        }
    }
    found
}

fn collect(dir: &Path, files: &mut Vec<PathBuf>) {
    for entry in fs::read_dir(dir).expect("readable folder").flatten() {
        let path = entry.path();
        if path.is_dir() {
            collect(&path, files);
        } else if path.extension().is_some_and(|e| e == "rs") {
            files.push(path);
        }
    }
}

#[test]
fn no_import_reaches_up_the_layers() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let found = violations(&src);
    let listed: Vec<String> = found
        .iter()
        .map(|v| format!("src/{}:{}: {} ({})", v.file, v.line, v.path, v.why))
        .collect();
    assert!(
        found.is_empty(),
        "{} imports reach up the layers:\n{}",
        found.len(),
        listed.join("\n")
    );
}

#[test]
fn every_layer_in_the_order_is_a_folder_of_src() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    for layer in ORDER {
        assert!(
            src.join(layer).is_dir(),
            "src/{layer}/ is missing: the order names a layer that is not there"
        );
    }
}

/// A scratch `src/` with one file, for the checker's own tests.
fn scratch(relative: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!(
        "gangway-layers-{}-{}",
        std::process::id(),
        relative.replace('/', "_")
    ));
    let _ = fs::remove_dir_all(&dir);
    let file = dir.join(relative);
    fs::create_dir_all(file.parent().expect("a folder")).expect("scratch folder");
    fs::write(&file, text).expect("scratch file");
    dir
}

#[test]
fn an_upward_import_is_found_with_its_file_and_line() {
    let src = scratch(
        "physics/dynamics/mod.rs",
        "//! mechanics\n\nuse crate::model::Model;\nuse crate::drive::session::Session;\n",
    );
    let found = violations(&src);
    assert_eq!(
        found,
        vec![Violation {
            file: "physics/dynamics/mod.rs".into(),
            line: 4,
            path: "crate::drive".into(),
            why: "physics is below drive".into()
        }]
    );
    let _ = fs::remove_dir_all(&src);
}

#[test]
fn each_item_of_a_group_is_judged() {
    let src = scratch(
        "plant/sim.rs",
        "use crate::{\n    model::Model,\n    gui::ui::Status,\n};\n",
    );
    let found = violations(&src);
    assert_eq!(found.len(), 1, "{found:?}");
    assert_eq!(found[0].path, "crate::gui");
    let _ = fs::remove_dir_all(&src);
}

#[test]
fn a_quote_in_a_char_or_a_raw_string_does_not_hide_an_import() {
    let text = "const Q: u8 = b'\"';\nconst R: &str = r#\"say \"crate::gui\" \"#;\nfn f<'a>(x: &'a str) -> &'a str { x }\nuse crate::drive::session::Session;\n";
    let src = scratch("plant/quotes.rs", text);
    let found = violations(&src);
    assert_eq!(found.len(), 1, "{found:?}");
    assert_eq!((found[0].line, found[0].path.as_str()), (4, "crate::drive"));
    let _ = fs::remove_dir_all(&src);
}

#[test]
fn a_root_re_export_is_refused_and_a_test_module_may_reach_up() {
    let text = "use crate::Session;\n\n#[cfg(test)]\nmod tests {\n    use crate::drive::runner;\n}\n// crate::gui in a comment\nconst S: &str = \"crate::gui\";\n";
    let src = scratch("model/mod.rs", text);
    let found = violations(&src);
    assert_eq!(found.len(), 1, "{found:?}");
    assert_eq!((found[0].line, found[0].path.as_str()), (1, "crate::Session"));
    let _ = fs::remove_dir_all(&src);
}
