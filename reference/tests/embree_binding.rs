//! Tests of the in-tree Embree 4.4 binding (`reference::embree`): struct layouts against the 4.4
//! headers, that no query writes a byte outside its struct, analytic hits for every query kind,
//! filter callbacks, typed errors for bad input, and queries from several threads.

use std::alloc::{alloc, dealloc, Layout};
use std::mem::{align_of, offset_of, size_of};
use std::sync::{Arc, Mutex};

use reference::embree::sys::{
    RTCHit, RTCHit16, RTCHit4, RTCHit8, RTCRay, RTCRay16, RTCRay4, RTCRay8, RTCRayHit, RTCRayHit16,
    RTCRayHit4, RTCRayHit8,
};
use reference::embree::{
    Coherence, Device, Error, FilterHit, Ray, Ray16, Ray4, Ray8, RayHit, RayHit16, RayHit4, RayHit8, Scene,
    SceneBuilder, INVALID_GEOMETRY_ID,
};

// ---------------------------------------------------------------------------------------------
// Layouts (rtcore_ray.h of Embree 4.3/4.4, RTC_MAX_INSTANCE_LEVEL_COUNT 1, instance arrays on)

#[test]
fn ray_hit_layout_matches_embree_4_4_header() {
    assert_eq!((size_of::<RTCRay>(), align_of::<RTCRay>()), (48, 16));
    assert_eq!((size_of::<RTCHit>(), align_of::<RTCHit>()), (48, 16));
    assert_eq!((size_of::<RTCRayHit>(), align_of::<RTCRayHit>()), (96, 16));

    let ray = [
        offset_of!(RTCRay, org_x),
        offset_of!(RTCRay, org_y),
        offset_of!(RTCRay, org_z),
        offset_of!(RTCRay, tnear),
        offset_of!(RTCRay, dir_x),
        offset_of!(RTCRay, dir_y),
        offset_of!(RTCRay, dir_z),
        offset_of!(RTCRay, time),
        offset_of!(RTCRay, tfar),
        offset_of!(RTCRay, mask),
        offset_of!(RTCRay, id),
        offset_of!(RTCRay, flags),
    ];
    assert_eq!(ray, [0, 4, 8, 12, 16, 20, 24, 28, 32, 36, 40, 44]);

    let hit = [
        offset_of!(RTCHit, Ng_x),
        offset_of!(RTCHit, Ng_y),
        offset_of!(RTCHit, Ng_z),
        offset_of!(RTCHit, u),
        offset_of!(RTCHit, v),
        offset_of!(RTCHit, primID),
        offset_of!(RTCHit, geomID),
        offset_of!(RTCHit, instID),
        offset_of!(RTCHit, instPrimID),
    ];
    assert_eq!(hit, [0, 4, 8, 12, 16, 20, 24, 28, 32]);
    assert_eq!((offset_of!(RTCRayHit, ray), offset_of!(RTCRayHit, hit)), (0, 48));
}

/// Checks an N-lane packet: every field is N words, in header order, and the hit follows the
/// twelve ray fields.
macro_rules! check_packet_layout {
    ($n:literal, $align:literal, $ray:ty, $hit:ty, $rayhit:ty, $size:literal) => {{
        let lane = 4 * $n;
        assert_eq!((size_of::<$ray>(), align_of::<$ray>()), (12 * lane, $align), "{}", stringify!($ray));
        assert_eq!((size_of::<$hit>(), align_of::<$hit>()), (9 * lane, $align), "{}", stringify!($hit));
        assert_eq!((size_of::<$rayhit>(), align_of::<$rayhit>()), ($size, $align), "{}", stringify!($rayhit));
        let ray = [
            offset_of!($ray, org_x),
            offset_of!($ray, org_y),
            offset_of!($ray, org_z),
            offset_of!($ray, tnear),
            offset_of!($ray, dir_x),
            offset_of!($ray, dir_y),
            offset_of!($ray, dir_z),
            offset_of!($ray, time),
            offset_of!($ray, tfar),
            offset_of!($ray, mask),
            offset_of!($ray, id),
            offset_of!($ray, flags),
        ];
        let hit = [
            offset_of!($hit, Ng_x),
            offset_of!($hit, Ng_y),
            offset_of!($hit, Ng_z),
            offset_of!($hit, u),
            offset_of!($hit, v),
            offset_of!($hit, primID),
            offset_of!($hit, geomID),
            offset_of!($hit, instID),
            offset_of!($hit, instPrimID),
        ];
        for (i, offset) in ray.iter().enumerate() {
            assert_eq!(*offset, i * lane, "{} field {i}", stringify!($ray));
        }
        for (i, offset) in hit.iter().enumerate() {
            assert_eq!(*offset, i * lane, "{} field {i}", stringify!($hit));
        }
        assert_eq!(offset_of!($rayhit, hit), 12 * lane, "{}", stringify!($rayhit));
    }};
}

#[test]
fn packet_layouts_match_embree_4_4_header() {
    check_packet_layout!(4, 16, RTCRay4, RTCHit4, RTCRayHit4, 336);
    check_packet_layout!(8, 32, RTCRay8, RTCHit8, RTCRayHit8, 672);
    check_packet_layout!(16, 64, RTCRay16, RTCHit16, RTCRayHit16, 1344);
}

#[test]
fn device_reports_embree_with_instance_prim_id_layout() {
    // The 96-byte RTCRayHit exists from Embree 4.3 on.
    let device = Device::new().expect("device");
    let (major, minor, patch) = device.version();
    assert!(major == 4 && minor >= 3, "linked Embree {major}.{minor}.{patch}, layouts need 4.3+");
    assert!(device.supports_filter_functions(), "this Embree build has no filter functions");
}

// ---------------------------------------------------------------------------------------------
// The analytic scene
//
// Geometry 0: a quad in the plane z = 2 over x, y in [-1, 3], as two triangles
//   T0 = (-1,-1), (3,-1), (-1,3)   and   T1 = (3,-1), (3,3), (-1,3).
// Geometry 1: a triangle in the plane z = 5: (10,0), (14,0), (10,4).
// Rays start at (x, y, 0) with direction (0, 0, 2), so t is half the plane's z.

const QUAD: [[f32; 3]; 4] = [[-1.0, -1.0, 2.0], [3.0, -1.0, 2.0], [-1.0, 3.0, 2.0], [3.0, 3.0, 2.0]];
const QUAD_TRIANGLES: [[u32; 3]; 2] = [[0, 1, 2], [1, 3, 2]];
const FAR_TRIANGLE: [[f32; 3]; 3] = [[10.0, 0.0, 5.0], [14.0, 0.0, 5.0], [10.0, 4.0, 5.0]];
const DIRECTION: [f32; 3] = [0.0, 0.0, 2.0];

/// (t, geomID, primID, u, v) of the ray through (x, y), from the geometry above.
fn expected_hit(x: f32, y: f32) -> Option<(f32, u32, u32, f32, f32)> {
    if (-1.0..=3.0).contains(&x) && (-1.0..=3.0).contains(&y) {
        if (x + 1.0) + (y + 1.0) < 4.0 {
            // p - p0 = u (4, 0) + v (0, 4)
            Some((1.0, 0, 0, (x + 1.0) / 4.0, (y + 1.0) / 4.0))
        } else {
            // p - q0 = u (0, 4) + v (-4, 4), q0 = (3, -1)
            let v = (3.0 - x) / 4.0;
            Some((1.0, 0, 1, (y + 1.0) / 4.0 - v, v))
        }
    } else if x >= 10.0 && y >= 0.0 && (x - 10.0) + y <= 4.0 {
        Some((2.5, 1, 0, (x - 10.0) / 4.0, y / 4.0))
    } else {
        None
    }
}

/// Ray start points: hits on both triangles of the quad, on the far triangle, and misses; no
/// point lies on an edge.
const POINTS: [(f32, f32); 16] = [
    (0.0, 0.0),
    (2.0, 1.5),
    (0.5, -0.5),
    (11.0, 1.0),
    (50.0, 0.0),
    (1.0, 2.5),
    (12.5, 0.5),
    (-5.0, 0.0),
    (-0.75, 2.5),
    (2.9, 2.9),
    (10.25, 3.25),
    (0.0, 40.0),
    (1.25, 0.25),
    (13.5, 0.25),
    (2.5, -0.9),
    (-0.2, -0.6),
];

const SENTINEL_WORD: u32 = 0x5A5A_5A5A;

/// Both hints: results must not depend on them.
const COHERENCES: [Coherence; 2] = [Coherence::Incoherent, Coherence::Coherent];

fn analytic_scene() -> Scene {
    let device = Device::new().expect("device");
    let mut builder = SceneBuilder::new(&device).expect("scene");
    assert_eq!(builder.add_triangle_mesh(&QUAD, &QUAD_TRIANGLES).expect("quad"), 0);
    assert_eq!(builder.add_triangle_mesh(&FAR_TRIANGLE, &[[0, 1, 2]]).expect("triangle"), 1);
    builder.commit().expect("commit")
}

fn assert_close(what: &str, actual: f32, expected: f32) {
    assert!((actual - expected).abs() <= 1e-5, "{what}: got {actual}, expected {expected}");
}

/// Checks one lane's hit against the analytic answer, including that Embree wrote the 4.3+
/// `instPrimID` word (preset to a sentinel) inside the struct.
#[allow(clippy::too_many_arguments)]
fn check_lane(
    what: &str,
    (x, y): (f32, f32),
    tfar: f32,
    geom: u32,
    prim: u32,
    u: f32,
    v: f32,
    normal: [f32; 3],
    inst_prim_id: u32,
) {
    match expected_hit(x, y) {
        Some((t, g, p, eu, ev)) => {
            assert_close(&format!("{what} ({x}, {y}) t"), tfar, t);
            assert_eq!((geom, prim), (g, p), "{what} ({x}, {y}) geomID, primID");
            assert_close(&format!("{what} ({x}, {y}) u"), u, eu);
            assert_close(&format!("{what} ({x}, {y}) v"), v, ev);
            let len = (normal[0] * normal[0] + normal[1] * normal[1] + normal[2] * normal[2]).sqrt();
            assert!(
                normal[0].abs() < 1e-5 && normal[1].abs() < 1e-5 && normal[2] > 0.0 && len > 0.0,
                "{what} ({x}, {y}) Ng {normal:?}, expected along +z ((p1 - p0) x (p2 - p0))"
            );
            assert_eq!(inst_prim_id, INVALID_GEOMETRY_ID, "{what} ({x}, {y}) instPrimID not written");
        }
        None => {
            assert_eq!(geom, INVALID_GEOMETRY_ID, "{what} ({x}, {y}) should miss");
            assert_eq!(tfar, f32::INFINITY, "{what} ({x}, {y}) tfar changed on a miss");
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Guarded buffers: the struct sits between 64 bytes of sentinel before and 256 after.

const GUARD_BEFORE: usize = 64;
const GUARD_AFTER: usize = 256;
const GUARD_BYTE: u8 = 0xA5;

struct Guarded<T> {
    base: *mut u8,
    layout: Layout,
    _marker: std::marker::PhantomData<T>,
}

impl<T: Copy> Guarded<T> {
    fn new(value: T) -> Self {
        assert!(align_of::<T>() <= GUARD_BEFORE);
        let layout = Layout::from_size_align(GUARD_BEFORE + size_of::<T>() + GUARD_AFTER, 64).unwrap();
        // SAFETY: the layout has a nonzero size.
        let base = unsafe { alloc(layout) };
        assert!(!base.is_null());
        // SAFETY: `base` is valid for `layout.size()` bytes; the value lands at a 64-byte
        // aligned offset, which satisfies T's alignment.
        unsafe {
            std::ptr::write_bytes(base, GUARD_BYTE, layout.size());
            std::ptr::write(base.add(GUARD_BEFORE) as *mut T, value);
        }
        Guarded { base, layout, _marker: std::marker::PhantomData }
    }

    fn value(&mut self) -> &mut T {
        // SAFETY: initialized in `new`, aligned, and borrowed exclusively through `&mut self`.
        unsafe { &mut *(self.base.add(GUARD_BEFORE) as *mut T) }
    }

    /// The first guard byte that changed, as (offset from the struct's start, new value).
    fn first_changed_guard(&self) -> Option<(isize, u8)> {
        let size = size_of::<T>();
        (0..GUARD_BEFORE).chain(GUARD_BEFORE + size..GUARD_BEFORE + size + GUARD_AFTER).find_map(|i| {
            // SAFETY: in bounds of the allocation; volatile so the check reads memory rather
            // than what the compiler believes it holds.
            let byte = unsafe { std::ptr::read_volatile(self.base.add(i)) };
            (byte != GUARD_BYTE).then_some((i as isize - GUARD_BEFORE as isize, byte))
        })
    }

    /// Panics naming the first guard byte that changed.
    fn assert_guards_untouched(&self, what: &str) {
        if let Some((offset, byte)) = self.first_changed_guard() {
            let size = size_of::<T>();
            panic!("{what}: the byte at offset {offset} of the {size}-byte struct's guards changed to {byte:#04x}");
        }
    }

    fn as_mut_ptr(&mut self) -> *mut T {
        // SAFETY: in bounds; see `value`.
        unsafe { self.base.add(GUARD_BEFORE) as *mut T }
    }
}

impl<T> Drop for Guarded<T> {
    fn drop(&mut self) {
        // SAFETY: allocated in `new` with this layout.
        unsafe { dealloc(self.base, self.layout) };
    }
}

/// `struct RTCRayHit` as the Embree 4.2 headers (and `embree4-sys`) declare it: 80 bytes.
#[repr(C, align(16))]
#[derive(Clone, Copy)]
struct RayHit42 {
    ray: RTCRay,
    hit: [u32; 8],
}

#[test]
fn embree_4_2_ray_hit_layout_is_overrun_by_linked_embree() {
    // Why the binding exists: the linked Embree writes instPrimID at byte 80, just past a
    // 4.2-layout struct. This also shows that the guard check below sees such writes.
    let scene = analytic_scene();
    let mut hit = [0u32; 8];
    hit[6] = INVALID_GEOMETRY_ID; // geomID
    let mut guarded = Guarded::new(RayHit42 { ray: Ray::new([0.0; 3], DIRECTION, 0.0, f32::INFINITY), hit });
    // SAFETY: the pointer is valid for the 96 bytes Embree 4.4 writes: the 80-byte struct plus
    // its 256-byte guard, all inside one allocation.
    unsafe {
        reference::embree::sys::rtcIntersect1(
            scene.as_raw(),
            guarded.as_mut_ptr() as *mut RTCRayHit,
            std::ptr::null_mut(),
        )
    };
    assert_eq!(guarded.value().hit[6], 0, "the ray should hit geometry 0");
    let changed = guarded.first_changed_guard();
    assert!(
        matches!(changed, Some((80..=83, _))),
        "expected Embree to write bytes 80..84 past an 80-byte RTCRayHit, first change: {changed:?}"
    );
}

#[test]
fn intersect1_writes_nothing_past_struct() {
    let scene = analytic_scene();
    for (&(x, y), coherence) in POINTS.iter().flat_map(|p| COHERENCES.map(|c| (p, c))) {
        let mut ray = RayHit::new([x, y, 0.0], DIRECTION);
        ray.hit.instPrimID[0] = SENTINEL_WORD;
        let mut guarded = Guarded::new(ray);
        scene.intersect1_with(guarded.value(), coherence);
        guarded.assert_guards_untouched(&format!("rtcIntersect1 {coherence:?}"));
        let r = *guarded.value();
        let n = [r.hit.Ng_x, r.hit.Ng_y, r.hit.Ng_z];
        let inst_prim = if r.hit.geomID == INVALID_GEOMETRY_ID { INVALID_GEOMETRY_ID } else { r.hit.instPrimID[0] };
        check_lane("rtcIntersect1", (x, y), r.ray.tfar, r.hit.geomID, r.hit.primID, r.hit.u, r.hit.v, n, inst_prim);
        if let Some(hit) = r.hit() {
            assert_eq!((hit.geom_id, hit.prim_id, hit.t), (r.hit.geomID, r.hit.primID, r.ray.tfar));
        }
    }
}

/// Casts the 16 points in packets of N (the last lane of each packet inactive), checks every
/// active lane against the analytic answer, that inactive lanes are untouched, and the guards.
macro_rules! intersect_packet_test {
    ($name:ident, $method:ident, $packet:ty, $n:literal, $call:literal) => {
        #[test]
        fn $name() {
            let scene = analytic_scene();
            for (chunk, coherence) in POINTS.chunks($n).flat_map(|c| COHERENCES.map(|h| (c, h))) {
                let mut packet = <$packet>::new();
                let mut valid = [-1; $n];
                valid[$n - 1] = 0;
                for (lane, &(x, y)) in chunk.iter().enumerate() {
                    packet.set(lane, [x, y, 0.0], DIRECTION, 0.0, f32::INFINITY);
                    packet.hit.instPrimID[0][lane] = SENTINEL_WORD;
                    packet.ray.id[lane] = lane as u32;
                }
                let before = packet;
                let mut guarded = Guarded::new(packet);
                scene.$method(&valid, guarded.value(), coherence);
                guarded.assert_guards_untouched(&format!("{} {coherence:?}", $call));
                let p = *guarded.value();
                for (lane, &point) in chunk.iter().enumerate() {
                    if valid[lane] == 0 {
                        assert_eq!(p.ray.tfar[lane], before.ray.tfar[lane], "{} inactive lane tfar", $call);
                        assert_eq!(p.hit.geomID[lane], before.hit.geomID[lane], "{} inactive lane geomID", $call);
                        assert_eq!(p.hit.instPrimID[0][lane], SENTINEL_WORD, "{} inactive lane instPrimID", $call);
                        continue;
                    }
                    let n = [p.hit.Ng_x[lane], p.hit.Ng_y[lane], p.hit.Ng_z[lane]];
                    let inst_prim = if p.hit.geomID[lane] == INVALID_GEOMETRY_ID {
                        INVALID_GEOMETRY_ID
                    } else {
                        p.hit.instPrimID[0][lane]
                    };
                    check_lane(
                        $call,
                        point,
                        p.ray.tfar[lane],
                        p.hit.geomID[lane],
                        p.hit.primID[lane],
                        p.hit.u[lane],
                        p.hit.v[lane],
                        n,
                        inst_prim,
                    );
                    assert_eq!(p.hit(lane).map(|h| h.geom_id), expected_hit(point.0, point.1).map(|e| e.1));
                }
            }
        }
    };
}

intersect_packet_test!(intersect4_writes_nothing_past_struct, intersect4_with, RayHit4, 4, "rtcIntersect4");
intersect_packet_test!(intersect8_writes_nothing_past_struct, intersect8_with, RayHit8, 8, "rtcIntersect8");
intersect_packet_test!(intersect16_writes_nothing_past_struct, intersect16_with, RayHit16, 16, "rtcIntersect16");

#[test]
fn occluded1_writes_nothing_past_struct() {
    let scene = analytic_scene();
    for (&(x, y), coherence) in POINTS.iter().flat_map(|p| COHERENCES.map(|c| (p, c))) {
        for tfar in [f32::INFINITY, 0.5] {
            let mut guarded = Guarded::new(Ray::new([x, y, 0.0], DIRECTION, 0.0, tfar));
            scene.occluded1_with(guarded.value(), coherence);
            guarded.assert_guards_untouched(&format!("rtcOccluded1 {coherence:?}"));
            let ray = *guarded.value();
            // Every blocker is at t >= 1, so the segment [0, 0.5] is never occluded.
            let expected = tfar > 1.0 && expected_hit(x, y).is_some();
            assert_eq!(ray.is_occluded(), expected, "rtcOccluded1 ({x}, {y}) tfar {tfar}");
            if !expected {
                assert_eq!(ray.tfar, tfar, "rtcOccluded1 ({x}, {y}) tfar changed without a hit");
            }
        }
    }
}

macro_rules! occluded_packet_test {
    ($name:ident, $method:ident, $packet:ty, $n:literal, $call:literal) => {
        #[test]
        fn $name() {
            let scene = analytic_scene();
            for (tfar, coherence) in [f32::INFINITY, 0.5].into_iter().flat_map(|t| COHERENCES.map(|c| (t, c))) {
                for chunk in POINTS.chunks($n) {
                    let mut packet = <$packet>::new();
                    let mut valid = [-1; $n];
                    valid[$n - 1] = 0;
                    for (lane, &(x, y)) in chunk.iter().enumerate() {
                        packet.set(lane, [x, y, 0.0], DIRECTION, 0.0, tfar);
                    }
                    let mut guarded = Guarded::new(packet);
                    scene.$method(&valid, guarded.value(), coherence);
                    guarded.assert_guards_untouched(&format!("{} {coherence:?}", $call));
                    let p = *guarded.value();
                    for (lane, &(x, y)) in chunk.iter().enumerate() {
                        let expected = valid[lane] != 0 && tfar > 1.0 && expected_hit(x, y).is_some();
                        assert_eq!(p.is_occluded(lane), expected, "{} ({x}, {y}) tfar {tfar}", $call);
                        if !expected {
                            assert_eq!(p.tfar[lane], tfar, "{} ({x}, {y}) tfar changed", $call);
                        }
                    }
                }
            }
        }
    };
}

occluded_packet_test!(occluded4_writes_nothing_past_struct, occluded4_with, Ray4, 4, "rtcOccluded4");
occluded_packet_test!(occluded8_writes_nothing_past_struct, occluded8_with, Ray8, 8, "rtcOccluded8");
occluded_packet_test!(occluded16_writes_nothing_past_struct, occluded16_with, Ray16, 16, "rtcOccluded16");

#[test]
fn intersect16_treats_any_nonzero_valid_entry_as_active() {
    let scene = analytic_scene();
    let mut packet = RayHit16::new();
    for (lane, &(x, y)) in POINTS.iter().enumerate() {
        packet.set(lane, [x, y, 0.0], DIRECTION, 0.0, f32::INFINITY);
    }
    let mut valid = [0; 16];
    valid[0] = 1; // not -1: the wrapper normalizes it
    scene.intersect16(&valid, &mut packet);
    assert_eq!(packet.hit(0).map(|h| h.prim_id), Some(0));
    assert_eq!(packet.hit(1), None, "inactive lane 1 was traced");
}

#[test]
fn intersect1_respects_tnear_and_tfar() {
    let scene = analytic_scene();
    // The quad is at t = 1; starting past it or ending before it misses.
    for (tnear, tfar) in [(1.5, f32::INFINITY), (0.0, 0.5)] {
        let mut ray = RayHit::with_segment([0.0, 0.0, 0.0], DIRECTION, tnear, tfar);
        scene.intersect1(&mut ray);
        assert_eq!(ray.hit(), None, "segment [{tnear}, {tfar}]");
    }
}

#[test]
fn empty_scene_commits_and_misses() {
    let device = Device::new().expect("device");
    let scene = SceneBuilder::new(&device).expect("scene").commit().expect("commit");
    let mut ray = RayHit::new([0.0; 3], [0.0, 0.0, 1.0]);
    scene.intersect1(&mut ray);
    assert_eq!(ray.hit(), None);
}

#[test]
fn scene_bounds_enclose_all_meshes() {
    let bounds = analytic_scene().bounds();
    assert_eq!(bounds.lower, [-1.0, -1.0, 2.0]);
    assert_eq!(bounds.upper, [14.0, 4.0, 5.0]);
}

// ---------------------------------------------------------------------------------------------
// Filters

/// The quad of the analytic scene with a "hole" (u < 0.5 on triangle 0 rejected), over a
/// backstop plane at z = 4 (geometry 1); filter candidates are recorded.
fn holed_scene() -> (Scene, Arc<Mutex<Vec<FilterHit>>>) {
    let device = Device::new().expect("device");
    let mut builder = SceneBuilder::new(&device).expect("scene");
    let seen = Arc::new(Mutex::new(Vec::new()));
    let record = Arc::clone(&seen);
    let quad = builder
        .add_triangle_mesh_with_filter(&QUAD, &QUAD_TRIANGLES, move |hit: &FilterHit| {
            record.lock().unwrap().push(*hit);
            !(hit.prim_id == 0 && hit.u < 0.5)
        })
        .expect("quad");
    let backstop = [[-10.0, -10.0, 4.0], [10.0, -10.0, 4.0], [-10.0, 10.0, 4.0], [10.0, 10.0, 4.0]];
    let plane = builder.add_triangle_mesh(&backstop, &[[0, 1, 2], [1, 3, 2]]).expect("backstop");
    assert_eq!((quad, plane), (0, 1));
    (builder.commit().expect("commit"), seen)
}

#[test]
fn filter_rejecting_hit_lets_ray_reach_geometry_behind() {
    let (scene, seen) = holed_scene();
    // (0, 0): triangle 0, u = 0.25: rejected; the ray goes on to the backstop at t = 2.
    let mut through = RayHit::new([0.0, 0.0, 0.0], DIRECTION);
    scene.intersect1(&mut through);
    let hit = through.hit().expect("backstop hit");
    assert_eq!(hit.geom_id, 1);
    assert_close("t through the hole", hit.t, 2.0);

    // (1.25, 0.25): triangle 0, u = 0.5625: accepted.
    let mut solid = RayHit::new([1.25, 0.25, 0.0], DIRECTION);
    scene.intersect1(&mut solid);
    let hit = solid.hit().expect("quad hit");
    assert_eq!((hit.geom_id, hit.prim_id), (0, 0));
    assert_close("t on the quad", hit.t, 1.0);

    let seen = seen.lock().unwrap();
    let candidate = seen.iter().find(|c| c.origin == [0.0, 0.0, 0.0]).expect("filter saw the (0, 0) ray");
    assert_eq!((candidate.geom_id, candidate.prim_id), (0, 0));
    assert_close("filter t", candidate.t, 1.0);
    assert_close("filter u", candidate.u, 0.25);
    assert_close("filter v", candidate.v, 0.25);
    assert_eq!(candidate.direction, DIRECTION);
}

/// What the context filter below reads and writes: the hole's edge, per query, and the
/// candidates it saw.
struct HoleContext {
    edge: f32,
    seen: std::cell::RefCell<Vec<(u32, u32)>>,
}

#[test]
fn context_filter_reads_and_writes_the_context_each_query_passes() {
    let device = Device::new().expect("device");
    let mut builder = SceneBuilder::<HoleContext>::with_context(&device).expect("scene");
    builder
        .add_triangle_mesh_with_context_filter(&QUAD, &QUAD_TRIANGLES, |hit: &FilterHit, context: &HoleContext| {
            context.seen.borrow_mut().push((hit.ray_id, hit.prim_id));
            !(hit.prim_id == 0 && hit.u < context.edge)
        })
        .expect("quad");
    let backstop = [[-10.0, -10.0, 4.0], [10.0, -10.0, 4.0], [-10.0, 10.0, 4.0], [10.0, 10.0, 4.0]];
    builder.add_triangle_mesh(&backstop, &[[0, 1, 2], [1, 3, 2]]).expect("backstop");
    let scene = builder.commit().expect("commit");
    // (0, 0) meets triangle 0 at u = 0.25: a hole for an edge of 0.5, solid for 0.1.
    for (edge, geom, t) in [(0.5, 1, 2.0), (0.1, 0, 1.0)] {
        let context = HoleContext { edge, seen: Default::default() };
        let mut ray = RayHit::new([0.0, 0.0, 0.0], DIRECTION);
        ray.ray.id = 7;
        scene.intersect1_in(&mut ray, Coherence::Incoherent, &context);
        let hit = ray.hit().expect("a hit");
        assert_eq!(hit.geom_id, geom, "edge {edge}");
        assert_close("t", hit.t, t);
        assert_eq!(context.seen.borrow().as_slice(), &[(7, 0)], "edge {edge}");

        // Packets and occlusion queries carry their context too.
        let context = HoleContext { edge, seen: Default::default() };
        let mut rays = RayHit16::new();
        let mut valid = [0; 16];
        for lane in [3, 9] {
            rays.set(lane, [0.0, 0.0, 0.0], DIRECTION, 0.0, f32::INFINITY);
            rays.ray.id[lane] = lane as u32;
            valid[lane] = -1;
        }
        scene.intersect16_in(&valid, &mut rays, Coherence::Coherent, &context);
        for lane in [3, 9] {
            assert_eq!(rays.hit(lane).expect("a hit").geom_id, geom, "edge {edge}, lane {lane}");
        }
        let mut seen = context.seen.borrow().clone();
        seen.sort();
        assert_eq!(seen, [(3, 0), (9, 0)], "edge {edge}");
        let context = HoleContext { edge: 1.0, seen: Default::default() };
        let mut shadow = Ray::new([0.0, 0.0, 0.0], DIRECTION, 0.0, 1.5);
        scene.occluded1_in(&mut shadow, Coherence::Incoherent, &context);
        assert!(!shadow.is_occluded(), "the whole of triangle 0 is a hole below the backstop");
        assert_eq!(context.seen.borrow().len(), 1);
    }
}

#[test]
fn filter_runs_for_packets_occlusion_and_coherent_queries() {
    let (scene, _) = holed_scene();
    let points = [(0.0, 0.0), (1.25, 0.25), (2.0, 1.5), (-0.5, 0.5)];
    // Expected geometry per point: hole -> backstop (1), else quad (0).
    let expected = [1, 0, 0, 1];

    for coherence in COHERENCES {
        let mut packet = RayHit16::new();
        let mut valid = [0; 16];
        for (lane, &(x, y)) in points.iter().enumerate() {
            packet.set(lane, [x, y, 0.0], DIRECTION, 0.0, f32::INFINITY);
            valid[lane] = -1;
        }
        scene.intersect16_with(&valid, &mut packet, coherence);
        for (lane, &geom) in expected.iter().enumerate() {
            let got = packet.hit(lane).map(|h| h.geom_id);
            assert_eq!(got, Some(geom), "rtcIntersect16 {coherence:?} lane {lane}");
        }

        // Occlusion up to t = 1.5 sees only the quad: blocked where it is solid, open at holes.
        let mut shadow = Ray16::new();
        for (lane, &(x, y)) in points.iter().enumerate() {
            shadow.set(lane, [x, y, 0.0], DIRECTION, 0.0, 1.5);
        }
        scene.occluded16_with(&valid, &mut shadow, coherence);
        for (lane, &geom) in expected.iter().enumerate() {
            assert_eq!(shadow.is_occluded(lane), geom == 0, "rtcOccluded16 {coherence:?} lane {lane}");
        }
        for (lane, &(x, y)) in points.iter().enumerate() {
            let mut ray = Ray::new([x, y, 0.0], DIRECTION, 0.0, 1.5);
            scene.occluded1_with(&mut ray, coherence);
            assert_eq!(ray.is_occluded(), expected[lane] == 0, "rtcOccluded1 {coherence:?} ({x}, {y})");
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Errors

#[test]
fn add_triangle_mesh_rejects_empty_mesh() {
    let device = Device::new().expect("device");
    let mut builder = SceneBuilder::new(&device).expect("scene");
    assert_eq!(
        builder.add_triangle_mesh(&[], &[]),
        Err(Error::EmptyMesh { vertices: 0, triangles: 0 })
    );
    assert_eq!(
        builder.add_triangle_mesh(&QUAD, &[]),
        Err(Error::EmptyMesh { vertices: 4, triangles: 0 })
    );
    assert_eq!(builder.mesh_count(), 0);
    // The builder is still usable afterwards.
    assert_eq!(builder.add_triangle_mesh(&QUAD, &QUAD_TRIANGLES), Ok(0));
}

#[test]
fn add_triangle_mesh_rejects_index_out_of_range() {
    let device = Device::new().expect("device");
    let mut builder = SceneBuilder::new(&device).expect("scene");
    let error = builder.add_triangle_mesh(&QUAD, &[[0, 1, 2], [1, 4, 2]]).unwrap_err();
    assert_eq!(error, Error::IndexOutOfRange { triangle: 1, corner: 1, index: 4, vertex_count: 4 });
    assert_eq!(error.code(), None);
    assert!(error.to_string().contains("triangle 1"), "{error}");
}

#[test]
fn add_triangle_mesh_rejects_non_finite_vertex() {
    let device = Device::new().expect("device");
    let mut builder = SceneBuilder::new(&device).expect("scene");
    let mut positions = QUAD;
    positions[2][1] = f32::NAN;
    match builder.add_triangle_mesh(&positions, &QUAD_TRIANGLES) {
        Err(Error::NonFiniteVertex { vertex: 2, .. }) => {}
        other => panic!("expected NonFiniteVertex for vertex 2, got {other:?}"),
    }
    positions[2][1] = f32::INFINITY;
    assert!(matches!(
        builder.add_triangle_mesh(&positions, &QUAD_TRIANGLES),
        Err(Error::NonFiniteVertex { vertex: 2, .. })
    ));
}

#[test]
fn device_with_config_rejects_interior_nul() {
    let error = Device::with_config("threads=1\0verbose=3").unwrap_err();
    assert_eq!(error, Error::ConfigContainsNul { config: "threads=1\0verbose=3".into(), position: 9 });
}

#[test]
fn device_with_malformed_config_gives_embree_error() {
    // Embree's own parser rejects this; the binding turns its code and message into a variant.
    let error = Device::with_config("threads=abc").unwrap_err();
    match &error {
        Error::Unknown { call: "rtcNewDevice", message } => {
            assert!(message.contains("integer expected"), "Embree's message: {message:?}")
        }
        other => panic!("expected Error::Unknown from rtcNewDevice, got {other:?}"),
    }
    assert_eq!(error.code(), Some(reference::embree::sys::RTCError::UNKNOWN));
}

#[test]
fn device_with_config_accepts_settings() {
    let device = Device::with_config("threads=1,verbose=0").expect("device");
    assert_eq!(device.version().0, 4);
}

// ---------------------------------------------------------------------------------------------
// Threads

fn assert_send_sync<T: Send + Sync>() {}
fn assert_send<T: Send>() {}

#[test]
fn device_and_scene_are_send_and_sync() {
    assert_send_sync::<Device>();
    assert_send_sync::<Scene>();
    assert_send::<SceneBuilder>();
}

#[test]
fn scene_answers_queries_from_several_threads() {
    let (scene, _) = holed_scene();
    let scene = &scene;
    let cast = |offset: f32| -> Vec<Option<(u32, u32)>> {
        (0..2000)
            .map(|i| {
                let x = -2.0 + ((i as f32 * 0.37 + offset) % 6.0);
                let y = -2.0 + ((i as f32 * 0.61 + offset) % 6.0);
                let mut ray = RayHit::new([x, y, 0.0], DIRECTION);
                scene.intersect1(&mut ray);
                ray.hit().map(|h| (h.geom_id, h.prim_id))
            })
            .collect()
    };
    let serial: Vec<_> = (0..4).map(|t| cast(t as f32 * 0.1)).collect();
    let parallel: Vec<_> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..4).map(|t| s.spawn(move || cast(t as f32 * 0.1))).collect();
        handles.into_iter().map(|h| h.join().expect("query thread")).collect()
    });
    assert_eq!(serial, parallel);
    assert!(serial[0].contains(&Some((1, 0))) && serial[0].contains(&Some((0, 0))), "both meshes should be hit");
}

#[test]
fn scene_moves_to_another_thread_and_outlives_device_handle() {
    let device = Device::new().expect("device");
    let mut builder = SceneBuilder::new(&device).expect("scene");
    builder.add_triangle_mesh(&QUAD, &QUAD_TRIANGLES).expect("quad");
    drop(device); // the scene keeps its own reference
    let scene = std::thread::spawn(move || builder.commit().expect("commit")).join().expect("thread");
    let mut ray = RayHit::new([0.0, 0.0, 0.0], DIRECTION);
    std::thread::spawn(move || {
        scene.intersect1(&mut ray);
        assert_eq!(ray.hit().map(|h| h.prim_id), Some(0));
    })
    .join()
    .expect("query thread");
}
