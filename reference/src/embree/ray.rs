//! Ray and hit records in the 4.4 layout, single and in packets of 4, 8 and 16 (SoA), and
//! the [`Hit`] read back from them.

use super::{sys, GeometryId, INVALID_GEOMETRY_ID};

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
