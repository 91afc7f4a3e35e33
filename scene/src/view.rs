//! Debug views: what a frame shows instead of its final colour, and how each quantity becomes a
//! colour. Both renderers take the same [`View`] names and colour every view with the functions
//! here (the realtime renderer with their WGSL twins in `realtime/src/shaders/view.wgsl`), so any
//! view of one renderer can be compared with the same view of the other.
//!
//! | name | shows | colour |
//! |---|---|---|
//! | `color` | the frame (default) | as rendered |
//! | `stencil` | the stencil buffer after the frame | each set bit adds its [`STENCIL_PALETTE`] colour (clamped) |
//! | `depth` | linear view depth of the depth owner | `1 − 0.92 · (d − near)/(far − near)`, the fraction clamped to 0..1, over [`depth_range`]: 1 near, 0.08 far; no surface black |
//! | `normals` | unit view-space normal of the depth owner | `n · 0.5 + 0.5`; no surface black |
//! | `ids` | object index of the depth owner | [`id_color`] of index + 1; no surface black |
//! | `emission`, `ambient`, `diffuse`, `specular` | one term of the lighting equation of lit surfaces | the term as it enters the sum (ambient and diffuse × diffuse map, specular × specular map); unlit surfaces black |
//! | `spot1` … `spot3` | the spot factor of light 1–3 where the shading model evaluates it | grey; unlit surfaces black; spot model off: 1 |
//!
//! The depth owner is the surface that holds the pixel's depth after the frame: the nearest
//! opaque or halo object (passes 1–2) or a light marker in front of it (pass 5). Glass and halos
//! (passes 3–4) own no depth, so the surface views show what is behind them. Views are
//! single-sample (no MSAA, one sample per pixel at its centre): they show what the pixel centre
//! sees, as the masks do.

use std::fmt;

use glam::DVec3;

use crate::Scene;

/// What a frame shows.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(into = "String", try_from = "String")]
pub enum View {
    /// The final colour.
    #[default]
    Color,
    /// The stencil buffer's bits.
    Stencil,
    /// Linear view depth.
    Depth,
    /// View-space normals.
    Normals,
    /// Object ids.
    Ids,
    /// Emission term.
    Emission,
    /// Ambient term (global and per light, × diffuse map).
    Ambient,
    /// Diffuse term (× diffuse map).
    Diffuse,
    /// Specular term (× specular map).
    Specular,
    /// Spot factor of light 0, 1 or 2 (named `spot1` … `spot3`).
    Spot(u8),
}

impl View {
    /// Every view, in the order the panel lists them.
    pub const ALL: [View; 12] = [
        View::Color,
        View::Stencil,
        View::Depth,
        View::Normals,
        View::Ids,
        View::Emission,
        View::Ambient,
        View::Diffuse,
        View::Specular,
        View::Spot(0),
        View::Spot(1),
        View::Spot(2),
    ];

    /// The view's name (`color`, `stencil`, …, `spot1`).
    pub fn name(self) -> String {
        match self {
            View::Color => "color".into(),
            View::Stencil => "stencil".into(),
            View::Depth => "depth".into(),
            View::Normals => "normals".into(),
            View::Ids => "ids".into(),
            View::Emission => "emission".into(),
            View::Ambient => "ambient".into(),
            View::Diffuse => "diffuse".into(),
            View::Specular => "specular".into(),
            View::Spot(i) => format!("spot{}", i + 1),
        }
    }

    /// The view of `name`, or an error listing the names.
    pub fn parse(name: &str) -> Result<View, UnknownView> {
        View::ALL
            .into_iter()
            .find(|v| v.name() == name.trim().to_ascii_lowercase())
            .ok_or_else(|| UnknownView(name.to_string()))
    }

    /// The code the shaders switch on (`VIEW` in `view.wgsl`).
    pub fn code(self) -> u32 {
        match self {
            View::Color => 0,
            View::Stencil => 1,
            View::Depth => 2,
            View::Normals => 3,
            View::Ids => 4,
            View::Emission => 5,
            View::Ambient => 6,
            View::Diffuse => 7,
            View::Specular => 8,
            View::Spot(i) => 9 + i.min(2) as u32,
        }
    }

    /// Whether the view shows a property of the depth owner (everything but `color` and
    /// `stencil`): glass and halos then write no colour.
    pub fn is_surface(self) -> bool {
        !matches!(self, View::Color | View::Stencil)
    }

    /// Whether the view is compared exactly (integer data: stencil bits, object ids).
    pub fn is_exact(self) -> bool {
        matches!(self, View::Stencil | View::Ids)
    }

    /// Whether the view shows a term of the lighting equation.
    pub fn is_lighting(self) -> bool {
        matches!(self, View::Emission | View::Ambient | View::Diffuse | View::Specular | View::Spot(_))
    }

    /// One line on what the view shows.
    pub fn describe(self) -> &'static str {
        match self {
            View::Color => "the final colour",
            View::Stencil => "stencil buffer: each halo bit its own colour",
            View::Depth => "linear view depth: near white, far dark grey, nothing black",
            View::Normals => "view-space normal, n·0.5 + 0.5",
            View::Ids => "object index, one colour per object",
            View::Emission => "emission term of lit surfaces",
            View::Ambient => "ambient term × diffuse map",
            View::Diffuse => "diffuse term × diffuse map",
            View::Specular => "specular term × specular map",
            View::Spot(_) => "spot factor of this light where the shading model evaluates it",
        }
    }
}

impl fmt::Display for View {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.name())
    }
}

impl From<View> for String {
    fn from(v: View) -> String {
        v.name()
    }
}

/// A view name that is none of [`View::ALL`] (the name as given); the message lists the names.
#[derive(Clone, Debug, thiserror::Error, PartialEq)]
#[error("unknown view {:?}: expected one of {}", .0, view_names())]
pub struct UnknownView(pub String);

/// Every view name, comma-separated.
fn view_names() -> String {
    View::ALL.iter().map(|v| v.name()).collect::<Vec<_>>().join(", ")
}

impl TryFrom<String> for View {
    type Error = UnknownView;
    fn try_from(s: String) -> Result<View, UnknownView> {
        View::parse(&s)
    }
}

impl std::str::FromStr for View {
    type Err = UnknownView;
    fn from_str(s: &str) -> Result<View, UnknownView> {
        View::parse(s)
    }
}

/// The colour of each stencil bit (bit k: entry k). Channels are 0, 0.4, 0.6 or 1: every sum
/// of entries, clamped to 1, is a whole number of 1/255 steps away from any rounding tie.
pub const STENCIL_PALETTE: [[f64; 3]; 8] = [
    [1.0, 0.0, 0.0],
    [0.0, 1.0, 0.0],
    [0.0, 0.0, 1.0],
    [1.0, 1.0, 0.0],
    [1.0, 0.0, 1.0],
    [0.0, 1.0, 1.0],
    [1.0, 0.6, 0.0],
    [0.6, 0.4, 1.0],
];

/// The colour of stencil value `bits`: the sum of the palette entries of its set bits, each
/// channel clamped to 1 (black for 0).
pub fn stencil_color(bits: u8) -> [f64; 3] {
    let mut c = [0.0; 3];
    for (k, p) in STENCIL_PALETTE.iter().enumerate() {
        if bits & (1 << k) != 0 {
            for i in 0..3 {
                c[i] += p[i];
            }
        }
    }
    c.map(|v: f64| v.min(1.0))
}

/// The colour of object id `id` (object index + 1; 0 = nothing): black for 0, else three bytes
/// of an integer hash (so neighbouring ids differ), as 8-bit values. The WGSL twin computes the
/// same bytes.
pub fn id_color(id: u32) -> [u8; 3] {
    if id == 0 {
        return [0; 3];
    }
    let mut h = id.wrapping_mul(0x9E37_79B1);
    h ^= h >> 15;
    h = h.wrapping_mul(0x85EB_CA77);
    h ^= h >> 13;
    // Keep every channel at least 48 so that no object is mistaken for the black background.
    [(h & 0xff) as u8, ((h >> 8) & 0xff) as u8, ((h >> 16) & 0xff) as u8].map(|b| 48 + (b as u32 * 207 / 255) as u8)
}

/// The colour of a unit view-space normal: `n · 0.5 + 0.5`.
pub fn normal_color(n: [f64; 3]) -> [f64; 3] {
    n.map(|v| v * 0.5 + 0.5)
}

/// Grey of the far end of the depth range (and beyond): dark, but not the black of "nothing";
/// 20.4 in 8 bits, away from a rounding tie (0.1 would be 25.5).
pub const DEPTH_FAR_GRAY: f64 = 0.08;

/// The grey of view depth `d` over `[near, far]`: 1 at `near`, [`DEPTH_FAR_GRAY`] at `far`,
/// linear between, the fraction clamped to 0..1.
pub fn depth_gray(d: f64, [near, far]: [f64; 2]) -> f64 {
    1.0 - (1.0 - DEPTH_FAR_GRAY) * ((d - near) / (far - near)).clamp(0.0, 1.0)
}

/// The depth range of the `depth` view of `scene`: the nearest and farthest view depth of any
/// vertex of a visible object that does not enclose the eye (a sky box would stretch the range
/// to its far corners), clamped to the camera's `[near, far]`; the camera's range where
/// that leaves less than 1e-6 (nothing visible, or everything at one depth).
pub fn depth_range(scene: &Scene) -> [f64; 2] {
    let (near, far) = (scene.camera.near, scene.camera.far);
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    let eye = scene.camera.eye();
    let view_from_world = scene.camera.view_from_world();
    for (i, o) in scene.visible_objects() {
        let world = scene.world_from_object(i);
        let points: Vec<DVec3> = scene.meshes[o.mesh].mesh.positions.iter().map(|p| world.transform_point3(DVec3::from(p.map(|v| v as f64)))).collect();
        let (min, max) = points.iter().fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(a, b), p| (a.min(*p), b.max(*p)));
        // An object around the eye (a sky box) would stretch the range to its far corners.
        if eye.cmpge(min).all() && eye.cmple(max).all() {
            continue;
        }
        for p in points {
            let d = -view_from_world.transform_point3(p).z;
            lo = lo.min(d);
            hi = hi.max(d);
        }
    }
    let (lo, hi) = (lo.max(near), hi.min(far));
    if hi - lo < 1e-6 || !lo.is_finite() || !hi.is_finite() {
        [near, far]
    } else {
        [lo, hi]
    }
}

/// One line of a view's legend: what a colour (if the line has one) means.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LegendLine {
    /// What the line is about before its colour (`bit 0`), or empty.
    pub key: String,
    /// The colour it explains, as 8-bit RGB.
    pub color: Option<[u8; 3]>,
    /// What it means.
    pub text: String,
}

impl LegendLine {
    fn text(text: String) -> LegendLine {
        LegendLine { key: String::new(), color: None, text }
    }
}

impl fmt::Display for LegendLine {
    /// `bit 0 #ff0000: ally (ally)`, `#a4b9ec: rock (object 1)`, or the text alone.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.key)?;
        if let Some([r, g, b]) = self.color {
            let space = if self.key.is_empty() { "" } else { " " };
            write!(f, "{space}#{r:02x}{g:02x}{b:02x}: ")?;
        }
        f.write_str(&self.text)
    }
}

/// What the colours of `view` mean in `scene`, one line each (for `--view` output and the
/// viewer's panel): the bit of each halo object, the depth range, the spot model.
pub fn legend(view: View, scene: &Scene) -> Vec<LegendLine> {
    match view {
        View::Stencil => {
            let halos = crate::Effects::of(scene).halos;
            if halos.is_empty() {
                return vec![LegendLine::text("no halos: the stencil buffer is empty (black)".into())];
            }
            halos
                .iter()
                .map(|h| LegendLine {
                    key: format!("bit {}", h.bit),
                    color: Some(STENCIL_PALETTE[h.bit as usize].map(|v| (v * 255.0).round() as u8)),
                    text: format!("{} ({})", scene.objects[h.object].name, if h.ally { "ally" } else { "enemy" }),
                })
                .collect()
        }
        View::Depth => {
            let [n, f] = depth_range(scene);
            vec![LegendLine::text(format!("near {n:.4} (white) … far {f:.4} (dark grey); nothing hit: black"))]
        }
        View::Ids => scene
            .visible_objects()
            .map(|(i, o)| LegendLine { key: String::new(), color: Some(id_color(i as u32 + 1)), text: format!("{} (object {i})", o.name) })
            .collect(),
        View::Spot(_) => match &scene.lighting {
            Some(l) => vec![LegendLine::text(format!("spot model {:?}: white 1, black 0", l.spot))],
            None => vec![LegendLine::text("no lit objects: black".into())],
        },
        v => vec![LegendLine::text(v.describe().to_string())],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn view_names_round_trip_and_codes_are_distinct() {
        let mut codes = std::collections::HashSet::new();
        for v in View::ALL {
            assert_eq!(View::parse(&v.name()), Ok(v));
            assert!(codes.insert(v.code()), "code of {v} repeats");
        }
        let err = View::parse("albedo").unwrap_err().to_string();
        assert!(err.contains("stencil") && err.contains("spot3"), "{err}");
    }

    #[test]
    fn stencil_colors_differ_per_bit_and_never_sit_on_a_rounding_tie() {
        let singles: std::collections::HashSet<[u8; 3]> =
            (0..8).map(|k| stencil_color(1 << k).map(|v| (v * 255.0).round() as u8)).collect();
        assert_eq!(singles.len(), 8, "each bit its own colour");
        assert_eq!(stencil_color(0), [0.0; 3]);
        for bits in 0..=255u8 {
            for v in stencil_color(bits) {
                let frac = (v * 255.0).fract();
                assert!(!(0.4..0.6).contains(&frac), "bits {bits:#x}: {v} is near a tie");
            }
        }
    }

    #[test]
    fn id_colors_are_never_black_and_neighbours_differ() {
        assert_eq!(id_color(0), [0; 3]);
        for id in 1..300 {
            assert!(id_color(id).iter().all(|&b| b >= 48), "id {id}");
            assert_ne!(id_color(id), id_color(id + 1), "ids {id} and {}", id + 1);
        }
    }

    #[test]
    fn depth_gray_maps_near_to_one_and_far_to_dark_grey_not_black() {
        assert_eq!(depth_gray(2.0, [2.0, 10.0]), 1.0);
        assert_eq!(depth_gray(1.0, [2.0, 10.0]), 1.0);
        assert!((depth_gray(10.0, [2.0, 10.0]) - DEPTH_FAR_GRAY).abs() < 1e-12);
        assert!((depth_gray(6.0, [2.0, 10.0]) - (1.0 + DEPTH_FAR_GRAY) / 2.0).abs() < 1e-12);
        assert!((depth_gray(20.0, [2.0, 10.0]) - DEPTH_FAR_GRAY).abs() < 1e-12, "beyond far: still not black");
    }
}
