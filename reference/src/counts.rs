//! What the passes count as they go: rays by pass, lighting-equation evaluations and texture
//! lookups, the alpha tests' texture work, and per band their sum with the shading time
//! (`BandStats`). The lowest layer: every layer above adds to these.

use serde::Serialize;

/// Texture work counted by the alpha tests in Embree's filters (kept in the query's
/// [`crate::filters::FilterContext`], added to the band's stats).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct TextureCounters {
    /// Neighbour-pixel rays intersected with a triangle's plane for derivatives.
    pub derivative_rays: u64,
    /// Alpha tests run by Embree filters.
    pub alpha_tests: u64,
    /// Filtered texture lookups (trilinear or bilinear).
    pub samples: u64,
}

impl std::ops::Add for TextureCounters {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Self { derivative_rays: self.derivative_rays + o.derivative_rays, alpha_tests: self.alpha_tests + o.alpha_tests, samples: self.samples + o.samples }
    }
}

impl std::ops::Sub for TextureCounters {
    type Output = Self;
    /// The work between two readings of the same counters (`later - earlier`).
    fn sub(self, o: Self) -> Self {
        Self { derivative_rays: self.derivative_rays - o.derivative_rays, alpha_tests: self.alpha_tests - o.alpha_tests, samples: self.samples - o.samples }
    }
}

/// Counts of lighting-equation evaluations.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct ShadingCounts {
    /// `light_components` calls per hit (Phong).
    pub lit_evaluations: u64,
    /// `light_components` calls per vertex (Gouraud cache).
    pub gouraud_vertices: u64,
    /// `light_components` calls per face (Flat cache).
    pub flat_faces: u64,
    /// Spot factors evaluated (lights × evaluations, only with a spot model on).
    pub spot_evaluations: u64,
    /// Texture lookups (maps, unlit textures, glass, alpha tests).
    pub texture_samples: u64,
    /// Alpha tests run inside Embree filters.
    pub alpha_tests: u64,
}

impl std::ops::Add for ShadingCounts {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Self {
            lit_evaluations: self.lit_evaluations + o.lit_evaluations,
            gouraud_vertices: self.gouraud_vertices + o.gouraud_vertices,
            flat_faces: self.flat_faces + o.flat_faces,
            spot_evaluations: self.spot_evaluations + o.spot_evaluations,
            texture_samples: self.texture_samples + o.texture_samples,
            alpha_tests: self.alpha_tests + o.alpha_tests,
        }
    }
}

/// Rays (and ray-like plane intersections) cast, per effect.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct RayCounts {
    /// Camera rays into the opaque scene (pass 1 and light markers).
    pub primary: u64,
    /// Re-cast camera rays that skip light markers, to find the pass-1 hit behind one.
    pub marker_recast: u64,
    /// Camera rays into halo objects' scenes (pass 2).
    pub halo_objects: u64,
    /// Camera rays into the glass scene (pass 3).
    pub glass: u64,
    /// Camera rays into inflated halo meshes (pass 4).
    pub halos: u64,
    /// Neighbour-pixel rays intersected with a triangle's plane for texture derivatives.
    pub texture_derivative: u64,
    /// Of the camera rays above, those read from the contract's log instead of cast (a
    /// hypothesis rendered from a kept contract, `crate::Contract`).
    pub replayed: u64,
}

impl std::ops::Add for RayCounts {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Self {
            primary: self.primary + o.primary,
            marker_recast: self.marker_recast + o.marker_recast,
            halo_objects: self.halo_objects + o.halo_objects,
            glass: self.glass + o.glass,
            halos: self.halos + o.halos,
            texture_derivative: self.texture_derivative + o.texture_derivative,
            replayed: self.replayed + o.replayed,
        }
    }
}

/// What one band of rows adds to the stats (summed over the bands when the frame is done).
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct BandStats {
    pub(crate) rays: RayCounts,
    pub(crate) shading: ShadingCounts,
    pub(crate) shading_time: std::time::Duration,
}

impl std::ops::Add for BandStats {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Self { rays: self.rays + o.rays, shading: self.shading + o.shading, shading_time: self.shading_time + o.shading_time }
    }
}
