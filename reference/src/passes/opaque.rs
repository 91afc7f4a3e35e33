//! Pass 1, opaque objects: the nearest front-facing hit of each sample in the opaque Embree
//! scene (back faces were culled when it was built, alpha holes are rejected by its filters),
//! and the colour of passes 1–2 once pass 2 has decided which surface owns the depth.
//!
//! The light markers are in the same scene (they are drawn with the same state, in pass 5): a
//! lane whose nearest hit is a marker keeps it for pass 5 and is cast again with the
//! `SKIP_MARKERS` flag, which the markers' filter rejects, to find the pass-1 surface behind.

use glam::DVec3;

use crate::counts::BandStats;
use crate::filters::SKIP_MARKERS;
use crate::sample::{Color, Sample};
use crate::surface::Surfaces;
use crate::trace::{DepthStencil, Hit, Packet, Scratch, Shaded, Tracer};
use crate::PACKET;

/// What pass 1 finds per lane.
pub(crate) struct Pass1<'g> {
    /// The nearest pass-1 surface.
    pub(crate) hits: [Option<Hit<'g>>; PACKET],
    /// A light marker nearer than it (for pass 5).
    pub(crate) markers: [Option<Hit<'g>>; PACKET],
}

/// Pass 1 for packet `pk`. (Lanes index several parallel arrays, hence the index loops.)
#[allow(clippy::needless_range_loop)]
pub(crate) fn pass<'a>(t: &Tracer<'a>, pk: &Packet, st: &mut BandStats, scratch: &mut Scratch) -> Pass1<'a> {
    let mut hits: [Option<Hit>; PACKET] = [None; PACKET];
    let mut markers: [Option<Hit>; PACKET] = [None; PACKET];
    let geometry = t.geometry;
    let Some(op) = &geometry.opaque else { return Pass1 { hits, markers } };
    let tfar = [t.far; PACKET];
    let found = t.query(scratch, op, pk, &pk.valid, &tfar, 0);
    st.rays.primary += pk.n;
    let mut recast = [0i32; PACKET];
    let mut nr = 0;
    for lane in 0..PACKET {
        if let Some((gi, tri, h)) = found[lane] {
            let hit = Tracer::exact(gi, tri, &h, pk.rays.view_dirs[lane]);
            if gi.pass == scene::Pass::LightMarkers {
                markers[lane] = Some(hit);
                recast[lane] = -1;
                nr += 1;
            } else {
                hits[lane] = Some(hit);
            }
        }
    }
    if nr > 0 {
        let behind = t.query(scratch, op, pk, &recast, &tfar, SKIP_MARKERS);
        st.rays.marker_recast += nr;
        for lane in 0..PACKET {
            if recast[lane] != 0 {
                hits[lane] = behind[lane].map(|(gi, tri, h)| Tracer::exact(gi, tri, &h, pk.rays.view_dirs[lane]));
            }
        }
    }
    Pass1 { hits, markers }
}

/// The colour of passes 1–2 into `out`: each valid lane's depth owner shaded, or the clear
/// colour where nothing was hit. Under MSAA a lane whose owner is the triangle `shaded` holds
/// for it (shaded at the same pixel centre by an earlier sample) takes that colour.
pub(crate) fn color(t: &Tracer, surfaces: &Surfaces, pk: &Packet, ds: &DepthStencil, st: &mut BandStats, out: &mut [Sample; PACKET], shaded: &mut [Shaded; PACKET]) {
    let rays = &pk.rays;
    let reuse = rays.shade_at_centre;
    for (lane, s) in out.iter_mut().enumerate() {
        if pk.valid[lane] == 0 {
            continue;
        }
        *s = match &ds.owner[lane] {
            Some(h) => {
                let (rgb, specular) = match shaded[lane] {
                    Some((object, tri, rgb, specular)) if reuse && object == h.g.object && tri == h.tri => (rgb, specular),
                    _ => {
                        let (at, dir) = h.shaded(rays, lane);
                        let (rgb, specular) = if t.keep_specular {
                            surfaces.shade_with_specular(&at, dir, rays.pixels[lane], rays.centred, st)
                        } else {
                            (surfaces.shade(&at, dir, rays.pixels[lane], rays.centred, st), 0.0)
                        };
                        // (Only a colour taken at the centre holds for the pixel's other samples:
                        // where the centre's ray misses the triangle's plane, the sample's own
                        // hit is shaded.)
                        if reuse && dir == rays.shade_dirs[lane] {
                            shaded[lane] = Some((h.g.object, h.tri, rgb, specular));
                        }
                        (rgb, specular)
                    }
                };
                Sample {
                    color: Color::opaque(rgb),
                    depth: h.t,
                    normal: if t.keep_normal { surfaces.normal(h) } else { DVec3::ZERO },
                    object: h.g.object as u32 + 1,
                    halo_last: 0,
                    glass_last: 0,
                    halos_drawn: 0,
                    specular: crate::sample::quantize(specular),
                }
            }
            None => Sample { color: t.clear, depth: 0.0, normal: DVec3::ZERO, object: 0, halo_last: 0, glass_last: 0, halos_drawn: 0, specular: 0 },
        };
    }
}
