//! The one-dimensional searches behind a fit: the screening's probe, a bracketed
//! golden-section minimum, and the interval of values within a threshold of it (bisected at
//! each end). Generic over the objective: they know nothing of frames.

use scene::params::Param;

/// The screening's probe either side of the scene's value `v0`: half a realistic small error
/// (one whole step for whole values), so that the objective drops on the side of an error of
/// that size or larger, and rises on both sides of a value that is right.
pub fn probe(p: Param, v0: f64) -> f64 {
    if p.whole() {
        1.0
    } else {
        0.5 * p.step(v0)
    }
}

/// Where a 1-D search starts: the scene's value and the objective there and one step either
/// side (`None`: outside the range), within `lo..=hi` (`whole`: whole values only).
#[derive(Clone, Copy, Debug)]
pub struct Start {
    /// The scene's value.
    pub v0: f64,
    /// The objective there.
    pub f0: f64,
    /// … one step below.
    pub fm: Option<f64>,
    /// … one step above.
    pub fp: Option<f64>,
    /// The step.
    pub step: f64,
    /// Lowest value.
    pub lo: f64,
    /// Highest value.
    pub hi: f64,
    /// Whole values only.
    pub whole: bool,
    /// The golden-section search stops when its bracket is this narrow.
    pub tol: f64,
}

const GOLDEN: f64 = 0.618_033_988_749_895;

/// The minimum of `f` from `start`: a bracket grown towards the lower side (steps growing by
/// the golden ratio, stopped at the range), then a golden-section search within it down to
/// `start.tol` (whole values: every whole value of the bracket).
pub fn minimize<E>(f: &mut dyn FnMut(f64) -> Result<f64, E>, start: Start) -> Result<(f64, f64), E> {
    let Start { v0, f0, fm, fp, step, lo, hi, whole, tol } = start;
    let (m, p) = (fm.unwrap_or(f64::INFINITY), fp.unwrap_or(f64::INFINITY));
    // The bracket (a, b, c): f(b) at most f(a) and f(c).
    let (mut a, mut b, mut fb) = (v0, v0, f0);
    let c;
    if m >= f0 && p >= f0 {
        (a, c) = (v0 - step, v0 + step);
    } else {
        let d = if m < p { -1.0 } else { 1.0 };
        b = v0 + d * step;
        fb = m.min(p);
        let mut width = step;
        loop {
            width *= 1.0 + 1.0 / GOLDEN;
            let next = (b + d * width).clamp(lo, hi);
            if whole && (next - b).abs() < 1.0 {
                c = next;
                break;
            }
            let fnext = f(if whole { next.round() } else { next })?;
            if fnext > fb || next == lo || next == hi {
                c = next;
                if fnext <= fb {
                    (a, b, fb) = (b, next, fnext);
                }
                break;
            }
            (a, b, fb) = (b, next, fnext);
        }
    }
    let (mut x0, mut x3) = (a.min(c).max(lo), a.max(c).min(hi));
    if whole {
        let (mut best, mut fbest) = (b.round(), fb);
        let mut v = x0.ceil();
        while v <= x3 {
            if v != best && v != v0 {
                let fv = f(v)?;
                if fv < fbest {
                    (best, fbest) = (v, fv);
                }
            }
            v += 1.0;
        }
        return Ok(if f0 <= fbest { (v0, f0) } else { (best, fbest) });
    }
    let mut x1 = x3 - GOLDEN * (x3 - x0);
    let mut x2 = x0 + GOLDEN * (x3 - x0);
    let (mut f1, mut f2) = (f(x1)?, f(x2)?);
    while x3 - x0 > tol {
        if f1 <= f2 {
            (x3, x2, f2) = (x2, x1, f1);
            x1 = x3 - GOLDEN * (x3 - x0);
            f1 = f(x1)?;
        } else {
            (x0, x1, f1) = (x1, x2, f2);
            x2 = x0 + GOLDEN * (x3 - x0);
            f2 = f(x2)?;
        }
    }
    // The best seen of the last points and the bracket's centre (never worse than the start).
    let mut best = if f1 <= f2 { (x1, f1) } else { (x2, f2) };
    for cand in [(b, fb), (v0, f0)] {
        if cand.1 < best.1 {
            best = cand;
        }
    }
    Ok(best)
}

/// The values around `best` whose objective stays at most `threshold`: on each side, steps of
/// `tol` doubling until the objective passes the threshold (or the range ends), then a
/// bisection to `tol` or a 16th of the half-interval, whichever is wider (whole values: the
/// last whole value within).
pub fn interval<E>(f: &mut dyn FnMut(f64) -> Result<f64, E>, best: f64, threshold: f64, tol: f64, lo: f64, hi: f64, whole: bool) -> Result<[f64; 2], E> {
    let mut edges = [best; 2];
    for (k, d) in [-1.0f64, 1.0].into_iter().enumerate() {
        let limit = if d < 0.0 { lo } else { hi };
        let mut inside = best;
        let mut step = if whole { 1.0 } else { tol };
        edges[k] = loop {
            let x = best + d * step;
            if (x - limit) * d > 0.0 {
                // Past the range: the edge is the range's, unless it is outside.
                if whole || (limit - inside).abs() < 1e-12 {
                    break inside;
                }
                break if f(limit)? <= threshold { limit } else { bisect(f, best, inside, limit, threshold, tol)? };
            }
            if f(x)? > threshold {
                break if whole { inside } else { bisect(f, best, inside, x, threshold, tol)? };
            }
            inside = x;
            step = if whole { step + 1.0 } else { step * 2.0 };
        };
    }
    Ok(edges)
}

/// Between `inside` (objective at most `threshold`) and `outside` (above it), where the
/// objective passes the threshold, to `tol` or a 16th of the way from `best`: the first value found outside (an interval a
/// little wide rather than narrow).
fn bisect<E>(f: &mut dyn FnMut(f64) -> Result<f64, E>, best: f64, mut inside: f64, mut outside: f64, threshold: f64, tol: f64) -> Result<f64, E> {
    while (outside - inside).abs() > tol.max((outside - best).abs() / 16.0) {
        let mid = 0.5 * (inside + outside);
        if f(mid)? <= threshold {
            inside = mid;
        } else {
            outside = mid;
        }
    }
    Ok(outside)
}
