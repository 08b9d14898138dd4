//! The module graph has no cycle at any level: among the top-level modules, among the modules of every folder,
//! and between a folder's own module (its `mod.rs`) and its children; and no layer uses one above it, tests
//! included. Read from every path of each file under `src/`: `crate::`, `super::` (in a file's test module,
//! `super::` is the file), `self::`, and in a folder's `mod.rs` the paths through its children. A path is
//! followed through `pub use` re-exports to the module that defines the item, so `super::Item` re-exported by a
//! parent from a sibling is a use of that sibling, and a name a folder's module re-exports from a child and uses
//! bare in its own code is a use of that child. A new cyclic import fails here with the modules it entangles.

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

/// The source without comments, split at `#[cfg(test)]`: (the code, its tests).
fn code(text: &str) -> (String, String) {
    let strip = |t: &str| t.lines().map(|l| l.split("//").next().unwrap()).collect::<Vec<_>>().join("\n");
    let (main, tests) = text.split_once("#[cfg(test)]").unwrap_or((text, ""));
    (strip(main), strip(tests))
}

/// Every path a use tree starting at `s` names, with the name it is bound to (`as`): `a::b`, `{a, b::c}`,
/// `a::{b, c as d}`, `super::super::a`, `a::*` (the glob's name is `*`).
fn use_tree(s: &str) -> Vec<(Vec<String>, String)> {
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
    if s.starts_with('*') {
        return vec![(Vec::new(), "*".to_string())];
    }
    let ident: String = s.chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect();
    if ident.is_empty() {
        return vec![(Vec::new(), String::new())];
    }
    let rest = &s[ident.len()..];
    match rest.strip_prefix("::") {
        Some(rest) => use_tree(rest).into_iter().map(|(t, name)| ([vec![ident.clone()], t].concat(), name)).collect(),
        None => {
            let alias = rest
                .trim_start()
                .strip_prefix("as ")
                .map(|a| a.trim_start().chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect::<String>());
            let name = alias.unwrap_or_else(|| ident.clone());
            vec![(vec![ident], name)]
        }
    }
}

/// A path written in module `at` made absolute: leading `crate`, `self` and `super`s resolved; a path that starts
/// with a child of `at` (a name in `children`) is taken as that child's. `None` for anything else (another crate,
/// a local name).
fn absolute(at: &[String], path: &[String], children: &BTreeSet<String>) -> Option<Vec<String>> {
    let (first, rest) = path.split_first()?;
    match first.as_str() {
        "crate" => Some(rest.to_vec()),
        "self" => Some([at, rest].concat()),
        "super" => {
            let parent = at[..at.len().checked_sub(1)?].to_vec();
            match rest.first().map(String::as_str) {
                Some("super") => absolute(&parent, rest, &BTreeSet::new()),
                _ => Some([parent.as_slice(), rest].concat()),
            }
        }
        name if children.contains(name) => Some([at, path].concat()),
        _ => None,
    }
}

/// The use tree of a re-export statement (`pub use …`, `pub(crate) use …`, `pub(super) use …`).
fn re_export(statement: &str) -> Option<&str> {
    let statement = statement.trim_start();
    ["pub use ", "pub(crate) use ", "pub(super) use "].iter().find_map(|p| statement.strip_prefix(p))
}

/// The crate's modules, what each re-exports and from where, and its children.
struct Crate {
    /// Each module's source.
    files: BTreeMap<Vec<String>, String>,
    known: BTreeSet<Vec<String>>,
    /// Per module: each name it re-exports (`pub use`), as the absolute path it names (`*` for a glob).
    exports: BTreeMap<Vec<String>, Vec<(String, Vec<String>)>>,
}

impl Crate {
    /// The crate whose sources are under `src`.
    fn read(src: &Path) -> Self {
        let mut files = BTreeMap::new();
        modules(src, &[], &mut files);
        let known: BTreeSet<Vec<String>> = files.keys().cloned().collect();
        let mut krate = Self { files, known, exports: BTreeMap::new() };
        let mut exports = BTreeMap::new();
        for (module, text) in &krate.files {
            let children = krate.children(module);
            let mut out = Vec::new();
            for statement in code(text).0.split(';') {
                let Some(tree) = re_export(statement) else { continue };
                for (path, name) in use_tree(tree) {
                    if let Some(full) = absolute(module, &path, &children) {
                        out.push((name, full));
                    }
                }
            }
            exports.insert(module.clone(), out);
        }
        krate.exports = exports;
        krate
    }

    /// The names of `module`'s child modules.
    fn children(&self, module: &[String]) -> BTreeSet<String> {
        self.known
            .iter()
            .filter(|k| k.len() == module.len() + 1 && k.starts_with(module))
            .map(|k| k[module.len()].clone())
            .collect()
    }

    /// The module that defines what absolute `path` names: its longest module, followed through that module's
    /// re-exports (at most a few levels deep).
    fn resolve(&self, path: &[String], depth: usize) -> Option<Vec<String>> {
        let module = (0..=path.len()).rev().map(|n| path[..n].to_vec()).find(|p| self.known.contains(p))?;
        let Some(item) = path.get(module.len()) else { return Some(module) };
        if depth < 8 {
            let exports = self.exports.get(&module).into_iter().flatten();
            let named: Vec<_> = exports.clone().filter(|(name, _)| name == item).collect();
            let via = named.first().map(|(_, full)| [full.clone(), path[module.len() + 1..].to_vec()].concat());
            let via = via.or_else(|| {
                // A glob re-export: the item is the glob's module's if that module is the one defining it.
                exports.filter(|(name, _)| name == "*").find_map(|(_, glob)| {
                    let full = [glob.clone(), path[module.len()..].to_vec()].concat();
                    self.resolve(&full, depth + 1).filter(|m| m != glob || self.children(glob).contains(item))
                })
            });
            if let Some(found) = via.and_then(|v| self.resolve(&v, depth + 1)) {
                return Some(found);
            }
        }
        Some(module)
    }

    /// The modules `module`'s code names (its re-exports aside), and with `tests` its tests' too: in a test
    /// module `super::` is the file itself.
    fn references(&self, module: &[String], tests: bool) -> BTreeSet<Vec<String>> {
        let (main, test_code) = code(&self.files[module]);
        let test_code = if tests { test_code } else { String::new() };
        let children = self.children(module);
        let mut out = BTreeSet::new();
        // A name the module re-exports from one of its children, used bare in its own code, is a use of that
        // child (a mod.rs whose code names `Mesh` after `pub use mesh::Mesh`).
        let declaration =
            |st: &str| ["mod ", "pub mod ", "pub(crate) mod "].iter().any(|d| st.trim_start().starts_with(d));
        let own_code: String =
            main.split(';').filter(|st| re_export(st).is_none() && !declaration(st)).collect::<Vec<_>>().join(";");
        let words: BTreeSet<&str> =
            own_code.split(|c: char| !(c.is_alphanumeric() || c == '_')).filter(|w| !w.is_empty()).collect();
        for (name, full) in self.exports.get(module).into_iter().flatten() {
            let from_child = full.len() > module.len() && full.starts_with(module);
            if from_child
                && words.contains(name.as_str())
                && let Some(t) = self.resolve(full, 0).filter(|t| t.as_slice() != module)
            {
                out.insert(t);
            }
        }
        // A test module is a child of the file's module.
        let test_module = [module, &["tests".to_string()]].concat();
        for (text, at) in [(main, module.to_vec()), (test_code, test_module)] {
            for statement in text.split(';') {
                let statement = statement.trim_start();
                let declaration = ["mod ", "pub mod ", "pub(crate) mod "].iter().any(|d| statement.starts_with(d));
                if re_export(statement).is_some() || declaration {
                    continue;
                }
                let mut rest = statement;
                loop {
                    // The next path: at `crate::`, `super::`, `self::` or `child::`, not inside a longer name.
                    let next = rest.char_indices().find(|&(i, _)| {
                        let before = rest[..i].chars().next_back();
                        if before.is_some_and(|c| c.is_alphanumeric() || c == '_' || c == ':') {
                            return false;
                        }
                        let word: String = rest[i..].chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect();
                        !word.is_empty()
                            && rest[i + word.len()..].starts_with("::")
                            && (matches!(word.as_str(), "crate" | "super" | "self") || children.contains(&word))
                    });
                    let Some((i, _)) = next else { break };
                    for (path, _) in use_tree(&rest[i..]) {
                        let own_children = if at == module { children.clone() } else { BTreeSet::new() };
                        let target = absolute(&at, &path, &own_children).and_then(|full| self.resolve(&full, 0));
                        if let Some(t) = target.filter(|t| t.as_slice() != module) {
                            out.insert(t);
                        }
                    }
                    rest = &rest[i + 1..];
                }
            }
        }
        out
    }
}

/// The groups of two or more nodes of `edges` that all reach each other (its strongly connected components).
fn tangles(edges: &BTreeMap<String, BTreeSet<String>>) -> Vec<BTreeSet<String>> {
    let reach = |from: &String| {
        let mut seen = BTreeSet::new();
        let mut todo = vec![from.clone()];
        while let Some(n) = todo.pop() {
            for m in edges.get(&n).into_iter().flatten() {
                if seen.insert(m.clone()) {
                    todo.push(m.clone());
                }
            }
        }
        seen
    };
    let reached: BTreeMap<&String, BTreeSet<String>> = edges.keys().map(|n| (n, reach(n))).collect();
    let mut groups: Vec<BTreeSet<String>> = Vec::new();
    for (n, from_n) in &reached {
        if !from_n.contains(*n) || groups.iter().any(|g| g.contains(*n)) {
            continue;
        }
        let group: BTreeSet<String> =
            from_n.iter().filter(|m| reached.get(m).is_some_and(|r| r.contains(*n))).cloned().collect();
        groups.push(group);
    }
    groups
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

/// Each source module under `src` and the modules its code names, with `tests` its tests' too.
fn module_graph(src: &Path, tests: bool) -> BTreeMap<Vec<String>, BTreeSet<Vec<String>>> {
    let krate = Crate::read(src);
    krate.files.keys().map(|m| (m.clone(), krate.references(m, tests))).collect()
}

fn this_crate() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("src")
}

/// The crate's top-level modules, lowest layer first: each may use only itself and those before it (lib.rs says
/// what each holds).
const LAYERS: [&str; 6] = ["util", "model", "gpu", "report", "studies", "app"];

/// Each use of a higher layer in `graph`, as a sentence.
fn layer_violations(graph: &BTreeMap<Vec<String>, BTreeSet<Vec<String>>>) -> Vec<String> {
    let layer = |m: &[String]| m.first().and_then(|top| LAYERS.iter().position(|l| l == top));
    let mut found = Vec::new();
    for (from, targets) in graph {
        let Some(own) = layer(from) else {
            assert!(from.is_empty(), "{} is in no layer: add it to LAYERS or move it into one", from.join("::"));
            continue;
        };
        for to in targets.iter().filter(|to| layer(to).is_some_and(|l| l > own)) {
            found.push(format!("{} ({}) uses {} ({})", from.join("::"), LAYERS[own], to.join("::"), to[0]));
        }
    }
    found
}

/// A cycle in each folder of `graph` that has one: among its children, or between them and its own module.
fn cycles(graph: &BTreeMap<Vec<String>, BTreeSet<Vec<String>>>) -> Vec<String> {
    let known: BTreeSet<Vec<String>> = graph.keys().cloned().collect();
    let folders: BTreeSet<Vec<String>> =
        known.iter().filter(|m| known.iter().any(|k| k.len() > m.len() && k.starts_with(m))).cloned().collect();
    let mut failures = Vec::new();
    for folder in &folders {
        // The folder's own module and its children, and which reaches which through any module under them.
        let child = |m: &Vec<String>| {
            if m == folder {
                return Some("(its mod.rs)".to_string());
            }
            (m.len() > folder.len() && m.starts_with(folder)).then(|| m[folder.len()].clone())
        };
        let mut edges: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
        for (from, targets) in graph {
            let Some(a) = child(from) else { continue };
            for to in targets {
                if let Some(b) = child(to).filter(|b| *b != a) {
                    edges.entry(a.clone()).or_default().insert(b);
                }
            }
        }
        // Every group of nodes that reach each other, each with one cycle through it.
        for group in tangles(&edges) {
            let inside: BTreeMap<String, BTreeSet<String>> = group
                .iter()
                .map(|n| {
                    (n.clone(), edges.get(n).into_iter().flatten().filter(|m| group.contains(*m)).cloned().collect())
                })
                .collect();
            let c = cycle(&inside).expect("nodes that reach each other lie on a cycle");
            let at = if folder.is_empty() { "crate".to_string() } else { folder.join("::") };
            let members: Vec<&str> = group.iter().map(String::as_str).collect();
            failures.push(format!("in {at}: {} reach each other, e.g. {}", members.join(", "), c.join(" -> ")));
        }
    }
    failures
}

#[test]
fn each_layer_uses_only_the_layers_below_it() {
    // A module's tests included: a lower layer's test needing a higher layer belongs to that layer.
    let graph = module_graph(&this_crate(), true);
    assert!(graph.keys().any(|m| m.len() == 1 && m[0] == "util"), "the scan found no util module");
    let found = layer_violations(&graph);
    assert!(found.is_empty(), "uses of a higher layer:\n{}", found.join("\n"));
}

#[test]
fn no_module_cycle_at_any_level() {
    // What the code needs, its tests aside: a test may build its fixtures with any module of its layer or below.
    let graph = module_graph(&this_crate(), false);
    assert!(graph.len() > 40, "the scan found {} modules", graph.len());
    let failures = cycles(&graph);
    assert!(failures.is_empty(), "module cycles:\n{}", failures.join("\n"));
}

#[test]
fn the_scan_sees_through_re_exports_parents_and_tests() {
    // A small crate with what the scan must find: siblings that reach each other only through their parent's
    // re-exports, a parent whose code uses a child that uses the parent's own item, and a lower layer's test
    // that uses a higher layer.
    let src = crate::common::temp_dir("layout-fixture").join("src");
    let files = [
        ("lib.rs", "pub mod util;\npub mod model;\npub mod gpu;\n"),
        ("util.rs", "pub fn f() {}\n#[cfg(test)]\nmod tests {\n    use super::*;\n    use crate::gpu::Device;\n}\n"),
        ("gpu.rs", "pub struct Device;\n"),
        (
            "model/mod.rs",
            "mod light;\nmod spectra;\npub use light::Light;\npub use spectra::{Spectrum as Given};\npub struct Scene(Vec<Light>);\n",
        ),
        ("model/light.rs", "use super::Given;\npub struct Light(Option<Given>);\n"),
        ("model/spectra.rs", "use super::Light;\npub struct Spectrum;\n"),
    ];
    for (path, text) in files {
        let path = src.join(path);
        std::fs::create_dir_all(path.parent().expect("a folder")).expect("the fixture's folder");
        std::fs::write(path, text).expect("the fixture's file");
    }
    let graph = module_graph(&src, false);
    let light = vec!["model".to_string(), "light".to_string()];
    assert!(graph[&light].contains(&vec!["model".to_string(), "spectra".to_string()]), "{graph:?}");
    let found = cycles(&graph);
    assert!(found.iter().any(|c| c.contains("light") && c.contains("spectra")), "{found:?}");
    // With the siblings' cycle cut (spectra no longer uses Light) and the child using its parent's own item, the
    // parent (whose `Scene` holds the re-exported `Light`) and the child reach each other.
    std::fs::write(src.join("model/spectra.rs"), "pub struct Spectrum;\n").expect("the fixture's file");
    let light_uses_scene =
        "use super::Given;\npub struct Light(Option<Given>);\nfn scene(s: super::Scene) -> super::Scene { s }\n";
    std::fs::write(src.join("model/light.rs"), light_uses_scene).expect("the fixture's file");
    let found = cycles(&module_graph(&src, false));
    assert!(found.iter().any(|c| c.contains("(its mod.rs)") && c.contains("light")), "{found:?}");
    assert!(layer_violations(&module_graph(&src, false)).is_empty(), "the use is in a test");
    let violations = layer_violations(&module_graph(&src, true));
    assert_eq!(violations, ["util (util) uses gpu (gpu)"]);
}

#[test]
fn each_item_has_one_public_path() {
    // A module re-exports its own children's items (`pub use sub::Item`), never another module's: a type reachable
    // as both `gpu::render::Samples` and `model::Samples` has two names for one thing.
    let mut files = BTreeMap::new();
    modules(&this_crate(), &[], &mut files);
    let mut found = Vec::new();
    for (module, text) in &files {
        for line in code(text).0.lines().map(str::trim).filter(|l| l.starts_with("pub use ")) {
            let path = line.trim_start_matches("pub use ");
            let foreign = path.starts_with("crate::") && !path.starts_with(&format!("crate::{}::", module.join("::")));
            if foreign {
                found.push(format!("{}: {line}", module.join("::")));
            }
        }
    }
    assert!(found.is_empty(), "re-exports of another module's items:\n{}", found.join("\n"));
}
