//! The measured numbers of the README and docs/ are the committed files' own: each block between
//! `<!-- include PATH -->` and `<!-- end include -->` (in README.md or any Markdown file under docs/) must be
//! exactly the file PATH, written by the command that measured it, and every included file must exist.
//! `SHADELAB_BLESS=1 cargo test --test readme` copies the files in.

use std::path::Path;

const START: &str = "<!-- include ";
const END: &str = "<!-- end include -->";

/// (path, the README's copy, the byte range of that copy) of every include block.
fn blocks(readme: &str) -> Vec<(String, String, std::ops::Range<usize>)> {
    let mut out = Vec::new();
    let mut at = 0;
    while let Some(start) = readme[at..].find(START).map(|i| at + i) {
        let line_end = start + readme[start..].find('\n').expect("the marker line ends");
        let path = readme[start + START.len()..line_end].trim_end().trim_end_matches("-->").trim().to_string();
        let body_start = line_end + 1;
        let end = body_start + readme[body_start..].find(END).unwrap_or_else(|| panic!("{path}: no {END}"));
        out.push((path, readme[body_start..end].to_string(), body_start..end));
        at = end + END.len();
    }
    out
}

/// README.md and every Markdown file under docs/ that is not itself included somewhere.
fn documents(root: &Path) -> Vec<std::path::PathBuf> {
    let mut out = vec![root.join("README.md")];
    let mut folders = vec![root.join("docs")];
    while let Some(folder) = folders.pop() {
        for entry in std::fs::read_dir(&folder).expect("docs/ is readable") {
            let path = entry.expect("an entry").path();
            if path.is_dir() {
                folders.push(path);
            } else if path.extension().is_some_and(|e| e == "md") {
                out.push(path);
            }
        }
    }
    out.sort();
    out
}

#[test]
fn every_included_block_is_the_committed_file_it_names() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let bless = std::env::var_os("SHADELAB_BLESS").is_some();
    let mut included = Vec::new();
    let mut stale = Vec::new();
    for document in documents(root) {
        let text = std::fs::read_to_string(&document).expect("a readable document");
        let found = blocks(&text);
        let mut blessed = text.clone();
        let mut changed = false;
        // From the last block back, so that earlier ranges stay valid while replacing.
        for (path, copy, range) in found.iter().rev() {
            let file = std::fs::read_to_string(root.join(path)).unwrap_or_else(|e| panic!("{path}: {e}"));
            included.push(path.clone());
            if copy != &file {
                stale.push(format!("{path} in {}", document.strip_prefix(root).unwrap_or(&document).display()));
                blessed.replace_range(range.clone(), &file);
                changed = true;
            }
        }
        if bless && changed {
            std::fs::write(&document, blessed).expect("the document is writable");
        }
    }
    let wanted = [
        "docs/chart/summary.md",
        "docs/auto-fixture-plan.md",
        "docs/stability/findings.md",
        "docs/measure/example.md",
        "docs/bench/bench.md",
        "docs/peer/ratios.md",
        "docs/peer/same-image.md",
        "docs/lab/window-encode.md",
        "docs/peer/residual.md",
    ];
    for wanted in wanted {
        assert!(included.iter().any(|p| p == wanted), "nothing includes {wanted}");
    }
    assert!(
        bless || stale.is_empty(),
        "these copies differ from their files: {} — run `SHADELAB_BLESS=1 cargo test --test suite -- readme::` after \
         checking them",
        stale.join(", ")
    );
}

#[test]
fn blocks_are_found_between_their_markers() {
    let text =
        "a\n<!-- include x.md -->\none\ntwo\n<!-- end include -->\nb\n<!-- include y.md -->\n<!-- end include -->\n";
    let found = blocks(text);
    assert_eq!(found.len(), 2);
    assert_eq!((found[0].0.as_str(), found[0].1.as_str()), ("x.md", "one\ntwo\n"));
    assert_eq!((found[1].0.as_str(), found[1].1.as_str()), ("y.md", ""));
}

/// Every link target of a Markdown text that is a path, with its `#anchor` if it has one: `](path#anchor)`; a
/// leading `/` is the repository's root.
fn links(text: &str) -> Vec<(String, Option<String>)> {
    let mut out = Vec::new();
    let mut rest = text;
    while let Some(i) = rest.find("](") {
        rest = &rest[i + 2..];
        let Some(end) = rest.find(')') else { break };
        let (target, anchor) = rest[..end].split_once('#').map_or((&rest[..end], None), |(t, a)| (t, Some(a)));
        let target = target.trim();
        let external = target.contains("://") || target.starts_with("mailto:");
        if !target.is_empty() && !external && !target.contains(' ') {
            out.push((target.to_string(), anchor.map(str::to_string)));
        }
    }
    out
}

/// The link targets of `text` that are paths, without their anchors.
fn linked_paths(text: &str) -> Vec<String> {
    links(text).into_iter().map(|(path, _)| path).collect()
}

/// The anchors of a Markdown text's headings, as GitHub makes them: lower case, spaces to `-`, punctuation gone.
fn anchors(text: &str) -> Vec<String> {
    let mut fenced = false;
    let mut out = Vec::new();
    for line in text.lines() {
        if line.starts_with("```") {
            fenced = !fenced;
        }
        let Some(title) = line.strip_prefix('#').filter(|_| !fenced) else { continue };
        let title = title.trim_start_matches('#').trim();
        let slug: String = title
            .to_lowercase()
            .chars()
            .filter_map(|c| match c {
                ' ' => Some('-'),
                c if c.is_alphanumeric() || c == '-' || c == '_' => Some(c),
                _ => None,
            })
            .collect();
        out.push(slug);
    }
    out
}

#[test]
fn every_link_of_the_readme_and_the_guide_leads_to_a_file() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut broken = Vec::new();
    for document in documents(root) {
        let text = std::fs::read_to_string(&document).expect("a readable document");
        let folder = document.parent().expect("a file has a folder");
        let name = document.strip_prefix(root).unwrap_or(&document).display().to_string();
        for (target, anchor) in links(&text) {
            let path = match target.strip_prefix('/') {
                Some(from_root) => root.join(from_root),
                None => folder.join(&target),
            };
            if !path.exists() {
                broken.push(format!("{name}: {target}"));
            } else if let Some(anchor) = anchor.filter(|_| target.ends_with(".md")) {
                let headings = anchors(&std::fs::read_to_string(&path).expect("a readable page"));
                if !headings.contains(&anchor) {
                    broken.push(format!("{name}: {target}#{anchor} (no such heading)"));
                }
            }
        }
    }
    assert!(broken.is_empty(), "links to nothing:\n{}", broken.join("\n"));
}

#[test]
fn headings_are_anchored_as_github_anchors_them() {
    let text = "# Quick start\n## Model no more than the scene needs: `shadelab auto`\n```\n# a comment\n```\n### The window's encode\n";
    assert_eq!(
        anchors(text),
        ["quick-start", "model-no-more-than-the-scene-needs-shadelab-auto", "the-windows-encode"]
    );
}

#[test]
fn the_readme_is_one_screen_and_the_guide_reaches_every_page() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let readme = std::fs::read_to_string(root.join("README.md")).expect("README.md");
    let lines = readme.lines().count();
    assert!(lines <= 300, "README.md has {lines} lines: move detail into docs/ (at most 300)");
    assert!(linked_paths(&readme).iter().any(|l| l == "docs/README.md"), "the README links no docs/README.md");
    // The two commands of a fresh machine, as the brief names them.
    for command in ["./scripts/install-system-deps.sh && cargo run --release", "cargo test"] {
        assert!(readme.lines().any(|l| l.trim() == command), "the README's quick start lacks `{command}`");
    }
    let index = std::fs::read_to_string(root.join("docs/README.md")).expect("docs/README.md");
    let linked = linked_paths(&index);
    for page in std::fs::read_dir(root.join("docs")).expect("docs/") {
        let name = page.expect("an entry").file_name().to_string_lossy().into_owned();
        let included = name == "auto-fixture-plan.md"; // a study's output, included by studies.md
        if name.ends_with(".md") && name != "README.md" && !included {
            assert!(linked.contains(&name), "docs/README.md does not link docs/{name}");
        }
    }
}
