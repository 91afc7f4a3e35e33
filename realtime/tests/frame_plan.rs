//! The frame plan of each bundled scene: what runs, in which order, with which state; and that
//! the plan a capture returns is the frame that ran.

use realtime::plan::{Blend, Compare, Cull, DrawRole, FramePlan, StencilOp};
use realtime::{ShaderKind, COLOR_FORMAT};
use scene::shading::SpotModel;
use scene::{Pass, Shading};

use crate::util::{bundled, object, renderer};

fn names(plan: &FramePlan, pass: Pass) -> Vec<String> {
    plan.pass(pass).map(|p| p.draws.iter().map(|d| d.object_name.clone()).collect()).unwrap_or_default()
}

#[test]
fn frame_plan_of_the_stencil_scene() {
    let scene = bundled("stencil");
    let plan = renderer().plan(&scene, COLOR_FORMAT, false);
    assert!(plan.lighting.is_none() && plan.compute.is_none(), "no lighting, no compute pass: {plan}");
    assert!(plan.stencil && plan.blending && plan.samples_textures && plan.render_passes == 1);
    assert_eq!(plan.depth_format, format!("{:?}", renderer().stencil_format()));
    let steps: Vec<_> = plan.passes.iter().map(|p| (p.pass.step(), p.pass.name())).collect();
    assert_eq!(steps, [(1, "opaque"), (2, "halo objects"), (3, "glass"), (4, "halos")]);
    assert_eq!(names(&plan, Pass::Opaque), ["ground", "rock", "player"]);
    // The sky after the halo objects, before the glass (the original's order in this scene).
    let sky = plan.sky.as_ref().expect("the stencil scene draws the sky");
    assert_eq!((sky.after, sky.before), (Pass::HaloObjects, 2), "{plan}");
    assert_eq!(names(&plan, Pass::HaloObjects), ["ally", "enemy in view", "enemy partly hidden"]);
    assert_eq!(names(&plan, Pass::Glass), ["glass wall"]);
    assert_eq!(names(&plan, Pass::Halos), ["ally", "enemy in view", "enemy partly hidden"]);
    for d in plan.draws() {
        assert!(!matches!(d.shader, ShaderKind::Lit { .. }), "{}: nothing is lit", d.label);
        assert!(d.constants.iter().all(|c| c.name != "USE_BLINN" && c.name != "SPOT_MODEL"), "{}: no lighting constants", d.label);
        let s = d.state;
        match d.key.role {
            DrawRole::Opaque => {
                assert_eq!((s.depth_compare, s.depth_write, s.cull, s.blend, s.stencil), (Compare::Less, true, Cull::Back, None, None), "{}", d.label);
            }
            DrawRole::HaloObject { bit, ally } => {
                let st = s.stencil.expect("halo objects mark the stencil");
                assert_eq!((s.depth_compare, s.depth_write, s.cull, s.blend), (Compare::Less, true, Cull::Back, None), "{}", d.label);
                assert_eq!((st.compare, st.reference, st.write_mask, st.pass_op), (Compare::Always, 0xFF, 1 << bit, StencilOp::Replace), "{}", d.label);
                assert_eq!(st.depth_fail_op, if ally { StencilOp::Replace } else { StencilOp::Keep }, "{}", d.label);
                assert_eq!(ally, d.object_name == "ally");
            }
            DrawRole::Glass => {
                assert_eq!((s.depth_compare, s.depth_write, s.cull, s.blend, s.stencil), (Compare::Less, false, Cull::None, Some(Blend::AlphaOver), None), "{}", d.label);
                assert_eq!(d.constants.iter().find(|c| c.name == "GLASS").map(|c| c.value), Some(1.0));
                assert_eq!(d.textures, ["glass.png"]);
            }
            DrawRole::Halo { bit, ally } => {
                let st = s.stencil.expect("halos test the stencil");
                assert_eq!(d.shader, ShaderKind::Halo);
                assert_eq!((s.depth_write, s.cull, s.blend), (false, Cull::Back, None), "{}", d.label);
                assert_eq!(s.depth_compare, if ally { Compare::Always } else { Compare::Less }, "{}", d.label);
                assert_eq!((st.compare, st.reference, st.read_mask, st.write_mask), (Compare::Equal, 0, 1 << bit, 0), "{}", d.label);
                assert!(d.textures.is_empty());
            }
            DrawRole::LightMarker => panic!("no light markers in the stencil scene"),
        }
    }
    let halo = plan.pass(Pass::Halos).unwrap().draws.iter().find(|d| d.object_name == "enemy in view").unwrap();
    assert_eq!(halo.label, format!("halo: enemy in view (object {}, bit 1)", object(&scene, "enemy in view")));
    assert_eq!(halo.pipeline, "halo: enemy (bit 1): inflated mesh, flat colour");
}

#[test]
fn frame_plan_of_the_lighting_scene_in_every_mode() {
    let mut labels = std::collections::HashSet::new();
    for shading in Shading::ALL {
        for blinn in [false, true] {
            for spot in [SpotModel::Off, SpotModel::OpenGl, SpotModel::Direct3D] {
                let mut scene = bundled("lighting");
                scene::Overrides { shading: Some(shading), blinn: Some(blinn), spot: Some(spot), ..Default::default() }.apply(&mut scene).unwrap();
                let plan = renderer().plan(&scene, COLOR_FORMAT, false);
                let mode = format!("{} blinn {blinn} spot {spot:?}", shading.name());
                assert!(!plan.stencil && !plan.blending, "{mode}: no stencil, no blending");
                assert_eq!(plan.depth_format, "Depth32Float", "{mode}: a depth format without stencil");
                assert!(plan.draws().all(|d| d.state.stencil.is_none() && d.state.blend.is_none()), "{mode}");
                let steps: Vec<_> = plan.passes.iter().map(|p| p.pass).collect();
                assert_eq!(steps, [Pass::Opaque, Pass::LightMarkers], "{mode}");
                assert_eq!(names(&plan, Pass::LightMarkers), ["red marker", "green marker", "blue marker"]);
                let model = &plan.pass(Pass::Opaque).unwrap().draws[0];
                assert_eq!(model.object_name, "model");
                let ShaderKind::Lit { shading: s, blinn: b, spot: sp, maps } = model.shader else { panic!("{mode}: the model is lit") };
                assert_eq!((s, b, sp, maps.diffuse, maps.specular), (shading, blinn, spot, true, true), "{mode}");
                let entries = match shading {
                    Shading::Flat => ("vs_flat", "fs_flat"),
                    Shading::Gouraud => ("vs_gouraud", "fs_gouraud"),
                    Shading::Phong => ("vs_phong", "fs_phong"),
                };
                assert_eq!((model.vertex_entry, model.fragment_entry), entries, "{mode}");
                let spot_value = match spot {
                    SpotModel::Off => 0.0,
                    SpotModel::OpenGl => 1.0,
                    SpotModel::Direct3D => 2.0,
                };
                let expect = [("USE_BLINN", blinn as u32 as f64), ("SPOT_MODEL", spot_value)];
                let constants = |c: &[realtime::plan::Constant]| c.iter().map(|c| (c.name, c.value)).collect::<Vec<_>>();
                match (&plan.compute, shading) {
                    (Some(c), Shading::Flat) => {
                        assert_eq!(constants(&c.constants), expect, "{mode}: the compute pass is specialised");
                        assert!(model.constants.is_empty(), "{mode}: Flat's draw reads per-face results only");
                        assert_eq!(c.dispatches.len(), 1);
                        assert_eq!((c.dispatches[0].object_name.as_str(), c.dispatches[0].faces, c.dispatches[0].workgroups), ("model", 960, 15));
                    }
                    (None, Shading::Gouraud | Shading::Phong) => assert_eq!(constants(&model.constants), expect, "{mode}"),
                    (c, _) => panic!("{mode}: compute pass {c:?}"),
                }
                assert_eq!(model.textures, ["diffuse map metal_diffuse.png", "specular map metal_specular.png"]);
                for m in &plan.pass(Pass::LightMarkers).unwrap().draws {
                    assert_eq!(m.shader, ShaderKind::Unlit { textured: false, glass: false });
                    assert!(m.textures.is_empty());
                }
                labels.insert(model.pipeline.clone());
            }
        }
    }
    assert_eq!(labels.len(), 18, "one pipeline per lighting mode: {labels:?}");
}

#[test]
fn frame_plan_without_halos_has_no_stencil_work() {
    let mut scene = bundled("stencil");
    for name in ["ally", "enemy in view", "enemy partly hidden"] {
        let i = object(&scene, name);
        scene.objects[i].visible = false;
    }
    scene.size = [64, 64];
    let frame = renderer().capture(&scene, &realtime::CaptureOptions::default()).unwrap();
    let plan = &frame.plan;
    assert_eq!(plan.depth_format, "Depth32Float");
    assert!(!plan.stencil && plan.draws().all(|d| d.state.stencil.is_none()));
    assert!(plan.pass(Pass::Halos).is_none() && plan.pass(Pass::HaloObjects).is_none());
}

#[test]
fn frame_plan_follows_visibility_and_renumbers_bits() {
    let mut scene = bundled("stencil");
    let i = object(&scene, "ally");
    scene.objects[i].visible = false;
    let plan = renderer().plan(&scene, COLOR_FORMAT, false);
    let bits: Vec<_> = plan.pass(Pass::Halos).unwrap().draws.iter().map(|d| (d.object_name.as_str(), d.state.stencil.unwrap().read_mask)).collect();
    assert_eq!(bits, [("enemy in view", 1), ("enemy partly hidden", 2)]);
}

#[test]
fn frame_plan_returned_by_capture_is_the_one_that_ran() {
    let mut scene = bundled("lighting");
    scene::Overrides { shading: Some(Shading::Flat), size: Some([64, 64]), ..Default::default() }.apply(&mut scene).unwrap();
    let frame = renderer().capture(&scene, &realtime::CaptureOptions { hdr: false, masks: true, msaa: 1, ..Default::default() }).unwrap();
    assert_eq!(frame.plan, renderer().plan(&scene, COLOR_FORMAT, true));
    let json = serde_json::to_value(&frame.plan).unwrap();
    assert_eq!(json["compute"]["dispatches"][0]["faces"], 960);
    assert_eq!(json["passes"][0]["draws"][0]["shader"]["shading"], "flat");
    assert_eq!(json["depth_format"], "Depth32Float");
}
