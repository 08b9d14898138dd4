//! The module graph has no cycle at any level: among the top-level modules, and among the modules of every
//! folder, none reaches back to one that reaches it. Read from the `crate::` and `super::` paths of each file
//! under `src/` (its tests excluded), so a new cyclic import fails here with the path that closes the cycle.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// Module path of each source file: `src/a/b.rs` and `src/a/b/mod.rs` are `a::b`; `src/lib.rs` is the root.
fn modules(dir: &Path, prefix: &[String], out: &mut BTreeMap<Vec<String>, String>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_stem().unwrap().to_string_lossy().into_owned();
        if path.is_dir() {
            let mut p = prefix.to_vec();
            p.push(name);
            modules(&path, &p, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            let module = match name.as_str() {
                "mod" | "lib" => prefix.to_vec(),
                "main" if prefix.is_empty() => continue,
                _ => [prefix, &[name]].concat(),
            };
            out.insert(module, std::fs::read_to_string(&path).unwrap());
        }
    }
}

/// The source without comments and without its `#[cfg(test)]` tail.
fn code(text: &str) -> String {
    let text = text.split("#[cfg(test)]").next().unwrap();
    text.lines().map(|l| l.split("//").next().unwrap()).collect::<Vec<_>>().join("\n")
}

/// Every path a use tree starting at `s` names: `a::b`, `{a, b::c}`, `a::{b, c}`.
fn use_tree(s: &str) -> Vec<Vec<String>> {
    let s = s.trim_start();
    if let Some(rest) = s.strip_prefix('{') {
        let mut depth = 0;
        let mut items = Vec::new();
        let mut start = 0;
        for (i, c) in rest.char_indices() {
            match c {
                '{' => depth += 1,
                '}' if depth == 0 => {
                    items.push(&rest[start..i]);
                    break;
                }
                '}' => depth -= 1,
                ',' if depth == 0 => {
                    items.push(&rest[start..i]);
                    start = i + 1;
                }
                _ => {}
            }
        }
        return items.into_iter().filter(|i| !i.trim().is_empty()).flat_map(use_tree).collect();
    }
    let ident: String = s.chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect();
    if ident.is_empty() || ident == "self" {
        return vec![Vec::new()];
    }
    let rest = &s[ident.len()..];
    match rest.strip_prefix("::") {
        Some(rest) => use_tree(rest).into_iter().map(|t| [vec![ident.clone()], t].concat()).collect(),
        None => vec![vec![ident]],
    }
}

/// The modules `module`'s code names, each as the longest known module its paths start with.
fn references(module: &[String], text: &str, known: &BTreeSet<Vec<String>>) -> BTreeSet<Vec<String>> {
    let mut out = BTreeSet::new();
    let text = code(text);
    // `super` of `a::b` (a file, or a folder's mod.rs) is `a`.
    let parent = module[..module.len().saturating_sub(1)].to_vec();
    for (anchor, base) in [("crate::", Vec::new()), ("super::", parent)] {
        let mut rest = text.as_str();
        while let Some(i) = rest.find(anchor) {
            let before = rest[..i].chars().last();
            rest = &rest[i + anchor.len()..];
            if before.is_some_and(|c| c.is_alphanumeric() || c == '_' || c == ':') {
                continue; // `pub(crate)` and the like, or a longer path such as `self::super::`
            }
            for path in use_tree(rest) {
                let full = [base.clone(), path].concat();
                let target = (0..=full.len()).rev().map(|n| full[..n].to_vec()).find(|p| known.contains(p));
                if let Some(t) = target.filter(|t| t.as_slice() != module) {
                    out.insert(t);
                }
            }
        }
    }
    out
}

/// A cycle among the nodes of `edges`, as the nodes in order, if there is one.
fn cycle(edges: &BTreeMap<String, BTreeSet<String>>) -> Option<Vec<String>> {
    fn visit(
        n: &str,
        edges: &BTreeMap<String, BTreeSet<String>>,
        state: &mut BTreeMap<String, u8>,
        stack: &mut Vec<String>,
    ) -> Option<Vec<String>> {
        state.insert(n.to_string(), 1);
        stack.push(n.to_string());
        for m in edges.get(n).into_iter().flatten() {
            match state.get(m.as_str()).copied().unwrap_or(0) {
                1 => {
                    let at = stack.iter().position(|s| s == m).unwrap();
                    return Some([&stack[at..], std::slice::from_ref(m)].concat());
                }
                0 => {
                    if let Some(c) = visit(m, edges, state, stack) {
                        return Some(c);
                    }
                }
                _ => {}
            }
        }
        stack.pop();
        state.insert(n.to_string(), 2);
        None
    }
    let mut state = BTreeMap::new();
    for n in edges.keys() {
        if state.get(n.as_str()).copied().unwrap_or(0) == 0
            && let Some(c) = visit(n, edges, &mut state, &mut Vec::new())
        {
            return Some(c);
        }
    }
    None
}

/// Each source module and the modules its code names.
fn module_graph() -> BTreeMap<Vec<String>, BTreeSet<Vec<String>>> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = BTreeMap::new();
    modules(&root, &[], &mut files);
    let known: BTreeSet<Vec<String>> = files.keys().cloned().collect();
    files.iter().map(|(m, text)| (m.clone(), references(m, text, &known))).collect()
}

/// The crate's top-level modules, lowest layer first: each may use only itself and those before it (lib.rs says
/// what each holds).
const LAYERS: [&str; 6] = ["util", "model", "gpu", "report", "studies", "app"];

#[test]
fn each_layer_uses_only_the_layers_below_it() {
    let graph = module_graph();
    let layer = |m: &[String]| m.first().and_then(|top| LAYERS.iter().position(|l| l == top));
    let mut found = Vec::new();
    for (from, targets) in &graph {
        let Some(own) = layer(from) else {
            assert!(from.is_empty(), "{} is in no layer: add it to LAYERS or move it into one", from.join("::"));
            continue;
        };
        for to in targets.iter().filter(|to| layer(to).is_some_and(|l| l > own)) {
            found.push(format!("{} ({}) uses {} ({})", from.join("::"), LAYERS[own], to.join("::"), to[0]));
        }
    }
    assert!(graph.keys().any(|m| m.len() == 1 && m[0] == "util"), "the scan found no util module");
    assert!(found.is_empty(), "uses of a higher layer:\n{}", found.join("\n"));
}

#[test]
fn no_module_cycle_at_any_level() {
    let graph = module_graph();
    let known: BTreeSet<Vec<String>> = graph.keys().cloned().collect();
    let folders: BTreeSet<Vec<String>> =
        known.iter().filter(|m| known.iter().any(|k| k.len() > m.len() && k.starts_with(m))).cloned().collect();
    assert!(graph.len() > 40, "the scan found {} modules", graph.len());
    let mut failures = Vec::new();
    for folder in &folders {
        // The folder's children, and which reaches which through any module under them.
        let child =
            |m: &Vec<String>| (m.len() > folder.len() && m.starts_with(folder)).then(|| m[folder.len()].clone());
        let mut edges: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
        for (from, targets) in &graph {
            let Some(a) = child(from) else { continue };
            for to in targets {
                if let Some(b) = child(to).filter(|b| *b != a) {
                    edges.entry(a.clone()).or_default().insert(b);
                }
            }
        }
        if let Some(c) = cycle(&edges) {
            let at = if folder.is_empty() { "crate".to_string() } else { folder.join("::") };
            failures.push(format!("in {at}: {}", c.join(" -> ")));
        }
    }
    assert!(failures.is_empty(), "module cycles:\n{}", failures.join("\n"));
}

#[test]
fn each_item_has_one_public_path() {
    // A module re-exports its own children's items (`pub use sub::Item`), never another module's: a type reachable
    // as both `gpu::render::Samples` and `model::Samples` has two names for one thing.
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = BTreeMap::new();
    modules(&root, &[], &mut files);
    let mut found = Vec::new();
    for (module, text) in &files {
        for line in code(text).lines().map(str::trim).filter(|l| l.starts_with("pub use ")) {
            let path = line.trim_start_matches("pub use ");
            let foreign = path.starts_with("crate::") && !path.starts_with(&format!("crate::{}::", module.join("::")));
            if foreign {
                found.push(format!("{}: {line}", module.join("::")));
            }
        }
    }
    assert!(found.is_empty(), "re-exports of another module's items:\n{}", found.join("\n"));
}
