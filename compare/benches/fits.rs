//! `compare explain`'s numeric fits measured on frames with a number off: the realtime
//! renderer draws each case with 4× MSAA (the original's framebuffer) and one number of the
//! scene or of the annex set to another value (`scene::params`, as `realtime render --set`
//! does), in both directions and at two magnitudes (the small one hard to see), over lighting,
//! spots, maps, halos, glass and the camera; and every case clean (the 18 lighting modes and
//! the stencil scene). Each frame is explained with the reference's 4× pattern, fits on.
//!
//! Prints one line per frame — what was injected, the share of pixels it changes, the verdict,
//! the fit of that parameter (its value and interval) and whether the interval holds the
//! injected value, the time — then the figures: the share of frames where the error shows
//! whose fitted interval holds the injected value (goal ≥ 90 %), the clean frames that fit
//! anything (goal none), and the time per frame (goal ≤ 15 s on 2 cores, singles and fits
//! together).
//!
//! Options: `--quick` (the first six injections and three clean cases), `--size WxH`
//! (default 800x800, the scenes' own).

use std::path::PathBuf;
use std::time::Instant;

use compare::explain::{explain_frame, ExplainOptions, Verdict, SHOWS};
use compare::measure::frame::Frame;
use scene::{Overrides, Param, Shading, SpotModel};

/// A lighting mode: shading, Blinn, spot model.
type Mode = (Shading, bool, SpotModel);

/// One injected error: the case (scene, mode) and the number set.
struct Injected {
    scene: &'static str,
    mode: Option<Mode>,
    param: &'static str,
    value: f64,
}

const fn lit(mode: Mode, param: &'static str, value: f64) -> Injected {
    Injected { scene: "lighting", mode: Some(mode), param, value }
}

const fn stencil(param: &'static str, value: f64) -> Injected {
    Injected { scene: "stencil", mode: None, param, value }
}

const PHONG_OFF: Mode = (Shading::Phong, false, SpotModel::Off);
const PHONG_GL: Mode = (Shading::Phong, false, SpotModel::OpenGl);
const BLINN_D3D: Mode = (Shading::Phong, true, SpotModel::Direct3D);
const GOURAUD_GL: Mode = (Shading::Gouraud, false, SpotModel::OpenGl);
const FLAT_OFF: Mode = (Shading::Flat, false, SpotModel::Off);

/// The injected errors: each parameter both ways where it can go both ways, a large and a
/// small (hard) magnitude (30: the maps' by the alpha threshold and the stencil ground's
/// level-of-detail bias).
const INJECTED: &[Injected] = &[
    lit(PHONG_GL, "spot.opening", 19.0),
    lit(PHONG_GL, "spot.opening", 20.3),
    lit(GOURAUD_GL, "spot.exponent", 4.0),
    lit(PHONG_GL, "spot.exponent", 0.7),
    lit(BLINN_D3D, "d3d.exponent-base", 1.2),
    lit(BLINN_D3D, "d3d.exponent-base", 0.98),
    lit(BLINN_D3D, "d3d.exponent-slope", 1.0),
    lit(BLINN_D3D, "d3d.exponent-slope", 0.45),
    lit(PHONG_OFF, "material.shininess", 80.0),
    lit(PHONG_OFF, "material.shininess", 110.0),
    lit(FLAT_OFF, "global-ambient", 0.3),
    lit(PHONG_OFF, "global-ambient", 0.18),
    lit(PHONG_OFF, "material.diffuse", 0.6),
    lit(GOURAUD_GL, "material.diffuse", 0.85),
    lit(PHONG_OFF, "light2.diffuse", 0.8),
    lit(PHONG_OFF, "light1.z", 1.3),
    lit(PHONG_GL, "light3.orientation.a", 48.0),
    lit(PHONG_OFF, "alpha-threshold", 0.4),
    lit(PHONG_OFF, "alpha-threshold", 0.25),
    lit(PHONG_OFF, "camera.yaw", 24.0),
    stencil("lod-bias", 0.7),
    stencil("lod-bias", -0.5),
    stencil("halo.thickness", 0.13),
    stencil("halo.thickness", 0.09),
    stencil("glass.alpha", 1.5),
    stencil("glass.alpha", 1.1),
    stencil("camera.yaw", 93.0),
    stencil("camera.pitch", -19.5),
    stencil("camera.scroll", 9.0),
    stencil("camera.fov", 42.0),
];

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let value = |flag: &str| args.iter().position(|a| a == flag).and_then(|i| args.get(i + 1)).cloned();
    let quick = args.iter().any(|a| a == "--quick");
    let size = value("--size").map(|s| scene::overrides::parse_size(&s).unwrap_or_else(|e| panic!("--size: {e}"))).unwrap_or([800, 800]);
    let renderer = realtime::Renderer::new_headless().expect("a GPU (or lavapipe)");
    let load = |name: &str, mode: Option<Mode>, set: Vec<(Param, f64)>| -> scene::Scene {
        let mut s = scene::load(&scene::assets_dir().join("scenes").join(format!("{name}.toml"))).expect("bundled scene");
        let o = match mode {
            Some((shading, blinn, spot)) => Overrides { shading: Some(shading), blinn: Some(blinn), spot: Some(spot), size: Some(size), camera: None, set },
            None => Overrides { size: Some(size), set, ..Default::default() },
        };
        o.apply(&mut s).unwrap_or_else(|e| panic!("{name}: {e}"));
        s
    };
    let draw = |s: &scene::Scene| -> Frame {
        let o = realtime::CaptureOptions { hdr: false, masks: false, msaa: 4, view: scene::View::Color, inject: realtime::Mutants::NONE };
        Frame::from_image(&renderer.capture(s, &o).expect("capture").color)
    };
    let explain = |frame: &Frame, s: &scene::Scene, label: &str| {
        let label = PathBuf::from(label);
        let t = Instant::now();
        let e = explain_frame(frame, &mut ExplainOptions { frame: &label, scene: s, thresholds: None, msaa: 4, ignore: &[], out: None, progress: &mut |_, _, _| {}, fits: true, screen: None, leave_out: &[] }).expect("explain");
        (e, t.elapsed().as_secs_f64())
    };

    println!("{}x{}, realtime and reference with 4x MSAA, fits on", size[0], size[1]);
    println!("{:<44} {:>8} {:<13} {:<34} {:>5} {:>7}", "injected", "changed", "verdict", "fitted (interval)", "holds", "seconds");
    let injected = if quick { &INJECTED[..6] } else { INJECTED };
    let (mut shows, mut held, mut named, mut times) = (0, 0, 0, vec![]);
    for inj in injected {
        let param = Param::parse(inj.param).expect("a parameter");
        let clean = load(inj.scene, inj.mode, vec![]);
        let scene_value = param.get(&clean).unwrap_or_else(|| panic!("{} applies to {}", inj.param, inj.scene));
        let frame = draw(&load(inj.scene, inj.mode, vec![(param, inj.value)]));
        let changed = compare::measure::metrics::compute(&frame, &draw(&clean), None, compare::measure::metrics::DEFAULT_TOLERANCE).over_tolerance;
        let case = match inj.mode {
            Some((sh, b, sp)) => format!("{}/{}", inj.scene, compare::report::mode_name(sh, b, sp)),
            None => inj.scene.to_owned(),
        };
        let label = format!("{case} {}={} (scene {})", inj.param, inj.value, (scene_value * 1e4).round() / 1e4);
        let (e, secs) = explain(&frame, &clean, &label);
        times.push(secs);
        let fit = e.fits.iter().find(|f| f.parameter == inj.param && f.base == "contract").or_else(|| e.fits.iter().find(|f| f.parameter == inj.param));
        let holds = fit.is_some_and(|f| f.holds(inj.value));
        // The closest hypothesis is that fit, or one the frame cannot tell from it (the same row).
        let closest = e.closest_fits().iter().any(|f| f.parameter == inj.param && f.holds(inj.value))
            || (holds && e.rows[0].hypotheses.iter().any(|h| h.starts_with(&format!("{}=", inj.param))));
        let visible = changed >= SHOWS;
        if visible {
            shows += 1;
            held += holds as usize;
            named += closest as usize;
        }
        println!(
            "{:<44} {:>7.3}% {:<13} {:<34} {:>5} {:>7.2}{}{}",
            label,
            100.0 * changed,
            format!("{:?}", e.verdict),
            fit.map_or_else(|| "-".to_owned(), |f| f.value_text()),
            if holds { "yes" } else { "NO" },
            secs,
            if visible { "" } else { "  (does not show)" },
            if closest || !holds { String::new() } else { format!("  (closest: {})", e.closest) }
        );
        if !holds && visible {
            for s in e.fits_searched.iter().take(4) {
                println!("    searched {}", s.summary());
            }
        }
    }

    println!("\nclean frames:");
    let mut clean_cases: Vec<(&str, Option<Mode>)> = vec![];
    for shading in [Shading::Flat, Shading::Gouraud, Shading::Phong] {
        for blinn in [false, true] {
            for spot in [SpotModel::Off, SpotModel::OpenGl, SpotModel::Direct3D] {
                clean_cases.push(("lighting", Some((shading, blinn, spot))));
            }
        }
    }
    clean_cases.push(("stencil", None));
    if quick {
        clean_cases = vec![clean_cases[4], clean_cases[17], clean_cases[18]];
    }
    let (mut clean_fitted, mut clean_conforms, mut worst_ratio) = (0, 0, 0.0f64);
    for (name, mode) in clean_cases {
        let s = load(name, mode, vec![]);
        let case = mode.map_or_else(|| name.to_owned(), |(sh, b, sp)| format!("{name}/{}", compare::report::mode_name(sh, b, sp)));
        let (e, secs) = explain(&draw(&s), &s, &case);
        times.push(secs);
        clean_fitted += !e.fits.is_empty() as usize;
        clean_conforms += (e.verdict == Verdict::Conforms) as usize;
        let closest = e.fits_searched.first().map_or_else(|| "nothing searched".to_owned(), |s| s.summary());
        // How close the noise came to the floor: the largest gain over floor of a search.
        let worst = e.fits_searched.iter().max_by(|a, b| a.ratio().total_cmp(&b.ratio()));
        worst_ratio = worst_ratio.max(worst.map_or(0.0, |s| s.ratio()));
        println!("{case:<32} {:<13} fits {:<2} {secs:>6.2} s  closest: {closest}", format!("{:?}", e.verdict), e.fits.len());
        if let Some(w) = worst {
            println!("    the largest gain over its floor: {:.2} ({})", w.ratio(), w.summary());
        }
    }
    let n_clean = if quick { 3 } else { 19 };
    let mean = times.iter().sum::<f64>() / times.len() as f64;
    let max = times.iter().copied().fold(0.0, f64::max);
    println!(
        "\nframes where the error shows: {shows} of {}; the fitted interval holds the injected value in {held} ({:.1} %), the closest hypothesis is that fit (or tied with it) in {named} ({:.1} %)",
        injected.len(),
        100.0 * held as f64 / shows.max(1) as f64,
        100.0 * named as f64 / shows.max(1) as f64
    );
    println!("clean frames: {clean_fitted} of {n_clean} fit anything; {clean_conforms} of {n_clean} conform; the largest gain of a search over its noise floor {worst_ratio:.2}");
    println!("time per frame: mean {mean:.2} s, slowest {max:.2} s");
}
