//! The README and the book (`docs/`, an mdBook) hold together without mdbook:
//! `SUMMARY.md` lists every page and every page it lists exists; every
//! relative link and image of the README and the book resolves to a file of
//! the repository, and so does every source path they quote; every
//! `gangway-sim …` command they give names a real
//! command with options it has; and the README's headless tour runs as
//! written.

mod scratch;
use scratch::scratch;
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::process::Command;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");
const BIN: &str = env!("CARGO_BIN_EXE_gangway-sim");

/// Every file under `dir`, at any depth (none if it does not exist).
fn files_under(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    for e in std::fs::read_dir(dir).into_iter().flatten().flatten() {
        let p = e.path();
        if p.is_dir() {
            out.extend(files_under(&p));
        } else {
            out.push(p);
        }
    }
    out
}

/// Every Markdown page of the book, relative to `docs/src`.
fn book_pages() -> Vec<PathBuf> {
    let base = Path::new(ROOT).join("docs/src");
    assert!(base.is_dir(), "docs/src reads");
    let mut out: Vec<PathBuf> = files_under(&base)
        .into_iter()
        .filter(|p| p.extension().is_some_and(|x| x == "md"))
        .map(|p| p.strip_prefix(&base).expect("under docs/src").to_path_buf())
        .collect();
    out.sort();
    out
}

/// The README and every book page: (path from the root, text).
fn documents() -> Vec<(PathBuf, String)> {
    let mut docs = vec![PathBuf::from("README.md")];
    docs.extend(book_pages().into_iter().map(|p| Path::new("docs/src").join(p)));
    docs.into_iter()
        .map(|p| {
            let text = std::fs::read_to_string(Path::new(ROOT).join(&p)).expect("reads");
            (p, text)
        })
        .collect()
}

/// Each line of `text` with whether it is inside a fenced code block (the
/// fence lines themselves count as inside).
fn fenced_lines(text: &str) -> impl Iterator<Item = (&str, bool)> {
    let mut fenced = false;
    text.lines().map(move |l| {
        if l.trim_start().starts_with("```") {
            fenced = !fenced;
            return (l, true);
        }
        (l, fenced)
    })
}

/// The text with fenced code blocks blanked (a link there is code, not a link).
fn outside_fences(text: &str) -> String {
    fenced_lines(text)
        .map(|(l, fenced)| if fenced { "" } else { l })
        .collect::<Vec<_>>()
        .join("\n")
}

/// The targets of the Markdown links and images `[text](target)` in `text`.
fn link_targets(text: &str) -> Vec<String> {
    let text = outside_fences(text);
    let mut out = Vec::new();
    let mut rest = text.as_str();
    while let Some(i) = rest.find("](") {
        rest = &rest[i + 2..];
        if let Some(end) = rest.find(')') {
            out.push(rest[..end].trim().to_string());
            rest = &rest[end..];
        }
    }
    out
}

#[test]
fn the_summary_lists_every_page_and_only_pages_that_exist() {
    let summary = std::fs::read_to_string(Path::new(ROOT).join("docs/src/SUMMARY.md")).expect("SUMMARY.md");
    assert!(
        std::fs::read_to_string(Path::new(ROOT).join("docs/book.toml")).is_ok_and(|t| t.contains("[book]")),
        "docs/book.toml describes the book"
    );
    let listed: BTreeSet<PathBuf> = link_targets(&summary).iter().map(PathBuf::from).collect();
    for p in &listed {
        assert!(
            Path::new(ROOT).join("docs/src").join(p).is_file(),
            "SUMMARY.md lists {}, which is not there",
            p.display()
        );
    }
    let pages: BTreeSet<PathBuf> = book_pages()
        .into_iter()
        .filter(|p| p != Path::new("SUMMARY.md"))
        .collect();
    let unlisted: Vec<_> = pages.difference(&listed).collect();
    assert!(unlisted.is_empty(), "pages SUMMARY.md does not list: {unlisted:?}");
}

#[test]
fn every_relative_link_resolves() {
    let mut broken = Vec::new();
    let mut checked = 0;
    for (doc, text) in documents() {
        let dir = doc.parent().unwrap_or(Path::new(""));
        for target in link_targets(&text) {
            let file = target.split('#').next().unwrap_or("").to_string();
            if file.is_empty() || file.contains("://") || file.starts_with("mailto:") {
                continue;
            }
            checked += 1;
            if !Path::new(ROOT).join(dir).join(&file).exists() {
                broken.push(format!("{}: ({target})", doc.display()));
            }
        }
    }
    assert!(checked > 30, "only {checked} links found: is the link reader broken?");
    assert!(broken.is_empty(), "links to nothing:\n{}", broken.join("\n"));
}

/// Every repository path the documents quote as code (`src/drive/session/`,
/// `tests/baseline.rs:42`) names a file or folder that exists; a placeholder
/// in capitals (`assets/scenarios/NAME.toml`) is not a path.
#[test]
fn every_quoted_source_path_exists() {
    const TOP: [&str; 8] = [
        "src/", "tests/", "benches/", "scripts/", "assets/", "deploy/", "shaders/", ".ci/",
    ];
    let mut missing = Vec::new();
    let mut checked = 0;
    for (doc, text) in documents() {
        let prose = outside_fences(&text);
        for quoted in prose.split('`').skip(1).step_by(2) {
            let path = quoted.split(':').next().unwrap_or("");
            let placeholder = path.chars().any(|c| c.is_ascii_uppercase());
            if !TOP.iter().any(|t| path.starts_with(t)) || path.contains(' ') || placeholder {
                continue;
            }
            checked += 1;
            if !Path::new(ROOT).join(path).exists() {
                missing.push(format!("{}: `{quoted}`", doc.display()));
            }
        }
    }
    assert!(checked > 50, "only {checked} paths found: is the reader broken?");
    assert!(missing.is_empty(), "paths to nothing:\n{}", missing.join("\n"));
}

/// The commands the documents give: `gangway-sim ARGS…` or
/// `cargo run --release -- ARGS…`, in inline code or a code block, as the
/// argument words after the program.
fn documented_commands() -> Vec<(PathBuf, Vec<String>)> {
    let mut out = Vec::new();
    for (doc, text) in documents() {
        let mut spans: Vec<String> = Vec::new();
        for (line, fenced) in fenced_lines(&text) {
            // the lines of fenced and indented code blocks
            if (fenced && !line.trim_start().starts_with("```")) || line.starts_with("    ") {
                spans.push(line.trim().to_string());
            }
            // inline code spans
            let mut parts = line.split('`');
            parts.next();
            while let (Some(code), _) = (parts.next(), parts.next()) {
                spans.push(code.to_string());
            }
        }
        // the command line page's tables: each row's first cell gives its
        // commands without the program's name
        if doc.ends_with("user/command-line.md") {
            for line in text.lines().filter(|l| l.starts_with("| `")) {
                let cell = line[2..].split(" | ").next().unwrap_or("");
                let mut parts = cell.split('`');
                parts.next();
                while let (Some(code), _) = (parts.next(), parts.next()) {
                    spans.push(format!("gangway-sim {}", code.replace("\\|", "|")));
                }
            }
        }
        for s in spans {
            for prefix in ["gangway-sim ", "cargo run --release -- "] {
                if let Some(args) = s.strip_prefix(prefix) {
                    let words: Vec<String> = args.split_whitespace().map(String::from).collect();
                    if !words.is_empty() {
                        out.push((doc.clone(), words));
                    }
                }
            }
        }
    }
    out
}

/// `gangway-sim [SUB] --help`.
fn help(sub: &[&str]) -> String {
    let out = Command::new(BIN)
        .args(sub)
        .arg("--help")
        .output()
        .expect("the binary runs");
    assert!(out.status.success(), "{sub:?} --help fails");
    String::from_utf8_lossy(&out.stdout).into_owned()
}

#[test]
fn every_documented_command_names_a_real_command_and_real_options() {
    let top = help(&[]);
    let commands: BTreeSet<String> = top
        .split("Commands:")
        .nth(1)
        .expect("a command list")
        .split("Options:")
        .next()
        .unwrap_or("")
        .lines()
        .filter_map(|l| l.split_whitespace().next().map(String::from))
        .collect();
    let mut helps: BTreeMap<Vec<String>, String> = BTreeMap::new();
    let mut wrong = Vec::new();
    let found = documented_commands();
    assert!(
        found.len() >= 15,
        "only {} commands found in the documents",
        found.len()
    );
    for (doc, words) in found {
        // the global options come before the command
        let mut i = 0;
        while words.get(i).is_some_and(|w| w == "--urdf" || w == "--params") {
            i += 2;
        }
        // a placeholder (`COMMAND`, `[SCENARIO]`) is not a command
        let Some(sub) = words
            .get(i)
            .filter(|w| !w.starts_with('[') && !w.starts_with('-') && w.chars().any(|c| c.is_lowercase()))
        else {
            continue;
        };
        if !commands.contains(sub) {
            wrong.push(format!("{}: `{}`: no command {sub}", doc.display(), words.join(" ")));
            continue;
        }
        let mut path = vec![sub.clone()];
        if sub == "sweep" && words.get(i + 1).is_some_and(|w| w == "merge") {
            path.push("merge".into());
        }
        // a command with commands of its own (`records export`): its own help
        let own = helps
            .entry(path.clone())
            .or_insert_with(|| help(&path.iter().map(String::as_str).collect::<Vec<_>>()))
            .clone();
        if let (Some(list), Some(next)) = (own.split("Commands:").nth(1), words.get(i + 1)) {
            let named = list
                .split("Options:")
                .next()
                .unwrap_or("")
                .lines()
                .any(|l| l.split_whitespace().next() == Some(next.as_str()));
            if named {
                path.push(next.clone());
            }
        }
        let text = helps
            .entry(path.clone())
            .or_insert_with(|| help(&path.iter().map(String::as_str).collect::<Vec<_>>()));
        for w in &words[i + 1..] {
            let flag = w.trim_matches(|c| c == '[' || c == ']' || c == ',' || c == '.' || c == ')');
            let flag = flag.split('=').next().unwrap_or(flag);
            if flag.starts_with("--") && flag.len() > 2 && !text.contains(flag) {
                wrong.push(format!("{}: `{}`: {sub} has no {flag}", doc.display(), words.join(" ")));
            }
        }
    }
    assert!(
        wrong.is_empty(),
        "documented commands that do not exist:\n{}",
        wrong.join("\n")
    );
}

/// The README's headless tour, run as written (the window and the
/// exercise need a display and are run by `tests/window_xvfb.rs`; the sweep
/// and the scoring of a recording are checked for their options above).
#[test]
fn the_readmes_headless_tour_runs_as_written() {
    let readme = std::fs::read_to_string(Path::new(ROOT).join("README.md")).expect("README");
    let dir = scratch("docs-tour");
    let mut ran = 0;
    for line in readme.lines() {
        let Some(args) = line.strip_prefix("    cargo run --release -- ") else {
            continue;
        };
        let words: Vec<&str> = args.split_whitespace().collect();
        if !matches!(words.first(), Some(&"run") | Some(&"compare")) {
            continue;
        }
        let out = Command::new(BIN)
            .args(&words)
            .current_dir(&dir)
            .output()
            .expect("the binary runs");
        assert!(
            out.status.success(),
            "`{args}` failed:\n{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let folder = words.iter().skip_while(|w| **w != "--out").nth(1).expect("an --out");
        assert!(dir.join(folder).is_dir(), "`{args}` wrote no {folder}");
        ran += 1;
    }
    assert!(
        dir.join("out/amc/trace.csv").is_file() && dir.join("out/amc/summary.json").is_file(),
        "the tour's run writes its trace and summary where the README says"
    );
    assert!(ran >= 2, "the README's tour has a run and a compare");
}

/// Every text file of the repository's own folders, relative to the root.
fn repository_texts() -> Vec<(PathBuf, String)> {
    let root = Path::new(ROOT);
    let mut files = vec![root.join("README.md"), root.join("Cargo.toml")];
    for dir in [
        "src", "docs", "assets", "tests", "scripts", "benches", "examples", "fmu", "deploy", ".ci", "shaders",
    ] {
        files.extend(files_under(&root.join(dir)));
    }
    files
        .into_iter()
        .filter_map(|p| {
            let text = std::fs::read_to_string(&p).ok()?; // binary files are skipped
            Some((p.strip_prefix(root).expect("under the root").to_path_buf(), text))
        })
        .collect()
}

#[test]
fn nothing_names_a_file_outside_the_repository_or_a_specification_section() {
    // spelt in pieces so that this file does not name them itself
    let outside = concat!("..", "/shared");
    let section = concat!("spec ", "§");
    let mut found = Vec::new();
    for (path, text) in repository_texts() {
        for (k, line) in text.lines().enumerate() {
            if line.contains(outside) || line.contains(section) {
                found.push(format!("{}:{}: {}", path.display(), k + 1, line.trim()));
            }
        }
    }
    assert!(
        found.is_empty(),
        "the repository names what it does not hold (the book states the model):\n{}",
        found.join("\n")
    );
}
