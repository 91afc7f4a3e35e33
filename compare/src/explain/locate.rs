//! Where a frame that nothing of the catalogue explains differs, said as a part of the lighting
//! equation and the requirement that governs it, without a name for the mistake.
//!
//! The difference left — the frame minus its base (the closest hypothesis where it comes near
//! and what it leaves is located with less left over, else the contract) over the lit region,
//! in 8-bit steps per channel — is fitted on a basis the reference computes for that frame: each term of the
//! equation alone (emission, ambient, diffuse and specular, each with its map: the reference's
//! debug views), and the diffuse map's share of the ambient and diffuse terms at once; each light's diffuse and specular terms alone (the scene with the other
//! lights' colours set to black) and what its spot takes from them, and with spots its ambient
//! term alone and the global ambient term alone; each map's share of its
//! terms (the terms with the map less the terms without it) and its share of the terms it does
//! not multiply (the other map in its place, or the diffuse map per pixel); the diffuse map
//! read otherwise ([`read_otherwise`]: its channels in another order, its values decoded from
//! or encoded to sRGB — the format it was uploaded in); the frame's sensitivities ([`Shifts`]: each
//! term's image-space gradient; [`sensitivities`]: a step of the highlight's exponent and of
//! each spot's numbers, and the other shading models' frames); and, fitted to each difference,
//! where the lights would have to be and where the spots would have to point and how wide
//! ([`crate::explain::moves`]: the lights' positions E18, the spots' shape E17). Components are chosen greedily
//! (the one that explains the most of what is left first, at most [`MAX_COMPONENTS`], each
//! adding at least [`COMPONENT_SHARE`]), fitted with one coefficient for the three channels
//! and, where that leaves most of it, per channel. Pixels the frame draws white where the base
//! is not (a term far larger there, which no fit of the unclipped samples sees) are a share of
//! their own: the specular formula's (Blinn's highlight, E16, in a Blinn frame; else the
//! model's). Each is said in words ("the specular term
//! is 52 % of the contract's over the lit region") with the requirement it governs. The frame's
//! illumination model's requirement (E13 Phong, E14 Gouraud, E15 Flat: "the model of each
//! shader is implemented correctly") governs its equation: a term left out or counted twice or
//! once per light, a term that is no uniform scale, a highlight's or the shading's shift,
//! another shading model's frame; a term scaled by another number alone is the material's
//! (E20); a map's share or gradient: E21; a light's terms or the lights' positions: E18; a
//! spot's share, numbers or axes: E17. Where the chosen
//! components explain less than [`LOCATED_SHARE`] of the difference, the frame is *not
//! located*.

use scene::{Scene, View};

use crate::explain::moves::{diff, render_hdr, solve};
use crate::explain::verdict::{ExplainError, Located};
use crate::measure::frame::Frame;

mod shifts;
use shifts::Shifts;

/// At most how many components a location holds.
pub const MAX_COMPONENTS: usize = 3;

/// The least share of the difference a component must add to be kept.
pub const COMPONENT_SHARE: f64 = 0.1;

/// The least share of the difference the components must explain together for the frame to be
/// located.
pub const LOCATED_SHARE: f64 = 0.5;

/// The share of the difference from the contract a location must explain for it to be the
/// answer alone, whatever the closest set of the catalogue leaves: parts of the equation that
/// draw nearly all of it need no entry beside them.
pub const WHOLE_SHARE: f64 = 0.9;

/// One basis image: a component and its 8-bit RGB per pixel.
struct Component {
    component: String,
    what: String,
    requirement: &'static str,
    rgb: Vec<[f64; 3]>,
    change: Change,
}

/// What a component's coefficient measures.
#[derive(Clone, Copy)]
enum Change {
    /// A term: the frame draws it at 1 + the coefficient times the base's.
    Term,
    /// A sensitivity: the coefficient is a multiple of the parameter's step (its size, its unit).
    Step(f64, &'static str),
    /// Another frame's difference: the coefficient is the share of the way to it.
    Toward,
    /// A term's image-space gradient: the coefficient is the shift in pixels.
    Shift,
    /// A share the contract does not have (a map on a term it does not multiply): the
    /// coefficient is how much of it the frame has (1: all of it).
    Present,
    /// What a factor takes from its terms (a spot's): the frame's factor takes 1 − the
    /// coefficient times what the base's takes.
    Taken,
    /// A fitted move's difference ([`crate::explain::moves`]): the coefficient is the share
    /// of it the frame draws (1: all of it, said only when it is not).
    Moved,
}

impl Component {
    fn term(component: &str, what: &str, requirement: &'static str, rgb: Vec<[f64; 3]>) -> Component {
        Component { component: component.into(), what: what.into(), requirement, rgb, change: Change::Term }
    }

    /// Its words and the factor the JSON records (module doc) for coefficient `a`.
    /// `of` names the base the factor is of (`the contract's`, `the closest set's`).
    fn said(&self, a: f64, channel: &str, region: &str, of_base: &str) -> (f64, String) {
        let of = if channel == "rgb" { String::new() } else { format!(" in the {channel} channel") };
        match self.change {
            Change::Term => (1.0 + a, words(&self.what, 1.0 + a, channel, region, of_base)),
            Change::Step(d, unit) => (a * d, format!("the difference{of} over the {region} region follows {} (as if it moved by {:+.2}{unit})", self.what, a * d)),
            Change::Toward => (a, format!("the difference{of} over the {region} region follows {} ({:.0} % of it)", self.what, 100.0 * a)),
            Change::Shift => (a, format!("the difference{of} over the {region} region follows {} (as if sampled {a:+.2} px off)", self.what)),
            Change::Present => (a, format!("{} is there{of} over the {region} region, at {:.0} % of it", self.what, 100.0 * a)),
            Change::Taken => (1.0 - a, words(&self.what, 1.0 - a, channel, region, of_base)),
            Change::Moved => {
                let share = if (a - 1.0).abs() < 0.15 { String::new() } else { format!(" (at {:.0} % of it)", 100.0 * a) };
                (a, format!("the difference{of} over the {region} region is what {}{share}", self.what))
            }
        }
    }
}

fn render_view(scene: &Scene, view: View) -> Result<Vec<[f64; 3]>, ExplainError> {
    let settings = reference::Settings { outputs: reference::Outputs::COLOR, view, ..Default::default() };
    let f = reference::render(scene, &settings).map_err(|source| ExplainError::Reference { hypothesis: format!("the {view:?} term"), source })?;
    Ok(f.color.rgba.chunks_exact(4).map(|p| [p[0] as f64, p[1] as f64, p[2] as f64]).collect())
}

/// The basis of a frame of a scene (module doc), rendered once for every difference located
/// on it.
pub struct Basis {
    /// The lights' and spots' fits, made for each difference ([`crate::explain::moves`]).
    moves: Option<crate::explain::moves::Fitter>,
    components: Vec<Component>,
    /// A Flat frame's faces ([`Faces`]).
    faces: Option<Faces>,
    /// The frame's illumination model's requirement (E13 Phong, E14 Gouraud, E15 Flat).
    model: &'static str,
    /// The requirement of the specular term's formula: Blinn's highlight (E16) in a Blinn
    /// frame, else the model's.
    white: &'static str,
}

/// The least share of the difference that changes from face to face, beyond what varies
/// smoothly over the model, for a Flat frame's difference to be located in what Flat takes
/// from each face (E15) — where no one component of the basis explains more alone.
pub const FACE_SHARE: f64 = 0.3;

/// A Flat frame's faces: each pixel's face (`u32::MAX`: none), and each face's neighbours on
/// screen. Read from the frame's colour without maps, which Flat draws constant over a face:
/// a face is a connected run of one value (two faces lit alike side by side are one).
struct Faces {
    label: Vec<u32>,
    neighbours: Vec<Vec<u32>>,
}

impl Faces {
    fn of(plain: &[[f64; 3]], object: &[bool], width: usize) -> Faces {
        let n = plain.len();
        let mut label = vec![u32::MAX; n];
        let mut count = 0u32;
        let mut stack = vec![];
        for start in 0..n {
            if !object[start] || label[start] != u32::MAX {
                continue;
            }
            label[start] = count;
            stack.push(start);
            while let Some(i) = stack.pop() {
                let (x, y) = (i % width, i / width);
                let near = [(x > 0).then(|| i - 1), (x + 1 < width).then(|| i + 1), (y > 0).then(|| i - width), (i + width < n).then(|| i + width)];
                for j in near.into_iter().flatten() {
                    if object[j] && label[j] == u32::MAX && plain[j] == plain[i] {
                        label[j] = count;
                        stack.push(j);
                    }
                }
            }
            count += 1;
        }
        let mut neighbours = vec![vec![]; count as usize];
        for i in 0..n {
            let a = label[i];
            for j in [i + 1, i + width] {
                if a != u32::MAX && j < n && (j != i + 1 || (i + 1) % width != 0) && label[j] != u32::MAX && label[j] != a {
                    let b = label[j];
                    if !neighbours[a as usize].contains(&b) {
                        neighbours[a as usize].push(b);
                        neighbours[b as usize].push(a);
                    }
                }
            }
        }
        Faces { label, neighbours }
    }

    /// Per pixel, the shape of the part of the difference `d` (per sample) that changes from
    /// face to face: each face's mean less its neighbours' mean, per channel.
    fn own(&self, samples: &[(usize, usize)], d: &[f64]) -> Vec<[f64; 3]> {
        let faces = self.neighbours.len();
        let mut sum = vec![[0.0f64; 3]; faces];
        let mut count = vec![[0usize; 3]; faces];
        for (&(i, c), &v) in samples.iter().zip(d) {
            let f = self.label[i];
            if f != u32::MAX {
                sum[f as usize][c] += v;
                count[f as usize][c] += 1;
            }
        }
        let mean = |f: usize, c: usize| (count[f][c] > 0).then(|| sum[f][c] / count[f][c] as f64);
        let own: Vec<[f64; 3]> = (0..faces)
            .map(|f| {
                let mut o = [0.0; 3];
                for (c, v) in o.iter_mut().enumerate() {
                    let near: Vec<f64> = self.neighbours[f].iter().filter_map(|&g| mean(g as usize, c)).collect();
                    if let (Some(m), false) = (mean(f, c), near.is_empty()) {
                        *v = m - near.iter().sum::<f64>() / near.len() as f64;
                    }
                }
                o
            })
            .collect();
        self.label.iter().map(|&f| if f == u32::MAX { [0.0; 3] } else { own[f as usize] }).collect()
    }

    /// [`Faces::own`] fitted to `d` (one coefficient): the share of `d` it explains and, per
    /// pixel, the part it explains.
    fn fitted(&self, samples: &[(usize, usize)], d: &[f64]) -> (f64, Vec<[f64; 3]>) {
        let mut own = self.own(samples, d);
        let (mut dot, mut norm, mut energy) = (0.0, 0.0, 0.0);
        for (&(i, c), &v) in samples.iter().zip(d) {
            dot += v * own[i][c];
            norm += own[i][c] * own[i][c];
            energy += v * v;
        }
        if norm == 0.0 || energy == 0.0 {
            return (0.0, vec![[0.0; 3]; own.len()]);
        }
        let a = dot / norm;
        for p in own.iter_mut() {
            for v in p.iter_mut() {
                *v *= a;
            }
        }
        (dot * dot / (norm * energy), own)
    }
}

impl Basis {
    /// The basis of `scene`'s frame.
    pub fn of(scene: &Scene) -> Result<Basis, ExplainError> {
        let moves = crate::explain::moves::Fitter::of(scene)?;
        // Without the sky, which no lit pixel shows (its faces are prepared again for every
        // render).
        let mut scene = scene.clone();
        scene.sky = None;
        let scene = &scene;
        let components = components(scene)?;
        let faces = match &scene.lighting {
            Some(l) if l.shading == scene::Shading::Flat => {
                let (plain, _, _) = without_maps(scene);
                let rgb = render_hdr(&only(&plain, [true, true, true]), "the frame without maps")?;
                let object: Vec<bool> = rgb.iter().map(|p| p.iter().any(|&c| c != 0.0)).collect();
                Some(Faces::of(&rgb, &object, scene.size[0] as usize))
            }
            _ => None,
        };
        let model = scene.lighting.as_ref().map_or("E13", |l| scene::mutants::model_requirement(l.shading));
        let white = if scene.lighting.as_ref().is_some_and(|l| l.blinn) { "E16" } else { model };
        Ok(Basis { moves, components, faces, model, white })
    }

    /// Locates the difference between `frame` and `base` (8-bit RGBA, the frame's size) over
    /// `region` (the lit region's pixels, ignored ones left out): the components that explain
    /// it (empty: not located), and the squared difference (8-bit steps) they leave
    /// unexplained (all of it where not located). `of_base` names the base in the words of a
    /// term's factor (`the contract's`, `the closest set's`).
    pub fn locate(&self, frame: &Frame, base: &[u8], region: &[bool], of_base: &str) -> Result<(Vec<Located>, f64), ExplainError> {
        let frame8 = frame.rgb8_pixels();
        // The lights' positions and the spots' shape, fitted to this difference.
        let moved: Vec<Component> = match &self.moves {
            Some(fitter) => fitter.fit(&frame8, base, region)?.into_iter().map(|m| Component { component: m.component, what: m.what, requirement: m.requirement, rgb: m.rgb, change: Change::Moved }).collect(),
            None => vec![],
        };
        let basis: Vec<&Component> = self.components.iter().chain(&moved).collect();
        let (mut located, energy) = locate_on(&basis, self.faces.as_ref(), &frame8, base, region, of_base, self.white);
        // A term left out or counted a whole number of times is the illumination model's sum;
        // a term that alone explains little is no uniform scale of it, so its shape differs:
        // the model's equation too. Only a term scaled by another number, alone, is the
        // material's number (E20).
        let single = located.len() == 1 && located[0].share >= SCALE_SHARE;
        let model = self.model;
        for l in located.iter_mut().filter(|l| l.requirement == "E20" || l.requirement == PART) {
            let part = l.requirement == PART;
            match counted(l.factor).filter(|_| l.channel == "rgb") {
                Some(n) => {
                    l.requirement = model;
                    // The words say "missing" and "counted twice" already.
                    let how = match n {
                        0 => "left out of",
                        2 => "once too often in",
                        _ => "three times (once per light?) in",
                    };
                    l.words += &format!(": {how} the illumination model's sum ({model})");
                }
                None if part => {
                    l.requirement = model;
                    l.words += &format!(": the illumination model's sum or a light's number ({model})");
                }
                None if !single => {
                    l.requirement = model;
                    l.words += &format!(", not a uniform scale of it: the illumination model's equation ({model})");
                }
                None => l.words += ": a number of the material (E20)",
            }
        }
        let left = energy * (1.0 - located.iter().map(|l| l.share).sum::<f64>()).max(0.0);
        Ok((located, left))
    }
}

/// `scene` with only the terms `[ambient, diffuse, specular]` kept (the emission, and the
/// others, black): its colour is their sum.
fn only(scene: &Scene, [ambient, diffuse, specular]: [bool; 3]) -> Scene {
    let mut s = scene.clone();
    if let Some(l) = s.lighting.as_mut() {
        l.material.emission = [0.0; 3];
        if !ambient {
            l.global_ambient = [0.0; 3];
        }
        for light in l.lights.iter_mut() {
            if !ambient {
                light.ambient = [0.0; 3];
            }
            if !diffuse {
                light.diffuse = [0.0; 3];
            }
            if !specular {
                light.specular = [0.0; 3];
            }
        }
    }
    s
}

/// `scene` with no lit material's maps, and whether it had a diffuse map and a specular map.
fn without_maps(scene: &Scene) -> (Scene, bool, bool) {
    let mut without = scene.clone();
    let (mut diffuse_map_on, mut specular_map_on) = (false, false);
    for m in without.materials.iter_mut() {
        if let scene::model::MaterialKind::Lit { diffuse_map, specular_map } = &mut m.kind {
            diffuse_map_on |= diffuse_map.take().is_some();
            specular_map_on |= specular_map.take().is_some();
        }
    }
    (without, diffuse_map_on, specular_map_on)
}

/// The components of `scene`'s frame (module doc).
fn components(scene: &Scene) -> Result<Vec<Component>, ExplainError> {
    let Some(lighting) = &scene.lighting else { return Ok(vec![]) };
    // The frame's illumination model: E13 Phong, E14 Gouraud, E15 Flat.
    let model = scene::mutants::model_requirement(lighting.shading);
    let spots = lighting.spot != scene::SpotModel::Off;
    let nonzero = |rgb: &[[f64; 3]]| rgb.iter().any(|p| p.iter().any(|&c| c != 0.0));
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
            out.push(Component::term(component, what, "E20", rgb));
        }
    }
    // Each map's share of each term it multiplies: the term with the map less the term without.
    let (without, diffuse_map_on, specular_map_on) = without_maps(scene);
    // The lit object's pixels (where a shift of a term's image is taken).
    let object: Vec<bool> = terms[1].iter().zip(&terms[2]).map(|(a, d)| a.iter().chain(d).any(|&c| c != 0.0)).collect();
    let shifts = Shifts { width: scene.size[0] as usize, object: &object };
    let mut diffuse_shading = None;
    // The diffuse map's share of the ambient and of the diffuse term.
    let mut map_shares: Vec<Vec<[f64; 3]>> = vec![];
    for (on, view, k, component, what) in [
        (diffuse_map_on, View::Ambient, 1, "diffuse map on ambient", "the diffuse map's share of the ambient term (the map on it, its coordinates, its channels)"),
        (diffuse_map_on, View::Diffuse, 2, "diffuse map on diffuse", "the diffuse map's share of the diffuse term (the map on it, its coordinates, its channels)"),
        (specular_map_on, View::Specular, 3, "specular map on specular", "the specular map's share of the specular term (the map on it, its coordinates)"),
    ] {
        if on {
            let plain = render_view(&without, view)?;
            let rgb = diff(&terms[k], &plain);
            if k == 2 {
                diffuse_shading = Some(plain);
            }
            if k != 3 {
                map_shares.push(rgb.clone());
            }
            if nonzero(&rgb) {
                if k != 1 {
                    // The map's image shifted: the map at the wrong coordinates.
                    let map = if k == 2 { "diffuse" } else { "specular" };
                    out.extend(shifts.of(&rgb, &format!("{map} map"), &format!("the {map} map's gradient, not the map (its texture coordinates: per face, per vertex, flipped or offset)"), "E21", false));
                }
                out.push(Component::term(component, what, "E21", rgb));
            }
        }
    }
    // Each map on the terms it does not multiply: the specular map in the diffuse map's place
    // (read as a colour) on ambient and diffuse, less those terms without maps; the diffuse
    // map's channels on the specular term and the emission.
    if specular_map_on {
        let mut s = without.clone();
        for (m, original) in s.materials.iter_mut().zip(&scene.materials) {
            if let (scene::model::MaterialKind::Lit { diffuse_map, .. }, scene::model::MaterialKind::Lit { specular_map, .. }) = (&mut m.kind, &original.kind) {
                *diffuse_map = *specular_map;
            }
        }
        let on = render_hdr(&only(&s, [true, true, false]), "the ambient and diffuse terms with the specular map")?;
        let plain = render_hdr(&only(&without, [true, true, false]), "the ambient and diffuse terms without maps")?;
        let rgb = diff(&on, &plain);
        if nonzero(&rgb) {
            out.push(Component { component: "specular map on ambient and diffuse".into(), what: "the specular map's share of the ambient and diffuse terms (a map on terms it does not multiply)".into(), requirement: "E21", rgb, change: Change::Present });
        }
    }
    if diffuse_map_on {
        // The map's share of both terms it multiplies at once (the map left out, or at a
        // power), before the ways of reading it otherwise: where both explain alike, the
        // simpler answer.
        let both: Vec<[f64; 3]> = map_shares[0].iter().zip(&map_shares[1]).map(|(a, d)| std::array::from_fn(|c| a[c] + d[c])).collect();
        if nonzero(&both) {
            out.push(Component::term("diffuse map on ambient and diffuse", "the diffuse map's share of the ambient and diffuse terms (the map on them, its coordinates, its channels)", "E21", both));
        }
        out.extend(read_otherwise(scene, &without)?);
        // The diffuse map per pixel, as the diffuse term with it over the term without it
        // (where that is over one step), on the specular term (with its own map) and the
        // emission: each of its colour channels on a term it does not multiply.
        let with = render_hdr(&only(scene, [false, true, false]), "the diffuse term")?;
        let plain = render_hdr(&only(&without, [false, true, false]), "the diffuse term without its map")?;
        let map: Vec<[f64; 3]> = with.iter().zip(&plain).map(|(a, b)| std::array::from_fn(|c| if b[c] > 1.0 { a[c] / b[c] } else { 1.0 })).collect();
        for (k, component, what) in [
            (3, "diffuse map on specular", "the diffuse map's share of the specular term (a map on a term it does not multiply)"),
            (0, "diffuse map on emission", "the diffuse map's share of the emission (a map on a term it does not multiply)"),
        ] {
            let rgb: Vec<[f64; 3]> = terms[k].iter().zip(&map).map(|(t, m)| std::array::from_fn(|c| t[c] * (m[c] - 1.0))).collect();
            if nonzero(&rgb) {
                out.push(Component { component: component.into(), what: what.into(), requirement: "E21", rgb, change: Change::Present });
            }
        }
    }
    // The shading's images shifted: a highlight or a shading gradient that slid or spread (a
    // vector of the equation of the wrong sign, length or space).
    out.extend(shifts.of(&terms[3], "highlights", "the highlights' gradient (they slid or spread: R·O or N·B of the wrong vectors, or lengths)", model, true));
    let shading = diffuse_shading.unwrap_or_else(|| terms[2].clone());
    out.extend(shifts.of(&shading, "diffuse shading", "the diffuse shading's gradient (N·L of the wrong vectors: L, N, their space or length)", model, false));
    // With spots, the global ambient term alone (the material's ambient times the global
    // ambient): the ambient term less each light's spotted one, a shape of its own, so a global
    // ambient left out or counted once per light is its count, not a scale of the whole
    // ambient term (without spots it is the lights' ambient's shape, and the frames cannot
    // tell the two apart from the material's ambient).
    if spots {
        let mut global = scene.clone();
        if let Some(l) = global.lighting.as_mut() {
            for light in l.lights.iter_mut() {
                light.ambient = [0.0; 3];
            }
        }
        let rgb = render_hdr(&only(&global, [true, false, false]), "the global ambient term")?;
        if nonzero(&rgb) {
            out.push(Component::term("global ambient", "the global ambient term (the material's ambient times the global ambient, with the diffuse map)", PART, rgb));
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
            let light = render_hdr(&only(&alone, [false, true, true]), &format!("light {name}'s terms"))?;
            if spots {
                let mut unspotted = alone.clone();
                if let Some(l) = unspotted.lighting.as_mut() {
                    l.spot = scene::SpotModel::Off;
                }
                let full = render_hdr(&only(&unspotted, [false, true, true]), &format!("light {name}'s terms without its spot"))?;
                let taken = diff(&full, &light);
                if nonzero(&taken) {
                    out.push(Component { component: format!("light {name} spot"), what: format!("what light {name}'s spot takes from its diffuse and specular terms (its spot factor: the cone, the falloff)"), requirement: "E17", rgb: taken, change: Change::Taken });
                }
            }
            if lighting.lights.len() > 1 && nonzero(&light) {
                out.push(Component::term(&format!("light {name}"), &format!("light {name}'s diffuse and specular terms (its position or its vectors: the calculations in the view's frame)"), "E18", light));
            }
            // Its ambient term alone: with spots each light's is a shape of its own (without,
            // every light's is the ambient term's, which the per-channel fit already scales).
            if spots {
                let mut ambient = scene.clone();
                if let Some(l) = ambient.lighting.as_mut() {
                    l.global_ambient = [0.0; 3];
                    for (j, light) in l.lights.iter_mut().enumerate() {
                        if j != i {
                            light.ambient = [0.0; 3];
                        }
                    }
                }
                let rgb = render_hdr(&only(&ambient, [true, false, false]), &format!("light {name}'s ambient term"))?;
                if nonzero(&rgb) {
                    out.push(Component::term(&format!("light {name} ambient"), &format!("light {name}'s ambient term (the material's ambient times its ambient colour, spotted)"), PART, rgb));
                }
            }
        }
    }
    out.extend(sensitivities(scene)?);
    Ok(out)
}

/// The ways a shader may read the diffuse map other than the contract's: its channels in
/// another order (the order it was uploaded in, or the channels the shader reads), its values
/// decoded from sRGB or encoded to it (its upload format). Each the ambient and diffuse terms
/// without maps times the map so read, less the terms with the map (the map per pixel: the
/// terms with it over the terms without, where those are over one step in every channel).
fn read_otherwise(scene: &Scene, without: &Scene) -> Result<Vec<Component>, ExplainError> {
    let with = render_hdr(&only(scene, [true, true, false]), "the ambient and diffuse terms")?;
    let plain = render_hdr(&only(without, [true, true, false]), "the ambient and diffuse terms without maps")?;
    let map: Vec<Option<[f64; 3]>> = with.iter().zip(&plain).map(|(a, b)| b.iter().all(|&v| v > 1.0).then(|| std::array::from_fn(|c| a[c] / b[c]))).collect();
    let decode = |v: f64| if v <= 0.04045 { v / 12.92 } else { ((v + 0.055) / 1.055).powf(2.4) };
    let encode = |v: f64| if v <= 0.0031308 { 12.92 * v } else { 1.055 * v.powf(1.0 / 2.4) - 0.055 };
    let order = |p: [usize; 3]| move |m: [f64; 3]| [m[p[0]], m[p[1]], m[p[2]]];
    let ways: [(&str, &str, Box<dyn Fn([f64; 3]) -> [f64; 3]>); 7] = [
        ("diffuse map as rbg", "the diffuse map read with its channels in RBG order (its green and blue swapped: the order it was uploaded in, or the channels the shader reads)", Box::new(order([0, 2, 1]))),
        ("diffuse map as grb", "the diffuse map read with its channels in GRB order (its red and green swapped: the order it was uploaded in, or the channels the shader reads)", Box::new(order([1, 0, 2]))),
        ("diffuse map as bgr", "the diffuse map read with its channels in BGR order (its red and blue swapped: the order it was uploaded in, or the channels the shader reads)", Box::new(order([2, 1, 0]))),
        ("diffuse map as gbr", "the diffuse map read with its channels in GBR order (rotated: the order it was uploaded in, or the channels the shader reads)", Box::new(order([1, 2, 0]))),
        ("diffuse map as brg", "the diffuse map read with its channels in BRG order (rotated: the order it was uploaded in, or the channels the shader reads)", Box::new(order([2, 0, 1]))),
        ("diffuse map decoded from srgb", "the diffuse map decoded from sRGB (uploaded in an sRGB format: its values darker)", Box::new(move |m: [f64; 3]| m.map(|v| decode(v.clamp(0.0, 1.0))))),
        ("diffuse map encoded to srgb", "the diffuse map encoded to sRGB (its values lighter: a linear map read as sRGB-encoded, or encoded once too often)", Box::new(move |m: [f64; 3]| m.map(|v| encode(v.clamp(0.0, 1.0))))),
    ];
    let mut out = vec![];
    for (component, what, read) in ways {
        let rgb: Vec<[f64; 3]> = map.iter().zip(&plain).map(|(m, p)| m.map_or([0.0; 3], |m| { let r = read(m); std::array::from_fn(|c| p[c] * (r[c] - m[c])) })).collect();
        if rgb.iter().any(|p| p.iter().any(|&c| c.abs() > 0.5)) {
            out.push(Component { component: component.into(), what: what.into(), requirement: "E21", rgb, change: Change::Present });
        }
    }
    Ok(out)
}

/// The frame's sensitivities: how its colour moves when a number of the equation's shape moves
/// by its step (the highlight's exponent: the specular cosine's shape; each spot's axis,
/// opening and exponent: the spot factor's shape), and what the other shading models draw
/// instead (what this model takes from each face or vertex). A light's position and a spot's
/// axis in the wrong space are moves too far for a derivative: [`crate::explain::moves`] fits
/// them for each difference. A vector of the wrong sign, length or space, a
/// formula of the wrong shape or a stage that passes on the wrong attribute changes a term's
/// shape, which no scale of the term explains but these follow.
fn sensitivities(scene: &Scene) -> Result<Vec<Component>, ExplainError> {
    use scene::params::Param;
    let Some(lighting) = &scene.lighting else { return Ok(vec![]) };
    let base = render_hdr(scene, "the contract")?;
    let mut out = vec![];
    let mut params: Vec<(Param, String, String, &'static str)> = vec![];
    // The highlight's width: Blinn's formula in a Blinn frame (its half vector's cosine is a
    // wider highlight than Phong's R·O: E16, annex B.1), the equation's vectors in a Phong one.
    if lighting.blinn {
        params.push((Param::Shininess, "highlight exponent".into(), "a change of the highlight's exponent (the specular cosine's shape: Blinn's N·B, its half vector, or R·O in its place)".into(), "E16"));
    } else {
        params.push((Param::Shininess, "highlight exponent".into(), "a change of the highlight's exponent (the specular cosine's shape: R·O of the wrong vectors or lengths, or N·B in its place)".into(), scene::mutants::model_requirement(lighting.shading)));
    }
    if lighting.spot != scene::SpotModel::Off {
        for (i, light) in lighting.lights.iter().enumerate() {
            for (k, a) in ["a", "b"].into_iter().enumerate() {
                params.push((Param::LightOrientation(i, k), format!("light {} spot axis {a}", light.name), format!("a turn of light {}'s spot axis (angle {a}: the spot direction D, its sign or space)", light.name), "E17"));
            }
        }
        params.push((Param::SpotOpening, "spot opening".into(), "a change of the spots' opening δ (the cone's edge: the cutoff, its angle or its cosine)".into(), "E17"));
        params.push((Param::SpotExponent, "spot exponent".into(), "a change of the spots' exponent c (the falloff's shape)".into(), "E17"));
    }
    for (param, component, what, requirement) in params {
        let Some(v) = param.get(scene) else { continue };
        let d = param.step(v);
        let mut moved = scene.clone();
        if param.set(&mut moved, v + d).is_err() {
            continue;
        }
        let rgb = diff(&render_hdr(&moved, &component)?, &base);
        if rgb.iter().any(|p| p.iter().any(|&c| c.abs() > 1e-6)) {
            out.push(Component { component, what, requirement, rgb, change: Change::Step(d, param.unit()) });
        }
    }
    // What the other shading models draw: the frame's own model's requirement (E13 Phong, E14
    // Gouraud, E15 Flat): its shader takes the wrong points, normals or attributes.
    use scene::Shading::*;
    let requirement = scene::mutants::model_requirement(lighting.shading);
    for other in [Flat, Gouraud, Phong].into_iter().filter(|&m| m != lighting.shading) {
        let mut s = scene.clone();
        s.lighting.as_mut().expect("lit").shading = other;
        let name = format!("{other:?}").to_lowercase();
        let rgb = diff(&render_hdr(&s, &name)?, &base);
        let what = format!("the {name} frame's difference from this one (what the {:?} model takes from each face or vertex: its point, its normal, what it interpolates)", lighting.shading);
        out.push(Component { component: format!("as {name} shading"), what, requirement, rgb, change: Change::Toward });
    }
    Ok(out)
}

/// The requirement of a part of a term that no number of the material scales alone (the global
/// ambient, a light's ambient): the frame's illumination model's sum, resolved in
/// [`Basis::locate`] to E13, E14 or E15.
const PART: &str = "the illumination model's sum";

/// How near a term's factor must be to a whole count (0: left out; 2, 3: counted twice, once per
/// light) to be read as the illumination model's sum rather than a number of the material.
pub const COUNT_TOLERANCE: f64 = 0.1;

/// The whole count a term's factor is (0, 2 or 3, within [`COUNT_TOLERANCE`]), if any.
fn counted(factor: f64) -> Option<u32> {
    [0u32, 2, 3].into_iter().find(|&n| (factor - n as f64).abs() < COUNT_TOLERANCE)
}

/// A term of the material whose component explains less than this share of the difference
/// alone is no uniform scale of the term: its shape differs, so the illumination model's
/// equation is the requirement (the frame's model's: E13, E14 or E15, where the catalogue places
/// the equation's own mistakes: a vector's sign, space or length, a factor on the wrong term),
/// not the material (E20).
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
    solve(m)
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

/// How much less of the difference an earlier component of the basis may explain than the best
/// and still be chosen in its place: the basis lists the terms before their finer readings (a
/// map's share before the map read in another format), and where two explain alike the simpler
/// is the answer.
pub const TIE_SHARE: f64 = 0.01;

/// Greedy forward selection of components of `basis` (each a vector over the same samples as
/// `r`): their indices, coefficients and the share of `r` they explain together, and each
/// one's share added. Each step takes the earliest component within [`TIE_SHARE`] of the best.
fn select(basis: &[Vec<f64>], r: &[f64]) -> (Vec<usize>, Vec<f64>, Vec<f64>) {
    let (mut chosen, mut coef, mut shares) = (vec![], vec![], vec![]);
    let mut explained = 0.0;
    while chosen.len() < MAX_COMPONENTS {
        let tried: Vec<(usize, f64, Vec<f64>)> = (0..basis.len())
            .filter(|k| !chosen.contains(k))
            .map(|k| {
                let mut set: Vec<&[f64]> = chosen.iter().map(|&c: &usize| &basis[c][..]).collect();
                set.push(&basis[k]);
                let a = least_squares(&set, r);
                (k, 1.0 - left(&set, &a, r), a)
            })
            .collect();
        let most = tried.iter().map(|t| t.1).fold(f64::NEG_INFINITY, f64::max);
        let Some((k, share, a)) = tried.into_iter().find(|t| t.1 >= most - TIE_SHARE) else { break };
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
fn words(what: &str, factor: f64, channel: &str, region: &str, of_base: &str) -> String {
    let of = if channel == "rgb" { String::new() } else { format!(" in the {channel} channel") };
    let how = if factor.abs() < COUNT_TOLERANCE {
        "missing".to_owned()
    } else if (factor - 2.0).abs() < COUNT_TOLERANCE {
        "counted twice".to_owned()
    } else {
        format!("{:.0} % of {of_base}", 100.0 * factor)
    };
    format!("{what} is {how}{of} over the {region} region")
}

/// Locates the difference between `frame8` and `base` over `region` on `basis` ([`Basis::locate`]);
/// `white` is the requirement of a specular term far larger than the base's (the frame white
/// where the base is not).
#[allow(clippy::too_many_arguments)]
fn locate_on(basis: &[&Component], faces: Option<&Faces>, frame8: &[[u8; 3]], base: &[u8], region: &[bool], of_base: &str, white: &'static str) -> (Vec<Located>, f64) {
    if basis.is_empty() {
        return (vec![], 0.0);
    }
    // The samples: the region's pixels where neither the frame nor the base is clipped.
    let pixels: Vec<usize> = (0..frame8.len()).filter(|&i| region.get(i).copied().unwrap_or(false)).collect();
    let unclipped = |i: usize, c: usize| frame8[i][c] < 255 && base[4 * i + c] < 255;
    let samples: Vec<(usize, usize)> = pixels.iter().flat_map(|&i| (0..3).map(move |c| (i, c))).filter(|&(i, c)| unclipped(i, c)).collect();
    if samples.is_empty() {
        return (vec![], 0.0);
    }
    let difference = |s: &[(usize, usize)]| -> Vec<f64> { s.iter().map(|&(i, c)| frame8[i][c] as f64 - base[4 * i + c] as f64).collect() };
    let d = difference(&samples);
    let energy: f64 = d.iter().map(|x| x * x).sum();
    // The pixels the frame draws white (every channel clipped) where the base is clearly not:
    // a term far larger there than the base's, which no fit of the unclipped samples sees. Their
    // difference (255 less the base's, a lower bound) is a share of the whole of its own.
    let whitened: Vec<usize> = pixels.iter().copied().filter(|&i| frame8[i].iter().all(|&v| v == 255) && (0..3).any(|c| base[4 * i + c] < 254)).collect();
    let white_energy: f64 = whitened.iter().flat_map(|&i| (0..3).map(move |c| 255.0 - base[4 * i + c] as f64)).map(|x| x * x).sum();
    let white_share = white_energy / (white_energy + energy).max(f64::MIN_POSITIVE);
    let mut first = vec![];
    if white_share >= COMPONENT_SHARE {
        first.push(Located {
            component: "white".into(),
            share: white_share,
            factor: whitened.len() as f64 / pixels.len() as f64,
            region: "lit",
            channel: "rgb",
            requirement: white,
            words: format!(
                "the frame is white (every channel clipped) over {:.0} % of the lit region where {} is not: the specular term is far larger there (a cosine of its formula above 1: a vector of it not normalized, or an exponent far lower)",
                100.0 * whitened.len() as f64 / pixels.len() as f64,
                of_base.trim_end_matches("'s")
            ),
        });
    }
    let all_energy = energy + white_energy;
    let unwhite = 1.0 - first.iter().map(|l| l.share).sum::<f64>();
    let vectors = |s: &[(usize, usize)]| -> Vec<Vec<f64>> { basis.iter().map(|b| s.iter().map(|&(i, c)| b.rgb[i][c]).collect()).collect() };
    // The basis over the samples, built once for the faces' test and the joint fit.
    let joint = vectors(&samples);
    // In a Flat frame, the part that changes from face to face first, where it is a clear share
    // (a smooth difference leaves each face near its neighbours' mean) and more than any one
    // component explains alone (Flat draws each term per face, so a term's scale — a sharp
    // highlight's above all — changes from face to face too: it is that term, not the faces).
    let mut own = vec![[0.0; 3]; frame8.len()];
    if let Some(faces) = faces {
        let (share, o) = faces.fitted(&samples, &d);
        let alone = |b: &Vec<f64>| {
            let (bd, bb) = (b.iter().zip(&d).map(|(x, y)| x * y).sum::<f64>(), b.iter().map(|x| x * x).sum::<f64>());
            if bb == 0.0 || energy == 0.0 { 0.0 } else { bd * bd / (bb * energy) }
        };
        let best = joint.iter().map(alone).fold(0.0, f64::max);
        if share >= FACE_SHARE && share > best {
            own = o;
            first.push(Located {
                component: "each face's own".into(),
                share: share * unwhite,
                factor: 1.0,
                region: "lit",
                channel: "rgb",
                requirement: "E15",
                words: "the difference over the lit region changes from face to face, beyond what varies smoothly over the model: what Flat takes from each face (the point it is lit at, its normal, its attributes)".into(),
            });
        }
    }
    let rest = 1.0 - first.iter().map(|l| l.share).sum::<f64>();
    let residual = |s: &[(usize, usize)]| -> Vec<f64> { s.iter().map(|&(i, c)| frame8[i][c] as f64 - base[4 * i + c] as f64 - own[i][c]).collect() };
    // One coefficient for the three channels first.
    let r = residual(&samples);
    let (chosen, coef, shares) = select(&joint, &r);
    let mut located: Vec<Located> = chosen
        .iter()
        .zip(&coef)
        .zip(&shares)
        .map(|((&k, &a), &share)| {
            let (factor, words) = basis[k].said(a, "rgb", "lit", of_base);
            Located { component: basis[k].component.clone(), share: share * rest, factor, region: "lit", channel: "rgb", requirement: basis[k].requirement, words }
        })
        .collect();
    let together: f64 = located.iter().map(|l| l.share).sum();
    if together + (1.0 - rest) < LOCATED_SHARE {
        // Per channel: a term's colour off in one channel (a map read in another order).
        let mut per: Vec<Located> = vec![];
        let total: f64 = r.iter().map(|x| x * x).sum();
        for (c, name) in ["r", "g", "b"].into_iter().enumerate() {
            let s: Vec<(usize, usize)> = samples.iter().copied().filter(|&(_, cc)| cc == c).collect();
            let rc = residual(&s);
            let weight = rc.iter().map(|x| x * x).sum::<f64>() / total.max(1e-12);
            let (chosen, coef, shares) = select(&vectors(&s), &rc);
            per.extend(chosen.iter().zip(&coef).zip(&shares).map(|((&k, &a), &share)| {
                let (factor, words) = basis[k].said(a, name, "lit", of_base);
                Located { component: basis[k].component.clone(), share: share * weight * rest, factor, region: "lit", channel: name, requirement: basis[k].requirement, words }
            }));
        }
        let per_share: f64 = per.iter().map(|l| l.share).sum();
        if per_share > together {
            per.sort_by(|a, b| b.share.total_cmp(&a.share));
            per.truncate(MAX_COMPONENTS);
            located = per;
        }
    }
    // Beside white pixels, a component whose share of the whole is under the least a component
    // adds is no part of the answer.
    if !first.is_empty() && first[0].component == "white" {
        located.retain(|l| l.share >= COMPONENT_SHARE);
    }
    first.extend(located);
    let located = first;
    if located.iter().map(|l| l.share).sum::<f64>() < LOCATED_SHARE {
        return (vec![], all_energy);
    }
    (located, all_energy)
}

#[cfg(test)]
mod tests;
