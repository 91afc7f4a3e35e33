//! Ray queries on a committed scene: closest hit (`rtcIntersect1/4/8/16`) and occlusion
//! (`rtcOccluded1/4/8/16`), with the coherence hint and the query arguments Embree reads.
//!
//! Every query passes arguments: its coherence flag and its context (`super::filter`), which
//! carries the caller's `&C` to the scene's filters. The `_in` forms take that context; the
//! plain and `_with` forms are those of a `Scene<()>`, whose filters take none.

use std::ffi::c_int;

use super::filter::QueryContext;
use super::{sys, Ray, Ray16, Ray4, Ray8, RayHit, RayHit16, RayHit4, RayHit8, Scene};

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

impl<C> Scene<C> {
    /// Closest hit along one ray (`rtcIntersect1`), `context` handed to the filters. On a hit,
    /// `ray.ray.tfar` becomes the hit distance and `ray.hit` is filled; on a miss both stay as
    /// they were (so [`RayHit::hit`] stays `None` for a ray made by [`RayHit::new`]).
    pub fn intersect1_in(&self, ray: &mut RayHit, coherence: Coherence, context: &C) {
        let mut context = QueryContext::new(context);
        let mut args = Padded::intersect(coherence, context.as_ptr());
        // SAFETY: the scene is committed and live for `&self`; `ray` is an exclusive, aligned
        // 4.4-layout RTCRayHit that Embree reads and writes only within its 96 bytes; `args`
        // is a padded argument struct whose context (a `QueryContext<C>`, what this scene's
        // filters read) outlives the call.
        unsafe { sys::rtcIntersect1(self.as_raw(), ray, &mut args.args) };
    }

    /// Closest hits of a 4-ray packet (`rtcIntersect4`) for lanes whose `valid` entry is
    /// nonzero (-1 by convention), `context` handed to the filters; other lanes are left
    /// untouched.
    pub fn intersect4_in(&self, valid: &[i32; 4], rays: &mut RayHit4, coherence: Coherence, context: &C) {
        let mask = Mask4::new(valid);
        let mut context = QueryContext::new(context);
        let mut args = Padded::intersect(coherence, context.as_ptr());
        // SAFETY: as in `intersect1_in`; `mask` and `rays` have the 16-byte alignment Embree
        // requires for 4-wide packets.
        unsafe { sys::rtcIntersect4(mask.0.as_ptr(), self.as_raw(), rays, &mut args.args) };
    }

    /// Closest hits of an 8-ray packet (`rtcIntersect8`); see
    /// [`intersect4_in`](Self::intersect4_in).
    pub fn intersect8_in(&self, valid: &[i32; 8], rays: &mut RayHit8, coherence: Coherence, context: &C) {
        let mask = Mask8::new(valid);
        let mut context = QueryContext::new(context);
        let mut args = Padded::intersect(coherence, context.as_ptr());
        // SAFETY: as in `intersect1_in`; `mask` and `rays` are 32-byte aligned.
        unsafe { sys::rtcIntersect8(mask.0.as_ptr(), self.as_raw(), rays, &mut args.args) };
    }

    /// Closest hits of a 16-ray packet (`rtcIntersect16`), e.g. a 4×4 pixel tile; see
    /// [`intersect4_in`](Self::intersect4_in). For a tile of primary rays,
    /// [`Coherence::Coherent`] is much faster.
    pub fn intersect16_in(&self, valid: &[i32; 16], rays: &mut RayHit16, coherence: Coherence, context: &C) {
        let mask = Mask16::new(valid);
        let mut context = QueryContext::new(context);
        let mut args = Padded::intersect(coherence, context.as_ptr());
        // SAFETY: as in `intersect1_in`; `mask` and `rays` are 64-byte aligned.
        unsafe { sys::rtcIntersect16(mask.0.as_ptr(), self.as_raw(), rays, &mut args.args) };
    }

    /// Whether anything lies on the ray's segment (`rtcOccluded1`), `context` handed to the
    /// filters. When occluded, Embree sets `ray.tfar` to -inf ([`Ray::is_occluded`]); otherwise
    /// the ray is untouched.
    pub fn occluded1_in(&self, ray: &mut Ray, coherence: Coherence, context: &C) {
        let mut context = QueryContext::new(context);
        let mut args = Padded::occluded(coherence, context.as_ptr());
        // SAFETY: the scene is committed; `ray` is an exclusive, aligned 48-byte RTCRay;
        // `args` is a padded argument struct whose context outlives the call.
        unsafe { sys::rtcOccluded1(self.as_raw(), ray, &mut args.args) };
    }

    /// Occlusion of a 4-ray packet (`rtcOccluded4`) for lanes whose `valid` entry is nonzero.
    pub fn occluded4_in(&self, valid: &[i32; 4], rays: &mut Ray4, coherence: Coherence, context: &C) {
        let mask = Mask4::new(valid);
        let mut context = QueryContext::new(context);
        let mut args = Padded::occluded(coherence, context.as_ptr());
        // SAFETY: as in `occluded1_in`; `mask` and `rays` are 16-byte aligned.
        unsafe { sys::rtcOccluded4(mask.0.as_ptr(), self.as_raw(), rays, &mut args.args) };
    }

    /// Occlusion of an 8-ray packet (`rtcOccluded8`).
    pub fn occluded8_in(&self, valid: &[i32; 8], rays: &mut Ray8, coherence: Coherence, context: &C) {
        let mask = Mask8::new(valid);
        let mut context = QueryContext::new(context);
        let mut args = Padded::occluded(coherence, context.as_ptr());
        // SAFETY: as in `occluded1_in`; `mask` and `rays` are 32-byte aligned.
        unsafe { sys::rtcOccluded8(mask.0.as_ptr(), self.as_raw(), rays, &mut args.args) };
    }

    /// Occlusion of a 16-ray packet (`rtcOccluded16`), e.g. shadow rays of a 4×4 tile.
    pub fn occluded16_in(&self, valid: &[i32; 16], rays: &mut Ray16, coherence: Coherence, context: &C) {
        let mask = Mask16::new(valid);
        let mut context = QueryContext::new(context);
        let mut args = Padded::occluded(coherence, context.as_ptr());
        // SAFETY: as in `occluded1_in`; `mask` and `rays` are 64-byte aligned.
        unsafe { sys::rtcOccluded16(mask.0.as_ptr(), self.as_raw(), rays, &mut args.args) };
    }
}

/// The queries of a scene whose filters take no context: incoherent (the plain forms) or with
/// a coherence hint (`_with`).
impl Scene {
    /// Closest hit along one ray (`rtcIntersect1`); see [`intersect1_in`](Self::intersect1_in).
    pub fn intersect1(&self, ray: &mut RayHit) {
        self.intersect1_in(ray, Coherence::Incoherent, &());
    }

    /// [`intersect1`](Self::intersect1) with a coherence hint.
    pub fn intersect1_with(&self, ray: &mut RayHit, coherence: Coherence) {
        self.intersect1_in(ray, coherence, &());
    }

    /// Closest hits of a 4-ray packet (`rtcIntersect4`); see
    /// [`intersect4_in`](Self::intersect4_in).
    pub fn intersect4(&self, valid: &[i32; 4], rays: &mut RayHit4) {
        self.intersect4_in(valid, rays, Coherence::Incoherent, &());
    }

    /// [`intersect4`](Self::intersect4) with a coherence hint.
    pub fn intersect4_with(&self, valid: &[i32; 4], rays: &mut RayHit4, coherence: Coherence) {
        self.intersect4_in(valid, rays, coherence, &());
    }

    /// Closest hits of an 8-ray packet (`rtcIntersect8`).
    pub fn intersect8(&self, valid: &[i32; 8], rays: &mut RayHit8) {
        self.intersect8_in(valid, rays, Coherence::Incoherent, &());
    }

    /// [`intersect8`](Self::intersect8) with a coherence hint.
    pub fn intersect8_with(&self, valid: &[i32; 8], rays: &mut RayHit8, coherence: Coherence) {
        self.intersect8_in(valid, rays, coherence, &());
    }

    /// Closest hits of a 16-ray packet (`rtcIntersect16`). For a tile of primary rays,
    /// [`intersect16_with`](Self::intersect16_with) and [`Coherence::Coherent`] is much faster.
    pub fn intersect16(&self, valid: &[i32; 16], rays: &mut RayHit16) {
        self.intersect16_in(valid, rays, Coherence::Incoherent, &());
    }

    /// [`intersect16`](Self::intersect16) with a coherence hint.
    pub fn intersect16_with(&self, valid: &[i32; 16], rays: &mut RayHit16, coherence: Coherence) {
        self.intersect16_in(valid, rays, coherence, &());
    }

    /// Whether anything lies on the ray's segment (`rtcOccluded1`); see
    /// [`occluded1_in`](Self::occluded1_in).
    pub fn occluded1(&self, ray: &mut Ray) {
        self.occluded1_in(ray, Coherence::Incoherent, &());
    }

    /// [`occluded1`](Self::occluded1) with a coherence hint.
    pub fn occluded1_with(&self, ray: &mut Ray, coherence: Coherence) {
        self.occluded1_in(ray, coherence, &());
    }

    /// Occlusion of a 4-ray packet (`rtcOccluded4`).
    pub fn occluded4(&self, valid: &[i32; 4], rays: &mut Ray4) {
        self.occluded4_in(valid, rays, Coherence::Incoherent, &());
    }

    /// [`occluded4`](Self::occluded4) with a coherence hint.
    pub fn occluded4_with(&self, valid: &[i32; 4], rays: &mut Ray4, coherence: Coherence) {
        self.occluded4_in(valid, rays, coherence, &());
    }

    /// Occlusion of an 8-ray packet (`rtcOccluded8`).
    pub fn occluded8(&self, valid: &[i32; 8], rays: &mut Ray8) {
        self.occluded8_in(valid, rays, Coherence::Incoherent, &());
    }

    /// [`occluded8`](Self::occluded8) with a coherence hint.
    pub fn occluded8_with(&self, valid: &[i32; 8], rays: &mut Ray8, coherence: Coherence) {
        self.occluded8_in(valid, rays, coherence, &());
    }

    /// Occlusion of a 16-ray packet (`rtcOccluded16`), e.g. shadow rays of a 4×4 tile.
    pub fn occluded16(&self, valid: &[i32; 16], rays: &mut Ray16) {
        self.occluded16_in(valid, rays, Coherence::Incoherent, &());
    }

    /// [`occluded16`](Self::occluded16) with a coherence hint.
    pub fn occluded16_with(&self, valid: &[i32; 16], rays: &mut Ray16, coherence: Coherence) {
        self.occluded16_in(valid, rays, coherence, &());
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

impl Coherence {
    fn flags(self) -> sys::RTCRayQueryFlags {
        match self {
            Coherence::Incoherent => sys::RTCRayQueryFlags::INCOHERENT,
            Coherence::Coherent => sys::RTCRayQueryFlags::COHERENT,
        }
    }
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

impl Padded<sys::RTCIntersectArguments> {
    /// What `rtcInitIntersectArguments` writes, with the coherence flag and `context`.
    #[inline]
    fn intersect(coherence: Coherence, context: *mut sys::RTCRayQueryContext) -> Self {
        let args = sys::RTCIntersectArguments { context, ..sys::RTCIntersectArguments::with_flags(coherence.flags()) };
        Padded { args, min_width_distance_factor: 0.0 }
    }
}

impl Padded<sys::RTCOccludedArguments> {
    /// What `rtcInitOccludedArguments` writes, with the coherence flag and `context`.
    #[inline]
    fn occluded(coherence: Coherence, context: *mut sys::RTCRayQueryContext) -> Self {
        let args = sys::RTCOccludedArguments { context, ..sys::RTCOccludedArguments::with_flags(coherence.flags()) };
        Padded { args, min_width_distance_factor: 0.0 }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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

