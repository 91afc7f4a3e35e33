//! Finds Embree 4 and tells rustc how to link it.
//!
//! Search order (the first hit wins):
//! 1. `EMBREE_DIR`: an Embree 4 install (Intel's release archive, a package prefix); the library
//!    is looked for in `$EMBREE_DIR/lib`, `$EMBREE_DIR/lib64`, then `$EMBREE_DIR` itself. When
//!    `EMBREE_DIR` is set and holds no Embree 4, the build fails: it never silently links
//!    another Embree.
//! 2. `pkg-config embree4` (the `pkg-config` binary, run directly; no build dependency).
//! 3. `<workspace root>/.deps/embree4/lib`, where `scripts/setup` unpacks Embree 4.4.
//!
//! Emitted for this package: `rustc-link-search=native=DIR`, `rustc-link-lib=dylib=embree4` and
//! `rustc-link-arg=-Wl,-rpath,DIR`, so this crate's tests, benches, examples and binaries find
//! `libembree4.so` at run time without `LD_LIBRARY_PATH`.
//!
//! A link argument does not reach crates that depend on `reference`: their binaries need the
//! rpath too. The package has `links = "embree4"`, so this script publishes, to direct
//! dependents' build scripts:
//! - `DEP_EMBREE4_LIBDIR`: the directory that holds `libembree4.so` (empty when the library is
//!   in the linker's default path, e.g. pkg-config reporting `/usr/lib`);
//! - `DEP_EMBREE4_ROOT`: the install prefix (the parent of that directory, or `EMBREE_DIR`).
//!
//! A dependent's `build.rs` then only needs:
//! ```text
//! if let Ok(dir) = std::env::var("DEP_EMBREE4_LIBDIR") {
//!     if !dir.is_empty() { println!("cargo:rustc-link-arg=-Wl,-rpath,{dir}"); }
//! }
//! ```

use std::env;
use std::path::{Path, PathBuf};
use std::process::Command;

/// Where the library was found, and by which rule (for the build log).
struct Found {
    /// Directory holding the linkable library; `None` when it is in the default search path.
    lib_dir: Option<PathBuf>,
    /// Install prefix reported to dependents.
    root: Option<PathBuf>,
    how: &'static str,
}

const NOT_FOUND: &str =
    "Embree 4 not found: run `scripts/setup` (or set EMBREE_DIR to an Embree 4 install)";

fn main() {
    println!("cargo::rerun-if-changed=build.rs");
    println!("cargo::rerun-if-env-changed=EMBREE_DIR");
    println!("cargo::rerun-if-env-changed=PKG_CONFIG");
    println!("cargo::rerun-if-env-changed=PKG_CONFIG_PATH");

    let manifest_dir = PathBuf::from(env::var_os("CARGO_MANIFEST_DIR").expect("set by cargo"));
    let workspace_root = manifest_dir.parent().unwrap_or(&manifest_dir).to_path_buf();
    let bundled = workspace_root.join(".deps").join("embree4").join("lib");
    // Watch the bundled folder even when it is not used yet, so running `scripts/setup` (or
    // replacing the library) re-runs this script.
    println!("cargo::rerun-if-changed={}", bundled.display());

    let found = match find(&bundled) {
        Ok(found) => found,
        Err(message) => {
            // `cargo::error` (Cargo 1.84+, below the workspace's rust-version 1.85) fails the
            // build with just this message, without a panic's backtrace.
            println!("cargo::error={message}");
            return;
        }
    };

    if let Some(dir) = &found.lib_dir {
        if *dir != bundled {
            println!("cargo::rerun-if-changed={}", dir.display());
        }
        println!("cargo::rustc-link-search=native={}", dir.display());
        if !cfg_target_is_windows() {
            println!("cargo::rustc-link-arg=-Wl,-rpath,{}", dir.display());
        }
    }
    println!("cargo::rustc-link-lib=dylib=embree4");

    let lib_dir = found.lib_dir.as_deref().map(path_str).unwrap_or_default();
    let root = found.root.as_deref().map(path_str).unwrap_or_default();
    println!("cargo::metadata=libdir={lib_dir}");
    println!("cargo::metadata=root={root}");
    // Kept out of `cargo::warning` (a warning on every build); visible with `cargo build -vv`.
    eprintln!("linking Embree 4 from {} ({})", display_dir(&found), found.how);
}

fn find(bundled: &Path) -> Result<Found, String> {
    if let Some(dir) = env::var_os("EMBREE_DIR").filter(|d| !d.is_empty()) {
        let dir = PathBuf::from(dir);
        for candidate in [dir.join("lib"), dir.join("lib64"), dir.clone()] {
            if has_embree4(&candidate) {
                return Ok(Found { lib_dir: Some(candidate), root: Some(dir), how: "EMBREE_DIR" });
            }
        }
        return Err(format!(
            "EMBREE_DIR={} holds no Embree 4 library (looked in lib/, lib64/ and the folder \
             itself for {}). {NOT_FOUND}",
            dir.display(),
            library_file_names().join(", ")
        ));
    }

    if let Some(found) = from_pkg_config() {
        return Ok(found);
    }

    if has_embree4(bundled) {
        let root = bundled.parent().map(Path::to_path_buf);
        return Ok(Found {
            lib_dir: Some(bundled.to_path_buf()),
            root,
            how: "scripts/setup (.deps/embree4)",
        });
    }

    Err(NOT_FOUND.to_string())
}

/// Asks `pkg-config` for `embree4`; `None` when pkg-config is missing or does not know it.
fn from_pkg_config() -> Option<Found> {
    let pkg_config = env::var_os("PKG_CONFIG").unwrap_or_else(|| "pkg-config".into());
    let output = Command::new(&pkg_config).args(["--libs-only-L", "embree4"]).output().ok()?;
    if !output.status.success() {
        return None;
    }
    let flags = String::from_utf8_lossy(&output.stdout);
    let dirs: Vec<PathBuf> = flags
        .split_whitespace()
        .filter_map(|flag| flag.strip_prefix("-L"))
        .map(PathBuf::from)
        .collect();
    if let Some(dir) = dirs.iter().find(|d| has_embree4(d)) {
        return Some(Found {
            lib_dir: Some(dir.clone()),
            root: dir.parent().map(Path::to_path_buf),
            how: "pkg-config embree4",
        });
    }
    // No -L at all: pkg-config strips the system library folders, so the library is on the
    // linker's default path and needs no search path and no rpath. Ask for `libdir` only to
    // report it.
    let libdir = Command::new(&pkg_config)
        .args(["--variable=libdir", "embree4"])
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| PathBuf::from(String::from_utf8_lossy(&o.stdout).trim()))
        .filter(|d| !d.as_os_str().is_empty());
    match libdir {
        Some(dir) if has_embree4(&dir) && dirs.is_empty() => Some(Found {
            lib_dir: None,
            root: dir.parent().map(Path::to_path_buf),
            how: "pkg-config embree4 (system library path)",
        }),
        Some(dir) if has_embree4(&dir) => Some(Found {
            lib_dir: Some(dir.clone()),
            root: dir.parent().map(Path::to_path_buf),
            how: "pkg-config embree4 (libdir)",
        }),
        _ => None,
    }
}

fn cfg_target_is_windows() -> bool {
    env::var("CARGO_CFG_TARGET_OS").is_ok_and(|os| os == "windows")
}

/// File names that `-l embree4` resolves to on the target.
fn library_file_names() -> Vec<&'static str> {
    match env::var("CARGO_CFG_TARGET_OS").as_deref() {
        Ok("windows") => vec!["embree4.lib"],
        Ok("macos") | Ok("ios") => vec!["libembree4.dylib"],
        _ => vec!["libembree4.so"],
    }
}

fn has_embree4(dir: &Path) -> bool {
    library_file_names().iter().any(|name| dir.join(name).exists())
}

fn path_str(path: &Path) -> String {
    path.to_string_lossy().into_owned()
}

fn display_dir(found: &Found) -> String {
    match &found.lib_dir {
        Some(dir) => dir.display().to_string(),
        None => "the linker's default path".to_string(),
    }
}
