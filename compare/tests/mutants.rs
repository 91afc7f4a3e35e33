//! The mutation catalogue end to end: every mistake reaches the frame of a quick case it applies
//! to, no plan without an injection sets the `MUTANT_*` constants (so a clean frame is the
//! contract's), and `compare mutants` records, pages and exits as it says.

use std::path::PathBuf;
use std::process::Command;

use compare::report::backends::Realtime;
use compare::mutants::QUICK_CASES;
use compare::report::{cases_of, CaseRenderer};
use realtime::Mutant;

fn temp(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("verity-mutants-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The quick cases, each as a scene with its overrides applied.
fn quick_scenes() -> Vec<(String, scene::Scene)> {
    let mut paths = scene::bundled_scenes();
    paths.extend(std::fs::read_dir(scene::assets_dir().join("scenes/hard")).unwrap().map(|e| e.unwrap().path()));
    let mut out = vec![];
    for p in paths {
        let s = scene::load(&p).unwrap();
        for case in cases_of(&s) {
            if QUICK_CASES.contains(&case.id().as_str()) {
                let mut cs = s.clone();
                case.overrides(None).apply(&mut cs).unwrap();
                out.push((case.id(), cs));
            }
        }
    }
    assert_eq!(out.len(), QUICK_CASES.len(), "every quick case found");
    out
}

#[test]
fn every_mistake_changes_a_quick_frame_and_clean_frames_are_reproducible() {
    let mut r = Realtime::new().unwrap();
    let scenes = quick_scenes();
    let mut clean = vec![];
    for (_, s) in &scenes {
        r.inject = realtime::Mutants::NONE;
        let a = r.render(s, scene::View::Color).unwrap();
        let b = r.render(s, scene::View::Color).unwrap();
        assert!(a.color.rgba == b.color.rgba, "a clean frame is reproducible");
        clean.push(a);
    }
    let mut silent = vec![];
    for &m in Mutant::ALL {
        r.inject = m.into();
        let mut applies = 0;
        let mut changed = false;
        for ((_, s), c) in scenes.iter().zip(&clean) {
            if !m.applies_to(s) {
                continue;
            }
            applies += 1;
            let f = r.render(s, scene::View::Color).unwrap();
            changed |= f.color.rgba != c.color.rgba || f.masks.rgba != c.masks.rgba;
        }
        if applies == 0 || !changed {
            silent.push(format!("{m}: applies to {applies} quick cases, changes {}", if changed { "a frame" } else { "none" }));
        }
    }
    assert!(silent.is_empty(), "mistakes the quick cases cannot show:\n{}", silent.join("\n"));
}

#[test]
fn plans_without_an_injection_set_no_mutant_constant() {
    let r = realtime::Renderer::new_headless().unwrap();
    for (id, s) in quick_scenes() {
        let plan = r.plan_with(&s, realtime::COLOR_FORMAT, true, 1, scene::View::Color, realtime::Mutants::NONE);
        for d in plan.draws() {
            assert!(d.constants.iter().all(|c| !c.name.starts_with("MUTANT")), "{id}: {} sets a MUTANT word", d.label);
        }
        // no-emission is bit 11 of the first word; ambient-not-spotted bit 9; n-negated (25)
        // and o-not-normalized (30) of it too; spot-cutoff-in-radians bit 63 − 32 = 31 of the second.
        let set = realtime::Mutants::of(&[Mutant::NoEmission, Mutant::AmbientNotSpotted, Mutant::SpotCutoffInRadians]);
        let injected = r.plan_with(&s, realtime::COLOR_FORMAT, true, 1, scene::View::Color, set);
        let word = |d: &realtime::plan::DrawPlan, name: &str| d.constants.iter().find(|c| c.name == name).map(|c| c.value);
        for d in injected.draws() {
            assert_eq!(word(d, "MUTANT_0"), Some(((1u64 << 11) | (1 << 9)) as f64), "{id}: {}", d.label);
            assert_eq!(word(d, "MUTANT_1"), Some((1u64 << 31) as f64), "{id}: {}", d.label);
            assert_eq!(word(d, "MUTANT_2"), Some(0.0), "{id}: {}", d.label);
        }
    }
}

#[test]
fn mutants_cli_records_catches_and_exits() {
    let bin = || Command::new(env!("CARGO_BIN_EXE_compare"));
    let d = temp("cli");
    let scene = scene::assets_dir().join("scenes/hard/emission-maps.toml");
    // One mistake this scene shows: caught, no false alarm, exit 0.
    let out = bin().args(["mutants", scene.to_str().unwrap(), "--only", "no-emission", "--out", d.to_str().unwrap()]).output().unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "{text}{}", String::from_utf8_lossy(&out.stderr));
    let json: serde_json::Value = serde_json::from_slice(&std::fs::read(d.join("mutants.json")).unwrap()).unwrap();
    let m = &json["mutants"][0];
    assert_eq!((m["name"].as_str(), m["caught"].as_bool()), (Some("no-emission"), Some(true)), "{json}");
    assert!(m["metric"].is_string() && m["region"].is_string() && m["worst_case"].is_string(), "{m}");
    assert_eq!(json["false_alarms"], 0);
    assert!(d.join("no-emission/realtime.png").exists() && d.join("no-emission/flip.png").exists(), "the worst case's frames");
    assert!(std::fs::read_to_string(d.join("index.html")).unwrap().contains("1 of 1 mistakes caught"));
    // A mistake this scene cannot show (no glass): untried, so the run does not pass.
    let out = bin().args(["mutants", scene.to_str().unwrap(), "--only", "glass-culls-back", "--out", d.to_str().unwrap()]).output().unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stdout).contains("UNTRIED glass-culls-back"));
    // Errors: an unknown mistake, a missing scene.
    let out = bin().args(["mutants", "--only", "nope", "--out", d.to_str().unwrap()]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let out = bin().args(["mutants", "/nonexistent.toml", "--out", d.to_str().unwrap()]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
}

/// Where the realtime renderer's frame of `s` (case `id`) with `set` injected and the
/// reference's with the same entries differ by the gate's colour bounds for the case: the
/// failures (empty: they conform). The masks' bounds (halo IoU, object ids) are left out: they
/// encode what each renderer records of a halo's bit, which `one-stencil-bit` and the halo
/// meshes change in each its own way, and explain never reads them (a screenshot has none).
fn conformance(realtime: &mut Realtime, reference: &mut compare::report::backends::Reference, id: &str, s: &scene::Scene, set: realtime::Mutants) -> Vec<String> {
    use compare::report::compare_rendered;
    let thresholds = compare::explain::bundled_thresholds();
    realtime.inject = set;
    reference.settings.mistakes = set;
    let test = realtime.render(s, scene::View::Color).unwrap();
    let r = reference.render(s, scene::View::Color).unwrap();
    let c = compare_rendered(s, ("realtime", &test.color, &test.masks), ("reference", &r.color, &r.masks), r.highlights.as_deref(), r.envelope.as_ref(), None).unwrap();
    let scene_name = id.rsplit_once('/').map_or(id, |(scene, _)| scene);
    compare::report::gate::check(&thresholds.bounds(scene_name, id), &c.comparison)
        .into_iter()
        .filter(|f| !f.message.starts_with("halo_iou") && !f.message.starts_with("object"))
        .map(|f| f.message)
        .collect()
}

/// Each entry of the catalogue, alone, drawn by the realtime renderer (`--inject`) and by the
/// reference (its alternative evaluation): the two frames conform, by the gate's bounds for the
/// case, on the first quick case it applies to — so an entry means the same mistake in both
/// renderers, and `compare explain` names what the realtime renderer drew. (The explain bench
/// measures the same over all 18 lighting modes and with MSAA.)
#[test]
fn both_renderers_draw_every_entry_alike() {
    let mut realtime = Realtime::new().unwrap();
    let mut reference = compare::report::backends::Reference { settings: reference::Settings::default(), exact_lod: false };
    let scenes = quick_scenes();
    let mut differ = vec![];
    let mut untried = vec![];
    for &m in Mutant::ALL {
        let Some((id, s)) = scenes.iter().find(|(_, s)| m.applies_to(s)) else {
            untried.push(m.name());
            continue;
        };
        let failures = conformance(&mut realtime, &mut reference, id, s, m.into());
        if !failures.is_empty() {
            differ.push(format!("{m} on {id}: {}", failures.join("; ")));
        }
    }
    assert!(untried.is_empty(), "entries no quick case calls for: {untried:?}");
    assert!(differ.is_empty(), "entries the two renderers draw differently:\n{}", differ.join("\n"));
}

/// Where the two renderers' frames of a set differ by rounding alone, at the gate's bound: the
/// mistake's arithmetic amplifies the GPU's f32 against the reference's f64 (a quick case, the
/// entries that do it together, why). Measured 2026-12-21; not a difference of meaning.
const ROUNDING: &[(&str, &[&str], &str)] = &[
    // (L + O)·N up to 2, raised to the shininess: highlights FLIP 0.0154 against its bound 0.015.
    ("hard/emission-maps/flat-blinn-opengl", &["blinn-half-unnormalized"], "an unnormalized half vector raised to the shininess"),
    // Ambient × 10 (the lights' diffuse colours) times the specular map: flat faces at the
    // 8-bit boundary, 0.3 % of the interior two steps off.
    ("hard/emission-maps/flat-blinn-opengl", &["light-ambient-is-diffuse", "specular-map-on-diffuse"], "bright flat faces at a rounding boundary"),
    // src·(1 − α) + dst·α: one step over the wall seen from behind (glass FLIP 0.019 / 0.015).
    ("hard/glass-behind/default", &["glass-blend-factors-swapped"], "the blend's rounding over the glass"),
];

/// Combinations, as builds carry them: on each quick case, sets of three entries that apply
/// and can be in one build (`Mutant::combines_with`), drawn alike by both renderers (the order
/// in which each applies its changes is the same), but for [`ROUNDING`].
/// `VERITY_SETS="case:a+b+c;…"` checks the sets given instead.
#[test]
fn both_renderers_draw_combinations_alike() {
    let mut realtime = Realtime::new().unwrap();
    let mut reference = compare::report::backends::Reference { settings: reference::Settings::default(), exact_lod: false };
    let scenes = quick_scenes();
    let mut plans: Vec<(usize, Vec<Mutant>)> = vec![];
    if let Ok(given) = std::env::var("VERITY_SETS") {
        for item in given.split(';').filter(|i| !i.is_empty()) {
            let (case, set) = item.split_once(':').expect("case:a+b");
            let k = scenes.iter().position(|(id, _)| id == case).unwrap_or_else(|| panic!("{case} is not a quick case"));
            plans.push((k, set.split('+').map(|n| Mutant::by_name(n).unwrap_or_else(|| panic!("{n}"))).collect()));
        }
    } else {
        // Each entry once in some set of three per case (a deterministic walk of the catalogue).
        for (k, (_, s)) in scenes.iter().enumerate() {
            let e: Vec<Mutant> = Mutant::ALL.iter().copied().filter(|m| m.applies_to(s)).collect();
            let mut left = e.clone();
            while let Some(a) = left.pop() {
                let mut set = vec![a];
                for &b in left.iter().rev().chain(e.iter()) {
                    if set.len() < 3 && set.iter().all(|&x| x.combines_with(b)) {
                        set.push(b);
                    }
                }
                left.retain(|m| !set.contains(m));
                plans.push((k, set));
            }
        }
    }
    let mut differ = vec![];
    for (k, set) in &plans {
        let (id, s) = &scenes[*k];
        if ROUNDING.iter().any(|(case, entries, _)| case == id && entries.iter().all(|e| set.iter().any(|m| m.name() == *e))) {
            continue;
        }
        let failures = conformance(&mut realtime, &mut reference, id, s, realtime::Mutants::of(set));
        if !failures.is_empty() {
            differ.push(format!("{} on {id}: {}", realtime::Mutants::of(set), failures.join("; ")));
        }
    }
    assert!(differ.is_empty(), "{} of {} combinations the two renderers draw differently:\n{}", differ.len(), plans.len(), differ.join("\n"));
}
