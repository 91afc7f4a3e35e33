//! The gate: a thresholds file says, per scene and case, what must hold; a case fails when any
//! of its bounds is exceeded, and the failure names the metric, the case and by how much.

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;

use crate::measure::images::Comparison;

/// Bounds a case must meet. Unset bounds are not checked.
#[derive(Clone, Debug, Default, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Bounds {
    /// Largest FLIP mean over the whole frame.
    pub flip_mean: Option<f64>,
    /// Smallest share (0..1) of interior pixels within the tolerance on every channel.
    pub interior_within_tolerance: Option<f64>,
    /// Smallest IoU of every halo.
    pub halo_iou: Option<f64>,
    /// Largest share of all pixels whose object id differs between the mask frames.
    pub object_mismatch: Option<f64>,
    /// Largest share of pixels that differ at all (0 for the exact debug views, stencil bits
    /// and object ids, unless a case says why not).
    pub differing: Option<f64>,
    /// Bounds on the pixels of one region (`lit`, `glass`, `halo`: an effect's own pixels), so
    /// that an error is caught where it is, however small its share of the frame.
    #[serde(default)]
    pub regions: BTreeMap<String, RegionBounds>,
    /// Why these bounds (shown in the report).
    pub note: Option<String>,
}

/// Bounds on one region's pixels.
#[derive(Clone, Debug, Default, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RegionBounds {
    /// Largest FLIP mean over the region's pixels (a region without pixels is not checked).
    pub flip_mean: Option<f64>,
}

impl Bounds {
    /// `self` with every bound `over` sets replaced.
    fn merged(&self, over: &Bounds) -> Bounds {
        Bounds {
            flip_mean: over.flip_mean.or(self.flip_mean),
            interior_within_tolerance: over.interior_within_tolerance.or(self.interior_within_tolerance),
            halo_iou: over.halo_iou.or(self.halo_iou),
            object_mismatch: over.object_mismatch.or(self.object_mismatch),
            differing: over.differing.or(self.differing),
            regions: {
                let mut r = self.regions.clone();
                for (name, b) in &over.regions {
                    let base = r.remove(name).unwrap_or_default();
                    r.insert(name.clone(), RegionBounds { flip_mean: b.flip_mean.or(base.flip_mean) });
                }
                r
            },
            note: over.note.clone().or_else(|| self.note.clone()),
        }
    }
}

/// The thresholds file.
#[derive(Clone, Debug, Default, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Thresholds {
    /// Bounds of every case.
    #[serde(default)]
    pub default: Bounds,
    /// Per scene name.
    #[serde(default)]
    pub scenes: BTreeMap<String, Bounds>,
    /// Per case id (`scene/case`). A key with `*` is a pattern (`*` matches any run of
    /// characters, e.g. `"hard/far-from-origin/*-direct3d"`): every pattern that matches applies,
    /// in key order, then the case's exact key.
    #[serde(default)]
    pub cases: BTreeMap<String, Bounds>,
}

/// One bound a case missed.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Failure {
    /// Metric name.
    pub metric: String,
    /// The region it was measured over (`all`, `interior`, `halo`, `glass`, `lit`).
    pub region: String,
    /// Measured value.
    pub value: f64,
    /// The bound.
    pub bound: f64,
    /// Human-readable: which metric, by how much.
    pub message: String,
}

/// A thresholds file that does not load: `{path}: {why}`.
#[derive(Debug, thiserror::Error)]
pub enum ThresholdsError {
    /// It cannot be read.
    #[error("{}: {source}", .path.display())]
    Read {
        /// The file.
        path: std::path::PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// It is not a thresholds file.
    #[error("{}: {source}", .path.display())]
    Parse {
        /// The file.
        path: std::path::PathBuf,
        /// Why.
        source: toml::de::Error,
    },
}

impl Thresholds {
    /// Reads a thresholds file.
    pub fn load(path: &Path) -> Result<Self, ThresholdsError> {
        let text = std::fs::read_to_string(path).map_err(|source| ThresholdsError::Read { path: path.to_path_buf(), source })?;
        toml::from_str(&text).map_err(|source| ThresholdsError::Parse { path: path.to_path_buf(), source })
    }

    /// The bounds of a case: default, then the scene's, then every case pattern that matches
    /// (in key order), then the case's own.
    pub fn bounds(&self, scene: &str, case_id: &str) -> Bounds {
        let mut b = self.default.clone();
        if let Some(s) = self.scenes.get(scene) {
            b = b.merged(s);
        }
        for (pattern, c) in &self.cases {
            if pattern.contains('*') && glob_match(pattern, case_id) {
                b = b.merged(c);
            }
        }
        if let Some(c) = self.cases.get(case_id) {
            b = b.merged(c);
        }
        b
    }
}

/// Whether `text` matches `pattern`, where `*` matches any run of characters (none included)
/// and every other character itself.
fn glob_match(pattern: &str, text: &str) -> bool {
    let mut parts = pattern.split('*');
    let first = parts.next().unwrap_or("");
    let Some(mut rest) = text.strip_prefix(first) else { return false };
    let parts: Vec<&str> = parts.collect();
    let Some((last, middle)) = parts.split_last() else { return rest.is_empty() };
    for part in middle {
        match rest.find(part) {
            Some(i) => rest = &rest[i + part.len()..],
            None => return false,
        }
    }
    rest.len() >= last.len() && rest.ends_with(last)
}

/// Checks a comparison against its bounds.
pub fn check(b: &Bounds, c: &Comparison) -> Vec<Failure> {
    let mut out = vec![];
    let mut over = |metric: &str, region: &str, value: f64, bound: f64, worse_when_higher: bool| {
        let bad = if worse_when_higher { value > bound } else { value < bound };
        if bad || value.is_nan() {
            let by = (value - bound).abs();
            let dir = if worse_when_higher { "above" } else { "below" };
            out.push(Failure {
                metric: metric.into(),
                region: region.into(),
                value,
                bound,
                message: format!("{metric} = {value:.6} is {by:.6} {dir} its bound {bound}"),
            });
        }
    };
    if let (Some(bound), Some(all)) = (b.differing, c.region("all")) {
        over("differing", "all", all.metrics.differing_pixels as f64 / all.metrics.pixels.max(1) as f64, bound, true);
    }
    if let (Some(bound), Some(all)) = (b.flip_mean, c.region("all")) {
        over("flip_mean", "all", all.flip.mean, bound, true);
    }
    if let (Some(bound), Some(r)) = (b.interior_within_tolerance, c.region("interior")) {
        over("interior_within_tolerance", "interior", 1.0 - r.metrics.over_tolerance, bound, false);
    }
    for (name, rb) in &b.regions {
        if let (Some(bound), Some(r)) = (rb.flip_mean, c.region(name)) {
            if r.metrics.pixels > 0 {
                over(&format!("{name}.flip_mean"), name, r.flip.mean, bound, true);
            }
        }
    }
    if let Some(bound) = b.halo_iou {
        for h in &c.halos {
            over(&format!("halo_iou[bit {}]", h.bit), scene::Pass::Halos.name(), h.iou, bound, false);
        }
    }
    if let (Some(bound), Some(n)) = (b.object_mismatch, c.object_mismatch_pixels) {
        let total = (c.size[0] as f64) * (c.size[1] as f64);
        over("object_mismatch", "all", n as f64 / total, bound, true);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::measure::flip::FlipStats;
    use crate::measure::images::RegionMetrics;
    use crate::measure::masks::HaloAgreement;
    use crate::measure::metrics::Metrics;

    fn comparison(flip: f64, interior_over: f64, iou: f64) -> Comparison {
        let region = |name: &str, over: f64| RegionMetrics {
            region: name.into(),
            metrics: Metrics { over_tolerance: over, ..Default::default() },
            flip: FlipStats { mean: flip, ..Default::default() },
        };
        Comparison {
            size: [10, 10],
            regions: vec![region("all", 0.0), region("interior", interior_over)],
            halos: vec![HaloAgreement { bit: 0, iou, both: 1, only_test: 0, only_reference: 0 }],
            object_mismatch_pixels: Some(3),
            maps: vec![],
        }
    }

    #[test]
    fn gate_passes_within_and_names_failures() {
        let t: Thresholds = toml::from_str(
            "[default]\nflip_mean = 0.005\ninterior_within_tolerance = 0.999\nhalo_iou = 0.999\n[scenes.s]\nflip_mean = 0.01\n[cases.\"s/c\"]\nhalo_iou = 0.5\n",
        )
        .unwrap();
        assert!(check(&t.bounds("x", "x/y"), &comparison(0.004, 0.0005, 0.9995)).is_empty());
        let f = check(&t.bounds("x", "x/y"), &comparison(0.006, 0.01, 0.9));
        let names: Vec<_> = f.iter().map(|f| f.metric.as_str()).collect();
        assert_eq!(names, ["flip_mean", "interior_within_tolerance", "halo_iou[bit 0]"]);
        assert!(f[0].message.contains("0.001000 above"), "{}", f[0].message);
        // Scene and case overrides.
        assert!(check(&t.bounds("s", "s/c"), &comparison(0.008, 0.0, 0.6)).is_empty());
    }

    #[test]
    fn case_patterns_apply_in_order_then_the_exact_case() {
        let t: Thresholds = toml::from_str(
            "[default]\nflip_mean = 0.005\n[cases.\"s/*-direct3d\"]\nflip_mean = 0.02\ninterior_within_tolerance = 0.9\n[cases.\"s/gouraud-*-direct3d\"]\nflip_mean = 0.03\n[cases.\"s/gouraud-phong-direct3d\"]\nflip_mean = 0.04\n",
        )
        .unwrap();
        assert_eq!(t.bounds("s", "s/flat-phong-opengl").flip_mean, Some(0.005), "no pattern matches");
        assert_eq!(t.bounds("s", "s/flat-phong-direct3d").flip_mean, Some(0.02));
        assert_eq!(t.bounds("s", "s/gouraud-blinn-direct3d").flip_mean, Some(0.03), "the later, narrower pattern wins");
        assert_eq!(t.bounds("s", "s/gouraud-blinn-direct3d").interior_within_tolerance, Some(0.9), "earlier patterns still apply");
        assert_eq!(t.bounds("s", "s/gouraud-phong-direct3d").flip_mean, Some(0.04), "the exact case last");
        assert_eq!(t.bounds("t", "t/flat-phong-direct3d").flip_mean, Some(0.005), "another scene");
    }

    #[test]
    fn glob_matches_runs_of_characters() {
        for (p, t, want) in [
            ("a*", "abc", true),
            ("*c", "abc", true),
            ("a*c", "ac", true),
            ("a*c", "abxc", true),
            ("a*b*c", "a-b-c", true),
            ("a*b*c", "a-c", false),
            ("ab*ba", "aba", false),
            ("abc", "abc", true),
            ("abc", "abcd", false),
            ("*", "", true),
        ] {
            assert_eq!(glob_match(p, t), want, "{p:?} vs {t:?}");
        }
    }

    #[test]
    fn region_bounds_check_the_regions_pixels_and_merge_per_region() {
        let t: Thresholds = toml::from_str(
            "[default.regions.lit]\nflip_mean = 0.01\n[default.regions.glass]\nflip_mean = 0.02\n[cases.\"s/c\"]\nregions.lit.flip_mean = 0.5\n",
        )
        .unwrap();
        let region = |name: &str, flip: f64, pixels: u64| RegionMetrics {
            region: name.into(),
            metrics: Metrics { pixels, ..Default::default() },
            flip: FlipStats { mean: flip, ..Default::default() },
        };
        let mut c = comparison(0.0, 0.0, 1.0);
        c.regions.push(region("lit", 0.03, 10));
        c.regions.push(region("glass", 0.5, 0));
        let f = check(&t.bounds("s", "s/x"), &c);
        assert_eq!(f.len(), 1, "{f:?}");
        assert_eq!((f[0].metric.as_str(), f[0].region.as_str()), ("lit.flip_mean", "lit"));
        // A region without pixels is not checked; the case's lit bound replaces the default's
        // and leaves the glass bound as it was.
        let b = t.bounds("s", "s/c");
        assert_eq!(b.regions["lit"].flip_mean, Some(0.5));
        assert_eq!(b.regions["glass"].flip_mean, Some(0.02));
        assert!(check(&b, &c).is_empty());
    }

    #[test]
    fn gate_refuses_unknown_keys() {
        assert!(toml::from_str::<Thresholds>("[default]\nflip = 1.0\n").is_err());
    }

    #[test]
    fn bundled_thresholds_parse() {
        let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("thresholds.toml");
        let t = Thresholds::load(&p).unwrap();
        assert!(t.default.flip_mean.is_some() && t.default.halo_iou.is_some());
    }
}
