//! The project's own binding to Embree 4.4: devices, triangle-mesh scenes, and the ray queries
//! the reference casts (`rtcIntersect1/4/8/16`, `rtcOccluded1/4/8/16`), with per-geometry
//! filter callbacks for alpha-tested surfaces.
//!
//! # Why not `embree4-rs`
//!
//! The published `embree4-rs` / `embree4-sys` crates bundle the Embree **4.2** headers. From 4.3
//! on (and in the official 4.4 build the project links), `RTCHit` carries `instPrimID` after
//! `instID`: `RTCRayHit` grew from 80 to 96 bytes and `RTCRayHitN` by 4 × N bytes. Linked
//! against 4.4, every 4.2-layout `intersect` call writes past the caller's struct (memory
//! corruption, seen as a panic with packets). Those crates also lack packets, occlusion queries
//! and filter callbacks, and their `Device::try_new` hands Embree a string without its NUL. So
//! the FFI is written by hand here ([`sys`]) from the 4.3/4.4 headers, without bindgen (so
//! without libclang), with compile-time size checks and a test (`tests/embree_binding.rs`)
//! that no query writes a byte past its struct.
//!
//! # Linking, and what dependents must add
//!
//! `reference/build.rs` finds Embree 4 (`EMBREE_DIR`, then `pkg-config embree4`, then the
//! `.deps/embree4/lib` that `scripts/setup` fills) and gives this crate's own binaries, tests,
//! benches and examples an rpath to it. A link argument does not propagate to other crates: a
//! crate that depends on `reference` (e.g. `compare`, `tests`) and builds binaries or tests
//! needs its own `build.rs`:
//!
//! ```text
//! // build.rs of a crate that depends on `reference`
//! fn main() {
//!     // Published by reference's build script (`links = "embree4"`): the folder that holds
//!     // libembree4.so, or "" when it is on the linker's default path.
//!     if let Ok(dir) = std::env::var("DEP_EMBREE4_LIBDIR") {
//!         if !dir.is_empty() {
//!             println!("cargo:rustc-link-arg=-Wl,-rpath,{dir}");
//!         }
//!     }
//! }
//! ```
//!
//! `DEP_EMBREE4_*` reaches direct dependents only; `DEP_EMBREE4_ROOT` holds the install prefix.
//!
//! # Threads
//!
//! [`Device`] and a committed [`Scene`] are `Send + Sync`: Embree allows any number of threads
//! to query a committed scene at once. A [`SceneBuilder`] is `Send` only.
//!
//! # Coherent rays
//!
//! Every query has a `_with` form taking a [`Coherence`] hint
//! (`RTC_RAY_QUERY_FLAG_COHERENT`). Results are identical; for 4×4 tiles of primary rays the
//! coherent hint made `rtcIntersect16` about three times faster here
//! (`benches/primary_rays.rs`). The plain forms are incoherent (Embree's default).
//!
//! # Alpha-tested surfaces
//!
//! [`SceneBuilder::add_triangle_mesh_with_filter`] attaches a Rust closure that Embree calls for
//! every candidate hit on that mesh, in `intersect*` and `occluded*` queries alike; returning
//! `false` lets the ray pass through (a texture hole), and traversal continues behind it. The
//! alternative, re-casting from the hit point with `tnear` just past it, also works with
//! [`SceneBuilder::add_triangle_mesh`], but costs a whole traversal per hole and can miss or
//! repeat hits at grazing angles; the filter needs no second traversal.
//!
//! # Filters with a per-query context
//!
//! A filter that needs the query's own data (the exact ray behind an f32 one, a list to record
//! candidates in) takes it as a second argument: a [`SceneBuilder<C>`] made with
//! [`SceneBuilder::with_context`] accepts
//! [`SceneBuilder::add_triangle_mesh_with_context_filter`], and the committed [`Scene<C>`] is
//! queried with a `&C` (`intersect16_in` and the other `_in` forms), which Embree hands to the
//! filters through the query's `RTCRayQueryContext`. Nothing is kept per thread.
//!
//! # Modules
//!
//! [`sys`] is the raw FFI. The safe binding is split by concept: the device (`device`), errors
//! (`error`), building and owning a scene (`scene`), filter callbacks and the query context
//! (`filter`), the queries (`query`), and the ray and hit records (`ray`).

#![deny(missing_docs)]
#![deny(unsafe_op_in_unsafe_fn)]

pub mod sys;

mod device;
mod error;
mod filter;
mod query;
mod ray;
mod scene;

pub use device::Device;
pub use error::Error;
pub use filter::FilterHit;
pub use query::Coherence;
pub use ray::{Hit, Ray, Ray16, Ray4, Ray8, RayHit, RayHit16, RayHit4, RayHit8};
pub use scene::{Bounds, Scene, SceneBuilder};

/// Geometry id returned by [`SceneBuilder::add_triangle_mesh`], reported in [`Hit::geom_id`].
pub type GeometryId = u32;

/// `geomID` of a ray that hit nothing (`RTC_INVALID_GEOMETRY_ID`).
pub const INVALID_GEOMETRY_ID: u32 = sys::RTC_INVALID_GEOMETRY_ID;
