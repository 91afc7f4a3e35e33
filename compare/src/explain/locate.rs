//! Where a frame that nothing of the catalogue explains differs, said as a part of the lighting
//! equation and the requirement that governs it, without a name for the mistake.
//!
//! The difference left — the frame minus its base (the closest hypothesis where it comes
//! clearly nearer than the contract, else the contract) over the lit region, in 8-bit steps per
//! channel — is fitted on a basis the reference computes for that frame: each term of the
//! equation alone (emission, ambient, diffuse and specular, each with its map: the reference's
//! debug views) and each light's diffuse and specular terms alone (the scene with the other
//! lights' colours set to black, so that a light's spot, its attenuation or its vector shows
//! as that light's terms), and each map's share of its terms (the terms with the map less the
//! terms without it: a map on the wrong terms, read from the wrong channels or at the wrong
//! coordinates). Components are chosen greedily (the one that explains the most of
//! what is left first, at most [`MAX_COMPONENTS`], each adding at least [`COMPONENT_SHARE`]),
//! fitted with one coefficient for the three channels and, where that leaves most of it, per
//! channel. Each is said in words ("the specular term is 52 % of the contract's over the lit
//! region") with the requirement it governs (a term of the material: E20; a map's share: E21;
//! one light's terms: E17 where spots are on, else E18). Where the chosen components explain less than [`LOCATED_SHARE`]
//! of the difference, the frame is *not located*.

use scene::{Scene, View};

use crate::explain::verdict::{ExplainError, Located};
use crate::measure::frame::Frame;

/// At most how many components a location holds.
pub const MAX_COMPONENTS: usize = 3;

/// The least share of the difference a component must add to be kept.
pub const COMPONENT_SHARE: f64 = 0.1;

/// The least share of the difference the components must explain together for the frame to be
/// located.
pub const LOCATED_SHARE: f64 = 0.5;

/// One basis image: a component and its 8-bit RGB per pixel.
struct Component {
    component: String,
    what: String,
    requirement: &'static str,
    rgb: Vec<[f64; 3]>,
}

fn render_view(scene: &Scene, view: View) -> Result<Vec<[f64; 3]>, ExplainError> {
    let settings = reference::Settings { outputs: reference::Outputs::COLOR, view, ..Default::default() };
    let f = reference::render(scene, &settings).map_err(|source| ExplainError::Reference { hypothesis: format!("the {view:?} term"), source })?;
    Ok(f.color.rgba.chunks_exact(4).map(|p| [p[0] as f64, p[1] as f64, p[2] as f64]).collect())
}

/// The basis of a frame of a scene (module doc), rendered once for every difference located
/// on it.
pub struct Basis {
    components: Vec<Component>,
}

impl Basis {
    /// The basis of `scene`'s frame.
    pub fn of(scene: &Scene) -> Result<Basis, ExplainError> {
        Ok(Basis { components: components(scene)? })
    }

    /// Locates the difference between `frame` and `base` (8-bit RGBA, the frame's size) over
    /// `region` (the lit region's pixels, ignored ones left out): the components that explain
    /// it (empty: not located).
    pub fn locate(&self, frame: &Frame, base: &[u8], region: &[bool]) -> Vec<Located> {
        let mut located = locate_on(&self.components, frame, base, region);
        // A term of the material that alone explains little is not the material's number.
        let single = located.len() == 1 && located[0].share >= SCALE_SHARE;
        for l in located.iter_mut().filter(|l| l.requirement == "E20") {
            if !single {
                l.requirement = "E13";
                l.words += ", not a uniform scale of it: the illumination model's equation (E13)";
            }
        }
        located
    }
}

/// The components of `scene`'s frame (module doc).
fn components(scene: &Scene) -> Result<Vec<Component>, ExplainError> {
    let Some(lighting) = &scene.lighting else { return Ok(vec![]) };
    let spots = lighting.spot != scene::SpotModel::Off;
    let nonzero = |rgb: &[[f64; 3]]| rgb.iter().any(|p| p.iter().any(|&c| c != 0.0));
    let diff = |a: &[[f64; 3]], b: &[[f64; 3]]| -> Vec<[f64; 3]> { a.iter().zip(b).map(|(x, y)| [x[0] - y[0], x[1] - y[1], x[2] - y[2]]).collect() };
    let sum = |a: &[[f64; 3]], b: &[[f64; 3]]| -> Vec<[f64; 3]> { a.iter().zip(b).map(|(x, y)| [x[0] + y[0], x[1] + y[1], x[2] + y[2]]).collect() };
    let mut out = vec![];
    let mut terms = vec![];
    for (view, component, what) in [
        (View::Emission, "emission", "the emission term (the material's emission)"),
        (View::Ambient, "ambient", "the ambient term (global and each light's, with the diffuse map)"),
        (View::Diffuse, "diffuse", "the diffuse term (with the diffuse map)"),
        (View::Specular, "specular", "the specular term (with the specular map)"),
    ] {
        let rgb = render_view(scene, view)?;
        terms.push(rgb.clone());
        if nonzero(&rgb) {
            out.push(Component { component: component.into(), what: what.into(), requirement: "E20", rgb });
        }
    }
    // Each map's share of each term it multiplies: the term with the map less the term without.
    let mut without = scene.clone();
    let (mut diffuse_map_on, mut specular_map_on) = (false, false);
    for m in without.materials.iter_mut() {
        if let scene::model::MaterialKind::Lit { diffuse_map, specular_map } = &mut m.kind {
            diffuse_map_on |= diffuse_map.take().is_some();
            specular_map_on |= specular_map.take().is_some();
        }
    }
    for (on, view, k, component, what) in [
        (diffuse_map_on, View::Ambient, 1, "diffuse map on ambient", "the diffuse map's share of the ambient term (the map on it, its coordinates, its channels)"),
        (diffuse_map_on, View::Diffuse, 2, "diffuse map on diffuse", "the diffuse map's share of the diffuse term (the map on it, its coordinates, its channels)"),
        (specular_map_on, View::Specular, 3, "specular map on specular", "the specular map's share of the specular term (the map on it, its coordinates)"),
    ] {
        if on {
            let rgb = diff(&terms[k], &render_view(&without, view)?);
            if nonzero(&rgb) {
                out.push(Component { component: component.into(), what: what.into(), requirement: "E21", rgb });
            }
        }
    }
    // Each light's diffuse and specular terms alone, and what its spot takes from them.
    if lighting.lights.len() > 1 || spots {
        for i in 0..lighting.lights.len() {
            let mut alone = scene.clone();
            if let Some(l) = alone.lighting.as_mut() {
                for (j, light) in l.lights.iter_mut().enumerate() {
                    if j != i {
                        light.diffuse = [0.0; 3];
                        light.specular = [0.0; 3];
                    }
                }
            }
            let name = &lighting.lights[i].name;
            let light = sum(&render_view(&alone, View::Diffuse)?, &render_view(&alone, View::Specular)?);
            if spots {
                let mut unspotted = alone.clone();
                if let Some(l) = unspotted.lighting.as_mut() {
                    l.spot = scene::SpotModel::Off;
                }
                let full = sum(&render_view(&unspotted, View::Diffuse)?, &render_view(&unspotted, View::Specular)?);
                let taken = diff(&full, &light);
                if nonzero(&taken) {
                    out.push(Component { component: format!("light {name} spot"), what: format!("what light {name}'s spot takes from its diffuse and specular terms (its spot factor: the cone, the falloff)"), requirement: "E17", rgb: taken });
                }
            }
            if lighting.lights.len() > 1 && nonzero(&light) {
                out.push(Component { component: format!("light {name}"), what: format!("light {name}'s diffuse and specular terms (its position or its vectors: the calculations in the view's frame)"), requirement: "E18", rgb: light });
            }
        }
    }
    Ok(out)
}

/// A term of the material whose component explains less than this share of the difference
/// alone is no uniform scale of the term: its shape differs, so the illumination model's
/// equation is the requirement (E13, where the catalogue places the equation's own mistakes:
/// a vector's sign, space or length, a factor on the wrong term), not the material (E20).
pub const SCALE_SHARE: f64 = 0.75;

/// Solves the least squares `a` of `r ≈ Σ a_k b_k` for the vectors `b` (normal equations,
/// Gaussian elimination; a singular system gives zeros for the dependent components).
fn least_squares(b: &[&[f64]], r: &[f64]) -> Vec<f64> {
    let k = b.len();
    let mut m = vec![vec![0.0; k + 1]; k];
    for i in 0..k {
        for j in 0..k {
            m[i][j] = b[i].iter().zip(b[j]).map(|(x, y)| x * y).sum();
        }
        m[i][k] = b[i].iter().zip(r).map(|(x, y)| x * y).sum();
    }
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

/// The share of `r` (its squared norm) that `a · b` leaves unexplained.
fn left(b: &[&[f64]], a: &[f64], r: &[f64]) -> f64 {
    let total: f64 = r.iter().map(|x| x * x).sum();
    if total == 0.0 {
        return 0.0;
    }
    let rest: f64 = (0..r.len()).map(|i| r[i] - b.iter().zip(a).map(|(v, c)| v[i] * c).sum::<f64>()).map(|x| x * x).sum();
    rest / total
}

/// Greedy forward selection of components of `basis` (each a vector over the same samples as
/// `r`): their indices, coefficients and the share of `r` they explain together, and each
/// one's share added.
fn select(basis: &[Vec<f64>], r: &[f64]) -> (Vec<usize>, Vec<f64>, Vec<f64>) {
    let (mut chosen, mut coef, mut shares) = (vec![], vec![], vec![]);
    let mut explained = 0.0;
    while chosen.len() < MAX_COMPONENTS {
        let best = (0..basis.len())
            .filter(|k| !chosen.contains(k))
            .map(|k| {
                let mut set: Vec<&[f64]> = chosen.iter().map(|&c: &usize| &basis[c][..]).collect();
                set.push(&basis[k]);
                let a = least_squares(&set, r);
                (k, 1.0 - left(&set, &a, r), a)
            })
            .max_by(|x, y| x.1.total_cmp(&y.1));
        let Some((k, share, a)) = best else { break };
        if share - explained < COMPONENT_SHARE {
            break;
        }
        chosen.push(k);
        shares.push(share - explained);
        explained = share;
        coef = a;
    }
    (chosen, coef, shares)
}

/// The words of a component whose term the frame draws at `factor` times the base's.
fn words(what: &str, factor: f64, channel: &str, region: &str) -> String {
    let of = if channel == "rgb" { String::new() } else { format!(" in the {channel} channel") };
    let how = if factor.abs() < 0.15 {
        "missing".to_owned()
    } else if (factor - 2.0).abs() < 0.15 {
        "counted twice".to_owned()
    } else {
        format!("{:.0} % of the contract's", 100.0 * factor)
    };
    format!("{what} is {how}{of} over the {region} region")
}

fn locate_on(basis: &[Component], frame: &Frame, base: &[u8], region: &[bool]) -> Vec<Located> {
    if basis.is_empty() {
        return vec![];
    }
    let frame8 = frame.rgb8_pixels();
    // The samples: the region's pixels where neither the frame nor the base is clipped.
    let pixels: Vec<usize> = (0..frame8.len()).filter(|&i| region.get(i).copied().unwrap_or(false)).collect();
    let unclipped = |i: usize, c: usize| frame8[i][c] < 255 && base[4 * i + c] < 255;
    let samples: Vec<(usize, usize)> = pixels.iter().flat_map(|&i| (0..3).map(move |c| (i, c))).filter(|&(i, c)| unclipped(i, c)).collect();
    if samples.is_empty() {
        return vec![];
    }
    let residual = |s: &[(usize, usize)]| -> Vec<f64> { s.iter().map(|&(i, c)| frame8[i][c] as f64 - base[4 * i + c] as f64).collect() };
    let vectors = |s: &[(usize, usize)]| -> Vec<Vec<f64>> { basis.iter().map(|b| s.iter().map(|&(i, c)| b.rgb[i][c]).collect()).collect() };
    // One coefficient for the three channels first.
    let r = residual(&samples);
    let (chosen, coef, shares) = select(&vectors(&samples), &r);
    let mut located: Vec<Located> = chosen
        .iter()
        .zip(&coef)
        .zip(&shares)
        .map(|((&k, &a), &share)| Located { component: basis[k].component.clone(), share, factor: 1.0 + a, region: "lit", channel: "rgb", requirement: basis[k].requirement, words: words(&basis[k].what, 1.0 + a, "rgb", "lit") })
        .collect();
    let together: f64 = shares.iter().sum();
    if together < LOCATED_SHARE {
        // Per channel: a term's colour off in one channel (a map read in another order).
        let mut per: Vec<Located> = vec![];
        let total: f64 = r.iter().map(|x| x * x).sum();
        for (c, name) in ["r", "g", "b"].into_iter().enumerate() {
            let s: Vec<(usize, usize)> = samples.iter().copied().filter(|&(_, cc)| cc == c).collect();
            let rc = residual(&s);
            let weight = rc.iter().map(|x| x * x).sum::<f64>() / total.max(1e-12);
            let (chosen, coef, shares) = select(&vectors(&s), &rc);
            per.extend(chosen.iter().zip(&coef).zip(&shares).map(|((&k, &a), &share)| Located {
                component: basis[k].component.clone(),
                share: share * weight,
                factor: 1.0 + a,
                region: "lit",
                channel: name,
                requirement: basis[k].requirement,
                words: words(&basis[k].what, 1.0 + a, name, "lit"),
            }));
        }
        let per_share: f64 = per.iter().map(|l| l.share).sum();
        if per_share > together {
            per.sort_by(|a, b| b.share.total_cmp(&a.share));
            per.truncate(MAX_COMPONENTS);
            located = per;
        }
    }
    if located.iter().map(|l| l.share).sum::<f64>() < LOCATED_SHARE {
        return vec![];
    }
    located
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn least_squares_recovers_a_known_combination() {
        let a = [1.0, 2.0, 0.0, 1.0, 3.0];
        let b = [0.0, 1.0, 1.0, 2.0, 1.0];
        let r: Vec<f64> = a.iter().zip(&b).map(|(x, y)| 0.5 * x - 2.0 * y).collect();
        let c = least_squares(&[&a, &b], &r);
        assert!((c[0] - 0.5).abs() < 1e-9 && (c[1] + 2.0).abs() < 1e-9, "{c:?}");
        assert!(left(&[&a, &b], &c, &r) < 1e-12);
    }

    #[test]
    fn selection_keeps_the_components_that_explain_the_difference() {
        // The difference is half of component 1 taken away; component 0 and 2 are noise to it.
        let basis = vec![vec![1.0, 0.0, 0.0, 1.0], vec![0.0, 4.0, 2.0, 0.0], vec![1.0, 1.0, 1.0, 1.0]];
        let r: Vec<f64> = basis[1].iter().map(|v| -0.5 * v).collect();
        let (chosen, coef, shares) = select(&basis, &r);
        assert_eq!(chosen, [1]);
        assert!((coef[0] + 0.5).abs() < 1e-9);
        assert!((shares[0] - 1.0).abs() < 1e-9);
        assert_eq!(words("the specular term", 1.0 + coef[0], "rgb", "lit"), "the specular term is 50 % of the contract's over the lit region");
        assert!(words("x", 0.05, "r", "lit").contains("missing in the r channel"));
    }
}
