//! `compare grade` on a build's folder, end to end: frames drawn by the realtime renderer with
//! mistakes of the catalogue (one in the lighting equation of two shading models, none in the
//! third; one of the glass), graded as a whole through the binary — the grid, the confinement of
//! the equation's mistake to the models that show it, the JSON, the page — and the folder's
//! errors (a misnamed file, a frame of the wrong size), each named, with nothing written.

use std::path::{Path, PathBuf};
use std::process::Command;

use scene::mutants::{Mutant, Mutants};
use scene::{Overrides, Shading, SpotModel};

const SIZE: [u32; 2] = [200, 200];

fn temp(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("verity-grade-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The bundled scene `name` at [`SIZE`], written as a scene file into `dir`.
fn scene_file(dir: &Path, name: &str) -> PathBuf {
    let mut s = scene::load(&scene::assets_dir().join("scenes").join(name)).unwrap();
    s.size = SIZE;
    let p = dir.join(name);
    std::fs::write(&p, scene::file::to_toml(&s).unwrap()).unwrap();
    p
}

fn draw(renderer: &realtime::Renderer, scene_path: &Path, overrides: Overrides, inject: &[Mutant], out: &Path) {
    let mut s = scene::load(scene_path).unwrap();
    overrides.apply(&mut s).unwrap();
    let o = realtime::CaptureOptions { hdr: false, masks: false, msaa: 1, view: scene::View::Color, inject: Mutants::of(inject) };
    scene::output::write_color_png(out, &renderer.capture(&s, &o).unwrap().color).unwrap();
}

fn lighting(shading: Shading) -> Overrides {
    Overrides { shading: Some(shading), blinn: Some(false), spot: Some(SpotModel::Off), ..Default::default() }
}

fn run(args: &[&std::ffi::OsStr]) -> (i32, String, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_compare")).arg("grade").args(args).output().unwrap();
    (o.status.code().unwrap_or(-1), String::from_utf8_lossy(&o.stdout).into_owned(), String::from_utf8_lossy(&o.stderr).into_owned())
}

#[test]
fn a_build_is_graded_requirement_by_requirement_across_its_frames() {
    let d = temp("build");
    let (lit, stencil) = (scene_file(&d, "lighting.toml"), scene_file(&d, "stencil.toml"));
    let build = d.join("build");
    std::fs::create_dir_all(&build).unwrap();
    let r = realtime::Renderer::new_headless().unwrap();
    // The specular term added twice in the Phong and Gouraud shaders, not in Flat's; the glass
    // blended additively.
    draw(&r, &lit, lighting(Shading::Phong), &[Mutant::SpecularTwice], &build.join("phong-phong-off.png"));
    draw(&r, &lit, lighting(Shading::Gouraud), &[Mutant::SpecularTwice], &build.join("gouraud-phong-off.png"));
    draw(&r, &lit, lighting(Shading::Flat), &[], &build.join("flat-phong-off.png"));
    draw(&r, &stencil, Overrides::default(), &[Mutant::GlassBlendAdditive], &build.join("stencil.png"));
    let out = d.join("grade");
    let (rc, stdout, stderr) = run(&[build.as_os_str(), "--lighting".as_ref(), lit.as_os_str(), "--stencil".as_ref(), stencil.as_os_str(), "--json".as_ref(), "--out".as_ref(), out.as_os_str()]);
    assert_eq!(rc, 1, "requirements are not met: {stderr}");
    let g: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let req = |name: &str| g["requirements"].as_array().unwrap().iter().find(|r| r["requirement"] == name).unwrap().clone();
    // A term counted twice is each shader's illumination model wrong (E13 Phong's, E14
    // Gouraud's, 5 points each), with its own model's frames.
    let (e13, e14) = (req("E13"), req("E14"));
    assert_eq!((&e13["verdict"], &e14["verdict"]), (&"not_met_named".into(), &"not_met_named".into()), "{e13} {e14}");
    assert_eq!(e13["points"], 5);
    assert_eq!(e13["frames"], serde_json::json!(["phong-phong-off"]));
    assert_eq!(e14["frames"], serde_json::json!(["gouraud-phong-off"]));
    let held = &e13["mistakes"][0];
    assert_eq!(held["mistake"], "specular-twice");
    assert_eq!(held["frames"], serde_json::json!(["phong-phong-off", "gouraud-phong-off"]));
    // The Flat frame shows it and is explained without it: the mistake is in the other two
    // shaders' copies of the equation.
    assert_eq!(held["confined_to"], serde_json::json!(["gouraud", "phong"]), "{held}");
    // The material's numbers are used right: every frame is explained without a mistake of E20.
    assert_eq!(req("E20")["verdict"], "met", "{}", req("E20"));
    assert_eq!(req("E10")["verdict"], "not_met_named");
    assert_eq!(req("E10")["mistakes"][0]["mistake"], "glass-blend-additive");
    // Flat's own requirement is met: its one frame conforms.
    assert_eq!(req("E15")["verdict"], "met", "{}", req("E15"));
    assert_eq!(req("E1")["verdict"], "not_checkable");
    assert_eq!(req("code")["verdict"], "not_checkable");
    // No frame has a spot: they can show one mistake of E17 alone (the spots always on, which
    // they are not), and the grade says which frames the other six need.
    let e17 = req("E17");
    assert_eq!(e17["verdict"], "met", "{e17}");
    let why = e17["why"].as_str().unwrap();
    assert!(why.contains(" 1 of its ") && why.contains("would need") && (why.contains("direct3d.png") || why.contains("opengl.png")), "{e17}");
    assert_eq!(g["frames"].as_array().unwrap().len(), 4);
    // The page: the grid, each frame's explain page, and the JSON.
    let html = std::fs::read_to_string(out.join("index.html")).unwrap();
    assert!(html.contains("not met — named") && html.contains("specular-twice"), "the grid names the mistake");
    for part in html.split("src='").skip(1) {
        let target = part.split('\'').next().unwrap();
        assert!(out.join(target).exists(), "{target}");
    }
    assert!(out.join("frames/stencil/index.html").exists() && out.join("grade.json").exists());
    // The screen (each frame tried first against the mistakes earlier frames named) gives the
    // whole search's verdicts.
    let (rc, thorough, stderr) = run(&[build.as_os_str(), "--lighting".as_ref(), lit.as_os_str(), "--stencil".as_ref(), stencil.as_os_str(), "--json".as_ref(), "--thorough".as_ref()]);
    assert_eq!(rc, 1, "{stderr}");
    let t: serde_json::Value = serde_json::from_str(&thorough).unwrap();
    let verdicts = |g: &serde_json::Value| g["requirements"].as_array().unwrap().iter().map(|r| (r["requirement"].to_string(), r["verdict"].to_string())).collect::<Vec<_>>();
    assert_eq!(verdicts(&g), verdicts(&t));
    assert_eq!(g["held"], t["held"]);
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn a_number_off_is_one_value_for_the_whole_build() {
    // A shininess of 60 where the scene says 100, drawn in three modes: the frames nothing of
    // the catalogue passes need the number, so the build holds it, and every frame that it
    // passes takes it — none is left "explained" by a mistake that draws a near frame. (At
    // 800x800 a shininess of 80 is told apart as well; at this test's 200x200 the highlight is
    // too small for the fit to place 80 beyond its noise floor.)
    let d = temp("number");
    let lit = scene_file(&d, "lighting.toml");
    let build = d.join("build");
    std::fs::create_dir_all(&build).unwrap();
    let r = realtime::Renderer::new_headless().unwrap();
    let mode = |shading, spot| Overrides { shading: Some(shading), blinn: Some(false), spot: Some(spot), set: vec![(scene::params::Param::Shininess, 60.0)], ..Default::default() };
    draw(&r, &lit, mode(Shading::Phong, SpotModel::Direct3D), &[], &build.join("phong-phong-direct3d.png"));
    draw(&r, &lit, mode(Shading::Gouraud, SpotModel::OpenGl), &[], &build.join("gouraud-phong-opengl.png"));
    draw(&r, &lit, mode(Shading::Flat, SpotModel::Off), &[], &build.join("flat-phong-off.png"));
    let (rc, stdout, stderr) = run(&[build.as_os_str(), "--lighting".as_ref(), lit.as_os_str(), "--json".as_ref()]);
    assert_eq!(rc, 1, "E20 is not met: {stderr}");
    let g: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let numbers = g["numbers"].as_array().unwrap();
    assert_eq!(numbers.len(), 1, "{numbers:?}");
    let n = &numbers[0];
    assert_eq!(n["parameter"], "material.shininess");
    let [lo, hi] = [n["interval"][0].as_f64().unwrap(), n["interval"][1].as_f64().unwrap()];
    assert!(lo <= 60.0 && (60.0..100.0).contains(&hi), "{n}");
    assert_eq!(n["frames"].as_array().unwrap().len(), 3, "one value explains every frame: {n}");
    assert_eq!(g["held"], serde_json::json!([]), "no mistake stands in for the number");
    let e20 = g["requirements"].as_array().unwrap().iter().find(|r| r["requirement"] == "E20").unwrap();
    assert_eq!(e20["verdict"], "not_met_named", "{e20}");
    assert_eq!(e20["numbers"][0]["parameter"], "material.shininess");
    for f in g["frames"].as_array().unwrap() {
        assert_eq!(f["verdict"], "explained", "{f}");
    }
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn a_folder_that_is_not_a_build_is_refused_by_file_before_anything_is_written() {
    let d = temp("errors");
    let lit = scene_file(&d, "lighting.toml");
    let build = d.join("build");
    std::fs::create_dir_all(&build).unwrap();
    let r = realtime::Renderer::new_headless().unwrap();
    draw(&r, &lit, lighting(Shading::Phong), &[], &build.join("phong-phong-off.png"));
    std::fs::write(build.join("phong-phong-of.png"), b"").unwrap();
    let out = d.join("grade");
    let (rc, _, stderr) = run(&[build.as_os_str(), "--lighting".as_ref(), lit.as_os_str(), "--out".as_ref(), out.as_os_str()]);
    assert_eq!(rc, 2, "{stderr}");
    assert!(stderr.contains("phong-phong-of.png") && stderr.contains("not a frame of a mode"), "{stderr}");
    assert!(!out.exists(), "nothing written");
    // A frame of another size than its scene: named, nothing written.
    std::fs::remove_file(build.join("phong-phong-of.png")).unwrap();
    let bundled = scene::assets_dir().join("scenes/lighting.toml");
    let (rc, _, stderr) = run(&[build.as_os_str(), "--lighting".as_ref(), bundled.as_os_str(), "--out".as_ref(), out.as_os_str()]);
    assert_eq!(rc, 2, "{stderr}");
    assert!(stderr.contains("phong-phong-off.png is 200x200, the scene renders 800x800"), "{stderr}");
    assert!(!out.exists(), "nothing written");
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn a_class_graded_in_shards_merges_into_one_table_in_the_class_order() {
    let d = temp("class");
    let lit = scene_file(&d, "lighting.toml");
    let r = realtime::Renderer::new_headless().unwrap();
    // Three builds of one frame each: clean, the specular term twice, no diffuse term.
    let builds: Vec<PathBuf> = [("ana", None), ("bo", Some(Mutant::SpecularTwice)), ("cy", Some(Mutant::NoDiffuse))]
        .iter()
        .map(|(name, m)| {
            let b = d.join(name);
            std::fs::create_dir_all(&b).unwrap();
            draw(&r, &lit, lighting(Shading::Phong), &m.iter().copied().collect::<Vec<_>>(), &b.join("phong-phong-off.png"));
            b
        })
        .collect();
    let mut args: Vec<&std::ffi::OsStr> = builds.iter().map(|b| b.as_os_str()).collect();
    args.extend(["--lighting".as_ref(), lit.as_os_str()]);
    let (s1, s2) = (d.join("s1"), d.join("s2"));
    fn with<'a>(args: &[&'a std::ffi::OsStr], extra: &[&'a std::ffi::OsStr]) -> Vec<&'a std::ffi::OsStr> {
        args.iter().chain(extra).copied().collect()
    }
    let (rc1, _, e1) = run(&with(&args, &["--shard".as_ref(), "1/2".as_ref(), "--out".as_ref(), s1.as_os_str()]));
    let (rc2, _, e2) = run(&with(&args, &["--shard".as_ref(), "2/2".as_ref(), "--out".as_ref(), s2.as_os_str()]));
    assert_eq!((rc1, rc2), (1, 1), "shard 1 holds ana and cy (cy fails), shard 2 bo (fails): {e1} {e2}");
    let merged = d.join("all");
    let o = Command::new(env!("CARGO_BIN_EXE_compare")).arg("grade-merge").arg(&s2).arg(&s1).arg("--out").arg(&merged).output().unwrap();
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert_eq!(o.status.code(), Some(1), "{stdout} {}", String::from_utf8_lossy(&o.stderr));
    let class: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(merged.join("class.json")).unwrap()).unwrap();
    let rows = class["rows"].as_array().unwrap();
    let names: Vec<&str> = rows.iter().map(|r| r["build"].as_str().unwrap()).collect();
    assert_eq!(names, ["ana", "bo", "cy"], "the class's order, whichever shard came first");
    assert_eq!(rows[0]["mistakes"], serde_json::json!([]));
    assert_eq!(rows[1]["mistakes"], serde_json::json!(["specular-twice"]));
    assert_eq!(rows[2]["mistakes"], serde_json::json!(["no-diffuse"]));
    assert!(merged.join("bo/index.html").exists() && merged.join("cy/frames/phong-phong-off/index.html").exists());
    assert!(stdout.contains("ana") && stdout.contains("specular-twice"), "{stdout}");
    // A shard missing: refused, nothing written.
    let o = Command::new(env!("CARGO_BIN_EXE_compare")).arg("grade-merge").arg(&s1).arg("--out").arg(d.join("half")).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("shard 2/2 is missing"));
    assert!(!d.join("half").exists());
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn the_capture_plan_covers_what_its_candidates_show_most_telling_first() {
    let d = temp("plan");
    let (lit, stencil) = (scene_file(&d, "lighting.toml"), scene_file(&d, "stencil.toml"));
    let layout = d.join("halos-8.toml");
    let mut s = scene::load(&scene::assets_dir().join("scenes/hard/halos-8.toml")).unwrap();
    s.size = SIZE;
    std::fs::write(&layout, scene::file::to_toml(&s).unwrap()).unwrap();
    let (rc, stdout, stderr) = run(&["--plan".as_ref(), "--lighting".as_ref(), lit.as_os_str(), "--stencil".as_ref(), stencil.as_os_str(), "--layout".as_ref(), layout.as_os_str(), "--json".as_ref()]);
    assert_eq!(rc, 0, "{stderr}");
    let p: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let steps = p["steps"].as_array().unwrap();
    assert!(steps.len() >= 3, "a lighting frame, the stencil frame and more: {stdout}");
    let new: Vec<usize> = steps.iter().map(|s| s["new"].as_array().unwrap().len()).collect();
    let separated: Vec<usize> = steps.iter().map(|s| s["separates"].as_array().unwrap().len()).collect();
    assert!(new.iter().zip(&separated).all(|(&n, &k)| n > 0 || k > 0), "every step shows or separates something new: {new:?} {separated:?}");
    // The plan takes the frame that newly separates the most first (then the one that newly
    // shows the most).
    let key: Vec<(usize, usize)> = separated.iter().copied().zip(new.iter().copied()).collect();
    assert!(key.windows(2).all(|w| w[0] >= w[1]), "the most telling first: {key:?}");
    // Each mistake is new once; the covered and the unseen make the catalogue's mistakes.
    let mut all: Vec<&str> = steps.iter().flat_map(|s| s["new"].as_array().unwrap().iter().map(|v| v.as_str().unwrap())).collect();
    let n = all.len();
    all.sort();
    all.dedup();
    assert_eq!(all.len(), n);
    assert_eq!(n + p["unseen"].as_array().unwrap().len(), p["mistakes"].as_u64().unwrap() as usize);
    // A mistake is separated once (told from the contract and every other entry), and only
    // once shown.
    let mut sep: Vec<&str> = steps.iter().flat_map(|s| s["separates"].as_array().unwrap().iter().map(|v| v.as_str().unwrap())).collect();
    let m = sep.len();
    sep.sort();
    sep.dedup();
    assert_eq!(sep.len(), m);
    assert!(sep.iter().all(|x| all.contains(x)), "separated, so shown");
    assert!(m > 0 && m + p["unseparated"].as_array().unwrap().len() == n, "every mistake shown is separated or said not to be");
    // The bundled capture layouts with the other models load.
    for l in compare::grade::plan::model_layouts() {
        assert!(scene::load(&l).is_ok_and(|s| s.lighting.is_some()), "{}", l.display());
    }
    // A Direct3D frame is planned (its mistakes show in no other mode), and a stencil layout.
    assert!(steps.iter().any(|s| s["frame"].as_str().unwrap().contains("direct3d")), "{stdout}");
    assert!(steps.iter().any(|s| s["frame"].as_str().unwrap().starts_with("stencil") || s["frame"].as_str().unwrap().contains("halos-8")), "{stdout}");
    std::fs::remove_dir_all(&d).ok();
}
