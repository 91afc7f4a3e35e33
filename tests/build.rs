//! Gives this crate's binaries and tests the run-time path of Embree 4, which the `reference`
//! crate found (its build script publishes the directory through `links = "embree4"`).
fn main() {
    println!("cargo::rerun-if-env-changed=DEP_EMBREE4_LIBDIR");
    if let Ok(dir) = std::env::var("DEP_EMBREE4_LIBDIR") {
        if !dir.is_empty() {
            println!("cargo::rustc-link-arg=-Wl,-rpath,{dir}");
        }
    }
}
