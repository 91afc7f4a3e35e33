//! Filter callbacks: what a filtered mesh's closure sees of a candidate hit ([`FilterHit`]) and
//! of the query that met it (the query's context), and the `extern "C"` trampoline Embree calls
//! for every candidate of such a mesh.
//!
//! # Per-query context
//!
//! A filter often needs more than the f32 ray Embree hands it (the reference's alpha test needs
//! the exact f64 ray and its pixel; the glass filter records every candidate). A scene's filters
//! therefore take a second argument, the context of the query in flight: a `Scene<C>` is
//! queried with a `&C` (`intersect16_in` and the other `_in` forms), which travels to the
//! filter through Embree's own channel for it. Every query passes `RTCIntersectArguments` (or
//! `RTCOccludedArguments`) whose `context` points to a [`QueryContext`]: Embree's
//! `RTCRayQueryContext` first, as Embree requires, followed by the caller's `&C`. Embree
//! guarantees that the very pointer given in the arguments reaches the filter callbacks
//! (`rtcInitRayQueryContext(3)`: "it is possible to attach arbitrary data to the end of the ray
//! query context"), so the trampoline reads the `&C` back behind the header. No thread-local
//! state is involved: the context is whatever the querying code passed, on its own stack.

use std::marker::PhantomData;

use super::{sys, GeometryId};

/// A candidate hit handed to a mesh's filter (see
/// [`SceneBuilder::add_triangle_mesh_with_filter`](super::SceneBuilder::add_triangle_mesh_with_filter)).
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

/// Boxed filter: `true` accepts the candidate hit, `false` lets the ray pass through it; its
/// second argument is the context the query was given.
pub(super) type FilterFn<C> = dyn Fn(&FilterHit, &C) -> bool + Send + Sync + 'static;

/// What every query hands Embree as its ray query context: Embree's `RTCRayQueryContext`
/// (initialized as `rtcInitRayQueryContext` does), then the caller's context, which the
/// trampoline reads back in the filters.
#[repr(C)]
pub(super) struct QueryContext<'c, C> {
    rtc: sys::RTCRayQueryContext,
    user: *const C,
    _borrow: PhantomData<&'c C>,
}

impl<'c, C> QueryContext<'c, C> {
    /// The context of one query, carrying `user` to the filters.
    #[inline]
    pub(super) fn new(user: &'c C) -> Self {
        QueryContext { rtc: sys::RTCRayQueryContext::new(), user, _borrow: PhantomData }
    }

    /// The pointer the query arguments carry (valid while `self` is): the whole struct's, so
    /// that the trampoline may read past Embree's header (`rtc` is first: same address).
    #[inline]
    pub(super) fn as_ptr(&mut self) -> *mut sys::RTCRayQueryContext {
        (self as *mut Self).cast()
    }
}

/// The filter callback Embree calls for candidate hits of filtered meshes, for ray packets of
/// any size `N` (1 for single rays). It reads each active lane from the SoA packets, asks the
/// Rust closure with the query's context, and clears the lane's valid flag to reject the hit.
///
/// A panic in the closure cannot unwind through Embree: it aborts the process (a panic in an
/// `extern "C"` function always does).
///
/// # Safety
///
/// Only Embree calls this, for a geometry of a `Scene<C>` set up by `add_mesh`, during a query
/// whose arguments carry a [`QueryContext<C>`] (every query of this binding does; a query
/// through a raw handle must too, unless `C` is zero-sized).
pub(super) unsafe extern "C" fn filter_trampoline<C>(args: *const sys::RTCFilterFunctionNArguments) {
    // SAFETY: Embree passes a valid argument struct for the duration of the call.
    let args = unsafe { &*args };
    // SAFETY: `geometryUserPtr` was set by `add_mesh` to a `Box<FilterFn<C>>` stored in the
    // scene's `filters`, which outlive the scene handle (released first in `SceneHandle::drop`),
    // so the closure is alive whenever Embree can call this. It is shared (`Sync`) and only
    // called through `&`.
    let filter = unsafe { &*(args.geometryUserPtr as *const Box<FilterFn<C>>) };
    let context: &C = if std::mem::size_of::<C>() == 0 {
        // SAFETY: a zero-sized value has no bytes to read: any aligned non-null pointer is a
        // valid reference to one (so a raw query with Embree's default context stays sound).
        unsafe { std::ptr::NonNull::<C>::dangling().as_ref() }
    } else {
        // SAFETY: `context` is the pointer the query's arguments carried (Embree passes it on
        // unchanged), and every query of a `Scene<C>` passes a live `QueryContext<C>` whose
        // `user` borrows the caller's `&C` for the whole call.
        unsafe { &*(*(args.context as *const QueryContext<C>)).user }
    };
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
        if !filter(&candidate, context) {
            // SAFETY: writing 0 to an active lane is how a filter rejects a hit.
            unsafe { *valid = 0 };
        }
    }
}
