//! The effects record: each bundled scene builds and casts what its effects call for, and
//! nothing else.

use scene::Pass;

use crate::util::bundled;

fn small(name: &str) -> scene::Scene {
    let mut s = bundled(name);
    s.size = [96, 96];
    s
}

#[test]
fn effects_lighting_builds_no_halo_or_glass_geometry_and_casts_no_such_rays() {
    for spot in [scene::SpotModel::Off, scene::SpotModel::OpenGl] {
        let mut scene = small("lighting");
        scene.lighting.as_mut().unwrap().spot = spot;
        let frame = crate::util::render(&scene);
        let st = &frame.stats;
        let effects: Vec<Pass> = st.plan.scenes.iter().map(|s| s.pass).collect();
        assert_eq!(effects, vec![Pass::Opaque], "plan {:?}", st.plan.scenes);
        assert_eq!(st.plan.scenes[0].objects, vec!["model", "red marker", "green marker", "blue marker"]);
        assert_eq!(st.plan.scenes[0].alpha_tested, vec!["model"], "the metal map has holes");
        assert!(st.plan.scenes[0].culled_back_faces > 0);
        let r = &st.rays;
        assert_eq!((r.halo_objects, r.glass, r.halos), (0, 0, 0), "{r:?}");
        assert_eq!(r.primary, 96 * 96);
        // Simulate only what is called for: the original's lightmaps have no mipmaps, so no
        // level of detail is chosen and no derivative ray is cast; with mipmaps they are.
        assert_eq!(r.texture_derivative, 0, "no mipmaps, no derivatives: {r:?}");
        let mut mipmapped = scene.clone();
        for t in &mut mipmapped.textures {
            t.sampler = scene::texture::Sampler::default();
        }
        let d = crate::util::render(&mipmapped).stats.rays.texture_derivative;
        assert!(d > 0, "mipmapped maps are sampled with derivatives: {d}");
        assert!(st.shading.lit_evaluations > 0);
        if spot == scene::SpotModel::Off {
            assert_eq!(st.shading.spot_evaluations, 0, "no spot work with spotlights off");
        } else {
            assert_eq!(st.shading.spot_evaluations, 3 * st.shading.lit_evaluations);
        }
        assert_eq!(st.settings.shading, Some(scene::Shading::Phong));
        assert_eq!(st.settings.spot, Some(spot));
    }
}

#[test]
fn effects_lighting_caches_follow_the_shading_model() {
    for shading in scene::Shading::ALL {
        let mut scene = small("lighting");
        scene.lighting.as_mut().unwrap().shading = shading;
        let st = crate::util::render(&scene).stats;
        let s = &st.shading;
        let mesh = &scene.meshes[scene.objects[0].mesh].mesh;
        match shading {
            scene::Shading::Phong => assert!(s.lit_evaluations > 0 && s.gouraud_vertices == 0 && s.flat_faces == 0, "{s:?}"),
            scene::Shading::Gouraud => {
                assert_eq!((s.lit_evaluations, s.gouraud_vertices, s.flat_faces), (0, mesh.positions.len() as u64, 0), "{s:?}")
            }
            scene::Shading::Flat => assert_eq!((s.lit_evaluations, s.gouraud_vertices, s.flat_faces), (0, 0, mesh.indices.len() as u64), "{s:?}"),
        }
    }
}

#[test]
fn effects_stencil_builds_halo_glass_and_inflated_scenes_and_no_lighting_work() {
    let scene = small("stencil");
    let st = crate::util::render(&scene).stats;
    let count = |e| st.plan.scenes_for(e).count();
    assert_eq!((count(Pass::Opaque), count(Pass::HaloObjects), count(Pass::Glass), count(Pass::Halos)), (1, 3, 1, 3), "{:?}", st.plan.scenes);
    let opaque = st.plan.scenes_for(Pass::Opaque).next().unwrap();
    let effects = scene::Effects::of(&scene);
    let names = |v: &[usize]| v.iter().map(|&i| scene.objects[i].name.clone()).collect::<Vec<_>>();
    assert_eq!(opaque.objects, names(&effects.opaque), "pass-1 objects in file order");
    assert_eq!(names(&effects.opaque).len(), 3, "ground, rock, player (the sky is a pass of its own)");
    assert!(opaque.alpha_tested.is_empty(), "no stencil texture has alpha below 0.3: {:?}", opaque.alpha_tested);
    let glass = st.plan.scenes_for(Pass::Glass).next().unwrap();
    assert_eq!((glass.triangles, glass.culled_back_faces), (2, 0), "glass is two-sided");
    let monkey = scene.meshes[scene.objects[effects.halos[0].object].mesh].mesh.indices.len();
    for s in st.plan.scenes_for(Pass::Halos) {
        assert_eq!(s.triangles + s.culled_back_faces, monkey, "{s:?}");
    }
    let r = &st.rays;
    assert_eq!(r.primary, 96 * 96);
    assert!(r.halo_objects > 0 && r.glass > 0 && r.halos > 0, "{r:?}");
    assert_eq!(r.marker_recast, 0);
    let s = &st.shading;
    assert_eq!((s.lit_evaluations, s.gouraud_vertices, s.flat_faces, s.spot_evaluations), (0, 0, 0, 0), "no lighting work: {s:?}");
    assert_eq!((st.settings.shading, st.settings.spot, st.settings.blinn), (None, None, None));
    assert!(st.plan.effects.lighting.is_none());
}

#[test]
fn effects_stats_serialize_to_json() {
    let st = crate::util::render(&small("stencil")).stats;
    let json = serde_json::to_value(&st).unwrap();
    for key in ["plan", "settings", "rays", "shading", "seconds"] {
        assert!(json.get(key).is_some(), "stats JSON lacks {key}: {json}");
    }
    assert_eq!(json["settings"]["precision"], "f64");
    assert_eq!(json["plan"]["scenes"][1]["pass"], "halo_objects");
}
