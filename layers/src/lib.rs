//! One check every crate of the workspace runs as a test: its modules form one-way layers.
//!
//! A crate lists its modules lowest layer first ([`Layers`]); modules on one line share a layer
//! and must not import each other. The check reads the crate's sources (every `crate::` and
//! `super::` path outside comments and `#[cfg(test)]` modules) and fails with the file and line
//! of each import that does not go down a layer, so that a newcomer sees the order of the
//! modules and a new upward import fails the test suite with the line that adds it.
//!
//! It knows no crate: each crate's test keeps its own `LAYERS` beside it and calls
//! [`assert_one_way`].
#![deny(missing_docs)]

use std::collections::BTreeMap;
use std::fmt;
use std::path::{Path, PathBuf};

/// A crate's order of modules.
#[derive(Debug, Clone, Copy)]
pub struct Layers {
    /// Lowest first. `"root"` names the items of `lib.rs` itself (and of `main.rs`, which is
    /// checked only when it is the crate's root).
    pub layers: &'static [&'static [&'static str]],
    /// Folders whose `mod.rs` only declares their modules (it may import nothing).
    pub namespaces: &'static [&'static str],
    /// Module trees that count as one module (`"embree"`: `embree`, `embree::sys`, …): their
    /// files import each other freely and take the tree's one place in the layers.
    pub families: &'static [&'static str],
}

/// One module's source.
#[derive(Debug, Clone)]
pub struct Module {
    /// Its path in the crate (`passes::glass`), `root` for `lib.rs`.
    pub name: String,
    /// Its file.
    pub file: PathBuf,
    /// Its text.
    pub text: String,
}

/// An import that does not go down a layer.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Upward {
    /// The importing module.
    pub from: String,
    /// Its layer.
    pub from_layer: usize,
    /// The imported module.
    pub to: String,
    /// Its layer.
    pub to_layer: usize,
    /// The path as written after `crate::` or `super::`.
    pub path: String,
    /// The file and 1-based line of the import.
    pub file: PathBuf,
    /// The line.
    pub line: usize,
}

impl fmt::Display for Upward {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}:{}: {} (layer {}) → {} (layer {}) via {}",
            self.file.display(),
            self.line,
            self.from,
            self.from_layer,
            self.to,
            self.to_layer,
            self.path
        )
    }
}

/// What the check found wrong with the crate or its `LAYERS`.
#[derive(Debug, Clone, Default)]
pub struct Findings {
    /// Imports that go up a layer, or sideways within one.
    pub upward: Vec<Upward>,
    /// Modules with no place in the layers.
    pub unplaced: Vec<String>,
    /// Names in the layers that are no module of the crate (a stale entry).
    pub stale: Vec<String>,
    /// Namespaces whose `mod.rs` imports something.
    pub impure_namespaces: Vec<String>,
}

impl Findings {
    /// Nothing wrong.
    pub fn is_empty(&self) -> bool {
        self.upward.is_empty() && self.unplaced.is_empty() && self.stale.is_empty() && self.impure_namespaces.is_empty()
    }
}

impl fmt::Display for Findings {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if !self.upward.is_empty() {
            writeln!(f, "imports that do not go down a layer:")?;
            for u in &self.upward {
                writeln!(f, "  {u}")?;
            }
        }
        for m in &self.unplaced {
            writeln!(f, "module {m} has no layer: place it in LAYERS")?;
        }
        for m in &self.stale {
            writeln!(f, "LAYERS names {m}, which is no module of the crate")?;
        }
        for m in &self.impure_namespaces {
            writeln!(f, "{m}/mod.rs imports: a namespace only declares its modules")?;
        }
        Ok(())
    }
}

/// Every module of the crate under `src` (`lib.rs` as `root`; `main.rs` and `bin/` are left
/// out: binaries sit above every module).
pub fn modules(src: &Path) -> Vec<Module> {
    let mut out = vec![];
    let mut stack = vec![src.to_path_buf()];
    while let Some(dir) = stack.pop() {
        let entries = std::fs::read_dir(&dir).unwrap_or_else(|e| panic!("cannot read {}: {e}", dir.display()));
        for e in entries {
            let p = e.expect("directory entry").path();
            if p.is_dir() {
                if p != src.join("bin") {
                    stack.push(p);
                }
                continue;
            }
            if p.extension().and_then(|e| e.to_str()) != Some("rs") {
                continue;
            }
            let rel = p.strip_prefix(src).expect("under src").with_extension("");
            let name = rel.to_string_lossy().replace('/', "::");
            let name = name.strip_suffix("::mod").unwrap_or(&name).to_string();
            if name == "main" {
                continue;
            }
            let name = if name == "lib" { "root".to_string() } else { name };
            let text = std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("cannot read {}: {e}", p.display()));
            out.push(Module { name, file: p, text });
        }
    }
    // A test module in a file of its own (`#[cfg(test)] #[path = "x_tests.rs"] mod tests;`) is
    // no module of the library: it is cut like an inline test module.
    let tests = test_files(&out);
    out.retain(|m| !tests.contains(&m.file));
    out.sort_by(|a, b| a.name.cmp(&b.name));
    out
}

/// The files that modules declare as `#[cfg(test)]` modules through a `#[path]` attribute
/// (relative to the declaring file's folder, as for a module declared outside an inline module).
fn test_files(modules: &[Module]) -> Vec<PathBuf> {
    let mut out = vec![];
    for m in modules {
        let lines: Vec<&str> = m.text.lines().map(str::trim).collect();
        for (i, line) in lines.iter().enumerate() {
            let Some(rest) = line.strip_prefix("#[path") else { continue };
            let test = lines[i.saturating_sub(2)..=i].iter().any(|l| l.starts_with("#[cfg(test)]"));
            let Some(file) = rest.split('"').nth(1) else { continue };
            if test {
                if let Some(dir) = m.file.parent() {
                    out.push(dir.join(file));
                }
            }
        }
    }
    out
}

/// The source with comments blanked (line comments and `/* */` blocks; strings kept) and the
/// `#[cfg(test)]` modules cut (tests may import anything). Lines keep their numbers.
pub fn code(src: &str) -> String {
    let mut out = String::with_capacity(src.len());
    let mut in_block = 0usize;
    let mut cut = false;
    for line in src.lines() {
        if cut {
            out.push('\n');
            continue;
        }
        if line.trim_start().starts_with("#[cfg(test)]") {
            // A test module to the end of the file (the crates keep them last).
            cut = true;
            out.push('\n');
            continue;
        }
        let mut kept = String::new();
        let mut chars = line.char_indices().peekable();
        let mut in_string = false;
        while let Some((i, c)) = chars.next() {
            if in_block > 0 {
                if line[i..].starts_with("*/") {
                    in_block -= 1;
                    chars.next();
                } else if line[i..].starts_with("/*") {
                    in_block += 1;
                    chars.next();
                }
                continue;
            }
            if in_string {
                kept.push(c);
                if c == '\\' {
                    if let Some((_, n)) = chars.next() {
                        kept.push(n);
                    }
                } else if c == '"' {
                    in_string = false;
                }
                continue;
            }
            if line[i..].starts_with("//") {
                break;
            }
            if line[i..].starts_with("/*") {
                in_block += 1;
                chars.next();
                continue;
            }
            if c == '"' {
                in_string = true;
            }
            kept.push(c);
        }
        out.push_str(&kept);
        out.push('\n');
    }
    out
}

/// The paths a module names after `crate::` or `super::`, each with its 1-based line: a path
/// `crate::a::b`, or each path of a group `crate::{a, b::{c, d}}` (`a`, `b::c`, `b::d`).
/// A `super::` path is returned with its `super::` prefixes (resolved by [`target`]).
pub fn paths(code: &str) -> Vec<(String, usize)> {
    fn tree(s: &str, prefix: &str, out: &mut Vec<String>) {
        let s = s.trim_start();
        let head: String = s.chars().take_while(|c| c.is_alphanumeric() || *c == '_' || *c == ':').collect();
        let rest = &s[head.len()..];
        let prefix = format!("{prefix}{head}");
        if !rest.starts_with('{') {
            out.push(prefix);
            return;
        }
        let (mut depth, mut start) = (0, 1);
        for (i, c) in rest.char_indices() {
            match c {
                '{' => depth += 1,
                '}' | ',' if depth == 1 => {
                    let item = rest[start..i].trim();
                    if !item.is_empty() {
                        tree(item, &prefix, out);
                    }
                    start = i + 1;
                    if c == '}' {
                        return;
                    }
                }
                '}' => depth -= 1,
                _ => {}
            }
        }
    }
    let line_starts: Vec<usize> = std::iter::once(0).chain(code.match_indices('\n').map(|(i, _)| i + 1)).collect();
    let line_of = |at: usize| line_starts.partition_point(|&s| s <= at);
    let mut out = vec![];
    for anchor in ["crate::", "super::"] {
        let mut from = 0;
        while let Some(i) = code[from..].find(anchor) {
            let at = from + i;
            from = at + anchor.len();
            // `$crate::` (a macro's) and the inner `super::` of `super::super::` are not starts.
            let before = code[..at].chars().next_back();
            if matches!(before, Some(c) if c.is_alphanumeric() || c == '_' || c == '$' || c == ':') {
                continue;
            }
            let mut found = vec![];
            let rest = &code[from..];
            if anchor == "super::" {
                // Keep the whole chain of `super::` in the path.
                let mut chain = String::from("super::");
                let mut r = rest;
                while let Some(next) = r.strip_prefix("super::") {
                    chain.push_str("super::");
                    r = next;
                }
                tree(r, &chain, &mut found);
            } else {
                tree(rest, "", &mut found);
            }
            let line = line_of(at);
            out.extend(found.into_iter().map(|p| (p, line)));
        }
    }
    out.sort_by_key(|(_, l)| *l);
    out
}

/// The module tree a module belongs to: its family's root, or itself.
fn family<'a>(module: &'a str, layers: &Layers) -> &'a str {
    for f in layers.families {
        if module == *f || module.starts_with(&format!("{f}::")) {
            return &module[..f.len()];
        }
    }
    module
}

/// The re-exports of the root and of each namespace: for each, the names its `pub use` lines
/// bring in and the module each comes from.
pub type Reexports = BTreeMap<String, BTreeMap<String, String>>;

/// The module a path names, from module `from`: the longest module prefix (after resolving
/// `super::` against `from`: a module's parent, whether its file is `a/b.rs` or `a/b/mod.rs`),
/// or, where that prefix is the root or a namespace that re-exports the next segment, the
/// module the name comes from; else the root.
pub fn target(path: &str, from: &str, modules: &BTreeMap<String, PathBuf>, reexports: &Reexports) -> String {
    let mut segments: Vec<String> = path
        .split("::")
        .map(|s| s.split_whitespace().next().unwrap_or("").to_string())
        .filter(|s| !s.is_empty())
        .collect();
    if segments.first().map(String::as_str) == Some("super") {
        let mut base: Vec<String> = if from == "root" { vec![] } else { from.split("::").map(str::to_string).collect() };
        while segments.first().map(String::as_str) == Some("super") {
            segments.remove(0);
            base.pop();
        }
        base.extend(segments);
        segments = base;
        if segments.is_empty() {
            return "root".into();
        }
    }
    for n in (0..=segments.len()).rev() {
        let prefix = if n == 0 { "root".to_string() } else { segments[..n].join("::") };
        if n > 0 && !modules.contains_key(&prefix) {
            continue;
        }
        // A namespace's (or the root's) re-export of the next segment.
        if let Some(m) = segments.get(n).and_then(|next| reexports.get(&prefix)?.get(next)) {
            return m.clone();
        }
        return prefix;
    }
    "root".into()
}

/// The re-exports of one module's text: for each name `pub use module::…::{A, B}` (or
/// `pub use self::module::…`) brings in, the module it comes from, as a path below `at` (the
/// re-exporting module's own path, `root` for the crate's root).
pub fn reexports(text: &str, at: &str) -> BTreeMap<String, String> {
    let root = text;
    let code = code(root);
    let mut out = BTreeMap::new();
    for stmt in code.split(';') {
        let s = stmt.trim();
        let Some(body) = s.strip_prefix("pub use ") else { continue };
        let body = body.trim().trim_start_matches("crate::").trim_start_matches("self::");
        let Some((module, names)) = body.split_once("::") else { continue };
        let names = names.trim();
        let names = names.strip_prefix('{').and_then(|n| n.strip_suffix('}')).unwrap_or(names);
        for n in names.split(',') {
            let n = n.trim();
            if n.is_empty() {
                continue;
            }
            // `a::B` inside the group: the name is its last segment; `X as Y` brings Y.
            let name = n.rsplit(" as ").next().unwrap_or(n).rsplit("::").next().unwrap_or(n).trim();
            let module = if at == "root" { module.to_string() } else { format!("{at}::{module}") };
            out.insert(name.to_string(), module);
        }
    }
    out
}

/// Checks the crate whose manifest directory is `manifest_dir` against its layers.
pub fn check(manifest_dir: &str, layers: &Layers) -> Findings {
    let src = Path::new(manifest_dir).join("src");
    let modules = modules(&src);
    let files: BTreeMap<String, PathBuf> = modules.iter().map(|m| (m.name.clone(), m.file.clone())).collect();
    let reexports: Reexports = modules
        .iter()
        .filter(|m| m.name == "root" || layers.namespaces.contains(&m.name.as_str()))
        .map(|m| (m.name.clone(), reexports(&m.text, &m.name)))
        .collect();
    let rank = |m: &str| layers.layers.iter().position(|l| l.contains(&family(m, layers)));
    let mut findings = Findings::default();
    for m in &modules {
        let own_family = family(&m.name, layers);
        let found = paths(&code(&m.text));
        if layers.namespaces.contains(&m.name.as_str()) {
            if !found.is_empty() {
                findings.impure_namespaces.push(m.name.clone());
            }
            continue;
        }
        let Some(own) = rank(&m.name) else {
            findings.unplaced.push(m.name.clone());
            continue;
        };
        for (p, line) in found {
            let t = target(&p, &m.name, &files, &reexports);
            let theirs_family = family(&t, layers);
            if theirs_family == own_family || layers.namespaces.contains(&t.as_str()) && m.name.starts_with(&format!("{t}::")) {
                continue;
            }
            let Some(theirs) = rank(&t) else {
                if !layers.namespaces.contains(&t.as_str()) {
                    findings.unplaced.push(t.clone());
                }
                continue;
            };
            if theirs >= own {
                let shown = if p.starts_with("super::") { p.clone() } else { format!("crate::{p}") };
                findings.upward.push(Upward {
                    from: m.name.clone(),
                    from_layer: own,
                    to: t.clone(),
                    to_layer: theirs,
                    path: shown,
                    file: m.file.clone(),
                    line,
                });
            }
        }
    }
    findings.unplaced.sort();
    findings.unplaced.dedup();
    for layer in layers.layers {
        for name in *layer {
            if !files.contains_key(*name) {
                findings.stale.push(name.to_string());
            }
        }
    }
    findings
}

/// Panics with every finding of [`check`]: the test each crate runs.
pub fn assert_one_way(manifest_dir: &str, layers: &Layers) {
    let findings = check(manifest_dir, layers);
    assert!(findings.is_empty(), "{findings}");
}

#[cfg(test)]
mod tests {
    use super::*;

    const FAKE: Layers = Layers {
        layers: &[&["root"], &["low"], &["mid::a", "mid::b"], &["high"]],
        namespaces: &["mid"],
        families: &[],
    };

    /// A crate in a temporary folder with the given files under `src/`.
    fn fake_crate(files: &[(&str, &str)]) -> PathBuf {
        use std::sync::atomic::{AtomicUsize, Ordering};
        static N: AtomicUsize = AtomicUsize::new(0);
        let dir = std::env::temp_dir().join(format!("layers-test-{}-{}", std::process::id(), N.fetch_add(1, Ordering::Relaxed)));
        for (path, text) in files {
            let p = dir.join("src").join(path);
            std::fs::create_dir_all(p.parent().unwrap()).unwrap();
            std::fs::write(p, text).unwrap();
        }
        dir
    }

    fn good() -> Vec<(&'static str, &'static str)> {
        vec![
            ("lib.rs", "pub mod low;\npub mod mid;\npub mod high;\npub use low::{Low, Other as Renamed};\n"),
            ("low.rs", "pub struct Low;\npub struct Other;\n"),
            ("mid/mod.rs", "pub mod a;\npub mod b;\n"),
            ("mid/a.rs", "use crate::Low;\n"),
            ("mid/b.rs", "use crate::{low::Other, Renamed};\n"),
            ("high.rs", "use crate::mid::{a, b};\nuse super::low::Low;\n// use crate::high::X; a comment\n#[cfg(test)]\nmod tests { use crate::high::Y; }\n"),
        ]
    }

    #[test]
    fn layers_one_way_crate_passes() {
        let dir = fake_crate(&good());
        let f = check(dir.to_str().unwrap(), &FAKE);
        assert!(f.is_empty(), "{f}");
    }

    #[test]
    fn layers_upward_import_names_file_and_line() {
        let mut files = good();
        files[1] = ("low.rs", "pub struct Low;\npub struct Other;\nuse crate::high;\n");
        let dir = fake_crate(&files);
        let f = check(dir.to_str().unwrap(), &FAKE);
        assert_eq!(f.upward.len(), 1, "{f}");
        let u = &f.upward[0];
        assert_eq!((u.from.as_str(), u.to.as_str(), u.line), ("low", "high", 3), "{u}");
        assert!(u.to_string().contains("low.rs:3:"), "{u}");
    }

    #[test]
    fn layers_sideways_import_within_a_layer_fails() {
        let mut files = good();
        files[4] = ("mid/b.rs", "use super::a;\n");
        let dir = fake_crate(&files);
        let f = check(dir.to_str().unwrap(), &FAKE);
        assert_eq!(f.upward.len(), 1, "{f}");
        assert_eq!((f.upward[0].from.as_str(), f.upward[0].to.as_str()), ("mid::b", "mid::a"));
    }

    #[test]
    fn layers_reexport_resolves_to_its_module() {
        let mut files = good();
        files[1] = ("low.rs", "pub struct Low;\npub struct Other;\nuse crate::Renamed;\n");
        files.push(("top.rs", ""));
        let dir = fake_crate(&files);
        let f = check(dir.to_str().unwrap(), &FAKE);
        // `Renamed` is low's own: no finding for it; `top` is unplaced.
        assert!(f.upward.is_empty(), "{f}");
        assert_eq!(f.unplaced, vec!["top".to_string()]);
    }

    #[test]
    fn layers_namespace_reexport_resolves_to_its_module() {
        let mut files = good();
        files[2] = ("mid/mod.rs", "pub mod a;\npub mod b;\n\npub use self::a::{Alpha, Beta as B2};\n");
        files[3] = ("mid/a.rs", "use crate::Low;\npub struct Alpha;\npub struct Beta;\n");
        files[1] = ("low.rs", "pub struct Low;\npub struct Other;\nfn f(_: crate::mid::B2) {}\n");
        let dir = fake_crate(&files);
        let f = check(dir.to_str().unwrap(), &FAKE);
        assert_eq!(f.upward.len(), 1, "{f}");
        assert_eq!((f.upward[0].from.as_str(), f.upward[0].to.as_str(), f.upward[0].line), ("low", "mid::a", 3), "{f}");
        assert!(f.impure_namespaces.is_empty(), "a namespace may re-export its own modules' items: {f}");
    }

    #[test]
    fn layers_stale_entry_and_impure_namespace_reported() {
        let mut files = good();
        files[2] = ("mid/mod.rs", "pub mod a;\npub mod b;\nuse crate::low::Low;\n");
        files.retain(|(p, _)| *p != "high.rs");
        let dir = fake_crate(&files);
        let f = check(dir.to_str().unwrap(), &FAKE);
        assert_eq!(f.stale, vec!["high".to_string()]);
        assert_eq!(f.impure_namespaces, vec!["mid".to_string()]);
    }

    #[test]
    fn layers_test_module_in_its_own_file_is_no_module() {
        let mut files = good();
        files[1] = ("low.rs", "pub struct Low;\npub struct Other;\n#[cfg(test)]\n#[path = \"low_tests.rs\"]\nmod tests;\n");
        files.push(("low_tests.rs", "use super::*;\nuse crate::high;\n"));
        let dir = fake_crate(&files);
        let f = check(dir.to_str().unwrap(), &FAKE);
        assert!(f.is_empty(), "{f}");
        assert!(modules(&dir.join("src")).iter().all(|m| m.name != "low_tests"));
    }

    #[test]
    fn layers_paths_read_groups_and_comments() {
        assert_eq!(
            paths("use crate::{a::B, c::{d, e::F}, G};").into_iter().map(|(p, _)| p).collect::<Vec<_>>(),
            vec!["a::B", "c::d", "c::e::F", "G"]
        );
        assert!(paths(&code("/* crate::x */ let s = \"// crate::y\"; // crate::z")).iter().all(|(p, _)| p != "x" && p != "z"));
        assert_eq!(paths("$crate::x; super::super::y").into_iter().map(|(p, _)| p).collect::<Vec<_>>(), vec!["super::super::y"]);
    }
}
