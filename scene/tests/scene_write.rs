//! Writing scenes back: `parse(to_toml(s))` gives `s` again, for the bundled scenes as loaded
//! and after the edits the viewer makes (camera, size, lighting, a swapped mesh, lightmaps
//! off, hidden glass, halo colours).

use std::path::{Path, PathBuf};

use scene::file::{to_toml, MeshSpec, WriteError};
use scene::{CameraRig, MaterialKind, MeshAsset, Scene, Shading, SpotModel};

fn bundled(name: &str) -> Scene {
    scene::load(&scene::assets_dir().join("scenes").join(format!("{name}.toml"))).unwrap()
}

fn canonical_path(p: &Path) -> PathBuf {
    std::fs::canonicalize(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// What a mesh is, independent of its index: its definition (OBJ paths canonical) and data.
fn mesh_key(s: &Scene, m: usize) -> (Option<MeshSpec>, usize, Vec<[f32; 3]>) {
    let a = &s.meshes[m];
    let spec = a.source.clone().map(|spec| match spec {
        MeshSpec::Obj { path, normals } => MeshSpec::Obj { path: canonical_path(Path::new(&path)).display().to_string(), normals },
        other => other,
    });
    (spec, a.mesh.indices.len(), a.mesh.positions.clone())
}

fn texture_key(s: &Scene, t: Option<usize>) -> Option<(PathBuf, usize)> {
    t.map(|t| (canonical_path(s.textures[t].source.as_ref().expect("loaded texture")), s.textures[t].levels.len()))
}

/// Asserts that `b` describes the same scene as `a` (meshes and textures compared by what
/// they are, not by index).
#[track_caller]
fn assert_same_scene(a: &Scene, b: &Scene) {
    assert_eq!(a.name, b.name);
    assert_eq!(a.size, b.size);
    assert_eq!(a.clear_color, b.clear_color);
    assert_eq!(a.camera, b.camera);
    assert_eq!(a.lighting, b.lighting);
    // The sky: its faces (pixels and the files they came from), sampler and place in the order.
    assert_eq!(a.sky.is_some(), b.sky.is_some(), "a sky on both sides or neither");
    if let (Some(sa), Some(sb)) = (&a.sky, &b.sky) {
        assert_eq!((&sa.faces, sa.filter, sa.after), (&sb.faces, sb.filter, sb.after), "the sky");
        let files = |s: &scene::Sky| s.sources.iter().map(|p| p.as_deref().map(canonical_path)).collect::<Vec<_>>();
        assert_eq!(files(sa), files(sb), "the sky's files");
    }
    if matches!(a.camera.rig, CameraRig::Orbit { .. }) {
        // (A fixed camera has no player: the file cannot name one then.)
        assert_eq!(a.player.map(|p| &a.objects[p].name), b.player.map(|p| &b.objects[p].name));
    }
    assert_eq!(a.objects.len(), b.objects.len());
    for (oa, ob) in a.objects.iter().zip(&b.objects) {
        let what = &oa.name;
        assert_eq!(oa.name, ob.name);
        assert_eq!((oa.role, oa.transform, oa.halo, oa.light, oa.visible), (ob.role, ob.transform, ob.halo, ob.light, ob.visible), "{what}");
        assert!(mesh_key(a, oa.mesh) == mesh_key(b, ob.mesh), "{what}: mesh {:?} vs {:?}", a.meshes[oa.mesh].source, b.meshes[ob.mesh].source);
        let (ma, mb) = (&a.materials[oa.material], &b.materials[ob.material]);
        assert_eq!(ma.name, mb.name, "{what}");
        match (&ma.kind, &mb.kind) {
            (MaterialKind::Lit { diffuse_map: da, specular_map: sa }, MaterialKind::Lit { diffuse_map: db, specular_map: sb }) => {
                assert_eq!(texture_key(a, *da), texture_key(b, *db), "{what}: diffuse map");
                assert_eq!(texture_key(a, *sa), texture_key(b, *sb), "{what}: specular map");
            }
            (MaterialKind::Unlit { color: ca, texture: ta }, MaterialKind::Unlit { color: cb, texture: tb }) => {
                assert_eq!(ca, cb, "{what}");
                assert_eq!(texture_key(a, *ta), texture_key(b, *tb), "{what}: texture");
            }
            (x, y) => panic!("{what}: material {x:?} vs {y:?}"),
        }
    }
}

/// Writes `s`, parses it back as a file in a temporary folder (so that no relative path can
/// resolve by luck), and returns the parsed scene.
fn round_trip(s: &Scene, name: &str) -> Scene {
    let text = to_toml(s).unwrap_or_else(|e| panic!("{name}: {e}"));
    let dir = std::env::temp_dir().join(format!("verity-scene-write-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, &text).unwrap();
    let back = scene::load(&path).unwrap_or_else(|e| panic!("{name}: {e}\n{text}"));
    let _ = std::fs::remove_dir_all(&dir);
    back
}

#[test]
fn to_toml_round_trips_the_bundled_scenes() {
    for name in ["lighting", "stencil"] {
        let s = bundled(name);
        assert_same_scene(&s, &round_trip(&s, name));
    }
}

#[test]
fn to_toml_round_trips_the_viewers_edits() {
    // Lighting scene: every lighting value changed, a cube for the model, lightmaps off,
    // a camera that is not on any grid.
    let mut s = bundled("lighting");
    let model = s.objects.iter().position(|o| o.name == "model").unwrap();
    s.meshes.push(MeshAsset { name: "cube".into(), mesh: scene::primitives::cube(), report: Default::default(), source: Some(MeshSpec::Cube {}) });
    s.objects[model].mesh = s.meshes.len() - 1;
    for m in &mut s.materials {
        if let MaterialKind::Lit { diffuse_map, specular_map } = &mut m.kind {
            *diffuse_map = None;
            *specular_map = None;
        }
    }
    let l = s.lighting.as_mut().unwrap();
    l.shading = Shading::Gouraud;
    l.blinn = true;
    l.spot = SpotModel::Direct3D;
    l.direct3d = true;
    l.spot_exponent = 12.345678901234567;
    l.spot_opening = 33.3;
    l.global_ambient = [0.1, 0.2, 0.30000000000000004];
    l.material.shininess = 999.0;
    l.material.emission = [0.01, 0.0, 1.0];
    l.lights[1].position = [-1.0 / 3.0, 2.5, 1e-9];
    l.lights[2].orientation = [12.0, -170.5];
    s.camera.rig = CameraRig::Orbit { target: [0.1, -0.2, 0.7], yaw: 123.456, pitch: -88.9, scroll_level: 3 };
    s.size = [640, 357];
    assert_same_scene(&s, &round_trip(&s, "lighting-edited"));

    // First person with a fixed camera on the stencil scene: glass hidden, halos recoloured.
    let mut s = bundled("stencil");
    if let CameraRig::Orbit { scroll_level, .. } = &mut s.camera.rig {
        *scroll_level = 1;
    }
    s.sync_player();
    for o in &mut s.objects {
        if o.role == scene::Role::Glass {
            o.visible = false;
        }
        if let Some(h) = &mut o.halo {
            h.color = [0.25, 0.5, 0.75];
            h.thickness = 0.3;
        }
    }
    let back = round_trip(&s, "stencil-first-person");
    assert_same_scene(&s, &back);
    let player = back.player.unwrap();
    assert!(!back.objects[player].visible, "first person hides the player's model");

    let mut fixed = bundled("stencil");
    fixed.camera.rig = CameraRig::Fixed { position: [1.0, 2.0, 3.0], target: [0.0, 0.5, 0.0] };
    assert_same_scene(&fixed, &round_trip(&fixed, "stencil-fixed"));
}

#[test]
fn to_toml_refuses_meshes_and_textures_built_in_code() {
    let mut s = bundled("lighting");
    s.meshes[0].source = None;
    assert!(matches!(to_toml(&s), Err(WriteError::MeshWithoutSource(_))));
    let mut s = bundled("stencil");
    s.textures[0].source = None;
    assert!(matches!(to_toml(&s), Err(WriteError::TextureWithoutSource(_))));
}

#[test]
fn direct3d_without_spotlights_is_valid_and_kept() {
    // The original's Spotlight and Direct3D boxes are independent: Direct3D checked with
    // spotlights off is a valid scene that renders with spotlights off, and saving keeps the box.
    let path = scene::assets_dir().join("scenes/lighting.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.contains("spotlight = false"), "the bundled lighting scene has spotlights off");
    let text = text.replace("direct3d = false", "direct3d = true");
    assert!(text.contains("direct3d = true"), "the bundled lighting scene has a direct3d line");
    let s = scene::parse(&path, &text).unwrap_or_else(|e| panic!("{e}"));
    let l = s.lighting.as_ref().unwrap();
    assert_eq!(l.spot, SpotModel::Off, "spotlights off: no spot model");
    assert!(l.direct3d && l.direct3d_has_no_effect());
    let back = scene::parse(&path, &to_toml(&s).unwrap()).unwrap();
    assert_same_scene(&s, &back);
    assert!(back.lighting.as_ref().unwrap().direct3d, "the Direct3D box survives a save");
}
