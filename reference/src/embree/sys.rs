//! Raw declarations for the part of the Embree 4.4 C API that the reference uses, written by hand
//! from the 4.3/4.4 headers (`rtcore_common.h`, `rtcore_device.h`, `rtcore_buffer.h`,
//! `rtcore_geometry.h`, `rtcore_scene.h`, `rtcore_ray.h`).
//!
//! Layouts follow the official Embree 4.4 build, whose `rtcore_config.h` has
//! `RTC_MAX_INSTANCE_LEVEL_COUNT 1`, `RTC_GEOMETRY_INSTANCE_ARRAY` defined (so every hit carries
//! `instPrimID` after `instID`) and `RTC_MIN_WIDTH 0`. The size and alignment of every struct
//! is checked at compile time below, and `tests/embree_binding.rs` checks each field offset and
//! that no query writes past its struct.
//!
//! C enums are `#[repr(transparent)]` newtypes over their `unsigned int` storage with associated
//! constants, so a value Embree returns that this file does not name is still a valid Rust value.
//!
//! Everything here is `unsafe` to call; the safe wrappers are in the parent module.

#![allow(non_camel_case_types, non_snake_case)]

use std::ffi::{c_char, c_int, c_uint, c_void};
use std::marker::{PhantomData, PhantomPinned};
use std::mem::{align_of, size_of};

/// `RTC_MAX_INSTANCE_LEVEL_COUNT` of the official Embree 4.4 build.
pub const RTC_MAX_INSTANCE_LEVEL_COUNT: usize = 1;

/// `RTC_INVALID_GEOMETRY_ID`: `geomID` of a ray that hit nothing, `instID` outside instances.
pub const RTC_INVALID_GEOMETRY_ID: c_uint = c_uint::MAX;

macro_rules! opaque {
    ($(#[$doc:meta])* $name:ident) => {
        $(#[$doc])*
        #[repr(C)]
        pub struct $name {
            _data: [u8; 0],
            _marker: PhantomData<(*mut u8, PhantomPinned)>,
        }
    };
}

opaque!(
    /// Opaque target of [`RTCDevice`].
    RTCDeviceTy
);
opaque!(
    /// Opaque target of [`RTCScene`].
    RTCSceneTy
);
opaque!(
    /// Opaque target of [`RTCGeometry`].
    RTCGeometryTy
);
opaque!(
    /// A ray packet of run-time size N in SoA layout (`struct RTCRayN`); see [`rayn_index`].
    RTCRayN
);
opaque!(
    /// A hit packet of run-time size N in SoA layout (`struct RTCHitN`); see [`hitn_index`].
    RTCHitN
);
opaque!(
    /// Arguments of a user-geometry intersect callback; not used by the reference.
    RTCIntersectFunctionNArguments
);
opaque!(
    /// Arguments of a user-geometry occlusion callback; not used by the reference.
    RTCOccludedFunctionNArguments
);

/// Embree device handle (`RTCDevice`), reference counted by Embree.
pub type RTCDevice = *mut RTCDeviceTy;
/// Embree scene handle (`RTCScene`), reference counted by Embree.
pub type RTCScene = *mut RTCSceneTy;
/// Embree geometry handle (`RTCGeometry`), reference counted by Embree.
pub type RTCGeometry = *mut RTCGeometryTy;

macro_rules! c_enum {
    ($(#[$doc:meta])* $name:ident { $($(#[$vdoc:meta])* $variant:ident = $value:expr,)* }) => {
        $(#[$doc])*
        #[repr(transparent)]
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        pub struct $name(pub c_uint);
        impl $name {
            $($(#[$vdoc])* pub const $variant: Self = Self($value);)*
        }
    };
}

c_enum!(
    /// `enum RTCError` (rtcore_device.h).
    RTCError {
        /// No error occurred.
        NONE = 0,
        /// An unknown error occurred.
        UNKNOWN = 1,
        /// An invalid argument was specified.
        INVALID_ARGUMENT = 2,
        /// The operation is not allowed for the specified object.
        INVALID_OPERATION = 3,
        /// There is not enough memory left to complete the operation.
        OUT_OF_MEMORY = 4,
        /// The CPU is not supported as it does not support the lowest ISA Embree is compiled for.
        UNSUPPORTED_CPU = 5,
        /// The operation got cancelled by a memory monitor or progress monitor callback.
        CANCELLED = 6,
        /// The device lacks Level Zero ray tracing support (SYCL devices only).
        LEVEL_ZERO_RAYTRACING_SUPPORT_MISSING = 7,
    }
);

c_enum!(
    /// `enum RTCDeviceProperty` (rtcore_device.h), the subset the reference reads.
    RTCDeviceProperty {
        /// Version as one number, e.g. 40400 for 4.4.0.
        VERSION = 0,
        /// Major version.
        VERSION_MAJOR = 1,
        /// Minor version.
        VERSION_MINOR = 2,
        /// Patch version.
        VERSION_PATCH = 3,
        /// Whether `rtcIntersect4`/`rtcOccluded4` run natively (not emulated with single rays).
        NATIVE_RAY4_SUPPORTED = 32,
        /// Whether `rtcIntersect8`/`rtcOccluded8` run natively.
        NATIVE_RAY8_SUPPORTED = 33,
        /// Whether `rtcIntersect16`/`rtcOccluded16` run natively.
        NATIVE_RAY16_SUPPORTED = 34,
        /// Whether ray masks are supported.
        RAY_MASK_SUPPORTED = 64,
        /// Whether back-face culling is compiled in (then back faces are never hit).
        BACKFACE_CULLING_ENABLED = 65,
        /// Whether filter functions are supported.
        FILTER_FUNCTION_SUPPORTED = 66,
        /// Whether invalid rays are ignored.
        IGNORE_INVALID_RAYS_ENABLED = 67,
        /// Whether triangle geometry is supported.
        TRIANGLE_GEOMETRY_SUPPORTED = 96,
        /// The tasking system: 0 internal, 1 TBB, 2 PPL.
        TASKING_SYSTEM = 128,
    }
);

c_enum!(
    /// `enum RTCFormat` (rtcore_common.h), the subset the reference uses.
    RTCFormat {
        /// No format.
        UNDEFINED = 0,
        /// Three 32-bit unsigned integers (triangle indices).
        UINT3 = 0x5003,
        /// Three 32-bit floats (vertex positions).
        FLOAT3 = 0x9003,
        /// Four 32-bit floats.
        FLOAT4 = 0x9004,
    }
);

c_enum!(
    /// `enum RTCGeometryType` (rtcore_geometry.h), the subset the reference uses.
    RTCGeometryType {
        /// Triangle mesh.
        TRIANGLE = 0,
        /// Quad mesh.
        QUAD = 1,
        /// User-defined geometry.
        USER = 120,
        /// Scene instance.
        INSTANCE = 121,
        /// Array of scene instances (4.3+).
        INSTANCE_ARRAY = 122,
    }
);

c_enum!(
    /// `enum RTCBufferType` (rtcore_buffer.h), the subset the reference uses.
    RTCBufferType {
        /// Index buffer.
        INDEX = 0,
        /// Vertex buffer.
        VERTEX = 1,
        /// Vertex attribute buffer.
        VERTEX_ATTRIBUTE = 2,
        /// Normal buffer.
        NORMAL = 3,
    }
);

c_enum!(
    /// `enum RTCRayQueryFlags` (rtcore_common.h).
    RTCRayQueryFlags {
        /// No flags: incoherent rays.
        NONE = 0,
        /// Optimize for coherent rays (e.g. primary rays of a tile).
        COHERENT = 1 << 16,
    }
);

impl RTCRayQueryFlags {
    /// Optimize for incoherent rays (the default, value 0).
    pub const INCOHERENT: Self = Self(0);
}

c_enum!(
    /// `enum RTCFeatureFlags` (rtcore_common.h), the values the reference needs.
    RTCFeatureFlags {
        /// No feature.
        NONE = 0,
        /// Triangles.
        TRIANGLE = 1 << 1,
        /// Filter functions set through the query arguments.
        FILTER_FUNCTION_IN_ARGUMENTS = 1 << 24,
        /// Filter functions set on the geometry.
        FILTER_FUNCTION_IN_GEOMETRY = 1 << 25,
        /// Every feature (the default).
        ALL = 0xffff_ffff,
    }
);

/// `RTCFilterFunctionN`: filter callback, invoked for every candidate hit.
pub type RTCFilterFunctionN = Option<unsafe extern "C" fn(args: *const RTCFilterFunctionNArguments)>;
/// `RTCIntersectFunctionN`: user-geometry intersect callback (unused by the reference).
pub type RTCIntersectFunctionN =
    Option<unsafe extern "C" fn(args: *const RTCIntersectFunctionNArguments)>;
/// `RTCOccludedFunctionN`: user-geometry occlusion callback (unused by the reference).
pub type RTCOccludedFunctionN =
    Option<unsafe extern "C" fn(args: *const RTCOccludedFunctionNArguments)>;

/// `struct RTCFilterFunctionNArguments` (rtcore_common.h).
#[repr(C)]
#[derive(Debug)]
pub struct RTCFilterFunctionNArguments {
    /// N lanes: -1 = candidate to judge, 0 = inactive. Write 0 to reject the candidate.
    pub valid: *mut c_int,
    /// The pointer set with `rtcSetGeometryUserData`.
    pub geometryUserPtr: *mut c_void,
    /// The query's context.
    pub context: *mut RTCRayQueryContext,
    /// N rays in SoA layout; `tfar` holds the candidate's distance.
    pub ray: *mut RTCRayN,
    /// N candidate hits in SoA layout.
    pub hit: *mut RTCHitN,
    /// Number of lanes.
    pub N: c_uint,
}

/// Index (in 4-byte words) of ray field `field` of lane `lane` in an `RTCRayN` of `n` lanes:
/// fields are org_x 0, org_y 1, org_z 2, tnear 3, dir_x 4, dir_y 5, dir_z 6, time 7, tfar 8,
/// mask 9, id 10, flags 11 (rtcore_ray.h `RTCRayN_*` helpers).
pub const fn rayn_index(field: usize, n: usize, lane: usize) -> usize {
    field * n + lane
}

/// Index (in 4-byte words) of hit field `field` of lane `lane` in an `RTCHitN` of `n` lanes:
/// Ng_x 0, Ng_y 1, Ng_z 2, u 3, v 4, primID 5, geomID 6, instID 7, instPrimID 8
/// (`RTC_MAX_INSTANCE_LEVEL_COUNT` = 1; rtcore_ray.h `RTCHitN_*` helpers).
pub const fn hitn_index(field: usize, n: usize, lane: usize) -> usize {
    field * n + lane
}

/// `struct RTCRayQueryContext` (rtcore_ray.h) with `RTC_MAX_INSTANCE_LEVEL_COUNT` 1 and
/// instance arrays on: the instance stacks Embree keeps per query. A query's arguments point to
/// one; Embree hands that very pointer to the filter callbacks, so data placed after it in one
/// `#[repr(C)]` struct reaches them.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct RTCRayQueryContext {
    /// Instance ids on the traversal's instance stack.
    pub instID: [c_uint; RTC_MAX_INSTANCE_LEVEL_COUNT],
    /// Instance primitive ids (instance arrays) on the stack.
    pub instPrimID: [c_uint; RTC_MAX_INSTANCE_LEVEL_COUNT],
}

impl RTCRayQueryContext {
    /// What `rtcInitRayQueryContext` (an inline function of the header, not exported) writes:
    /// every id invalid.
    pub const fn new() -> Self {
        Self {
            instID: [RTC_INVALID_GEOMETRY_ID; RTC_MAX_INSTANCE_LEVEL_COUNT],
            instPrimID: [RTC_INVALID_GEOMETRY_ID; RTC_MAX_INSTANCE_LEVEL_COUNT],
        }
    }
}

impl Default for RTCRayQueryContext {
    fn default() -> Self {
        Self::new()
    }
}

/// `struct RTCIntersectArguments` (rtcore_scene.h) with `RTC_MIN_WIDTH` 0.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct RTCIntersectArguments {
    /// Query flags (coherent or incoherent).
    pub flags: RTCRayQueryFlags,
    /// Features traversal may meet; `ALL` by default.
    pub feature_mask: RTCFeatureFlags,
    /// Optional ray query context.
    pub context: *mut RTCRayQueryContext,
    /// Argument filter function.
    pub filter: RTCFilterFunctionN,
    /// User-geometry intersect callback.
    pub intersect: RTCIntersectFunctionN,
}

/// `struct RTCOccludedArguments` (rtcore_scene.h) with `RTC_MIN_WIDTH` 0.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct RTCOccludedArguments {
    /// Query flags (coherent or incoherent).
    pub flags: RTCRayQueryFlags,
    /// Features traversal may meet; `ALL` by default.
    pub feature_mask: RTCFeatureFlags,
    /// Optional ray query context.
    pub context: *mut RTCRayQueryContext,
    /// Argument filter function.
    pub filter: RTCFilterFunctionN,
    /// User-geometry occlusion callback.
    pub occluded: RTCOccludedFunctionN,
}

impl RTCIntersectArguments {
    /// What `rtcInitIntersectArguments` writes, with `flags` in place of the default.
    pub const fn with_flags(flags: RTCRayQueryFlags) -> Self {
        Self {
            flags,
            feature_mask: RTCFeatureFlags::ALL,
            context: std::ptr::null_mut(),
            filter: None,
            intersect: None,
        }
    }
}

impl RTCOccludedArguments {
    /// What `rtcInitOccludedArguments` writes, with `flags` in place of the default.
    pub const fn with_flags(flags: RTCRayQueryFlags) -> Self {
        Self {
            flags,
            feature_mask: RTCFeatureFlags::ALL,
            context: std::ptr::null_mut(),
            filter: None,
            occluded: None,
        }
    }
}

/// `struct RTCBounds` (rtcore_common.h).
#[repr(C, align(16))]
#[derive(Debug, Clone, Copy, Default)]
pub struct RTCBounds {
    /// Lower x.
    pub lower_x: f32,
    /// Lower y.
    pub lower_y: f32,
    /// Lower z.
    pub lower_z: f32,
    /// Padding.
    pub align0: f32,
    /// Upper x.
    pub upper_x: f32,
    /// Upper y.
    pub upper_y: f32,
    /// Upper z.
    pub upper_z: f32,
    /// Padding.
    pub align1: f32,
}

/// `struct RTCRay` (rtcore_ray.h): a single ray, 48 bytes, 16-byte aligned.
#[repr(C, align(16))]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RTCRay {
    /// Origin x.
    pub org_x: f32,
    /// Origin y.
    pub org_y: f32,
    /// Origin z.
    pub org_z: f32,
    /// Start of the ray segment.
    pub tnear: f32,
    /// Direction x.
    pub dir_x: f32,
    /// Direction y.
    pub dir_y: f32,
    /// Direction z.
    pub dir_z: f32,
    /// Time for motion blur.
    pub time: f32,
    /// End of the segment; set to the hit distance (or -inf by an occlusion hit).
    pub tfar: f32,
    /// Ray mask.
    pub mask: c_uint,
    /// Ray id.
    pub id: c_uint,
    /// Ray flags.
    pub flags: c_uint,
}

/// `struct RTCHit` (rtcore_ray.h, 4.3+): a single hit, 48 bytes, 16-byte aligned.
#[repr(C, align(16))]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RTCHit {
    /// Unnormalized geometric normal x (object space).
    pub Ng_x: f32,
    /// Unnormalized geometric normal y.
    pub Ng_y: f32,
    /// Unnormalized geometric normal z.
    pub Ng_z: f32,
    /// Barycentric u: weight of the triangle's second vertex.
    pub u: f32,
    /// Barycentric v: weight of the triangle's third vertex.
    pub v: f32,
    /// Primitive id.
    pub primID: c_uint,
    /// Geometry id; `RTC_INVALID_GEOMETRY_ID` when nothing was hit.
    pub geomID: c_uint,
    /// Instance id stack.
    pub instID: [c_uint; RTC_MAX_INSTANCE_LEVEL_COUNT],
    /// Instance primitive id stack (added in 4.3, `RTC_GEOMETRY_INSTANCE_ARRAY`).
    pub instPrimID: [c_uint; RTC_MAX_INSTANCE_LEVEL_COUNT],
}

/// `struct RTCRayHit` (rtcore_ray.h): 96 bytes in 4.3+ (80 in 4.2).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RTCRayHit {
    /// The ray.
    pub ray: RTCRay,
    /// The hit.
    pub hit: RTCHit,
}

macro_rules! packet {
    ($n:literal, $align:literal, $ray:ident, $hit:ident, $rayhit:ident) => {
        #[doc = concat!("`struct ", stringify!($ray), "` (rtcore_ray.h): ", stringify!($n),
                        " rays in SoA layout, ", stringify!($align), "-byte aligned.")]
        #[repr(C, align($align))]
        #[derive(Debug, Clone, Copy, PartialEq)]
        pub struct $ray {
            /// Origin x per lane.
            pub org_x: [f32; $n],
            /// Origin y per lane.
            pub org_y: [f32; $n],
            /// Origin z per lane.
            pub org_z: [f32; $n],
            /// Segment start per lane.
            pub tnear: [f32; $n],
            /// Direction x per lane.
            pub dir_x: [f32; $n],
            /// Direction y per lane.
            pub dir_y: [f32; $n],
            /// Direction z per lane.
            pub dir_z: [f32; $n],
            /// Time per lane.
            pub time: [f32; $n],
            /// Segment end per lane; hit distance after a hit.
            pub tfar: [f32; $n],
            /// Ray mask per lane.
            pub mask: [c_uint; $n],
            /// Ray id per lane.
            pub id: [c_uint; $n],
            /// Ray flags per lane.
            pub flags: [c_uint; $n],
        }

        #[doc = concat!("`struct ", stringify!($hit), "` (rtcore_ray.h, 4.3+): ", stringify!($n),
                        " hits in SoA layout, ", stringify!($align), "-byte aligned.")]
        #[repr(C, align($align))]
        #[derive(Debug, Clone, Copy, PartialEq)]
        pub struct $hit {
            /// Geometric normal x per lane.
            pub Ng_x: [f32; $n],
            /// Geometric normal y per lane.
            pub Ng_y: [f32; $n],
            /// Geometric normal z per lane.
            pub Ng_z: [f32; $n],
            /// Barycentric u per lane.
            pub u: [f32; $n],
            /// Barycentric v per lane.
            pub v: [f32; $n],
            /// Primitive id per lane.
            pub primID: [c_uint; $n],
            /// Geometry id per lane.
            pub geomID: [c_uint; $n],
            /// Instance id stack per lane.
            pub instID: [[c_uint; $n]; RTC_MAX_INSTANCE_LEVEL_COUNT],
            /// Instance primitive id stack per lane (4.3+).
            pub instPrimID: [[c_uint; $n]; RTC_MAX_INSTANCE_LEVEL_COUNT],
        }

        #[doc = concat!("`struct ", stringify!($rayhit), "` (rtcore_ray.h): ray and hit packet of ",
                        stringify!($n), " lanes.")]
        #[repr(C)]
        #[derive(Debug, Clone, Copy, PartialEq)]
        pub struct $rayhit {
            /// The rays.
            pub ray: $ray,
            /// The hits.
            pub hit: $hit,
        }
    };
}

packet!(4, 16, RTCRay4, RTCHit4, RTCRayHit4);
packet!(8, 32, RTCRay8, RTCHit8, RTCRayHit8);
packet!(16, 64, RTCRay16, RTCHit16, RTCRayHit16);

// The 4.4 layouts. A mismatch here is memory corruption at run time, so it fails the build.
const _: () = assert!(size_of::<RTCRay>() == 48 && align_of::<RTCRay>() == 16);
const _: () = assert!(size_of::<RTCHit>() == 48 && align_of::<RTCHit>() == 16);
const _: () = assert!(size_of::<RTCRayHit>() == 96 && align_of::<RTCRayHit>() == 16);
const _: () = assert!(size_of::<RTCRay4>() == 192 && align_of::<RTCRay4>() == 16);
const _: () = assert!(size_of::<RTCHit4>() == 144 && align_of::<RTCHit4>() == 16);
const _: () = assert!(size_of::<RTCRayHit4>() == 336 && align_of::<RTCRayHit4>() == 16);
const _: () = assert!(size_of::<RTCRay8>() == 384 && align_of::<RTCRay8>() == 32);
const _: () = assert!(size_of::<RTCHit8>() == 288 && align_of::<RTCHit8>() == 32);
const _: () = assert!(size_of::<RTCRayHit8>() == 672 && align_of::<RTCRayHit8>() == 32);
const _: () = assert!(size_of::<RTCRay16>() == 768 && align_of::<RTCRay16>() == 64);
const _: () = assert!(size_of::<RTCHit16>() == 576 && align_of::<RTCHit16>() == 64);
const _: () = assert!(size_of::<RTCRayHit16>() == 1344 && align_of::<RTCRayHit16>() == 64);
const _: () = assert!(size_of::<RTCBounds>() == 32);
const _: () = assert!(size_of::<RTCIntersectArguments>() == 32);
const _: () = assert!(size_of::<RTCOccludedArguments>() == 32);
const _: () = assert!(size_of::<RTCFilterFunctionNArguments>() == 48);
const _: () = assert!(size_of::<RTCRayQueryContext>() == 8);
const _: () = assert!(size_of::<RTCError>() == 4 && size_of::<RTCFormat>() == 4);

// Linked by `build.rs` (`rustc-link-lib=dylib=embree4`).
extern "C" {
    // rtcore_device.h
    /// Creates a device from a NUL-terminated configuration string (NULL = defaults).
    pub fn rtcNewDevice(config: *const c_char) -> RTCDevice;
    /// Increments the device's reference count.
    pub fn rtcRetainDevice(device: RTCDevice);
    /// Decrements the device's reference count.
    pub fn rtcReleaseDevice(device: RTCDevice);
    /// Reads a device property.
    pub fn rtcGetDeviceProperty(device: RTCDevice, prop: RTCDeviceProperty) -> isize;
    /// Returns and clears this thread's error code for `device` (NULL: device creation).
    pub fn rtcGetDeviceError(device: RTCDevice) -> RTCError;
    /// Message of this thread's last error for `device` (NULL: device creation). 4.3.3+.
    pub fn rtcGetDeviceLastErrorMessage(device: RTCDevice) -> *const c_char;

    // rtcore_scene.h
    /// Creates a scene.
    pub fn rtcNewScene(device: RTCDevice) -> RTCScene;
    /// Decrements the scene's reference count.
    pub fn rtcReleaseScene(scene: RTCScene);
    /// Attaches a geometry and returns its id; the scene retains the geometry.
    pub fn rtcAttachGeometry(scene: RTCScene, geometry: RTCGeometry) -> c_uint;
    /// Commits (builds) the scene.
    pub fn rtcCommitScene(scene: RTCScene);
    /// Bounds of a committed scene.
    pub fn rtcGetSceneBounds(scene: RTCScene, bounds_o: *mut RTCBounds);

    /// Closest hit of one ray; `args` may be NULL.
    pub fn rtcIntersect1(scene: RTCScene, rayhit: *mut RTCRayHit, args: *mut RTCIntersectArguments);
    /// Closest hits of 4 rays; `valid` (-1 active, 0 inactive) and `rayhit` 16-byte aligned.
    pub fn rtcIntersect4(
        valid: *const c_int,
        scene: RTCScene,
        rayhit: *mut RTCRayHit4,
        args: *mut RTCIntersectArguments,
    );
    /// Closest hits of 8 rays; `valid` and `rayhit` 32-byte aligned.
    pub fn rtcIntersect8(
        valid: *const c_int,
        scene: RTCScene,
        rayhit: *mut RTCRayHit8,
        args: *mut RTCIntersectArguments,
    );
    /// Closest hits of 16 rays; `valid` and `rayhit` 64-byte aligned.
    pub fn rtcIntersect16(
        valid: *const c_int,
        scene: RTCScene,
        rayhit: *mut RTCRayHit16,
        args: *mut RTCIntersectArguments,
    );
    /// Any hit of one ray: sets `tfar` to -inf when occluded; `args` may be NULL.
    pub fn rtcOccluded1(scene: RTCScene, ray: *mut RTCRay, args: *mut RTCOccludedArguments);
    /// Any hit of 4 rays; `valid` and `ray` 16-byte aligned.
    pub fn rtcOccluded4(
        valid: *const c_int,
        scene: RTCScene,
        ray: *mut RTCRay4,
        args: *mut RTCOccludedArguments,
    );
    /// Any hit of 8 rays; `valid` and `ray` 32-byte aligned.
    pub fn rtcOccluded8(
        valid: *const c_int,
        scene: RTCScene,
        ray: *mut RTCRay8,
        args: *mut RTCOccludedArguments,
    );
    /// Any hit of 16 rays; `valid` and `ray` 64-byte aligned.
    pub fn rtcOccluded16(
        valid: *const c_int,
        scene: RTCScene,
        ray: *mut RTCRay16,
        args: *mut RTCOccludedArguments,
    );

    // rtcore_geometry.h
    /// Creates a geometry of a type.
    pub fn rtcNewGeometry(device: RTCDevice, kind: RTCGeometryType) -> RTCGeometry;
    /// Decrements the geometry's reference count.
    pub fn rtcReleaseGeometry(geometry: RTCGeometry);
    /// Commits the geometry.
    pub fn rtcCommitGeometry(geometry: RTCGeometry);
    /// Allocates a buffer owned by the geometry (padded for 16-byte vertex loads) and returns it.
    pub fn rtcSetNewGeometryBuffer(
        geometry: RTCGeometry,
        kind: RTCBufferType,
        slot: c_uint,
        format: RTCFormat,
        byte_stride: usize,
        item_count: usize,
    ) -> *mut c_void;
    /// Sets the pointer handed to the geometry's callbacks as `geometryUserPtr`.
    pub fn rtcSetGeometryUserData(geometry: RTCGeometry, ptr: *mut c_void);
    /// Sets the filter invoked for every candidate hit of `rtcIntersect*`.
    pub fn rtcSetGeometryIntersectFilterFunction(geometry: RTCGeometry, filter: RTCFilterFunctionN);
    /// Sets the filter invoked for every candidate hit of `rtcOccluded*`.
    pub fn rtcSetGeometryOccludedFilterFunction(geometry: RTCGeometry, filter: RTCFilterFunctionN);
}
