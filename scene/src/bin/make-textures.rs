//! Writes the project's procedural textures (default: `assets/textures/` of the workspace).

fn main() {
    let dir = std::env::args_os()
        .nth(1)
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|| std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/textures"));
    match scene::procedural::write_all(&dir) {
        Ok(paths) => {
            for p in paths {
                println!("wrote {}", p.display());
            }
        }
        Err(e) => {
            eprintln!("make-textures: cannot write into {}: {e}", dir.display());
            std::process::exit(2);
        }
    }
}
