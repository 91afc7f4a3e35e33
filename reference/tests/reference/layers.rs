//! The reference's modules form one-way layers: each module imports only modules of lower
//! layers (read from the sources: every `crate::` path outside comments), no two passes import
//! each other, and every module has its place in [`LAYERS`] (a new one must be placed).

use std::collections::BTreeMap;
use std::path::Path;

/// Lowest first. Modules on one line share a layer and must not import each other.
const LAYERS: &[&[&str]] = &[
    &["root"], // lib.rs's own items: PACKET, Precision
    &["embree"],
    &["settings"],
    &["error"],
    &["progress"],
    &["counts"],
    &["sample"],
    &["camera"],
    &["textures"],
    &["mesh"],
    &["filters"],
    &["mistakes::mesh", "mistakes::passes", "mistakes::changes"],
    &["geometry"],
    &["trace"],
    &["stats"],
    &["mistakes::lighting"],
    &["shading"],
    &["surface"],
    &["passes::opaque", "passes::halo", "passes::glass", "passes::markers"],
    &["film"],
    &["render"],
    &["primary"],
];

/// Folders whose `mod.rs` only declares their modules.
const NAMESPACES: &[&str] = &["mistakes", "passes"];

fn rank(module: &str) -> Option<usize> {
    let family = if module.starts_with("embree") { "embree" } else { module };
    LAYERS.iter().position(|l| l.contains(&family))
}

/// The source without comments (line comments; the crate has no block comments).
fn code(src: &str) -> String {
    src.lines().map(|l| match l.find("//") {
        Some(i) if !l[..i].contains('"') => &l[..i],
        _ => l,
    })
    .collect::<Vec<_>>()
    .join("\n")
}

/// The paths a `crate::` reference names: `crate::a::b`, or each path of a group
/// `crate::{a, b::{c, d}}` (`a`, `b::c`, `b::d`).
fn paths(code: &str) -> Vec<String> {
    /// The paths of the tree at the start of `s` (a path, a group, or a path ending in a group).
    fn tree(s: &str, prefix: &str, out: &mut Vec<String>) {
        let head: String = s.chars().take_while(|c| c.is_alphanumeric() || *c == '_' || *c == ':').collect();
        let rest = &s[head.len()..];
        let prefix = format!("{prefix}{head}");
        if !rest.starts_with('{') {
            out.push(prefix);
            return;
        }
        // The group's top-level items, each a tree of its own.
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
    let mut out = vec![];
    let mut rest = code;
    while let Some(i) = rest.find("crate::") {
        rest = &rest[i + "crate::".len()..];
        tree(rest, "", &mut out);
    }
    out
}

/// The module a path names: the longest module prefix, or the root's re-export, or the root.
fn target(path: &str, modules: &BTreeMap<String, String>, reexports: &BTreeMap<String, String>) -> String {
    let segments: Vec<&str> = path.split("::").map(|s| s.split_whitespace().next().unwrap_or("")).filter(|s| !s.is_empty()).collect();
    for n in (1..=segments.len()).rev() {
        let prefix = segments[..n].join("::");
        if modules.contains_key(&prefix) {
            return if prefix.starts_with("embree") { "embree".into() } else { prefix };
        }
    }
    reexports.get(segments[0]).cloned().unwrap_or_else(|| "root".into())
}

#[test]
fn the_reference_modules_import_only_lower_layers() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut modules = BTreeMap::new();
    let mut stack = vec![src.clone()];
    while let Some(dir) = stack.pop() {
        for e in std::fs::read_dir(&dir).expect("src") {
            let p = e.expect("entry").path();
            if p.is_dir() {
                stack.push(p);
                continue;
            }
            let rel = p.strip_prefix(&src).expect("under src").with_extension("");
            let name = rel.to_string_lossy().replace('/', "::").trim_end_matches("::mod").to_string();
            if name != "lib" && name != "main" {
                modules.insert(name, std::fs::read_to_string(&p).expect("read"));
            }
        }
    }
    // The root's re-exports: `pub use module::{a, b};`.
    let lib = std::fs::read_to_string(src.join("lib.rs")).expect("lib.rs");
    let mut reexports = BTreeMap::new();
    for line in lib.lines().filter_map(|l| l.strip_prefix("pub use ")) {
        let (module, names) = line.trim_end_matches(';').split_once("::").expect("pub use a::b");
        for n in names.trim_matches(|c| c == '{' || c == '}').split(',') {
            reexports.insert(n.trim().to_string(), module.to_string());
        }
    }
    assert!(reexports.contains_key("Frame") && reexports.contains_key("Error"), "{reexports:?}");

    let mut upward = vec![];
    for (name, text) in &modules {
        let family = if name.starts_with("embree") { "embree".to_string() } else { name.clone() };
        if NAMESPACES.contains(&name.as_str()) {
            assert!(paths(&code(text)).is_empty(), "{name} only declares its modules");
            continue;
        }
        let Some(own) = rank(&family) else { panic!("module {name} has no layer: place it in LAYERS") };
        for p in paths(&code(text)) {
            let t = target(&p, &modules, &reexports);
            if t == family {
                continue;
            }
            let theirs = rank(&t).unwrap_or_else(|| panic!("{name} imports {t}, which has no layer"));
            if theirs >= own {
                upward.push(format!("{name} (layer {own}) → {t} (layer {theirs}) via crate::{p}"));
            }
        }
    }
    assert!(upward.is_empty(), "imports that do not go down a layer:\n{}", upward.join("\n"));
    // The check reads what it should: the passes are there, and a path resolves as expected.
    assert!(modules.contains_key("passes::glass") && modules.contains_key("mistakes::lighting"));
    assert_eq!(target("mistakes::lighting as mistakes", &modules, &reexports), "mistakes::lighting");
    assert_eq!(target("Frame", &modules, &reexports), "film");
    assert_eq!(paths("use crate::{a::B, c::{d, e::F}, G};"), vec!["a::B", "c::d", "c::e::F", "G"]);
}
