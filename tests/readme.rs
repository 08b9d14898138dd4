//! The README's measured numbers are the committed files' own: each block between `<!-- include PATH -->` and
//! `<!-- end include -->` must be exactly the file PATH (written by the command that measured it), and every
//! included file must exist. `SHADELAB_BLESS=1 cargo test --test readme` copies the files into the README.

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

#[test]
fn every_included_block_is_the_committed_file_it_names() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let readme_path = root.join("README.md");
    let readme = std::fs::read_to_string(&readme_path).expect("README.md");
    let found = blocks(&readme);
    let wanted =
        ["docs/chart/summary.md", "docs/auto-fixture-plan.md", "docs/stability/findings.md", "docs/measure/example.md"];
    for wanted in wanted {
        assert!(found.iter().any(|(p, _, _)| p == wanted), "the README includes no {wanted}");
    }
    let bless = std::env::var_os("SHADELAB_BLESS").is_some();
    let mut blessed = readme.clone();
    let mut stale = Vec::new();
    // From the last block back, so that earlier ranges stay valid while replacing.
    for (path, copy, range) in found.iter().rev() {
        let file = std::fs::read_to_string(root.join(path)).unwrap_or_else(|e| panic!("{path}: {e}"));
        if copy != &file {
            stale.push(path.clone());
            blessed.replace_range(range.clone(), &file);
        }
    }
    if bless && !stale.is_empty() {
        std::fs::write(&readme_path, blessed).expect("README.md is writable");
        return;
    }
    assert!(
        stale.is_empty(),
        "the README's copies of {} differ from the files: run `SHADELAB_BLESS=1 cargo test --test readme` after \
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
