//! Scene files: the bundled scenes load with what the contract says, every kind of error names
//! file, line and field, and no input panics.

use scene::{Effects, ErrorKind, MaterialKind, Role, Shading, SpotModel};
use std::path::{Path, PathBuf};

fn scenes_dir() -> PathBuf {
    scene::assets_dir().join("scenes")
}

/// Parses `text` as a scene file beside the bundled ones (so relative asset paths resolve).
fn parse(text: &str) -> Result<scene::Scene, scene::SceneError> {
    scene::parse(&scenes_dir().join("test.toml"), text)
}

fn lighting_text() -> String {
    std::fs::read_to_string(scenes_dir().join("lighting.toml")).unwrap()
}

/// Asserts that `text` fails with the given line, field and a message containing `needle`.
#[track_caller]
fn assert_error(text: &str, line: usize, field: &str, needle: &str) {
    let err = parse(text).expect_err("expected an error");
    let shown = err.to_string();
    assert_eq!(err.line, Some(line), "line of: {shown}");
    assert_eq!(err.field.as_deref(), Some(field), "field of: {shown}");
    assert!(shown.contains(needle), "message {shown:?} lacks {needle:?}");
    assert!(shown.contains("test.toml"), "message names the file: {shown}");
}

/// The lighting scene's text with `from` replaced by `to` (which must occur).
fn edit(from: &str, to: &str) -> String {
    let t = lighting_text();
    assert!(t.contains(from), "{from:?} not in lighting.toml");
    t.replacen(from, to, 1)
}

fn line_of(text: &str, needle: &str) -> usize {
    text.lines().position(|l| l.contains(needle)).expect("needle present") + 1
}

#[test]
fn lighting_scene_has_the_original_defaults() {
    let s = scene::load(&scenes_dir().join("lighting.toml")).unwrap();
    let l = s.lighting.as_ref().unwrap();
    assert_eq!(l.global_ambient, [0.2; 3]);
    assert_eq!((l.blinn, l.spot, l.spot_exponent, l.spot_opening), (false, SpotModel::Off, 1.0, 20.0));
    assert_eq!(l.shading, Shading::Phong);
    assert_eq!((l.material.ambient, l.material.diffuse, l.material.specular, l.material.shininess), ([0.8; 3], [0.8; 3], [1.0; 3], 100.0));
    let names: Vec<_> = l.lights.iter().map(|l| l.name.as_str()).collect();
    assert_eq!(names, ["red", "green", "blue"]);
    assert_eq!(l.lights[0].position, [1.5, 2.0, 1.0]);
    assert_eq!(l.lights[2].orientation, [45.0, 180.0]);
    assert_eq!(s.size, [800, 800]);
    assert_eq!(s.clear_color, [1.0; 4]);
    assert_eq!((s.camera.fov_y_degrees, s.camera.near, s.camera.far), (70.0, 0.1, 200.0));
    let markers = s.objects.iter().filter(|o| o.role == Role::LightMarker).count();
    assert_eq!(markers, 3);
}

#[test]
fn stencil_scene_has_ally_and_enemies() {
    let s = scene::load(&scenes_dir().join("stencil.toml")).unwrap();
    let halos: Vec<_> = s.objects.iter().filter_map(|o| o.halo.map(|h| (o.name.as_str(), h.ally, h.color))).collect();
    assert_eq!(halos.len(), 3);
    assert_eq!(halos.iter().filter(|h| h.1).count(), 1, "one ally");
    for (name, ally, color) in halos {
        assert_eq!(color, if ally { [0.0, 0.0, 1.0] } else { [1.0, 0.0, 0.0] }, "{name}");
    }
    let monkey = s.objects.iter().find(|o| o.name == "ally").unwrap();
    assert_eq!(monkey.transform.scale, [0.5; 3]);
    assert_eq!(s.meshes[monkey.mesh].mesh.indices.len(), 968);
    // All four monkeys share one loaded mesh.
    let monkeys: std::collections::BTreeSet<_> = s.objects.iter().filter(|o| o.name.contains("enemy") || o.name == "ally" || o.name == "player").map(|o| o.mesh).collect();
    assert_eq!(monkeys.len(), 1);
    let wall = s.objects.iter().find(|o| o.role == Role::Glass).unwrap();
    assert_eq!(wall.transform.translation[0], 2.0);
    assert!(s.lighting.is_none());
    // The player stands at the camera's target in third person.
    let player = &s.objects[s.player.unwrap()];
    assert!(player.visible);
    assert_eq!(player.transform.translation, [7.0, 0.2, 0.0]);
}

#[test]
fn halo_key_ally_and_its_old_name_see_through_read_the_same() {
    let text = std::fs::read_to_string(scenes_dir().join("stencil.toml")).unwrap();
    assert!(text.contains("ally = true") && !text.contains("see_through"), "the bundled scene spells it ally");
    let new = parse(&text).unwrap();
    let old = parse(&text.replace("ally = true }", "see_through = true }").replace("ally = false }", "see_through = false }")).unwrap();
    let halos = |s: &scene::Scene| s.objects.iter().map(|o| o.halo).collect::<Vec<_>>();
    assert_eq!(halos(&old), halos(&new), "see_through (the old key) still reads");
    assert!(halos(&new).iter().flatten().any(|h| h.ally));
    // Both names at once is one field given twice.
    let both = text.replacen("ally = true }", "ally = true, see_through = true }", 1);
    let err = parse(&both).expect_err("both keys");
    assert!(err.to_string().contains("duplicate") || err.to_string().contains("ally"), "{err}");
    // The writer spells it ally.
    assert!(scene::file::to_toml(&new).unwrap().contains("ally = true"));
}

#[test]
fn effects_lighting_scene_needs_no_halo_or_glass_work() {
    let s = scene::load(&scenes_dir().join("lighting.toml")).unwrap();
    let e = Effects::of(&s);
    assert!(e.halos.is_empty() && e.glass.is_empty());
    assert_eq!(e.lighting.map(|l| l.shading), Some(Shading::Phong));
    assert!(!e.spotlights(), "the default lighting scene has spotlights off");
    assert!(e.diffuse_maps && e.specular_maps && !e.unlit_textures);
    assert_eq!(e.light_markers.len(), 3);
    assert_eq!(e.opaque, vec![0]);
}

#[test]
fn effects_stencil_scene_needs_no_spotlight_work() {
    let s = scene::load(&scenes_dir().join("stencil.toml")).unwrap();
    let e = Effects::of(&s);
    assert!(e.lighting.is_none() && !e.spotlights());
    assert!(!e.diffuse_maps && !e.specular_maps && e.unlit_textures);
    let bits: Vec<_> = e.halos.iter().map(|h| (h.bit, h.ally)).collect();
    assert_eq!(bits, vec![(0, true), (1, false), (2, false)]);
    assert_eq!(e.glass.len(), 1);
    assert!(e.light_markers.is_empty());
}

#[test]
fn effects_follow_visibility_and_overrides() {
    let mut s = scene::load(&scenes_dir().join("lighting.toml")).unwrap();
    scene::Overrides { spot: Some(SpotModel::Direct3D), shading: Some(Shading::Flat), ..Default::default() }.apply(&mut s).unwrap();
    let e = Effects::of(&s);
    assert!(e.spotlights());
    assert_eq!(e.lighting.unwrap().shading, Shading::Flat);
    // Hiding the only lit object removes all lighting and map work.
    s.objects[0].visible = false;
    let e = Effects::of(&s);
    assert!(e.lighting.is_none() && !e.samples_textures());
    // Lighting overrides on a scene without lighting are refused.
    let mut st = scene::load(&scenes_dir().join("stencil.toml")).unwrap();
    assert!(scene::Overrides { blinn: Some(true), ..Default::default() }.apply(&mut st).is_err());
}

#[test]
fn error_unknown_field() {
    let t = edit("blinn = false", "blinn = false\nbilnn = true");
    assert_error(&t, line_of(&t, "bilnn"), "lighting.bilnn", "unknown field");
}

#[test]
fn error_wrong_type() {
    let t = edit("spot_exponent = 1.0", "spot_exponent = \"one\"");
    assert_error(&t, line_of(&t, "spot_exponent = \"one\""), "lighting.spot_exponent", "invalid type");
}

#[test]
fn error_negative_shininess() {
    let t = edit("shininess = 100.0", "shininess = -1.0");
    assert_error(&t, line_of(&t, "shininess = -1.0"), "lighting.material.shininess", "out of range");
}

#[test]
fn error_opening_outside_range() {
    for bad in ["-5.0", "361.0", "nan", "inf"] {
        let t = edit("spot_opening = 20.0", &format!("spot_opening = {bad}"));
        assert_error(&t, line_of(&t, "spot_opening ="), "lighting.spot_opening", "out of range");
    }
}

#[test]
fn error_not_three_lights() {
    // Drop the blue light: everything from its table to the materials.
    let t = lighting_text();
    let start = t.rfind("[[lighting.lights]]").unwrap();
    let end = t.find("[materials.metal]").unwrap();
    let two = format!("{}{}", &t[..start], &t[end..]);
    let err = parse(&two).unwrap_err();
    assert_eq!(err.field.as_deref(), Some("lighting.lights"));
    assert!(err.to_string().contains("exactly 3 lights") && err.to_string().contains("gives 2"), "{err}");
    assert!(err.line.is_some());
    // And four.
    let four = format!("{}{}{}", &t[..end], &t[start..end], &t[end..]);
    assert!(parse(&four).unwrap_err().to_string().contains("gives 4"));
}

#[test]
fn error_more_than_eight_halos() {
    let mut t = std::fs::read_to_string(scenes_dir().join("stencil.toml")).unwrap();
    for i in 0..6 {
        t += &format!(
            "\n[[objects]]\nname = \"extra {i}\"\nmesh = {{ kind = \"cube\" }}\nmaterial = \"rock\"\nhalo = {{ color = [1.0, 0.0, 0.0], ally = false }}\n"
        );
    }
    let err = parse(&t).unwrap_err();
    assert!(err.to_string().contains("at most 8"), "{err}");
    assert_eq!(err.field.as_deref(), Some("objects[12].halo"));
    assert_eq!(err.line, Some(t.lines().enumerate().filter(|(_, l)| l.contains("halo =")).nth(8).unwrap().0 + 1));
}

#[test]
fn error_missing_mesh_file() {
    let t = edit("mesh = { kind = \"sphere\", segments = 32, rings = 16 }", "mesh = { kind = \"obj\", path = \"../models/nope.obj\" }");
    let err = parse(&t).unwrap_err();
    assert_eq!(err.kind, ErrorKind::Io);
    assert_eq!(err.field.as_deref(), Some("objects[0].mesh.path"));
    assert_eq!(err.line, Some(line_of(&t, "nope.obj")));
    assert!(err.to_string().contains("nope.obj"), "{err}");
}

#[test]
fn error_missing_texture_file() {
    let t = edit("../textures/metal_specular.png", "../textures/missing.png");
    let err = parse(&t).unwrap_err();
    assert_eq!(err.kind, ErrorKind::Asset);
    assert_eq!(err.field.as_deref(), Some("materials.metal.specular_map"));
    assert_eq!(err.line, Some(line_of(&t, "missing.png")));
}

#[test]
fn error_missing_scene_file() {
    let err = scene::load(Path::new("/definitely/not/here.toml")).unwrap_err();
    assert_eq!(err.kind, ErrorKind::Io);
    assert!(err.to_string().starts_with("/definitely/not/here.toml: cannot read"), "{err}");
}

#[test]
fn error_unknown_names() {
    let t = edit("material = \"metal\"", "material = \"metl\"");
    assert_error(&t, line_of(&t, "\"metl\""), "objects[0].material", "no material named");
    let t = edit("light = \"red\"", "light = \"purple\"");
    assert_error(&t, line_of(&t, "purple"), "objects[1].light", "no light named");
    let t = edit("kind = \"sphere\", segments = 32", "kind = \"spear\", segments = 32");
    let err = parse(&t).unwrap_err();
    assert_eq!(err.line, Some(line_of(&t, "spear")), "{err}");
    assert!(err.field.as_deref().unwrap().starts_with("objects"), "{err}");
    assert!(err.to_string().contains("spear"), "{err}");
}

#[test]
fn error_bad_camera() {
    let t = edit("scroll_level = 6", "scroll_level = 13");
    assert_error(&t, line_of(&t, "scroll_level = 13"), "camera.scroll_level", "1..=12");
    let t = edit("pitch = -25.0", "pitch = -95.0");
    assert_error(&t, line_of(&t, "pitch"), "camera.pitch", "out of range");
}

#[test]
fn error_bad_size_and_colour() {
    let t = edit("size = [800, 800]", "size = [0, 800]");
    assert_error(&t, line_of(&t, "size = [0"), "size", "out of range");
    let t = edit("diffuse = [1.0, 0.2, 0.2]", "diffuse = [1.5, 0.2, 0.2]");
    assert_error(&t, line_of(&t, "1.5, 0.2"), "lighting.lights.diffuse", "out of range");
}

#[test]
fn error_syntax() {
    let t = edit("blinn = false", "blinn = ");
    let err = parse(&t).unwrap_err();
    assert_eq!(err.line, Some(line_of(&t, "blinn =")), "{err}");
}

#[test]
fn garbage_never_panics() {
    let base = lighting_text();
    // Truncations and byte flips of a real file: errors or scenes, never a panic.
    for cut in (0..base.len()).step_by(97) {
        let _ = parse(&base[..cut]);
    }
    let bytes = base.as_bytes();
    for i in (0..bytes.len()).step_by(31) {
        let mut b = bytes.to_vec();
        b[i] = b"=[]{}\"x0-,.\n"[i % 12];
        if let Ok(s) = std::str::from_utf8(&b) {
            let _ = parse(s);
        }
    }
}

#[test]
fn lit_material_without_lighting_is_refused() {
    let t = std::fs::read_to_string(scenes_dir().join("stencil.toml")).unwrap().replace("[materials.rock]\nlit = false", "[materials.rock]\nlit = true");
    let err = parse(&t).unwrap_err();
    assert!(err.to_string().contains("lit") && err.field.as_deref() == Some("materials.rock"), "{err}");
}

#[test]
fn materials_resolve_textures_once() {
    let s = scene::load(&scenes_dir().join("stencil.toml")).unwrap();
    // rock.png is used by two materials and loaded once.
    let rock_textures = s.textures.iter().filter(|t| t.name == "rock.png").count();
    assert_eq!(rock_textures, 1);
    let m = s.materials.iter().find(|m| m.name == "monkey").unwrap();
    assert!(matches!(m.kind, MaterialKind::Unlit { texture: Some(_), .. }));
}

#[test]
fn hard_cases_all_load_and_each_says_why() {
    let dir = scene::assets_dir().join("scenes/hard");
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let p = entry.unwrap().path();
        if p.extension().is_none_or(|e| e != "toml") {
            continue;
        }
        let text = std::fs::read_to_string(&p).unwrap();
        let comment: Vec<&str> = text.lines().take_while(|l| l.starts_with('#')).map(|l| l.trim_start_matches('#').trim()).collect();
        let comment = comment.join(" ");
        assert!(comment.starts_with("Hard case:") && comment.contains("Defined result:"), "{} must say what makes it hard and its defined result", p.display());
        let s = scene::load(&p).unwrap_or_else(|e| panic!("{e}"));
        assert!(s.name.starts_with("hard/"), "{}", s.name);
        n += 1;
    }
    assert!(n >= 22, "{n} hard cases");
    let docs = std::fs::read_to_string(scene::assets_dir().join("../docs/hard-cases.md")).unwrap();
    for entry in std::fs::read_dir(&dir).unwrap() {
        let name = entry.unwrap().path().file_stem().unwrap().to_string_lossy().into_owned();
        assert!(docs.contains(&format!("`{name}`")), "docs/hard-cases.md lists {name}");
    }
}

#[test]
fn hard_halos_eight_uses_every_bit() {
    let s = scene::load(&scene::assets_dir().join("scenes/hard/halos-8.toml")).unwrap();
    let bits: Vec<u32> = Effects::of(&s).halos.iter().map(|h| h.bit).collect();
    assert_eq!(bits, (0..8).collect::<Vec<_>>());
}

#[test]
fn samplers_are_the_originals_in_the_bundled_scenes_and_read_and_write() {
    use scene::texture::{Filter, Mipmaps, Sampler, Wrap};
    // original.md: the lightmaps, rock, monkeys, glass GL_LINEAR, no mipmaps, clamp to edge;
    // the ground mipmapped, trilinear, repeating.
    let lighting = scene::load(&scenes_dir().join("lighting.toml")).unwrap();
    assert!(lighting.textures.iter().all(|t| t.sampler == Sampler::ORIGINAL), "lightmaps: {:?}", lighting.textures.iter().map(|t| t.sampler).collect::<Vec<_>>());
    let stencil = scene::load(&scenes_dir().join("stencil.toml")).unwrap();
    let of = |material: &str| {
        let m = stencil.materials.iter().find(|m| m.name == material).unwrap();
        match m.kind {
            MaterialKind::Unlit { texture: Some(t), .. } => stencil.textures[t].sampler,
            _ => panic!("{material} is textured"),
        }
    };
    assert_eq!(of("ground"), Sampler { filter: Filter::Linear, mipmaps: Mipmaps::Linear, wrap: Wrap::Repeat });
    for m in ["rock", "monkey", "glass"] {
        assert_eq!(of(m), Sampler::ORIGINAL, "{m}");
    }
    // And the sky's cube map (its own sampler: `sky_bundled_scenes_draw_the_originals_cube_map`).
    assert_eq!(stencil.sky.as_ref().map(|s| s.sampler()), Some(Sampler::ORIGINAL));
    // One image sampled two ways is two textures (an OpenGL texture object holds its state).
    let text = std::fs::read_to_string(scenes_dir().join("stencil.toml")).unwrap();
    let two = text.replacen("texture = \"../textures/rock.png\"\nsampler = { filter = \"linear\", mipmaps = \"none\", wrap = \"clamp_to_edge\" }", "texture = \"../textures/rock.png\"\nsampler = { filter = \"nearest\" }", 1);
    assert_ne!(two, text);
    let s = parse(&two).unwrap();
    let rocks: Vec<_> = s.textures.iter().filter(|t| t.name == "rock.png").map(|t| t.sampler).collect();
    assert_eq!(rocks.len(), 2, "{rocks:?}");
    assert!(rocks.contains(&Sampler { filter: Filter::Nearest, ..Sampler::default() }) && rocks.contains(&Sampler::ORIGINAL), "{rocks:?}");
    // Written back, the states read the same (the default is not written).
    let again = parse(&scene::file::to_toml(&s).unwrap()).unwrap();
    assert_eq!(again.textures.iter().map(|t| t.sampler).collect::<Vec<_>>(), s.textures.iter().map(|t| t.sampler).collect::<Vec<_>>());
    // An unknown value or field names the material.
    for bad in ["sampler = { wrap = \"mirror\" }", "sampler = { filtre = \"linear\" }"] {
        let t = edit("specular_map = \"../textures/metal_specular.png\"\nsampler = { filter = \"linear\", mipmaps = \"none\", wrap = \"clamp_to_edge\" }", &format!("specular_map = \"../textures/metal_specular.png\"\n{bad}"));
        let err = parse(&t).expect_err(bad).to_string();
        assert!(err.contains("materials") || err.contains("sampler"), "{bad}: {err}");
    }
}

#[test]
fn sky_bundled_scenes_draw_the_originals_cube_map() {
    for (name, after) in [("lighting", scene::Pass::LightMarkers), ("stencil", scene::Pass::HaloObjects)] {
        let s = scene::load(&scenes_dir().join(format!("{name}.toml"))).unwrap();
        let sky = s.sky.as_ref().unwrap_or_else(|| panic!("{name} has a sky"));
        assert_eq!(sky.after, after, "{name}");
        assert_eq!(sky.size(), 256);
        assert_eq!(sky.sampler(), scene::texture::Sampler::ORIGINAL, "GL_LINEAR, no mipmaps, clamp to edge");
        // OpenGL's order: the files named Right, Left, Top, Bottom, Front, Back.
        let files: Vec<String> = sky.sources.iter().map(|p| p.as_ref().unwrap().file_name().unwrap().to_string_lossy().into_owned()).collect();
        assert_eq!(files, ["sky_right.png", "sky_left.png", "sky_top.png", "sky_bottom.png", "sky_front.png", "sky_back.png"]);
    }
}

#[test]
fn sky_errors_name_the_field() {
    let faces = r#"faces = ["../textures/sky_right.png", "../textures/sky_left.png", "../textures/sky_top.png", "../textures/sky_bottom.png", "../textures/sky_front.png", "../textures/sky_back.png"]"#;
    let five = edit(faces, r#"faces = ["../textures/sky_right.png", "../textures/sky_left.png", "../textures/sky_top.png", "../textures/sky_bottom.png", "../textures/sky_front.png"]"#);
    assert_error(&five, line_of(&five, "sky_front.png"), "sky.faces", "a sky has 6 faces");
    let not_square = edit("\"../textures/sky_top.png\"", "\"../textures/glass.png\"");
    assert_error(&not_square, line_of(&not_square, "glass.png\", \"../textures/sky_bottom"), "sky.faces[2]", "512x128: cube faces are square");
    let sizes = edit("\"../textures/sky_back.png\"", "\"../textures/alpha_ramp.png\"");
    assert_error(&sizes, line_of(&sizes, "alpha_ramp.png"), "sky.faces[5]", "the faces have one size");
    let missing = edit("\"../textures/sky_left.png\"", "\"../textures/no-such-face.png\"");
    assert_error(&missing, line_of(&missing, "no-such-face.png"), "sky.faces[1]", "no-such-face.png");
    let t = lighting_text();
    let sky_at = t.find("[sky]").expect("a [sky] table");
    let sampler = t[sky_at..].find("sampler = ").unwrap() + sky_at;
    let mip = format!("{}sampler = {{ filter = \"linear\", mipmaps = \"linear\", wrap = \"clamp_to_edge\" }}{}", &t[..sampler], &t[t[sampler..].find('\n').unwrap() + sampler..]);
    assert_error(&mip, line_of(&mip, "mipmaps = \"linear\", wrap = \"clamp_to_edge\""), "sky.sampler", "without mipmaps");
    let unknown = edit("[sky]\n", "[sky]\nseamless = true\n");
    let err = parse(&unknown).expect_err("an unknown field");
    assert!(err.to_string().contains("seamless"), "{err}");
}
