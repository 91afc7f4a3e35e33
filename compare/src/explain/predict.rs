//! Pairs of entries predicted to work together, for `compare explain`'s search: mistakes that
//! compensate (a diffuse term counted twice, then divided by a distance of about 2) leave each
//! single further from the frame than the contract, so a beam that grows the closest sets never
//! reaches the pair. Before rendering any pair, what a set leaves out of the frame (the frame
//! minus the set's frame) is fitted by least squares as the sum of two entries' changes (each
//! scaled within [`SCALES`]): as the singles change the contract's frame, or as a set's
//! children (the set with one more entry) change the set's; the pairs that explain it together
//! well beyond what each explains alone ([`TOGETHER`]) are rendered with the search's next step.
//!
//! The colour targets hold the lighting's values as computed (no sRGB encoding), so changes of
//! the terms add in the 8-bit values. The fit runs on a sample of the pixels where something
//! happens (the frame differs from the set's, or some entry changes it): at most [`SAMPLE`] of
//! them, evenly spaced.

use rayon::prelude::*;
use scene::mutants::Mutant;

/// The most pixels a prediction is fitted on.
pub const SAMPLE: usize = 16_384;

/// The most pairs predicted for a set at each step (rendered beside the beam's sets).
pub const PREDICTED: usize = 5;

/// The frame and what each entry changes of the frame it was added to (the contract's, for the
/// singles; a set's, for its children), at the sampled pixels (values 0..1, three channels a
/// pixel).
pub struct Predictor {
    /// The sampled pixels.
    sample: Vec<usize>,
    /// The frame.
    frame: Vec<f32>,
    /// Each entry and its change.
    children: Vec<(Mutant, Vec<f32>)>,
}

fn dot(a: &[f32], b: &[f32]) -> f64 {
    a.iter().zip(b).map(|(&x, &y)| x as f64 * y as f64).sum()
}

/// The least scale a pair's entries may take in the fit, and the largest: an entry's change
/// counts where the frame holds it about as the child draws it (a clamped highlight, a
/// saturated term: not exactly).
const SCALES: std::ops::RangeInclusive<f64> = 0.25..=4.0;

/// The least share of what is left to explain (its energy) a pair must explain beyond its two
/// entries fitted apart.
const TOGETHER: f64 = 0.02;

impl Predictor {
    /// `frame8`: the frame's 8-bit pixels; `of`: the RGBA of a set (the contract's, or a set's
    /// of the search); `ignored`: per pixel (empty: none); `children`: each entry with the RGBA
    /// of that set with it.
    pub fn new(frame8: &[[u8; 3]], of: &[u8], ignored: &[bool], children: &[(Mutant, &[u8])]) -> Self {
        let n = frame8.len();
        let active: Vec<usize> = (0..n)
            .into_par_iter()
            .filter(|&i| !ignored.get(i).copied().unwrap_or(false))
            .filter(|&i| {
                let f = frame8[i];
                crate::measure::metrics::moves(&[f[0], f[1], f[2], 255], &of[4 * i..4 * i + 4], 0) || children.iter().any(|(_, s)| crate::measure::metrics::moves(s, of, i))
            })
            .collect();
        let step = active.len().div_ceil(SAMPLE).max(1);
        let sample: Vec<usize> = active.into_iter().step_by(step).collect();
        let minus = |rgb: &dyn Fn(usize, usize) -> u8| -> Vec<f32> { sample.iter().flat_map(|&i| (0..3).map(move |k| (rgb(i, k) as f32 - of[4 * i + k] as f32) / 255.0)).collect() };
        let children = children.iter().map(|(m, s)| (*m, minus(&|i, k| s[4 * i + k]))).collect();
        let frame = sample.iter().flat_map(|&i| frame8[i].map(|v| v as f32 / 255.0)).collect();
        Predictor { sample, frame, children }
    }

    /// The pairs (in catalogue order) of the entries that can be in one build with `members`, a
    /// set whose frame is `base` (RGBA), and that explain what the set leaves out of the frame
    /// together beyond what each explains alone: what is left (the frame minus `base`) fitted
    /// (least squares) as the sum of the two entries' changes, each scaled within [`SCALES`],
    /// explains at least [`TOGETHER`] of it more than the two fitted apart (each scaled by a
    /// positive factor) add up to. Mistakes that compensate (each alone moves the frame away)
    /// are such pairs; two entries that change different pixels, or that each bring the frame
    /// closer as they would apart, are not (the beam grows them one by one). Most together
    /// first, at most `n`.
    pub fn pairs(&self, base: &[u8], members: &[Mutant], n: usize) -> Vec<[Mutant; 2]> {
        let left: Vec<f32> = self.sample.iter().flat_map(|&i| (0..3).map(move |k| base[4 * i + k] as f32 / 255.0)).zip(&self.frame).map(|(b, f)| f - b).collect();
        let left = &left[..];
        let rr = dot(left, left);
        if rr == 0.0 {
            return vec![];
        }
        let can = |m: Mutant| members.iter().all(|&p| p.combines_with(m));
        let children: Vec<&(Mutant, Vec<f32>)> = self.children.iter().filter(|(m, _)| can(*m)).collect();
        // Per child: |d|², d·left, and what it explains alone (a positive scale).
        let of: Vec<(f64, f64, f64)> = children
            .par_iter()
            .map(|(_, d)| {
                let (dd, dr) = (dot(d, d), dot(d, left));
                (dd, dr, if dd > 0.0 { dr.max(0.0).powi(2) / dd } else { 0.0 })
            })
            .collect();
        let (of, children) = (&of[..], &children[..]);
        let mut pairs: Vec<(f64, [Mutant; 2])> = (0..children.len())
            .into_par_iter()
            .flat_map_iter(|i| {
                let (a, da) = children[i];
                children[i + 1..].iter().enumerate().filter(|(_, (b, _))| a.combines_with(*b)).filter_map(move |(j, (b, db))| {
                    let ((aa, ar, ea), (bb, br, eb)) = (of[i], of[i + 1 + j]);
                    let ab = dot(da, db);
                    let det = aa * bb - ab * ab;
                    if det <= 1e-9 * aa * bb {
                        return None;
                    }
                    let (alpha, beta) = ((bb * ar - ab * br) / det, (aa * br - ab * ar) / det);
                    let together = alpha * ar + beta * br - ea - eb;
                    (SCALES.contains(&alpha) && SCALES.contains(&beta) && together >= TOGETHER * rr).then(|| {
                        let mut p = [*a, *b];
                        p.sort_by_key(|&m| m as usize);
                        (together, p)
                    })
                })
            })
            .collect();
        pairs.sort_by(|x, y| y.0.total_cmp(&x.0).then((x.1[0] as usize, x.1[1] as usize).cmp(&(y.1[0] as usize, y.1[1] as usize))));
        pairs.into_iter().take(n).map(|(_, p)| p).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An RGBA frame from per-pixel grey levels.
    fn grey(levels: &[u8]) -> Vec<u8> {
        levels.iter().flat_map(|&v| [v, v, v, 255]).collect()
    }

    #[test]
    fn predicts_compensating_factors_and_added_terms() {
        // The contract's grey ramp; one entry doubles it (a term counted twice), one halves it
        // (a distance attenuation): the frame holds both, the contract again up to rounding,
        // while a third adds a constant term the frame does not hold.
        let contract: Vec<u8> = (0..100).map(|i| 10 + i as u8).collect();
        let doubled: Vec<u8> = contract.iter().map(|&v| v * 2).collect();
        let halved: Vec<u8> = contract.iter().map(|&v| v / 2).collect();
        let plus: Vec<u8> = contract.iter().map(|&v| v + 30).collect();
        let frame: Vec<[u8; 3]> = contract.iter().map(|&v| [(v / 2) * 2; 3]).collect();
        let (c, a, b, d) = (grey(&contract), grey(&doubled), grey(&halved), grey(&plus));
        let [da, ha, pa] = [Mutant::DiffuseTwice, Mutant::AttenuationLinear, Mutant::SpecularTwice];
        let p = Predictor::new(&frame, &c, &[], &[(da, &a), (ha, &b), (pa, &d)]);
        assert_eq!(p.pairs(&c, &[], PREDICTED), vec![{
            let mut x = [da, ha];
            x.sort_by_key(|&m| m as usize);
            x
        }]);
        // Terms that add: one entry brightens the ramp in proportion (0.4 v), one darkens it by
        // 30 steps; the frame holds both (they pull the same pixels opposite ways), and a third
        // entry draws the frame alone (the beam's single: no pair with it is predicted).
        let with = |f: &dyn Fn(f32) -> f32| contract.iter().map(|&v| f(v as f32).round().clamp(0.0, 255.0) as u8).collect::<Vec<u8>>();
        let frame: Vec<[u8; 3]> = with(&|v| v + 0.4 * v - 30.0).into_iter().map(|v| [v; 3]).collect();
        let [up, down, right] = [Mutant::SpecularTwice, Mutant::NoGlobalAmbient, Mutant::DiffuseTwice];
        let (u, d, r) = (grey(&with(&|v| 1.4 * v)), grey(&with(&|v| v - 30.0)), grey(&with(&|v| 1.4 * v - 30.0)));
        let p = Predictor::new(&frame, &c, &[], &[(up, &u), (down, &d), (right, &r)]);
        let mut both = [up, down];
        both.sort_by_key(|&m| m as usize);
        assert_eq!(p.pairs(&c, &[], PREDICTED), vec![both]);
    }

    #[test]
    fn ignored_pixels_and_unchanged_ones_are_not_sampled() {
        let c = grey(&[10, 10, 10, 10]);
        let a = grey(&[10, 50, 10, 10]);
        let frame = vec![[10; 3], [10; 3], [200; 3], [10; 3]];
        // Pixel 2 differs from the contract but is ignored; pixel 1 is the single's change.
        let p = Predictor::new(&frame, &c, &[false, false, true, false], &[(Mutant::DiffuseTwice, &a)]);
        assert_eq!(p.sample, vec![1]);
        assert_eq!(p.frame, vec![10.0 / 255.0; 3]);
    }
}
