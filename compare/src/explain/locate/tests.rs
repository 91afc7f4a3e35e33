//! The location's unit tests: the basis, the greedy fit and the words of each component.

use super::*;

#[test]
fn a_darker_diffuse_term_is_the_diffuse_term_not_the_lights_moved() {
    // Moved lights darken much of the model too (less of it faces a light): the diffuse
    // term's own component explains its scale whole, and is the answer.
    let mut s = scene::load(&scene::assets_dir().join("scenes/lighting.toml")).expect("the bundled lighting scene");
    s.size = [256, 256];
    let mut darker = s.clone();
    darker.lighting.as_mut().expect("lit").material.diffuse = [0.5; 3];
    let render = |s: &Scene| reference::render(s, &reference::Settings::default()).expect("render");
    let (base, frame) = (render(&s), render(&darker));
    let model: Vec<bool> = base.object_id.iter().map(|&id| id == 1).collect();
    let (located, _) = Basis::of(&s).expect("basis").locate(&Frame::from_image(&frame.color), &base.color.rgba, &model, "the contract's").expect("locate");
    assert!(!located.is_empty(), "not located");
    assert_eq!(located[0].component, "diffuse", "{located:?}");
    assert_eq!(located[0].requirement, "E20");
    // 0.5 / 0.8 of the contract's.
    assert!((located[0].factor - 0.625).abs() < 0.05 && located[0].share > 0.9, "{located:?}");
}

#[test]
fn a_term_counted_twice_is_the_frames_illumination_model_and_not_the_material() {
    // The diffuse term at twice the contract's (mat.diffuse · 2 draws what the term added
    // twice draws) in a Gouraud frame: a whole count, so Gouraud's model's sum (E14), where
    // 0.625 of it is the material's number (E20, the test above).
    let mut s = scene::load(&scene::assets_dir().join("scenes/lighting.toml")).expect("the bundled lighting scene");
    s.size = [256, 256];
    s.lighting.as_mut().expect("lit").shading = scene::Shading::Gouraud;
    let mut twice = s.clone();
    let l = twice.lighting.as_mut().expect("lit");
    l.material.diffuse = l.material.diffuse.map(|c| 2.0 * c);
    let render = |s: &Scene| reference::render(s, &reference::Settings::default()).expect("render");
    let (base, frame) = (render(&s), render(&twice));
    let model: Vec<bool> = base.object_id.iter().map(|&id| id == 1).collect();
    let (located, _) = Basis::of(&s).expect("basis").locate(&Frame::from_image(&frame.color), &base.color.rgba, &model, "the contract's").expect("locate");
    assert_eq!(located[0].component, "diffuse", "{located:?}");
    assert_eq!(located[0].requirement, "E14", "{located:?}");
    assert!((located[0].factor - 2.0).abs() < COUNT_TOLERANCE, "{located:?}");
    assert!(located[0].words.contains("is counted twice over the lit region: once too often in the illumination model's sum (E14)"), "{}", located[0].words);
    assert_eq!(counted(0.04), Some(0));
    assert_eq!(counted(2.95), Some(3));
    assert_eq!(counted(1.6), None);
}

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
fn a_term_sampled_off_by_a_fraction_of_a_pixel_is_its_gradient() {
    // A smooth bump on a 16 × 12 object inside a 20 × 16 frame, drawn 0.3 px off along x:
    // the difference is the bump's x gradient times 0.3, and nothing of its y gradient.
    let (w, h) = (20usize, 16usize);
    let bump = |x: f64, y: f64| 200.0 * (-((x - 9.0).powi(2) + (y - 7.0).powi(2)) / 18.0).exp();
    let object: Vec<bool> = (0..w * h).map(|i| (2..18).contains(&(i % w)) && (2..14).contains(&(i / w))).collect();
    let at = |dx: f64| -> Vec<[f64; 3]> { (0..w * h).map(|i| if object[i] { let v = bump((i % w) as f64 + dx, (i / w) as f64); [v, 0.5 * v, 0.0] } else { [0.0; 3] }).collect() };
    let shifts = Shifts { width: w, object: &object };
    let basis = shifts.of(&at(0.0), "highlights", "the highlights' gradient", "E13", true);
    let names: Vec<&str> = basis.iter().map(|c| c.component.as_str()).collect();
    assert_eq!(names, ["highlights shifted along x", "highlights shifted along y", "highlights spread"]);
    // Fitted where every component is defined (one pixel in from the object's edge).
    let inner: Vec<usize> = (0..w * h).filter(|&i| (3..17).contains(&(i % w)) && (3..13).contains(&(i / w))).collect();
    let r: Vec<f64> = inner.iter().flat_map(|&i| (0..2).map(move |c| (i, c))).map(|(i, c)| at(0.3)[i][c] - at(0.0)[i][c]).collect();
    let vectors: Vec<Vec<f64>> = basis.iter().map(|b| inner.iter().flat_map(|&i| (0..2).map(move |c| (i, c))).map(|(i, c)| b.rgb[i][c]).collect()).collect();
    let (chosen, coef, shares) = select(&vectors, &r);
    assert_eq!(chosen[0], 0, "the x gradient first: {chosen:?}");
    assert!((coef[0] - 0.3).abs() < 0.03, "shift {coef:?}");
    assert!(shares[0] > 0.95, "{shares:?}");
    assert!(basis[0].said(coef[0], "rgb", "lit", "the contract's").1.contains("as if sampled +0.3"), "{}", basis[0].said(coef[0], "rgb", "lit", "the contract's").1);
    // Off the object, and at its edge, the gradients are zero: a silhouette is no shift.
    assert!(basis.iter().all(|b| (0..w * h).filter(|&i| !object[i]).all(|i| b.rgb[i] == [0.0; 3])));
}

#[test]
fn a_difference_that_changes_face_by_face_is_told_from_a_smooth_one() {
    // A Flat frame of 6 × 5 faces of 4 × 4 pixels, each its own colour; a difference that
    // alternates from face to face (a vertex chosen per face) is each face's own, one
    // that ramps smoothly across the model (a term's scale) leaves its interior faces
    // at their neighbours' mean.
    let (fw, fh, k) = (6usize, 5usize, 4usize);
    let w = fw * k;
    let face = |i: usize| ((i / w) / k) * fw + (i % w) / k;
    let n = w * fh * k;
    let plain: Vec<[f64; 3]> = (0..n).map(|i| [10.0 + face(i) as f64, 5.0, 1.0]).collect();
    let faces = Faces::of(&plain, &vec![true; n], w);
    assert_eq!(faces.neighbours.len(), fw * fh);
    assert_eq!(faces.neighbours[fw + 1].len(), 4, "an inner face has four neighbours");
    let samples: Vec<(usize, usize)> = (0..n).map(|i| (i, 0)).collect();
    let share = |d: &[f64]| faces.fitted(&samples, d).0;
    let alternating: Vec<f64> = (0..n).map(|i| if (face(i) / fw + face(i) % fw) % 2 == 0 { 6.0 } else { -6.0 }).collect();
    let ramp: Vec<f64> = (0..n).map(|i| 20.0 + 2.0 * (face(i) % fw) as f64 + 3.0 * (face(i) / fw) as f64).collect();
    assert!(share(&alternating) > 0.9, "{}", share(&alternating));
    assert!(share(&ramp) < FACE_SHARE, "{}", share(&ramp));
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
    assert_eq!(words("the specular term", 1.0 + coef[0], "rgb", "lit", "the contract's"), "the specular term is 50 % of the contract's over the lit region");
    assert!(words("x", 0.05, "r", "lit", "the contract's").contains("missing in the r channel"));
    // A share the contract lacks is there at the fitted coefficient; what a spot takes is
    // 1 − the coefficient of what the contract's takes (a coefficient of 1: it takes nothing).
    let c = |change| Component { component: "c".into(), what: "the diffuse map's share of the specular term".into(), requirement: "E21", rgb: vec![], change };
    assert_eq!(c(Change::Present).said(0.98, "rgb", "lit", "the contract's"), (0.98, "the diffuse map's share of the specular term is there over the lit region, at 98 % of it".to_owned()));
    let (factor, said) = c(Change::Taken).said(1.0, "rgb", "lit", "the contract's");
    assert_eq!(factor, 0.0);
    assert!(said.ends_with("is missing over the lit region"), "{said}");
    // A move is said without its share where the frame draws all of it.
    let m = Component { component: "m".into(), what: "the lights would draw at other places (red at (0.2, 3.5, 2.4) for (1.5, 2.0, 1.0))".into(), requirement: "E18", rgb: vec![], change: Change::Moved };
    assert_eq!(m.said(0.98, "rgb", "lit", "the contract's").1, "the difference over the lit region is what the lights would draw at other places (red at (0.2, 3.5, 2.4) for (1.5, 2.0, 1.0))");
    assert!(m.said(0.5, "rgb", "lit", "the contract's").1.ends_with("(at 50 % of it)"));
    // A factor of the closest set's frame is said as of that frame.
    assert_eq!(c(Change::Term).said(-0.5, "rgb", "lit", "what the closest set draws").1, "the diffuse map's share of the specular term is 50 % of what the closest set draws over the lit region");
}

/// The bundled lighting scene at 256 × 256 in `shading` (Blinn highlights where `blinn`), spots
/// off, its frame under the contract and with `mistakes` (the reference's own alternatives),
/// and the model's pixels.
fn frames_with(shading: scene::Shading, blinn: bool, mistakes: &[scene::mutants::Mutant]) -> (Scene, reference::Frame, reference::Frame, Vec<bool>) {
    let mut s = scene::load(&scene::assets_dir().join("scenes/lighting.toml")).expect("the bundled lighting scene");
    s.size = [256, 256];
    let l = s.lighting.as_mut().expect("lit");
    (l.shading, l.blinn, l.spot) = (shading, blinn, scene::SpotModel::Off);
    let render = |m: &[scene::mutants::Mutant]| reference::render(&s, &reference::Settings { mistakes: scene::mutants::Mutants::of(m), ..Default::default() }).expect("render");
    let (base, frame) = (render(&[]), render(mistakes));
    let model: Vec<bool> = base.object_id.iter().map(|&id| id == 1).collect();
    (s, base, frame, model)
}

#[test]
fn a_diffuse_map_read_in_another_channel_order_is_the_maps_format() {
    // The map's red and blue swapped (a BGR upload read as RGB): its own component, the maps'
    // requirement (E21), nearly all of the difference — not a light's colour or a term's scale.
    let (s, base, frame, model) = frames_with(scene::Shading::Phong, false, &[scene::mutants::Mutant::DiffuseMapBgr]);
    let (located, _) = Basis::of(&s).expect("basis").locate(&Frame::from_image(&frame.color), &base.color.rgba, &model, "the contract's").expect("locate");
    assert_eq!(located[0].component, "diffuse map as bgr", "{located:?}");
    assert_eq!(located[0].requirement, "E21", "{located:?}");
    assert!(located[0].share > 0.8, "{located:?}");
    assert!((located[0].factor - 1.0).abs() < 0.15, "all of it: {located:?}");
}

#[test]
fn a_frame_white_where_the_contract_is_not_is_the_specular_formula() {
    // Blinn's half vector left unnormalized (|L + O| up to 2): N·B above 1, the highlights white
    // over much of the model — samples no fit of the unclipped ones sees. Their share is the
    // specular formula's, Blinn's highlight in a Blinn frame (E16, annex B.1).
    let (s, base, frame, model) = frames_with(scene::Shading::Flat, true, &[scene::mutants::Mutant::BlinnHalfUnnormalized]);
    let (located, _) = Basis::of(&s).expect("basis").locate(&Frame::from_image(&frame.color), &base.color.rgba, &model, "the contract's").expect("locate");
    assert_eq!(located[0].component, "white", "{located:?}");
    assert_eq!(located[0].requirement, "E16", "{located:?}");
    assert!(located[0].factor > 0.05, "a clear share of the model is white: {located:?}");
    assert!(located[0].words.contains("where the contract is not"), "{}", located[0].words);
    // With Phong's highlights, the specular formula is the frame's model's (E15 in a Flat frame).
    let (s, _, _, _) = frames_with(scene::Shading::Flat, false, &[]);
    assert_eq!(Basis::of(&s).expect("basis").white, "E15");
}
