//! Frame times: the interval between the starts of consecutive presented frames (a full frame:
//! input, panel, scene render, blit, panel draw, present, and any wait for the swapchain), kept
//! for the panel's readout (smoothed and last) and for `--report-frame-times` (median, min and
//! max, overall and per scene), with the CPU time of each stage beside it.

use std::collections::BTreeMap;
use std::time::Instant;

/// CPU milliseconds of a frame's stages.
#[derive(Clone, Copy, Debug, Default)]
pub struct Stages {
    /// Waiting for the surface texture.
    pub acquire: f64,
    /// Script, controls, panel (egui run and tessellation), re-prepare.
    pub ui: f64,
    /// Recording the scene, blit and panel passes, and submitting them.
    pub encode: f64,
    /// `present`.
    pub present: f64,
}

/// All frame times of a run.
#[derive(Debug, Default)]
pub struct FrameTimes {
    last_start: Option<Instant>,
    last_scene: String,
    /// Every interval (ms) with the scene it showed and the stages of that frame.
    samples: Vec<(String, f64, Stages)>,
    /// Exponentially smoothed interval (ms).
    pub smoothed: f64,
    /// The last interval (ms).
    pub last: f64,
}

/// Median, minimum and maximum of some samples.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Summary {
    /// Number of samples.
    pub count: usize,
    /// Median.
    pub median: f64,
    /// Minimum.
    pub min: f64,
    /// Maximum.
    pub max: f64,
}

/// The summary of `values` (`None` if empty).
pub fn summarize(values: &[f64]) -> Option<Summary> {
    if values.is_empty() {
        return None;
    }
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let n = v.len();
    let median = if n % 2 == 1 { v[n / 2] } else { (v[n / 2 - 1] + v[n / 2]) / 2.0 };
    Some(Summary { count: n, median, min: v[0], max: v[n - 1] })
}

impl FrameTimes {
    /// Marks the start of a frame that will be presented, showing `scene`; the interval since
    /// the previous start is a sample of the previous frame (which showed the previous scene).
    pub fn frame_started(&mut self, now: Instant, scene: &str, stages_of_previous: Stages) {
        if let Some(prev) = self.last_start {
            let ms = now.duration_since(prev).as_secs_f64() * 1e3;
            self.last = ms;
            self.smoothed = if self.samples.is_empty() { ms } else { 0.9 * self.smoothed + 0.1 * ms };
            self.samples.push((self.last_scene.clone(), ms, stages_of_previous));
        }
        self.last_start = Some(now);
        self.last_scene = scene.to_string();
    }

    /// Drops the start mark (after a skipped frame, so that the wait is not counted as a frame).
    pub fn interrupt(&mut self) {
        self.last_start = None;
    }

    /// The report printed by `--report-frame-times`.
    pub fn report(&self) -> String {
        let mut out = String::new();
        let all: Vec<f64> = self.samples.iter().map(|s| s.1).collect();
        let Some(total) = summarize(&all) else {
            return "frame times: no frame was timed (fewer than two frames presented)\n".into();
        };
        let line = |name: &str, s: Summary| format!("frame times {name}: {} frames, median {:.2} ms, min {:.2} ms, max {:.2} ms\n", s.count, s.median, s.min, s.max);
        out += &line("(all)", total);
        let mut per_scene: BTreeMap<&str, Vec<&(String, f64, Stages)>> = BTreeMap::new();
        for s in &self.samples {
            per_scene.entry(s.0.as_str()).or_default().push(s);
        }
        for (scene, samples) in per_scene {
            let times: Vec<f64> = samples.iter().map(|s| s.1).collect();
            if let Some(s) = summarize(&times) {
                out += &line(&format!("[{scene}]"), s);
            }
            let stage = |f: fn(&Stages) -> f64| summarize(&samples.iter().map(|s| f(&s.2)).collect::<Vec<_>>()).map_or(0.0, |s| s.median);
            out += &format!(
                "  [{scene}] median CPU ms per stage: acquire {:.2}, script+panel {:.2}, encode+submit {:.2}, present {:.2}\n",
                stage(|s| s.acquire),
                stage(|s| s.ui),
                stage(|s| s.encode),
                stage(|s| s.present)
            );
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn summary_median_of_odd_and_even_counts() {
        assert_eq!(summarize(&[3.0, 1.0, 2.0]).unwrap().median, 2.0);
        let s = summarize(&[4.0, 1.0, 2.0, 3.0]).unwrap();
        assert_eq!((s.median, s.min, s.max, s.count), (2.5, 1.0, 4.0, 4));
        assert!(summarize(&[]).is_none());
    }
}
