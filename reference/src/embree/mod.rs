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
//! (`benches/primary_rays.rs`). The plain forms pass no arguments (Embree's defaults,
//! incoherent).
//!
//! # Alpha-tested surfaces
//!
//! [`SceneBuilder::add_triangle_mesh_with_filter`] attaches a Rust closure that Embree calls for
//! every candidate hit on that mesh, in `intersect*` and `occluded*` queries alike; returning
//! `false` lets the ray pass through (a texture hole), and traversal continues behind it. The
//! alternative, re-casting from the hit point with `tnear` just past it, also works with
//! [`SceneBuilder::add_triangle_mesh`], but costs a whole traversal per hole and can miss or
//! repeat hits at grazing angles; the filter needs no second traversal.

#![deny(missing_docs)]
#![deny(unsafe_op_in_unsafe_fn)]

pub mod sys;

use std::ffi::{c_int, c_void, CStr, CString};
use std::fmt;
use std::ptr::{self, NonNull};

/// Geometry id returned by [`SceneBuilder::add_triangle_mesh`], reported in [`Hit::geom_id`].
pub type GeometryId = u32;

/// `geomID` of a ray that hit nothing (`RTC_INVALID_GEOMETRY_ID`).
pub const INVALID_GEOMETRY_ID: u32 = sys::RTC_INVALID_GEOMETRY_ID;

/// What went wrong: an error Embree reported (one variant per `RTCError` code, with the call
/// and Embree's message), or input rejected before Embree saw it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// `RTC_ERROR_UNKNOWN`.
    #[error("Embree: unknown error in {call}{}", fmt_message(.message))]
    Unknown {
        /// The Embree function that failed.
        call: &'static str,
        /// Embree's message (`rtcGetDeviceLastErrorMessage`), possibly empty.
        message: String,
    },
    /// `RTC_ERROR_INVALID_ARGUMENT`.
    #[error("Embree: invalid argument to {call}{}", fmt_message(.message))]
    InvalidArgument {
        /// The Embree function that failed.
        call: &'static str,
        /// Embree's message, possibly empty.
        message: String,
    },
    /// `RTC_ERROR_INVALID_OPERATION`.
    #[error("Embree: invalid operation in {call}{}", fmt_message(.message))]
    InvalidOperation {
        /// The Embree function that failed.
        call: &'static str,
        /// Embree's message, possibly empty.
        message: String,
    },
    /// `RTC_ERROR_OUT_OF_MEMORY`.
    #[error("Embree: out of memory in {call}{}", fmt_message(.message))]
    OutOfMemory {
        /// The Embree function that failed.
        call: &'static str,
        /// Embree's message, possibly empty.
        message: String,
    },
    /// `RTC_ERROR_UNSUPPORTED_CPU`: the CPU lacks the lowest ISA Embree was built for.
    #[error("Embree: unsupported CPU in {call}{}", fmt_message(.message))]
    UnsupportedCpu {
        /// The Embree function that failed.
        call: &'static str,
        /// Embree's message, possibly empty.
        message: String,
    },
    /// `RTC_ERROR_CANCELLED`: a memory or progress monitor cancelled the operation.
    #[error("Embree: {call} was cancelled{}", fmt_message(.message))]
    Cancelled {
        /// The Embree function that failed.
        call: &'static str,
        /// Embree's message, possibly empty.
        message: String,
    },
    /// `RTC_ERROR_LEVEL_ZERO_RAYTRACING_SUPPORT_MISSING` (SYCL devices only).
    #[error("Embree: Level Zero ray tracing support missing in {call}{}", fmt_message(.message))]
    LevelZeroRaytracingSupportMissing {
        /// The Embree function that failed.
        call: &'static str,
        /// Embree's message, possibly empty.
        message: String,
    },
    /// An error code this binding does not know (a newer Embree).
    #[error("Embree: error code {code} in {call}{}", fmt_message(.message))]
    UnrecognizedCode {
        /// The raw `RTCError` value.
        code: u32,
        /// The Embree function that failed.
        call: &'static str,
        /// Embree's message, possibly empty.
        message: String,
    },
    /// The device configuration string holds a NUL byte (Embree would see it cut short).
    #[error("Embree device configuration {config:?} holds a NUL byte at {position}")]
    ConfigContainsNul {
        /// The configuration as given.
        config: String,
        /// Byte offset of the NUL.
        position: usize,
    },
    /// A mesh without vertices or without triangles.
    #[error("triangle mesh is empty: {vertices} vertices, {triangles} triangles")]
    EmptyMesh {
        /// Number of vertices given.
        vertices: usize,
        /// Number of triangles given.
        triangles: usize,
    },
    /// A mesh with more vertices or triangles than Embree's 32-bit ids can name.
    #[error("triangle mesh too large: {vertices} vertices, {triangles} triangles (max {})", u32::MAX)]
    MeshTooLarge {
        /// Number of vertices given.
        vertices: usize,
        /// Number of triangles given.
        triangles: usize,
    },
    /// A triangle names a vertex that does not exist.
    #[error("triangle {triangle} corner {corner} has index {index}, but the mesh has {vertex_count} vertices")]
    IndexOutOfRange {
        /// The triangle's position in the index slice.
        triangle: usize,
        /// Which of its three indices (0, 1, 2).
        corner: usize,
        /// The offending index.
        index: u32,
        /// Number of vertices in the mesh.
        vertex_count: usize,
    },
    /// A vertex with a NaN or infinite coordinate (Embree requires finite positions).
    #[error("vertex {vertex} is not finite: {position:?}")]
    NonFiniteVertex {
        /// The vertex's position in the position slice.
        vertex: usize,
        /// Its coordinates.
        position: [f32; 3],
    },
}

fn fmt_message(message: &str) -> String {
    if message.is_empty() {
        String::new()
    } else {
        format!(": {message}")
    }
}

impl Error {
    /// Builds the variant for an Embree error `code` raised by `call`.
    pub fn from_code(code: sys::RTCError, call: &'static str, message: String) -> Self {
        match code {
            sys::RTCError::INVALID_ARGUMENT => Error::InvalidArgument { call, message },
            sys::RTCError::INVALID_OPERATION => Error::InvalidOperation { call, message },
            sys::RTCError::OUT_OF_MEMORY => Error::OutOfMemory { call, message },
            sys::RTCError::UNSUPPORTED_CPU => Error::UnsupportedCpu { call, message },
            sys::RTCError::CANCELLED => Error::Cancelled { call, message },
            sys::RTCError::LEVEL_ZERO_RAYTRACING_SUPPORT_MISSING => {
                Error::LevelZeroRaytracingSupportMissing { call, message }
            }
            sys::RTCError::UNKNOWN => Error::Unknown { call, message },
            other => Error::UnrecognizedCode { code: other.0, call, message },
        }
    }

    /// The Embree error code, for errors Embree reported; `None` for rejected input.
    pub fn code(&self) -> Option<sys::RTCError> {
        Some(match self {
            Error::Unknown { .. } => sys::RTCError::UNKNOWN,
            Error::InvalidArgument { .. } => sys::RTCError::INVALID_ARGUMENT,
            Error::InvalidOperation { .. } => sys::RTCError::INVALID_OPERATION,
            Error::OutOfMemory { .. } => sys::RTCError::OUT_OF_MEMORY,
            Error::UnsupportedCpu { .. } => sys::RTCError::UNSUPPORTED_CPU,
            Error::Cancelled { .. } => sys::RTCError::CANCELLED,
            Error::LevelZeroRaytracingSupportMissing { .. } => {
                sys::RTCError::LEVEL_ZERO_RAYTRACING_SUPPORT_MISSING
            }
            Error::UnrecognizedCode { code, .. } => sys::RTCError(*code),
            Error::ConfigContainsNul { .. }
            | Error::EmptyMesh { .. }
            | Error::MeshTooLarge { .. }
            | Error::IndexOutOfRange { .. }
            | Error::NonFiniteVertex { .. } => return None,
        })
    }
}

/// Reads and clears this thread's pending Embree error for `device` (NULL: the device-creation
/// error), naming `call` in the result.
fn take_error(device: sys::RTCDevice, call: &'static str) -> Result<(), Error> {
    // SAFETY: `device` is NULL or a live device handle (every caller holds a `Device`); both
    // functions only read this thread's error slot for it.
    let code = unsafe { sys::rtcGetDeviceError(device) };
    if code == sys::RTCError::NONE {
        return Ok(());
    }
    // SAFETY: as above; the returned pointer is NULL or a NUL-terminated string owned by
    // Embree, valid until the next error on this thread, and copied out at once.
    let message = unsafe {
        let text = sys::rtcGetDeviceLastErrorMessage(device);
        if text.is_null() {
            String::new()
        } else {
            CStr::from_ptr(text).to_string_lossy().into_owned()
        }
    };
    Err(Error::from_code(code, call, message))
}

/// Like [`take_error`], for a call that returned NULL: an error even when Embree set no code.
fn null_result_error(device: sys::RTCDevice, call: &'static str) -> Error {
    match take_error(device, call) {
        Err(error) => error,
        Ok(()) => Error::Unknown { call, message: "returned NULL without an error code".into() },
    }
}

/// An Embree device: owns Embree's configuration, thread pool and memory. Cloning retains the
/// same device; the last clone (and the last [`Scene`] made from it) releases it.
pub struct Device {
    raw: NonNull<sys::RTCDeviceTy>,
}

// SAFETY: an RTCDevice is reference counted atomically by Embree and may be used and released
// from any thread. Through `&Device` this binding only creates new objects (rtcNewScene,
// rtcNewGeometry, which Embree allows concurrently), reads properties, and reads the calling
// thread's own error slot (Embree keeps error codes per thread and device).
unsafe impl Send for Device {}
// SAFETY: see `Send`: no method mutates shared device state without Embree's own locking.
unsafe impl Sync for Device {}

impl Device {
    /// A device with Embree's default configuration.
    pub fn new() -> Result<Self, Error> {
        Self::with_config("")
    }

    /// A device with an Embree configuration string, e.g. `"threads=2,verbose=0"` (see
    /// Embree's `rtcNewDevice`). The string is passed NUL-terminated; an interior NUL is an
    /// error instead of a silently truncated configuration.
    pub fn with_config(config: &str) -> Result<Self, Error> {
        let c_config = CString::new(config).map_err(|e| Error::ConfigContainsNul {
            config: config.to_owned(),
            position: e.nul_position(),
        })?;
        // SAFETY: `c_config` is a valid NUL-terminated string that outlives the call; Embree
        // copies what it needs.
        let raw = unsafe { sys::rtcNewDevice(c_config.as_ptr()) };
        match NonNull::new(raw) {
            Some(raw) => {
                let device = Device { raw };
                // A device may be created while a configuration warning/error is recorded.
                take_error(device.as_raw(), "rtcNewDevice")?;
                Ok(device)
            }
            None => Err(null_result_error(ptr::null_mut(), "rtcNewDevice")),
        }
    }

    /// The raw handle, for calls this module does not wrap. It stays owned by `self`.
    pub fn as_raw(&self) -> sys::RTCDevice {
        self.raw.as_ptr()
    }

    /// Reads a device property (`rtcGetDeviceProperty`).
    pub fn property(&self, property: sys::RTCDeviceProperty) -> isize {
        // SAFETY: the handle is live; an unknown property only sets an error code, which is
        // cleared here so it cannot be blamed on a later call.
        let value = unsafe { sys::rtcGetDeviceProperty(self.as_raw(), property) };
        let _ = take_error(self.as_raw(), "rtcGetDeviceProperty");
        value
    }

    /// The linked Embree's version as (major, minor, patch).
    pub fn version(&self) -> (u32, u32, u32) {
        let part = |p| u32::try_from(self.property(p)).unwrap_or(0);
        (
            part(sys::RTCDeviceProperty::VERSION_MAJOR),
            part(sys::RTCDeviceProperty::VERSION_MINOR),
            part(sys::RTCDeviceProperty::VERSION_PATCH),
        )
    }

    /// Whether this Embree build calls geometry filter functions (needed by
    /// [`SceneBuilder::add_triangle_mesh_with_filter`]).
    pub fn supports_filter_functions(&self) -> bool {
        self.property(sys::RTCDeviceProperty::FILTER_FUNCTION_SUPPORTED) != 0
    }
}

impl Clone for Device {
    fn clone(&self) -> Self {
        // SAFETY: the handle is live; retaining adds the reference the clone's Drop releases.
        unsafe { sys::rtcRetainDevice(self.as_raw()) };
        Device { raw: self.raw }
    }
}

impl Drop for Device {
    fn drop(&mut self) {
        // SAFETY: releases the one reference this value owns; no borrow of it outlives self.
        unsafe { sys::rtcReleaseDevice(self.as_raw()) };
    }
}

impl fmt::Debug for Device {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Device").field("raw", &self.raw).finish()
    }
}

/// BVH build quality (`RTCBuildQuality`): a trade between build time and ray speed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum BuildQuality {
    /// Fastest build, slower rays.
    Low,
    /// Embree's default.
    #[default]
    Medium,
    /// Spatial-split BVH: slowest build, fastest rays. Filters may then see a hit twice.
    High,
}

impl BuildQuality {
    fn raw(self) -> sys::RTCBuildQuality {
        match self {
            BuildQuality::Low => sys::RTCBuildQuality::LOW,
            BuildQuality::Medium => sys::RTCBuildQuality::MEDIUM,
            BuildQuality::High => sys::RTCBuildQuality::HIGH,
        }
    }
}

/// A candidate hit handed to a mesh's filter (see
/// [`SceneBuilder::add_triangle_mesh_with_filter`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FilterHit {
    /// Ray origin.
    pub origin: [f32; 3],
    /// Ray direction (as given, not normalized).
    pub direction: [f32; 3],
    /// Distance of the candidate along the ray, in units of `direction`.
    pub t: f32,
    /// Barycentric weight of the triangle's second vertex.
    pub u: f32,
    /// Barycentric weight of the triangle's third vertex.
    pub v: f32,
    /// Triangle index within the mesh.
    pub prim_id: u32,
    /// The mesh.
    pub geom_id: GeometryId,
    /// Unnormalized geometric normal, `(p1 - p0) × (p2 - p0)`.
    pub normal: [f32; 3],
    /// The ray's `id` field.
    pub ray_id: u32,
}

/// Boxed filter: `true` accepts the candidate hit, `false` lets the ray pass through it.
type FilterFn = dyn Fn(&FilterHit) -> bool + Send + Sync + 'static;

/// The filter callback Embree calls for candidate hits of filtered meshes, for ray packets of
/// any size `N` (1 for single rays). It reads each active lane from the SoA packets, asks the
/// Rust closure, and clears the lane's valid flag to reject the hit.
///
/// A panic in the closure cannot unwind through Embree: it aborts the process (a panic in an
/// `extern "C"` function always does).
unsafe extern "C" fn filter_trampoline(args: *const sys::RTCFilterFunctionNArguments) {
    // SAFETY: Embree passes a valid argument struct for the duration of the call.
    let args = unsafe { &*args };
    // SAFETY: `geometryUserPtr` was set by `add_mesh` to a `Box<FilterFn>` stored in the
    // scene's `filters`, which outlive the scene handle (released first in `SceneHandle::drop`),
    // so the closure is alive whenever Embree can call this. It is shared (`Sync`) and only
    // called through `&`.
    let filter = unsafe { &*(args.geometryUserPtr as *const Box<FilterFn>) };
    let n = args.N as usize;
    let ray = args.ray as *const f32;
    let ray_u = args.ray as *const u32;
    let hit = args.hit as *const f32;
    let hit_u = args.hit as *const u32;
    for lane in 0..n {
        // SAFETY: `valid` has N lanes; lane < N.
        let valid = unsafe { args.valid.add(lane) };
        // SAFETY: as above.
        if unsafe { *valid } != -1 {
            continue;
        }
        // SAFETY: `ray` and `hit` point to N-lane SoA packets (rtcore_ray.h `RTCRayN_*`,
        // `RTCHitN_*`): 12 ray words and 9 hit words per lane, indices below those bounds.
        let candidate = unsafe {
            let rf = |field| *ray.add(sys::rayn_index(field, n, lane));
            let hf = |field| *hit.add(sys::hitn_index(field, n, lane));
            FilterHit {
                origin: [rf(0), rf(1), rf(2)],
                direction: [rf(4), rf(5), rf(6)],
                t: rf(8),
                u: hf(3),
                v: hf(4),
                prim_id: *hit_u.add(sys::hitn_index(5, n, lane)),
                geom_id: *hit_u.add(sys::hitn_index(6, n, lane)),
                normal: [hf(0), hf(1), hf(2)],
                ray_id: *ray_u.add(sys::rayn_index(10, n, lane)),
            }
        };
        if !filter(&candidate) {
            // SAFETY: writing 0 to an active lane is how a filter rejects a hit.
            unsafe { *valid = 0 };
        }
    }
}

/// Owns an RTCScene handle, the device it came from, and the filter closures its geometries
/// point to; dropping it releases the scene before the closures are freed.
struct SceneHandle {
    raw: NonNull<sys::RTCSceneTy>,
    device: Device,
    // Double box on purpose: Embree's user pointer must be thin and stable, and the inner
    // `Box<dyn Fn>` is a fat pointer; the outer box gives it a fixed heap address.
    #[allow(clippy::vec_box)]
    filters: Vec<Box<Box<FilterFn>>>,
}

impl Drop for SceneHandle {
    fn drop(&mut self) {
        // SAFETY: releases the one reference this value owns. The scene holds the only
        // references to its geometries, so after this no filter can run, and the fields
        // (device, then filters) are dropped afterwards.
        unsafe { sys::rtcReleaseScene(self.raw.as_ptr()) };
    }
}

/// Releases a geometry handle on every exit path of `add_mesh`.
struct GeometryGuard(NonNull<sys::RTCGeometryTy>);

impl Drop for GeometryGuard {
    fn drop(&mut self) {
        // SAFETY: releases the reference `rtcNewGeometry` returned; once attached, the scene
        // holds its own.
        unsafe { sys::rtcReleaseGeometry(self.0.as_ptr()) };
    }
}

/// A scene being assembled: add meshes, set options, then [`commit`](SceneBuilder::commit).
pub struct SceneBuilder {
    inner: SceneHandle,
    meshes: u32,
}

// SAFETY: the scene handle is only touched through `&mut self` (Embree objects may move
// between threads; they just must not be used from two threads at once while being built);
// the filters are `Send + Sync`.
unsafe impl Send for SceneBuilder {}

impl SceneBuilder {
    /// An empty scene on `device`.
    pub fn new(device: &Device) -> Result<Self, Error> {
        // SAFETY: the device handle is live.
        let raw = unsafe { sys::rtcNewScene(device.as_raw()) };
        let raw = NonNull::new(raw).ok_or_else(|| null_result_error(device.as_raw(), "rtcNewScene"))?;
        let builder = SceneBuilder {
            inner: SceneHandle { raw, device: device.clone(), filters: Vec::new() },
            meshes: 0,
        };
        take_error(device.as_raw(), "rtcNewScene")?;
        Ok(builder)
    }

    /// Sets the BVH build quality of the scene.
    pub fn set_build_quality(&mut self, quality: BuildQuality) -> Result<&mut Self, Error> {
        // SAFETY: the scene handle is live and not yet committed.
        unsafe { sys::rtcSetSceneBuildQuality(self.inner.raw.as_ptr(), quality.raw()) };
        take_error(self.inner.device.as_raw(), "rtcSetSceneBuildQuality")?;
        Ok(self)
    }

    /// Asks for `RTC_SCENE_FLAG_ROBUST`: no optimizations that trade accuracy for speed
    /// (watertight edges at some cost in speed).
    pub fn set_robust(&mut self, robust: bool) -> Result<&mut Self, Error> {
        let raw = self.inner.raw.as_ptr();
        // SAFETY: the scene handle is live and not yet committed.
        unsafe {
            let flags = sys::rtcGetSceneFlags(raw);
            let flags = if robust {
                flags | sys::RTCSceneFlags::ROBUST
            } else {
                sys::RTCSceneFlags(flags.0 & !sys::RTCSceneFlags::ROBUST.0)
            };
            sys::rtcSetSceneFlags(raw, flags);
        }
        take_error(self.inner.device.as_raw(), "rtcSetSceneFlags")?;
        Ok(self)
    }

    /// Adds a triangle mesh (copied into Embree) and returns its geometry id. Triangles index
    /// `positions`; they are hit from both sides. Rejects empty meshes, indices out of range
    /// and non-finite positions before calling Embree.
    pub fn add_triangle_mesh(
        &mut self,
        positions: &[[f32; 3]],
        indices: &[[u32; 3]],
    ) -> Result<GeometryId, Error> {
        self.add_mesh(positions, indices, None)
    }

    /// Like [`add_triangle_mesh`](Self::add_triangle_mesh), with a filter that Embree calls
    /// for every candidate hit on this mesh in every query (`intersect*` and `occluded*`):
    /// return `true` to accept the hit, `false` to let the ray pass through (an alpha-texture
    /// hole); traversal then continues behind the candidate. Candidates arrive in no
    /// particular order, possibly beyond the closest hit, and (with [`BuildQuality::High`])
    /// possibly twice, so the filter must be a pure function of the candidate. It runs on the
    /// querying thread; a panic in it aborts the process.
    pub fn add_triangle_mesh_with_filter<F>(
        &mut self,
        positions: &[[f32; 3]],
        indices: &[[u32; 3]],
        filter: F,
    ) -> Result<GeometryId, Error>
    where
        F: Fn(&FilterHit) -> bool + Send + Sync + 'static,
    {
        self.add_mesh(positions, indices, Some(Box::new(Box::new(filter))))
    }

    fn add_mesh(
        &mut self,
        positions: &[[f32; 3]],
        indices: &[[u32; 3]],
        filter: Option<Box<Box<FilterFn>>>,
    ) -> Result<GeometryId, Error> {
        validate_mesh(positions, indices)?;
        let device = self.inner.device.as_raw();
        // SAFETY: the device handle is live.
        let geometry = unsafe { sys::rtcNewGeometry(device, sys::RTCGeometryType::TRIANGLE) };
        let geometry = GeometryGuard(
            NonNull::new(geometry).ok_or_else(|| null_result_error(device, "rtcNewGeometry"))?,
        );
        let g = geometry.0.as_ptr();

        // SAFETY: `g` is a live triangle geometry; Embree allocates `len` items of 12 bytes
        // (over-allocated for 16-byte loads) and returns a pointer aligned for them, or NULL.
        let vertices = unsafe {
            sys::rtcSetNewGeometryBuffer(
                g,
                sys::RTCBufferType::VERTEX,
                0,
                sys::RTCFormat::FLOAT3,
                std::mem::size_of::<[f32; 3]>(),
                positions.len(),
            )
        } as *mut [f32; 3];
        if vertices.is_null() {
            return Err(null_result_error(device, "rtcSetNewGeometryBuffer(VERTEX)"));
        }
        // SAFETY: the buffer holds `positions.len()` items of `[f32; 3]` (see above) and does
        // not overlap the caller's slice.
        unsafe { ptr::copy_nonoverlapping(positions.as_ptr(), vertices, positions.len()) };

        // SAFETY: as for the vertex buffer, with 12-byte UINT3 items.
        let triangles = unsafe {
            sys::rtcSetNewGeometryBuffer(
                g,
                sys::RTCBufferType::INDEX,
                0,
                sys::RTCFormat::UINT3,
                std::mem::size_of::<[u32; 3]>(),
                indices.len(),
            )
        } as *mut [u32; 3];
        if triangles.is_null() {
            return Err(null_result_error(device, "rtcSetNewGeometryBuffer(INDEX)"));
        }
        // SAFETY: the buffer holds `indices.len()` items of `[u32; 3]`.
        unsafe { ptr::copy_nonoverlapping(indices.as_ptr(), triangles, indices.len()) };

        if let Some(filter) = &filter {
            let user = &**filter as *const Box<FilterFn> as *mut c_void;
            // SAFETY: `user` points into a heap box that is moved into `self.inner.filters`
            // below (moving the outer Box does not move its contents) and lives until the
            // scene is released; the trampoline only reads it through `&`.
            unsafe {
                sys::rtcSetGeometryUserData(g, user);
                sys::rtcSetGeometryIntersectFilterFunction(g, Some(filter_trampoline));
                sys::rtcSetGeometryOccludedFilterFunction(g, Some(filter_trampoline));
            }
        }

        // SAFETY: the geometry is live and fully described.
        unsafe { sys::rtcCommitGeometry(g) };
        take_error(device, "rtcCommitGeometry")?;
        // SAFETY: scene and geometry are live and from the same device; attaching retains it.
        let id = unsafe { sys::rtcAttachGeometry(self.inner.raw.as_ptr(), g) };
        take_error(device, "rtcAttachGeometry")?;
        if let Some(filter) = filter {
            self.inner.filters.push(filter);
        }
        self.meshes += 1;
        drop(geometry);
        Ok(id)
    }

    /// Number of meshes added so far.
    pub fn mesh_count(&self) -> u32 {
        self.meshes
    }

    /// Builds the BVH. The returned scene can be queried from any number of threads.
    pub fn commit(self) -> Result<Scene, Error> {
        let SceneBuilder { inner, .. } = self;
        // SAFETY: the scene handle is live and owned exclusively here.
        unsafe { sys::rtcCommitScene(inner.raw.as_ptr()) };
        take_error(inner.device.as_raw(), "rtcCommitScene")?;
        Ok(Scene { inner })
    }
}

impl fmt::Debug for SceneBuilder {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("SceneBuilder").field("meshes", &self.meshes).finish_non_exhaustive()
    }
}

fn validate_mesh(positions: &[[f32; 3]], indices: &[[u32; 3]]) -> Result<(), Error> {
    let (vertices, triangles) = (positions.len(), indices.len());
    if vertices == 0 || triangles == 0 {
        return Err(Error::EmptyMesh { vertices, triangles });
    }
    if u32::try_from(vertices).is_err() || u32::try_from(triangles).is_err() {
        return Err(Error::MeshTooLarge { vertices, triangles });
    }
    if let Some(vertex) = positions.iter().position(|p| !p.iter().all(|c| c.is_finite())) {
        return Err(Error::NonFiniteVertex { vertex, position: positions[vertex] });
    }
    for (triangle, corners) in indices.iter().enumerate() {
        for (corner, &index) in corners.iter().enumerate() {
            if index as usize >= vertices {
                return Err(Error::IndexOutOfRange { triangle, corner, index, vertex_count: vertices });
            }
        }
    }
    Ok(())
}

/// Axis-aligned bounds of a committed scene.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    /// Minimum corner.
    pub lower: [f32; 3],
    /// Maximum corner.
    pub upper: [f32; 3],
}

/// A committed scene: immutable, queried from any number of threads at once.
pub struct Scene {
    inner: SceneHandle,
}

// SAFETY: a committed RTCScene may be queried concurrently from any threads (Embree's
// documented guarantee: "performing ray queries in a scene is thread-safe"); this type offers
// no way to modify it. The filter closures it owns are `Send + Sync`.
unsafe impl Send for Scene {}
// SAFETY: see `Send`.
unsafe impl Sync for Scene {}

impl fmt::Debug for Scene {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Scene").field("raw", &self.inner.raw).finish_non_exhaustive()
    }
}

/// A `valid` mask copied to the alignment Embree requires for an N-lane packet (16, 32 or 64
/// bytes), with every nonzero lane normalized to -1 (Embree only reads -1 as active).
macro_rules! aligned_mask {
    ($name:ident, $n:literal, $align:literal) => {
        #[repr(C, align($align))]
        struct $name([c_int; $n]);
        impl $name {
            #[inline]
            fn new(valid: &[i32; $n]) -> Self {
                let mut mask = [0; $n];
                for (m, &v) in mask.iter_mut().zip(valid) {
                    *m = if v != 0 { -1 } else { 0 };
                }
                Self(mask)
            }
        }
    };
}
aligned_mask!(Mask4, 4, 16);
aligned_mask!(Mask8, 8, 32);
aligned_mask!(Mask16, 16, 64);

impl Scene {
    /// The device the scene was built on.
    pub fn device(&self) -> &Device {
        &self.inner.device
    }

    /// The raw handle, for calls this module does not wrap. It stays owned by `self`, and
    /// must not be modified (it is shared between threads).
    pub fn as_raw(&self) -> sys::RTCScene {
        self.inner.raw.as_ptr()
    }

    /// Bounds of all geometry in the scene.
    pub fn bounds(&self) -> Bounds {
        let mut b = sys::RTCBounds::default();
        // SAFETY: the scene is live and committed; `b` is a valid, aligned RTCBounds.
        unsafe { sys::rtcGetSceneBounds(self.as_raw(), &mut b) };
        Bounds { lower: [b.lower_x, b.lower_y, b.lower_z], upper: [b.upper_x, b.upper_y, b.upper_z] }
    }

    /// Closest hit along one ray (`rtcIntersect1`). On a hit, `ray.ray.tfar` becomes the hit
    /// distance and `ray.hit` is filled; on a miss both stay as they were (so
    /// [`RayHit::hit`] stays `None` for a ray made by [`RayHit::new`]).
    pub fn intersect1(&self, ray: &mut RayHit) {
        self.intersect1_with(ray, Coherence::Incoherent);
    }

    /// [`intersect1`](Self::intersect1) with a coherence hint.
    pub fn intersect1_with(&self, ray: &mut RayHit, coherence: Coherence) {
        let mut args = IntersectArgs::new(coherence);
        // SAFETY: the scene is committed and live for `&self`; `ray` is an exclusive, aligned
        // 4.4-layout RTCRayHit that Embree reads and writes only within its 96 bytes; `args`
        // is NULL (Embree's defaults) or a padded argument struct that outlives the call.
        unsafe { sys::rtcIntersect1(self.as_raw(), ray, args.as_ptr()) };
    }

    /// Closest hits of a 4-ray packet (`rtcIntersect4`) for lanes whose `valid` entry is
    /// nonzero (-1 by convention); other lanes are left untouched.
    pub fn intersect4(&self, valid: &[i32; 4], rays: &mut RayHit4) {
        self.intersect4_with(valid, rays, Coherence::Incoherent);
    }

    /// [`intersect4`](Self::intersect4) with a coherence hint.
    pub fn intersect4_with(&self, valid: &[i32; 4], rays: &mut RayHit4, coherence: Coherence) {
        let mask = Mask4::new(valid);
        let mut args = IntersectArgs::new(coherence);
        // SAFETY: as in `intersect1_with`; `mask` and `rays` have the 16-byte alignment Embree
        // requires for 4-wide packets.
        unsafe { sys::rtcIntersect4(mask.0.as_ptr(), self.as_raw(), rays, args.as_ptr()) };
    }

    /// Closest hits of an 8-ray packet (`rtcIntersect8`); see [`intersect4`](Self::intersect4).
    pub fn intersect8(&self, valid: &[i32; 8], rays: &mut RayHit8) {
        self.intersect8_with(valid, rays, Coherence::Incoherent);
    }

    /// [`intersect8`](Self::intersect8) with a coherence hint.
    pub fn intersect8_with(&self, valid: &[i32; 8], rays: &mut RayHit8, coherence: Coherence) {
        let mask = Mask8::new(valid);
        let mut args = IntersectArgs::new(coherence);
        // SAFETY: as in `intersect1_with`; `mask` and `rays` are 32-byte aligned.
        unsafe { sys::rtcIntersect8(mask.0.as_ptr(), self.as_raw(), rays, args.as_ptr()) };
    }

    /// Closest hits of a 16-ray packet (`rtcIntersect16`), e.g. a 4×4 pixel tile; see
    /// [`intersect4`](Self::intersect4). For a tile of primary rays,
    /// [`intersect16_with`](Self::intersect16_with) and [`Coherence::Coherent`] is much faster.
    pub fn intersect16(&self, valid: &[i32; 16], rays: &mut RayHit16) {
        self.intersect16_with(valid, rays, Coherence::Incoherent);
    }

    /// [`intersect16`](Self::intersect16) with a coherence hint.
    pub fn intersect16_with(&self, valid: &[i32; 16], rays: &mut RayHit16, coherence: Coherence) {
        let mask = Mask16::new(valid);
        let mut args = IntersectArgs::new(coherence);
        // SAFETY: as in `intersect1_with`; `mask` and `rays` are 64-byte aligned.
        unsafe { sys::rtcIntersect16(mask.0.as_ptr(), self.as_raw(), rays, args.as_ptr()) };
    }

    /// Whether anything lies on the ray's segment (`rtcOccluded1`). When occluded, Embree sets
    /// `ray.tfar` to -inf ([`Ray::is_occluded`]); otherwise the ray is untouched.
    pub fn occluded1(&self, ray: &mut Ray) {
        self.occluded1_with(ray, Coherence::Incoherent);
    }

    /// [`occluded1`](Self::occluded1) with a coherence hint.
    pub fn occluded1_with(&self, ray: &mut Ray, coherence: Coherence) {
        let mut args = OccludedArgs::new(coherence);
        // SAFETY: the scene is committed; `ray` is an exclusive, aligned 48-byte RTCRay;
        // `args` is NULL or a padded argument struct that outlives the call.
        unsafe { sys::rtcOccluded1(self.as_raw(), ray, args.as_ptr()) };
    }

    /// Occlusion of a 4-ray packet (`rtcOccluded4`) for lanes whose `valid` entry is nonzero.
    pub fn occluded4(&self, valid: &[i32; 4], rays: &mut Ray4) {
        self.occluded4_with(valid, rays, Coherence::Incoherent);
    }

    /// [`occluded4`](Self::occluded4) with a coherence hint.
    pub fn occluded4_with(&self, valid: &[i32; 4], rays: &mut Ray4, coherence: Coherence) {
        let mask = Mask4::new(valid);
        let mut args = OccludedArgs::new(coherence);
        // SAFETY: as in `occluded1_with`; `mask` and `rays` are 16-byte aligned.
        unsafe { sys::rtcOccluded4(mask.0.as_ptr(), self.as_raw(), rays, args.as_ptr()) };
    }

    /// Occlusion of an 8-ray packet (`rtcOccluded8`).
    pub fn occluded8(&self, valid: &[i32; 8], rays: &mut Ray8) {
        self.occluded8_with(valid, rays, Coherence::Incoherent);
    }

    /// [`occluded8`](Self::occluded8) with a coherence hint.
    pub fn occluded8_with(&self, valid: &[i32; 8], rays: &mut Ray8, coherence: Coherence) {
        let mask = Mask8::new(valid);
        let mut args = OccludedArgs::new(coherence);
        // SAFETY: as in `occluded1_with`; `mask` and `rays` are 32-byte aligned.
        unsafe { sys::rtcOccluded8(mask.0.as_ptr(), self.as_raw(), rays, args.as_ptr()) };
    }

    /// Occlusion of a 16-ray packet (`rtcOccluded16`), e.g. shadow rays of a 4×4 tile.
    pub fn occluded16(&self, valid: &[i32; 16], rays: &mut Ray16) {
        self.occluded16_with(valid, rays, Coherence::Incoherent);
    }

    /// [`occluded16`](Self::occluded16) with a coherence hint.
    pub fn occluded16_with(&self, valid: &[i32; 16], rays: &mut Ray16, coherence: Coherence) {
        let mask = Mask16::new(valid);
        let mut args = OccludedArgs::new(coherence);
        // SAFETY: as in `occluded1_with`; `mask` and `rays` are 64-byte aligned.
        unsafe { sys::rtcOccluded16(mask.0.as_ptr(), self.as_raw(), rays, args.as_ptr()) };
    }
}

/// How alike the rays of a query are (`RTC_RAY_QUERY_FLAG_INCOHERENT` / `_COHERENT`). Only a
/// hint to Embree's traversal: results are the same either way.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Coherence {
    /// Rays in unrelated directions (bounces, random shadow rays): Embree's default.
    #[default]
    Incoherent,
    /// Rays from one origin through neighbouring pixels (a primary-ray tile, shadow rays to
    /// one light). Several times faster for 4×4 packets of primary rays.
    Coherent,
}

/// `RTCIntersectArguments`/`RTCOccludedArguments` as passed to a query, followed by the
/// `minWidthDistanceFactor` word that builds with `RTC_MIN_WIDTH` enabled read: set to 0.0, what
/// `rtcInitIntersectArguments` writes, so the struct is right for either build.
#[repr(C)]
struct Padded<A> {
    args: A,
    // Never read by Rust; read by Embree builds with `RTC_MIN_WIDTH`.
    #[allow(dead_code)]
    min_width_distance_factor: f32,
}

/// Query arguments for a coherence hint: NULL (Embree's defaults) for incoherent rays.
enum QueryArgs<A> {
    Default,
    Given(Padded<A>),
}

type IntersectArgs = QueryArgs<sys::RTCIntersectArguments>;
type OccludedArgs = QueryArgs<sys::RTCOccludedArguments>;

impl<A> QueryArgs<A> {
    #[inline]
    fn as_ptr(&mut self) -> *mut A {
        match self {
            QueryArgs::Default => ptr::null_mut(),
            QueryArgs::Given(padded) => &mut padded.args,
        }
    }
}

impl IntersectArgs {
    #[inline]
    fn new(coherence: Coherence) -> Self {
        match coherence {
            Coherence::Incoherent => QueryArgs::Default,
            Coherence::Coherent => QueryArgs::Given(Padded {
                args: sys::RTCIntersectArguments::with_flags(sys::RTCRayQueryFlags::COHERENT),
                min_width_distance_factor: 0.0,
            }),
        }
    }
}

impl OccludedArgs {
    #[inline]
    fn new(coherence: Coherence) -> Self {
        match coherence {
            Coherence::Incoherent => QueryArgs::Default,
            Coherence::Coherent => QueryArgs::Given(Padded {
                args: sys::RTCOccludedArguments::with_flags(sys::RTCRayQueryFlags::COHERENT),
                min_width_distance_factor: 0.0,
            }),
        }
    }
}

/// One ray with its hit record, as `rtcIntersect1` reads and writes it (4.4 layout, 96 bytes).
pub type RayHit = sys::RTCRayHit;
/// A 4-ray packet with hit records (SoA, 16-byte aligned).
pub type RayHit4 = sys::RTCRayHit4;
/// An 8-ray packet with hit records (SoA, 32-byte aligned).
pub type RayHit8 = sys::RTCRayHit8;
/// A 16-ray packet with hit records (SoA, 64-byte aligned).
pub type RayHit16 = sys::RTCRayHit16;
/// One ray for occlusion queries (48 bytes).
pub type Ray = sys::RTCRay;
/// A 4-ray occlusion packet (SoA, 16-byte aligned).
pub type Ray4 = sys::RTCRay4;
/// An 8-ray occlusion packet (SoA, 32-byte aligned).
pub type Ray8 = sys::RTCRay8;
/// A 16-ray occlusion packet (SoA, 64-byte aligned).
pub type Ray16 = sys::RTCRay16;

/// The closest hit of a ray, read back from a hit record.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hit {
    /// Distance along the ray, in units of its direction.
    pub t: f32,
    /// Barycentric weight of the triangle's second vertex.
    pub u: f32,
    /// Barycentric weight of the triangle's third vertex: the hit point is
    /// `(1 - u - v) p0 + u p1 + v p2`.
    pub v: f32,
    /// Triangle index within its mesh.
    pub prim_id: u32,
    /// The mesh.
    pub geom_id: GeometryId,
    /// Unnormalized geometric normal, `(p1 - p0) × (p2 - p0)`.
    pub normal: [f32; 3],
}

impl sys::RTCRay {
    /// A ray over the segment `[tnear, tfar]` of `origin + t * direction`, with every mask bit
    /// set, id 0, time 0.
    pub fn new(origin: [f32; 3], direction: [f32; 3], tnear: f32, tfar: f32) -> Self {
        sys::RTCRay {
            org_x: origin[0],
            org_y: origin[1],
            org_z: origin[2],
            tnear,
            dir_x: direction[0],
            dir_y: direction[1],
            dir_z: direction[2],
            time: 0.0,
            tfar,
            mask: u32::MAX,
            id: 0,
            flags: 0,
        }
    }

    /// After an occlusion query: whether something was hit (Embree sets `tfar` to -inf).
    pub fn is_occluded(&self) -> bool {
        self.tfar == f32::NEG_INFINITY
    }
}

impl sys::RTCHit {
    /// A hit record that says "nothing hit yet": all ids `RTC_INVALID_GEOMETRY_ID`.
    pub const fn none() -> Self {
        sys::RTCHit {
            Ng_x: 0.0,
            Ng_y: 0.0,
            Ng_z: 0.0,
            u: 0.0,
            v: 0.0,
            primID: INVALID_GEOMETRY_ID,
            geomID: INVALID_GEOMETRY_ID,
            instID: [INVALID_GEOMETRY_ID; sys::RTC_MAX_INSTANCE_LEVEL_COUNT],
            instPrimID: [INVALID_GEOMETRY_ID; sys::RTC_MAX_INSTANCE_LEVEL_COUNT],
        }
    }
}

impl sys::RTCRayHit {
    /// A ray from `origin` along `direction` over `[0, inf)`, with an empty hit record.
    pub fn new(origin: [f32; 3], direction: [f32; 3]) -> Self {
        Self::with_segment(origin, direction, 0.0, f32::INFINITY)
    }

    /// A ray over `[tnear, tfar]`, with an empty hit record.
    pub fn with_segment(origin: [f32; 3], direction: [f32; 3], tnear: f32, tfar: f32) -> Self {
        sys::RTCRayHit { ray: sys::RTCRay::new(origin, direction, tnear, tfar), hit: sys::RTCHit::none() }
    }

    /// The hit, if the last query found one (`geomID` is valid).
    pub fn hit(&self) -> Option<Hit> {
        if self.hit.geomID == INVALID_GEOMETRY_ID {
            return None;
        }
        Some(Hit {
            t: self.ray.tfar,
            u: self.hit.u,
            v: self.hit.v,
            prim_id: self.hit.primID,
            geom_id: self.hit.geomID,
            normal: [self.hit.Ng_x, self.hit.Ng_y, self.hit.Ng_z],
        })
    }
}

macro_rules! packet_methods {
    ($n:literal, $ray:ident, $rayhit:ident) => {
        impl sys::$ray {
            /// A packet whose lanes all hold the ray `origin (0,0,0)`, `direction (0,0,1)`,
            /// segment `[0, inf)`: fill lanes with [`set`](Self::set).
            pub fn new() -> Self {
                let ray = sys::RTCRay::new([0.0; 3], [0.0, 0.0, 1.0], 0.0, f32::INFINITY);
                Self {
                    org_x: [ray.org_x; $n],
                    org_y: [ray.org_y; $n],
                    org_z: [ray.org_z; $n],
                    tnear: [ray.tnear; $n],
                    dir_x: [ray.dir_x; $n],
                    dir_y: [ray.dir_y; $n],
                    dir_z: [ray.dir_z; $n],
                    time: [ray.time; $n],
                    tfar: [ray.tfar; $n],
                    mask: [ray.mask; $n],
                    id: [ray.id; $n],
                    flags: [ray.flags; $n],
                }
            }

            /// Sets lane `lane` to the ray over `[tnear, tfar]` of `origin + t * direction`.
            /// Panics if `lane` is not below the packet size.
            pub fn set(&mut self, lane: usize, origin: [f32; 3], direction: [f32; 3], tnear: f32, tfar: f32) {
                self.org_x[lane] = origin[0];
                self.org_y[lane] = origin[1];
                self.org_z[lane] = origin[2];
                self.tnear[lane] = tnear;
                self.dir_x[lane] = direction[0];
                self.dir_y[lane] = direction[1];
                self.dir_z[lane] = direction[2];
                self.time[lane] = 0.0;
                self.tfar[lane] = tfar;
                self.mask[lane] = u32::MAX;
                self.id[lane] = 0;
                self.flags[lane] = 0;
            }

            /// After an occlusion query: whether lane `lane` was occluded (`tfar` is -inf).
            pub fn is_occluded(&self, lane: usize) -> bool {
                self.tfar[lane] == f32::NEG_INFINITY
            }
        }

        impl Default for sys::$ray {
            fn default() -> Self {
                Self::new()
            }
        }

        impl sys::$rayhit {
            /// A packet of default rays (see the ray packet's `new`) with empty hit records.
            pub fn new() -> Self {
                let none = sys::RTCHit::none();
                Self {
                    ray: sys::$ray::new(),
                    hit: HitPacket::splat(&none),
                }
            }

            /// Sets lane `lane` to the ray over `[tnear, tfar]` and clears its hit record.
            /// Panics if `lane` is not below the packet size.
            pub fn set(&mut self, lane: usize, origin: [f32; 3], direction: [f32; 3], tnear: f32, tfar: f32) {
                self.ray.set(lane, origin, direction, tnear, tfar);
                self.hit.geomID[lane] = INVALID_GEOMETRY_ID;
                self.hit.primID[lane] = INVALID_GEOMETRY_ID;
                self.hit.instID[0][lane] = INVALID_GEOMETRY_ID;
                self.hit.instPrimID[0][lane] = INVALID_GEOMETRY_ID;
            }

            /// The hit of lane `lane`, if the last query found one.
            pub fn hit(&self, lane: usize) -> Option<Hit> {
                if self.hit.geomID[lane] == INVALID_GEOMETRY_ID {
                    return None;
                }
                Some(Hit {
                    t: self.ray.tfar[lane],
                    u: self.hit.u[lane],
                    v: self.hit.v[lane],
                    prim_id: self.hit.primID[lane],
                    geom_id: self.hit.geomID[lane],
                    normal: [self.hit.Ng_x[lane], self.hit.Ng_y[lane], self.hit.Ng_z[lane]],
                })
            }
        }

        impl Default for sys::$rayhit {
            fn default() -> Self {
                Self::new()
            }
        }
    };
}

/// Builds an SoA hit packet with every lane equal to one hit.
trait HitPacket {
    fn splat(hit: &sys::RTCHit) -> Self;
}

macro_rules! hit_packet {
    ($n:literal, $hit:ident) => {
        impl HitPacket for sys::$hit {
            fn splat(h: &sys::RTCHit) -> Self {
                Self {
                    Ng_x: [h.Ng_x; $n],
                    Ng_y: [h.Ng_y; $n],
                    Ng_z: [h.Ng_z; $n],
                    u: [h.u; $n],
                    v: [h.v; $n],
                    primID: [h.primID; $n],
                    geomID: [h.geomID; $n],
                    instID: [[h.instID[0]; $n]; sys::RTC_MAX_INSTANCE_LEVEL_COUNT],
                    instPrimID: [[h.instPrimID[0]; $n]; sys::RTC_MAX_INSTANCE_LEVEL_COUNT],
                }
            }
        }
    };
}

hit_packet!(4, RTCHit4);
hit_packet!(8, RTCHit8);
hit_packet!(16, RTCHit16);
packet_methods!(4, RTCRay4, RTCRayHit4);
packet_methods!(8, RTCRay8, RTCRayHit8);
packet_methods!(16, RTCRay16, RTCRayHit16);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn error_from_code_maps_every_rtc_error() {
        let cases = [
            (sys::RTCError::UNKNOWN, "unknown error"),
            (sys::RTCError::INVALID_ARGUMENT, "invalid argument"),
            (sys::RTCError::INVALID_OPERATION, "invalid operation"),
            (sys::RTCError::OUT_OF_MEMORY, "out of memory"),
            (sys::RTCError::UNSUPPORTED_CPU, "unsupported CPU"),
            (sys::RTCError::CANCELLED, "cancelled"),
            (sys::RTCError::LEVEL_ZERO_RAYTRACING_SUPPORT_MISSING, "Level Zero"),
            (sys::RTCError(99), "error code 99"),
        ];
        for (code, words) in cases {
            let error = Error::from_code(code, "rtcTest", "details".into());
            assert_eq!(error.code(), Some(code), "{error}");
            let text = error.to_string();
            assert!(text.contains(words) && text.contains("rtcTest") && text.ends_with(": details"), "{text}");
        }
    }

    #[test]
    fn aligned_mask_normalizes_nonzero_lanes_to_minus_one() {
        let mask = Mask16::new(&[1, 0, -1, 7, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, i32::MIN]);
        assert_eq!(&mask.0[..4], &[-1, 0, -1, -1]);
        assert_eq!(mask.0[15], -1);
        assert_eq!(std::mem::align_of::<Mask16>(), 64);
        assert_eq!(std::mem::align_of::<Mask8>(), 32);
        assert_eq!(std::mem::align_of::<Mask4>(), 16);
    }
}
