//! Where the lights would have to be, and where the spots would have to point and how wide, for
//! a frame's difference: a nonlinear fit of every light's position together (and of the spots'
//! shape together), where the location's sensitivities are derivatives.
//!
//! A light taken in another space than the point it lights (world coordinates used as view
//! coordinates, the view transform applied twice) is not a small move of it: the red light of
//! the bundled scene ends up metres away, behind the eye. A derivative follows a move of a
//! tenth; this follows the whole way. On the frame box-filtered by [`COARSE`] per side (the
//! reference at that size, one sample per pixel, the light markers left out so that a moved
//! marker draws nothing over the model), a Levenberg–Marquardt search over the lights'
//! positions (three numbers each, world units) minimizes the squared difference between the
//! frame's difference (frame less base) and the reference's (moved less contract); then once
//! over the spots' shape where spots are on: their axes (two angles each), the opening δ and
//! the exponent c together, each first scanned over a grid (`Slot::scan`) — a spot's
//! formula of the wrong shape moves and reshapes its cone, and a fit of the lights' positions
//! alone would take that for lights moved. Each move is rendered from a kept coarse contract
//! (only the lit blocks are shaded again). A fit that removes less than
//! [`MOVE_GAIN`] of the coarse difference is no answer and is dropped; one that does is
//! rendered at full size as one more component of the location: the lights' positions (E18: the
//! calculations in the view's frame) or the spots' shape (E17, annex B.2: the spot direction D,
//! the cone, the falloff).

use std::cell::RefCell;

use scene::model::Role;
use scene::Scene;

use crate::explain::verdict::ExplainError;

/// The coarse frame is the frame box-filtered by this factor per side.
pub const COARSE: usize = 4;

/// The least share of the coarse difference a fit must remove to be kept.
pub const MOVE_GAIN: f64 = 0.3;

/// The least share of a fit's gain one light's move must carry to be kept (else that light is
/// put back where the scene has it).
pub const TELLS: f64 = 0.05;

/// At most how many Levenberg–Marquardt steps a fit takes.
pub const STEPS: usize = 8;

/// A fitted move: the difference it makes at full size (8-bit steps, before clamping) and what
/// it is, in words.
pub struct Moved {
    /// The component's name (`lights' positions`, `spots' shape`).
    pub component: String,
    /// What moved, and how far.
    pub what: String,
    /// The requirement it governs.
    pub requirement: &'static str,
    /// Per pixel, the moved frame less the contract's.
    pub rgb: Vec<[f64; 3]>,
}

/// The numbers a fit moves.
#[derive(Clone, Copy, PartialEq)]
enum Group {
    /// Every light's position (x, y, z).
    Positions,
    /// The spots' shape: every spot's orientation angles (a, b), then the opening δ and the
    /// exponent c they share.
    Spots,
}

/// One number of a group.
#[derive(Clone, Copy)]
enum Slot {
    Position(usize, usize),
    Orientation(usize, usize),
    Opening,
    Exponent,
}

impl Slot {
    /// The light it belongs to (none for the numbers the spots share).
    fn light(self) -> Option<usize> {
        match self {
            Slot::Position(i, _) | Slot::Orientation(i, _) => Some(i),
            Slot::Opening | Slot::Exponent => None,
        }
    }

    fn get(self, l: &scene::Lighting) -> f64 {
        match self {
            Slot::Position(i, a) => l.lights[i].position[a],
            Slot::Orientation(i, a) => l.lights[i].orientation[a],
            Slot::Opening => l.spot_opening,
            Slot::Exponent => l.spot_exponent,
        }
    }

    fn set(self, l: &mut scene::Lighting, v: f64) {
        match self {
            Slot::Position(i, a) => l.lights[i].position[a] = v,
            Slot::Orientation(i, a) => l.lights[i].orientation[a] = v,
            Slot::Opening => l.spot_opening = v,
            Slot::Exponent => l.spot_exponent = v,
        }
    }

    /// The finite difference's step, and the range a fit keeps it in around the scene's `v`.
    fn step_and_range(self, v: f64) -> (f64, f64, f64) {
        match self {
            Slot::Position(..) => (0.25, v - 8.0, v + 8.0),
            Slot::Orientation(..) => (2.0, v - 90.0, v + 90.0),
            Slot::Opening => (1.0, 0.5, 89.5),
            Slot::Exponent => (0.25, 0.0, 128.0),
        }
    }

    /// The values tried one by one before the search, around the scene's `v`, and the least
    /// share of the difference one must remove to be taken: for a number whose effect a
    /// derivative sees only at an edge (an axis or an opening: only the pixels at the cone's
    /// rim move, and a cone turned off its place shares no rim with it; the exponent over its
    /// decades), the search starts from the best.
    fn scan(self, v: f64) -> (Vec<f64>, f64) {
        match self {
            Slot::Orientation(..) => ([-40.0, -30.0, -20.0, -15.0, -10.0, -5.0, 5.0, 10.0, 15.0, 20.0, 30.0, 40.0].iter().map(|d| v + d).collect(), 0.005),
            Slot::Opening => (vec![5.0, 10.0, 15.0, 20.0, 25.0, 30.0, 40.0, 50.0, 60.0, 70.0, 80.0, 89.0], 0.05),
            Slot::Exponent => (vec![0.0, 0.5, 1.0, 2.0, 4.0, 8.0, 16.0, 32.0, 64.0], 0.05),
            Slot::Position(..) => (vec![], 0.0),
        }
    }
}

impl Group {
    fn slots(self, l: &scene::Lighting) -> Vec<Slot> {
        let n = l.lights.len();
        match self {
            Group::Positions => (0..n).flat_map(|i| (0..3).map(move |a| Slot::Position(i, a))).collect(),
            Group::Spots => (0..n).flat_map(|i| (0..2).map(move |a| Slot::Orientation(i, a))).chain([Slot::Opening, Slot::Exponent]).collect(),
        }
    }

    fn values(self, scene: &Scene) -> Vec<f64> {
        let l = scene.lighting.as_ref().expect("lit");
        self.slots(l).into_iter().map(|s| s.get(l)).collect()
    }

    fn with(self, scene: &Scene, v: &[f64]) -> Scene {
        let mut s = scene.clone();
        let l = s.lighting.as_mut().expect("lit");
        for (slot, &x) in self.slots(l).into_iter().zip(v) {
            slot.set(l, x);
        }
        s
    }
}

/// Solves `m x = y` for a small dense system (`m` augmented with `y` as its last column) by
/// Gaussian elimination with partial pivoting; a dependent unknown gets 0.
pub fn solve(mut m: Vec<Vec<f64>>) -> Vec<f64> {
    let k = m.len();
    for c in 0..k {
        let p = (c..k).max_by(|&x, &y| m[x][c].abs().total_cmp(&m[y][c].abs())).expect("a row");
        m.swap(c, p);
        if m[c][c].abs() < 1e-9 {
            continue;
        }
        let pivot = m[c].clone();
        for (row, r) in m.iter_mut().enumerate() {
            if row != c {
                let f = r[c] / pivot[c];
                for (v, p) in r.iter_mut().zip(&pivot).skip(c) {
                    *v -= f * p;
                }
            }
        }
    }
    (0..k).map(|i| if m[i][i].abs() < 1e-9 { 0.0 } else { m[i][k] / m[i][i] }).collect()
}

/// The frame's colour before clamping, in 8-bit steps (a finite difference is taken on it,
/// free of the rounding); `what` names it in an error.
pub fn render_hdr(scene: &Scene, what: &str) -> Result<Vec<[f64; 3]>, ExplainError> {
    let settings = reference::Settings { outputs: reference::Outputs { hdr: true, ..reference::Outputs::COLOR }, ..Default::default() };
    let f = reference::render(scene, &settings).map_err(|source| ExplainError::Reference { hypothesis: what.to_owned(), source })?;
    Ok(f.hdr64.iter().map(|p| [255.0 * p[0], 255.0 * p[1], 255.0 * p[2]]).collect())
}

/// `a − b`, pixel by pixel.
pub fn diff(a: &[[f64; 3]], b: &[[f64; 3]]) -> Vec<[f64; 3]> {
    a.iter().zip(b).map(|(x, y)| [x[0] - y[0], x[1] - y[1], x[2] - y[2]]).collect()
}

/// What the fits of one frame's scene share, built once for every difference located on it
/// ([`Fitter::of`]): the scene without markers and sky, the coarse frame's scene and its kept
/// contract (each move renders again from it: only the lit blocks are shaded again, and the
/// geometry is kept — a moved light without its marker changes no geometry), and, once a fit is
/// kept, the full-size contract it is rendered against.
pub struct Fitter {
    full: Scene,
    coarse: Scene,
    contract: reference::Contract,
    previous: RefCell<Option<reference::Frame>>,
    full_contract: RefCell<Option<Vec<[f64; 3]>>>,
}

/// The coarse difference a fit is measured on: per coarse pixel whose whole block is in the
/// region and unclipped in both frames, the block's mean difference per channel.
struct Target<'a> {
    fitter: &'a Fitter,
    pixels: Vec<usize>,
    d: Vec<[f64; 3]>,
}

impl Fitter {
    /// The fits' shared part for `scene`'s frames: `None` where there is nothing to fit (no
    /// lights) or the frame is too small or does not divide into [`COARSE`] blocks.
    pub fn of(scene: &Scene) -> Result<Option<Fitter>, ExplainError> {
        if scene.lighting.as_ref().is_none_or(|l| l.lights.is_empty()) {
            return Ok(None);
        }
        let [w, h] = [scene.size[0] as usize, scene.size[1] as usize];
        if w % COARSE != 0 || h % COARSE != 0 || w < 8 * COARSE || h < 8 * COARSE {
            return Ok(None);
        }
        let full = markerless(scene);
        let mut coarse = full.clone();
        coarse.size = [(w / COARSE) as u32, (h / COARSE) as u32];
        let settings = reference::Settings { outputs: reference::Outputs::COLOR, ..Default::default() };
        let (first, contract) = reference::render_contract(&coarse, &settings).map_err(|source| ExplainError::Reference { hypothesis: "the coarse contract".into(), source })?;
        Ok(Some(Fitter { full, coarse, contract, previous: RefCell::new(Some(first)), full_contract: RefCell::new(None) }))
    }

    /// The full-size contract without markers and sky, rendered the first time a fit is kept.
    fn full_contract(&self) -> Result<std::cell::Ref<'_, Vec<[f64; 3]>>, ExplainError> {
        if self.full_contract.borrow().is_none() {
            *self.full_contract.borrow_mut() = Some(render_hdr(&self.full, "the contract without markers")?);
        }
        Ok(std::cell::Ref::map(self.full_contract.borrow(), |c| c.as_ref().expect("rendered")))
    }
}

impl<'a> Target<'a> {
    fn of(fitter: &'a Fitter, frame8: &[[u8; 3]], base: &[u8], region: &[bool]) -> Option<Target<'a>> {
        let [w, h] = [fitter.full.size[0] as usize, fitter.full.size[1] as usize];
        let cw = w / COARSE;
        let (mut pixels, mut d) = (vec![], vec![]);
        for cy in 0..h / COARSE {
            'block: for cx in 0..cw {
                let mut sum = [0.0; 3];
                for y in cy * COARSE..(cy + 1) * COARSE {
                    for x in cx * COARSE..(cx + 1) * COARSE {
                        let i = y * w + x;
                        if !region.get(i).copied().unwrap_or(false) || (0..3).any(|c| frame8[i][c] == 255 || base[4 * i + c] == 255) {
                            continue 'block;
                        }
                        for (c, s) in sum.iter_mut().enumerate() {
                            *s += frame8[i][c] as f64 - base[4 * i + c] as f64;
                        }
                    }
                }
                pixels.push(cy * cw + cx);
                d.push(sum.map(|s| s / (COARSE * COARSE) as f64));
            }
        }
        (pixels.len() >= 16).then_some(Target { fitter, pixels, d })
    }

    /// The coarse frame's colour at `v` over the target's pixels.
    fn at(&self, group: Group, v: &[f64]) -> Result<Vec<[f64; 3]>, ExplainError> {
        let f = self.fitter;
        let lit = reference::mistakes::changes::Changes { lit: true, ..Default::default() };
        let frame = f.contract.render_changed(&group.with(&f.coarse, v), scene::mutants::Mutants::NONE, lit, f.previous.take()).map_err(|source| ExplainError::Reference { hypothesis: "the lights moved".into(), source })?;
        let rgba = &frame.color.rgba;
        let out = self.pixels.iter().map(|&i| [rgba[4 * i] as f64, rgba[4 * i + 1] as f64, rgba[4 * i + 2] as f64]).collect();
        *f.previous.borrow_mut() = Some(frame);
        Ok(out)
    }

    /// What `moved − contract` leaves of the difference, per sample, and its squared norm.
    fn residual(&self, moved: &[[f64; 3]], contract: &[[f64; 3]]) -> (Vec<f64>, f64) {
        let r: Vec<f64> = self.d.iter().zip(moved.iter().zip(contract)).flat_map(|(d, (m, c))| (0..3).map(move |k| d[k] - (m[k] - c[k]))).collect();
        let cost = r.iter().map(|x| x * x).sum();
        (r, cost)
    }
}

/// The scene without its light markers (a moved light's marker would draw over the model) and
/// without its sky (no lit pixel shows it, and its faces are prepared again for every render:
/// most of a small frame's time).
fn markerless(scene: &Scene) -> Scene {
    let mut s = scene.clone();
    s.objects.retain(|o| o.role != Role::LightMarker);
    s.sky = None;
    s
}

/// Levenberg–Marquardt over `group`'s numbers: the fitted values and the share of the target's
/// squared difference they remove.
fn fit_group(t: &Target, group: Group) -> Result<(Vec<f64>, f64), ExplainError> {
    let v0 = group.values(&t.fitter.coarse);
    let slots = group.slots(t.fitter.coarse.lighting.as_ref().expect("lit"));
    let ranges: Vec<(f64, f64, f64)> = slots.iter().zip(&v0).map(|(s, &v)| s.step_and_range(v)).collect();
    let contract = t.at(group, &v0)?;
    let (mut v, mut now) = (v0.clone(), contract.clone());
    let (mut r, mut cost) = t.residual(&now, &contract);
    let start = cost;
    if start == 0.0 {
        return Ok((v0, 0.0));
    }
    // The scanned numbers first, one at a time.
    for (k, slot) in slots.iter().enumerate() {
        let (values, least) = slot.scan(v0[k]);
        for x in values {
            let mut w = v.clone();
            w[k] = x.clamp(ranges[k].1, ranges[k].2);
            let f = t.at(group, &w)?;
            let (r2, c2) = t.residual(&f, &contract);
            // Only a clear gain moves the start (a number scanned to its end for a few pixels
            // leaves the others' derivatives flat).
            if c2 < cost - least * start {
                (v, now, r, cost) = (w, f, r2, c2);
            }
        }
    }
    let mut lambda = 1e-2;
    for _ in 0..STEPS {
        // The Jacobian of the moved frame, by forward differences.
        let mut jac: Vec<Vec<f64>> = vec![];
        for k in 0..v.len() {
            // Forward, or backward at the top of the range.
            let (step, _, hi) = ranges[k];
            let h = if v[k] + step <= hi { step } else { -step };
            let mut w = v.clone();
            w[k] += h;
            let f = t.at(group, &w)?;
            jac.push(f.iter().zip(&now).flat_map(|(a, b)| (0..3).map(move |c| (a[c] - b[c]) / h)).collect());
        }
        let n = v.len();
        let a: Vec<Vec<f64>> = (0..n).map(|i| (0..n).map(|j| jac[i].iter().zip(&jac[j]).map(|(x, y)| x * y).sum()).collect()).collect();
        let b: Vec<f64> = (0..n).map(|i| jac[i].iter().zip(&r).map(|(x, y)| x * y).sum()).collect();
        let mut better = false;
        for _ in 0..4 {
            let m: Vec<Vec<f64>> = (0..n)
                .map(|i| {
                    let mut row: Vec<f64> = (0..n).map(|j| a[i][j] + if i == j { lambda * a[i][i].max(1e-9) } else { 0.0 }).collect();
                    row.push(b[i]);
                    row
                })
                .collect();
            let step = solve(m);
            let w: Vec<f64> = v.iter().zip(&step).zip(&ranges).map(|((x, s), &(_, lo, hi))| (x + s).clamp(lo, hi)).collect();
            let f = t.at(group, &w)?;
            let (r2, c2) = t.residual(&f, &contract);
            if c2 < cost {
                better = cost - c2 > 1e-3 * start;
                (v, now, r, cost) = (w, f, r2, c2);
                lambda = (lambda / 3.0).max(1e-6);
                break;
            }
            lambda *= 4.0;
        }
        if !better {
            break;
        }
    }
    // A light whose own move tells little (one behind the model, which lights little of what
    // the frame shows, drifts anywhere near its place) is put back: only the moves the frame
    // asks for are said.
    let gained = start - cost;
    let lights = t.fitter.coarse.lighting.as_ref().expect("lit").lights.len();
    for i in 0..lights {
        let own: Vec<usize> = (0..slots.len()).filter(|&k| slots[k].light() == Some(i) && v[k] != v0[k]).collect();
        if own.is_empty() {
            continue;
        }
        let mut w = v.clone();
        for &k in &own {
            w[k] = v0[k];
        }
        let (_, back) = t.residual(&t.at(group, &w)?, &contract);
        if back - cost < TELLS * gained {
            (v, cost) = (w, back);
        }
    }
    Ok((v, 1.0 - cost / start))
}

impl Fitter {
    /// The fitted moves of the scene's lights (and spots) for the difference `frame8 − base`
    /// over `region` (module doc): each kept fit as a component at full size.
    pub fn fit(&self, frame8: &[[u8; 3]], base: &[u8], region: &[bool]) -> Result<Vec<Moved>, ExplainError> {
        let Some(t) = Target::of(self, frame8, base, region) else { return Ok(vec![]) };
        let lighting = self.full.lighting.as_ref().expect("lit");
        let mut groups = vec![Group::Positions];
        if lighting.spot != scene::SpotModel::Off {
            groups.push(Group::Spots);
        }
        let mut out = vec![];
        for group in groups {
            let (v, gain) = fit_group(&t, group)?;
            if gain < MOVE_GAIN {
                continue;
            }
            let v0 = group.values(&self.full);
            let slots = group.slots(lighting);
            let shown = |k: &[usize], x: &[f64]| k.iter().map(|&k| format!("{:.1}", x[k])).collect::<Vec<_>>().join(", ");
            let far = |k: &[usize]| k.iter().any(|&k| (v[k] - v0[k]).abs() >= slots[k].step_and_range(v0[k]).0);
            // What moved by at least its step: per light its numbers, then the shared ones.
            let mut moved: Vec<String> = vec![];
            for (i, light) in lighting.lights.iter().enumerate() {
                let own: Vec<usize> = (0..slots.len()).filter(|&k| slots[k].light() == Some(i)).collect();
                if far(&own) {
                    moved.push(format!("{} at ({}) for ({})", light.name, shown(&own, &v), shown(&own, &v0)));
                }
            }
            for (k, slot) in slots.iter().enumerate() {
                let name = match slot {
                    Slot::Opening => "the opening δ",
                    Slot::Exponent => "the exponent c",
                    Slot::Position(..) | Slot::Orientation(..) => continue,
                };
                if far(&[k]) {
                    moved.push(format!("{name} {:.1} for {:.1}", v[k], v0[k]));
                }
            }
            if moved.is_empty() {
                continue;
            }
            let rgb = diff(&render_hdr(&group.with(&self.full, &v), "the lights moved")?, &self.full_contract()?);
            out.push(match group {
                Group::Positions => Moved {
                    component: "lights' positions".into(),
                    what: format!("the lights would draw at other places ({}): a light's position in another space than the point it lights (the calculations in the view's frame)", moved.join("; ")),
                    requirement: "E18",
                    rgb,
                },
                Group::Spots => Moved {
                    component: "spots' shape".into(),
                    what: format!("the spots would draw turned or reshaped (axis angles a, b in degrees: {}): the spot direction D, its sign or its space, the cone's edge, its falloff", moved.join("; ")),
                    requirement: "E17",
                    rgb,
                },
            });
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The bundled lighting scene at 256×256 (the coarse frame 64×64), with `spot`.
    fn scene(spot: scene::SpotModel) -> Scene {
        let mut s = scene::load(&scene::assets_dir().join("scenes/lighting.toml")).expect("the bundled lighting scene");
        s.size = [256, 256];
        s.lighting.as_mut().expect("lit").spot = spot;
        s
    }

    /// `moved`'s frame as the frame, `scene`'s contract as the base, the model's pixels as the
    /// region: what [`fit_group`] fits for `group`.
    fn fitted(scene: &Scene, moved: &Scene, group: Group) -> (Vec<f64>, f64) {
        let render = |s: &Scene| reference::render(s, &reference::Settings::default()).expect("render");
        let (base, frame) = (render(scene), render(moved));
        let frame8: Vec<[u8; 3]> = frame.color.rgba.chunks_exact(4).map(|p| [p[0], p[1], p[2]]).collect();
        let model: Vec<bool> = base.object_id.iter().map(|&id| id == 1).collect();
        let fitter = Fitter::of(scene).expect("coarse contract").expect("a fitter");
        let t = Target::of(&fitter, &frame8, &base.color.rgba, &model).expect("a target");
        fit_group(&t, group).expect("fit")
    }

    #[test]
    fn a_light_moved_far_is_found_where_it_is() {
        // The red light moved by more than a metre: a finite move no derivative follows.
        let s = scene(scene::SpotModel::Off);
        let mut moved = s.clone();
        let truth = [0.3, 3.0, 2.2];
        moved.lighting.as_mut().expect("lit").lights[0].position = truth;
        let (v, gain) = fitted(&s, &moved, Group::Positions);
        assert!(gain > 0.9, "removes {gain}");
        // Without attenuation a light's distance moves the shading little (only the direction
        // to it from each point counts): its direction from the model is what a frame tells.
        let len = |a: &[f64]| a.iter().map(|x| x * x).sum::<f64>().sqrt();
        let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
        let (got, want) = (&v[..3], &truth[..]);
        let angle = (dot(got, want) / (len(got) * len(want))).clamp(-1.0, 1.0).acos().to_degrees();
        assert!(angle < 5.0, "{angle:.1}° off: {got:?} for {want:?}");
        assert!((len(got) / len(want) - 1.0).abs() < 0.25, "{got:?} for {want:?}");
        // The green light, which did not move and lights the model's front, stays where it is
        // (the blue one, behind the model, lights little the frame shows: anywhere near there).
        let was = Group::Positions.values(&s);
        let (a, b) = (&v[3..6], &was[3..6]);
        let angle = (dot(a, b) / (len(a) * len(b))).clamp(-1.0, 1.0).acos().to_degrees();
        assert!(angle < 5.0, "green turned {angle:.1}°: {a:?} for {b:?}");
    }

    #[test]
    fn a_spot_turned_is_found_turned() {
        let s = scene(scene::SpotModel::OpenGl);
        let mut moved = s.clone();
        let was = moved.lighting.as_ref().expect("lit").lights[1].orientation;
        let truth = [was[0] + 12.0, was[1] - 15.0];
        moved.lighting.as_mut().expect("lit").lights[1].orientation = truth;
        let (v, gain) = fitted(&s, &moved, Group::Spots);
        assert!(gain > 0.8, "removes {gain}");
        assert!((v[2] - truth[0]).abs() < 3.0 && (v[3] - truth[1]).abs() < 3.0, "{v:?} for {truth:?}");
    }

    #[test]
    fn solve_recovers_a_known_solution() {
        // 2x + y = 5, x − y = 1: x = 2, y = 1.
        let x = solve(vec![vec![2.0, 1.0, 5.0], vec![1.0, -1.0, 1.0]]);
        assert!((x[0] - 2.0).abs() < 1e-12 && (x[1] - 1.0).abs() < 1e-12, "{x:?}");
    }
}
