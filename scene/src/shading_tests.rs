//! Tests of the shading math: every defined value of the frame contract, analytic values, and
//! property tests showing results stay finite and within their bounds.

use super::*;
use proptest::prelude::*;

type V = V3<f64>;

fn v(x: f64, y: f64, z: f64) -> V {
    V::new(x, y, z)
}

#[test]
fn safe_normalize_zero_is_zero() {
    assert_eq!(safe_normalize(V::ZERO), V::ZERO);
    assert_eq!(safe_normalize(v(1e-16, 0.0, 0.0)), V::ZERO, "below the 1e-30 squared-length floor");
    assert_eq!(safe_normalize(v(f64::NAN, 0.0, 0.0)), V::ZERO);
    assert_eq!(safe_normalize(v(f64::INFINITY, 0.0, 0.0)), V::ZERO);
    let n = safe_normalize(v(1e-14, 0.0, 0.0));
    assert!((n.x - 1.0).abs() < 1e-12, "just above the floor normalizes: {n:?}");
    let f = safe_normalize(V3::<f32>::new(3.0, 4.0, 0.0));
    assert_eq!((f.x, f.y), (0.6, 0.8));
}

#[test]
fn safe_pow_defined_values() {
    assert_eq!(safe_pow(0.0f64, 0.0), 1.0, "pow(0, 0) = 1");
    assert_eq!(safe_pow(0.0f64, 5.0), 0.0);
    assert_eq!(safe_pow(-0.5f64, 2.0), -0.25, "negative base: odd extension");
    assert_eq!(safe_pow(0.5f64, 1.0), 0.5);
    assert_eq!(safe_pow(-3.0f32, 0.0), 1.0);
}

#[test]
fn spot_smoothstep_equal_and_reversed_edges_are_a_step() {
    assert_eq!(spot_smoothstep(0.5f64, 0.5, 0.5001), 1.0);
    assert_eq!(spot_smoothstep(0.5f64, 0.5, 0.5), 0.0, "equal edges: the strict step, 0 at the edge");
    assert_eq!(spot_smoothstep(0.5f64, 0.5, 0.4999), 0.0);
    assert_eq!(spot_smoothstep(0.2f64, -0.1, 0.0), 1.0, "reversed: step at e1");
    assert_eq!(spot_smoothstep(0.2f64, -0.1, -0.1), 0.0);
    assert_eq!(spot_smoothstep(0.2f64, -0.1, -0.2), 0.0);
    assert_eq!(spot_smoothstep(0.0f64, 1.0, 0.5), 0.5);
    assert_eq!(spot_smoothstep(0.0f64, 1.0, 2.0), 1.0);
    assert_eq!(spot_smoothstep(0.0f64, 1.0, -2.0), 0.0);
}

#[test]
fn phong_specular_peaks_on_mirror_direction() {
    let n = v(0.0, 0.0, 1.0);
    let l = safe_normalize(v(1.0, 0.0, 1.0));
    let o = safe_normalize(v(-1.0, 0.0, 1.0));
    assert!((phong_specular(n, l, o, 100.0) - 1.0).abs() < 1e-12);
    // 10° off the mirror direction: cos(10°)^s.
    let o2 = v(-(55f64.to_radians().cos()), 0.0, 55f64.to_radians().sin());
    let expect = (10f64.to_radians()).cos().powf(20.0);
    assert!((phong_specular(n, l, o2, 20.0) - expect).abs() < 1e-12);
}

#[test]
fn blinn_specular_uses_half_vector() {
    let n = v(0.0, 0.0, 1.0);
    let l = safe_normalize(v(1.0, 0.0, 1.0));
    let o = v(0.0, 0.0, 1.0);
    let h = safe_normalize(l + o);
    let expect = h.z.powf(8.0);
    assert!((blinn_specular(n, l, o, 8.0) - expect).abs() < 1e-12);
    // Blinn's lobe is wider than Phong's at the same exponent.
    assert!(blinn_specular(n, l, o, 8.0) > phong_specular(n, l, o, 8.0));
}

#[test]
fn specular_is_zero_when_light_is_behind() {
    let n = v(0.0, 0.0, 1.0);
    let l = v(0.0, 0.0, -1.0);
    let o = v(0.0, 0.0, 1.0);
    assert_eq!(phong_specular(n, l, o, 0.0), 0.0, "no highlight from behind, even with shininess 0");
    assert_eq!(blinn_specular(n, l, o, 0.0), 0.0);
    // Grazing light: N·L = 0 exactly counts as behind.
    assert_eq!(phong_specular(n, v(1.0, 0.0, 0.0), o, 1.0), 0.0);
}

#[test]
fn specular_shininess_zero_is_one_in_front() {
    let n = v(0.0, 0.0, 1.0);
    let l = safe_normalize(v(1.0, 0.0, 0.2));
    let o = safe_normalize(v(1.0, 0.0, 0.1)); // reflection points away from O: base 0
    assert_eq!(phong_specular(n, l, o, 0.0), 1.0, "pow(0, 0) = 1");
}

#[test]
fn specular_of_nearly_parallel_unit_vectors_stays_at_most_one() {
    // Two inputs that CI's property run found: unit vectors whose cosine rounds a few ulps past 1,
    // which a shininess of 388 or 1000 carried to 1.0000000000009 and 1.0000000000002.
    let cases = [
        (v(-1.0, 0.0, 2.75e-7), v(-5.17e-7, 0.0, -1.0), v(0.0, 0.0, 1.0), 388.48),
        (v(0.0, 1.0, 1e-300), v(-0.9999999999995577, 9.999999999995577e-301, -9.407098587992689e-7), v(0.999999999999551, 0.0, 9.475902136313722e-7), 1000.0),
    ];
    for (n, l, o, s) in cases {
        let (n, l, o) = (safe_normalize(n), safe_normalize(l), safe_normalize(o));
        for x in [phong_specular(n, l, o, s), blinn_specular(n, l, o, s)] {
            assert!((0.0..=1.0).contains(&x), "{x} for n {n:?}, l {l:?}, o {o:?}, s {s}");
        }
    }
    // The mirror direction still peaks at 1 (up to the rounding of √2), the clamp taking nothing
    // from a true highlight.
    let n = v(0.0, 0.0, 1.0);
    let l = safe_normalize(v(1.0, 0.0, 1.0));
    let peak = phong_specular(n, l, safe_normalize(v(-1.0, 0.0, 1.0)), 1000.0);
    assert!((1.0 - 1e-9..=1.0).contains(&peak), "{peak}");
}

#[test]
fn spot_factors_at_their_edges() {
    let cd = spot_cos_cutoff(20.0f64);
    assert_eq!(spot_factor_opengl(cd, cd, 1.0), 0.0, "exactly on the cone's edge is outside");
    assert_eq!(spot_factor_opengl(cd - 1e-9, cd, 1.0), 0.0);
    let inside = 0.99f64;
    assert!((spot_factor_opengl(inside, cd, 3.0) - 0.99f64.powf(3.0)).abs() < 1e-15);
    // Direct3D: 1 at and inside the inner edge, 0 at and past the outer one, a ramp between.
    assert_eq!(spot_factor_direct3d(cd, cd, 1.0), 1.0, "the inner edge is inside");
    assert_eq!(spot_factor_direct3d(inside, cd, 3.0), 1.0);
    let outer = spot_direct3d_outer(cd, 1.0);
    assert!(outer < cd);
    assert_eq!(spot_factor_direct3d(outer, cd, 1.0), 0.0, "the outer edge is outside");
    assert_eq!(spot_factor_direct3d(outer - 1e-9, cd, 1.0), 0.0);
    let mid = spot_factor_direct3d(0.5 * (outer + cd), cd, 1.0);
    assert!((mid - 0.5).abs() < 1e-12, "smoothstep is 1/2 half-way: {mid}");
}

#[test]
fn spot_opening_zero_is_dark_and_180_is_open() {
    let c0 = spot_cos_cutoff(0.0f64);
    assert_eq!(spot_factor_opengl(1.0, c0, 1.0), 0.0);
    assert_eq!(spot_factor_direct3d(1.0, c0, 1.0), 0.0, "equal edges at 1: the strict step, dark even on the axis");
    let c180 = spot_cos_cutoff(180.0f64);
    assert_eq!(spot_factor_direct3d(-0.999, c180, 1.0), 1.0, "equal edges at -1: a step, open almost everywhere");
    assert_eq!(spot_factor_direct3d(-1.0, c180, 1.0), 0.0, "… but the exact opposite direction");
    assert_eq!(spot_factor_opengl(-0.5, c180, 1.0), 0.0, "OpenGL clamps a negative cos γ before the power");
    assert_eq!(spot_factor_opengl(-0.5, c180, 0.0), 1.0, "… and pow(0, 0) = 1");
}

#[test]
fn spot_direct3d_past_ninety_negative_base_is_defined() {
    for opening in [90.0, 90.0001, 91.0, 120.0, 179.0] {
        let cd = spot_cos_cutoff(opening);
        for c in [0.0, 1.0, 500.0] {
            for cg in [-1.0, cd - 1e-3, cd + 1e-3, 0.0, 0.5, 1.0] {
                let s = spot_factor_direct3d(cg, cd, c);
                assert!(s.is_finite() && (0.0..=1.0).contains(&s), "opening {opening} c {c} cosγ {cg}: {s}");
                let expect = if cg > cd { 1.0 } else { 0.0 };
                assert_eq!(s, expect, "from 90° on the edges meet or reverse: a hard cone (opening {opening}, cosγ {cg})");
            }
        }
    }
}

fn one_light(position: V, axis: V) -> ShadingLight<f64> {
    ShadingLight { ambient: v(0.1, 0.0, 0.0), diffuse: v(1.0, 0.2, 0.2), specular: v(0.5, 0.1, 0.1), position, spot_axis: axis }
}

fn mat() -> ShadingMaterial<f64> {
    ShadingMaterial { emission: v(0.01, 0.02, 0.03), ambient: V::splat(0.8), diffuse: V::splat(0.8), specular: V::splat(1.0), shininess: 100.0 }
}

fn settings(spot: SpotModel) -> ShadingSettings<f64> {
    ShadingSettings { global_ambient: V::splat(0.2), blinn: false, spot, spot_exponent: 1.0, cos_cutoff: spot_cos_cutoff(20.0), d3d_exponent: D3D_STATEMENT }
}

#[test]
fn light_components_match_closed_form() {
    let p = v(0.0, 0.0, -5.0);
    let n = v(0.0, 0.0, 1.0);
    let light = one_light(v(3.0, 0.0, -1.0), v(1.0, 0.0, 0.0));
    let c = light_components(p, n, &mat(), &[light], &settings(SpotModel::Off));
    let l = safe_normalize(light.position - p);
    let ndl = l.z;
    assert_eq!(c.emission, mat().emission);
    assert!((c.ambient.x - (0.8 * 0.2 + 0.8 * 0.1)).abs() < 1e-15 && (c.ambient.y - 0.16).abs() < 1e-15);
    assert!((c.diffuse.x - 0.8 * ndl).abs() < 1e-15 && (c.diffuse.y - 0.8 * 0.2 * ndl).abs() < 1e-15);
    let o = safe_normalize(-p);
    let spec = reflect(-l, n).dot(o).max(0.0).powf(100.0);
    assert!((c.specular.x - 0.5 * spec).abs() < 1e-15);
}

#[test]
fn light_components_spot_scales_whole_light() {
    let p = v(0.0, 0.0, -5.0);
    let n = v(0.0, 0.0, 1.0);
    // Spot axis pointing away from the point: the point is outside the cone.
    let light = one_light(v(0.0, 0.0, -1.0), v(0.0, 0.0, -1.0));
    for model in [SpotModel::OpenGl, SpotModel::Direct3D] {
        let c = light_components(p, n, &mat(), &[light], &settings(model));
        assert_eq!(c.diffuse, V::ZERO, "{model:?}");
        assert_eq!(c.specular, V::ZERO);
        assert!((c.ambient.x - 0.16).abs() < 1e-15, "the light's own ambient term is cut too: {:?}", c.ambient);
    }
}

#[test]
fn light_at_surface_point_contributes_only_global_terms() {
    let p = v(1.0, 2.0, -3.0);
    let light = one_light(p, v(0.0, 1.0, 0.0));
    let c = light_components(p, v(0.0, 1.0, 0.0), &mat(), &[light], &settings(SpotModel::Off));
    assert_eq!(c.diffuse, V::ZERO);
    assert_eq!(c.specular, V::ZERO);
    assert!(c.ambient.is_finite());
    // 1e-7 away the equation is well defined again and finite.
    let near = one_light(p + v(0.0, 1e-7, 0.0), v(0.0, 1.0, 0.0));
    let c = light_components(p, v(0.0, 1.0, 0.0), &mat(), &[near], &settings(SpotModel::Off));
    assert!((c.diffuse.x - 0.8).abs() < 1e-9, "{:?}", c.diffuse);
}

#[test]
fn degenerate_face_has_zero_normal() {
    let (centroid, n) = flat_face_inputs([v(0.0, 0.0, 0.0), v(1.0, 1.0, 1.0), v(2.0, 2.0, 2.0)]);
    assert_eq!(n, V::ZERO);
    assert_eq!(centroid, v(1.0, 1.0, 1.0));
    let c = light_components(centroid, n, &mat(), &[one_light(v(0.0, 5.0, 0.0), V::ZERO)], &settings(SpotModel::Off));
    assert_eq!((c.diffuse, c.specular), (V::ZERO, V::ZERO));
}

#[test]
fn flat_face_normal_is_counter_clockwise() {
    let (_, n) = flat_face_inputs([v(0.0, 0.0, 0.0), v(1.0, 0.0, 0.0), v(0.0, 1.0, 0.0)]);
    assert_eq!(n, v(0.0, 0.0, 1.0));
}

#[test]
fn combine_applies_maps_to_their_terms_only() {
    let c = Components { emission: V::splat(0.1), ambient: V::splat(0.2), diffuse: V::splat(0.3), specular: V::splat(0.4) };
    let out = combine_components(&c, v(0.5, 1.0, 0.0), 0.25);
    assert!((out.x - (0.1 + 0.5 * 0.5 + 0.1)).abs() < 1e-15);
    assert!((out.y - (0.1 + 0.5 + 0.1)).abs() < 1e-15);
    assert!((out.z - (0.1 + 0.1)).abs() < 1e-15);
}

#[test]
fn gouraud_blend_is_barycentric() {
    let a = Components { emission: V::splat(1.0), ..Default::default() };
    let b = Components { ambient: V::splat(1.0), ..Default::default() };
    let c = Components { specular: V::splat(1.0), ..Default::default() };
    let m = Components::blend([&a, &b, &c], [0.2, 0.3, 0.5]);
    assert_eq!((m.emission.x, m.ambient.x, m.specular.x, m.diffuse.x), (0.2, 0.3, 0.5, 0.0));
}

#[test]
fn f32_and_f64_agree_on_ordinary_inputs() {
    // Both lights inside their cones (the spot axis a few degrees off the direction to the
    // point, within the 20° opening) and near the mirror direction of the eye, so every term
    // (ambient, diffuse, a real highlight, the spot factor) is compared, in every spot model and
    // with both highlight models.
    let p = v(0.3, -0.2, -4.0);
    let n = safe_normalize(v(0.1, 0.9, 0.3));
    let o = safe_normalize(-p);
    let mirror = n.scale(2.0 * n.dot(o)) - o;
    let off = |d: V, by: V| safe_normalize(d + by);
    let l1 = off(mirror, v(0.02, 0.0, 0.01));
    let l2 = off(mirror, v(-0.03, 0.01, 0.02));
    let lights = [
        one_light(p + l1.scale(3.0), off(l1, v(0.0, 0.05, 0.05))),
        one_light(p + l2.scale(5.0), off(l2, v(0.06, 0.0, -0.04))),
    ];
    let to32 = |x: V| V3::<f32>::from_f64(x.to_f64());
    let m = mat();
    let m32 = ShadingMaterial { emission: to32(m.emission), ambient: to32(m.ambient), diffuse: to32(m.diffuse), specular: to32(m.specular), shininess: 100.0f32 };
    let l32: Vec<_> = lights
        .iter()
        .map(|l| ShadingLight { ambient: to32(l.ambient), diffuse: to32(l.diffuse), specular: to32(l.specular), position: to32(l.position), spot_axis: to32(l.spot_axis) })
        .collect();
    for spot in [SpotModel::Off, SpotModel::OpenGl, SpotModel::Direct3D] {
        for blinn in [false, true] {
            let s64 = ShadingSettings { blinn, ..settings(spot) };
            let s32 = ShadingSettings { global_ambient: V3::splat(0.2f32), blinn, spot, spot_exponent: 1.0f32, cos_cutoff: spot_cos_cutoff(20.0f32), d3d_exponent: D3D_STATEMENT };
            for light in &lights {
                let l = safe_normalize(light.position - p);
                assert!(spot_factor(l, light, &s64) > 0.9, "{spot:?}: the light is inside its cone");
            }
            let c64 = light_components(p, n, &m, &lights, &s64);
            let c32 = light_components(to32(p), to32(n), &m32, &l32, &s32);
            // A real highlight and real diffuse light from both lights (one light gives at most
            // 0.5 specular and 0.8 diffuse in red).
            assert!(c64.specular.x > 0.6 && c64.diffuse.x > 0.5, "{spot:?} blinn {blinn}: {c64:?}");
            for (a, b) in [(c64.emission, c32.emission), (c64.ambient, c32.ambient), (c64.diffuse, c32.diffuse), (c64.specular, c32.specular)] {
                for (x, y) in a.to_f64().iter().zip(b.to_f64()) {
                    assert!((x - y).abs() < 1e-5 * x.abs().max(1.0), "{spot:?} blinn {blinn}: f64 {x} vs f32 {y}");
                }
            }
        }
    }
}

// ---- property tests ------------------------------------------------------------------------

fn wide() -> impl Strategy<Value = f64> {
    prop_oneof![
        -1e6f64..1e6,
        -1.0f64..1.0,
        -1e-6f64..1e-6,
        Just(0.0),
        Just(-0.0),
        Just(1.0),
        Just(-1.0),
        Just(1e-300),
        Just(1e30),
    ]
}

fn vec3() -> impl Strategy<Value = V> {
    (wide(), wide(), wide()).prop_map(|(x, y, z)| v(x, y, z))
}

fn unit() -> impl Strategy<Value = V> {
    vec3().prop_map(safe_normalize)
}

fn color() -> impl Strategy<Value = V> {
    (0.0f64..=1.0, 0.0f64..=1.0, 0.0f64..=1.0).prop_map(|(x, y, z)| v(x, y, z))
}

fn spot_model() -> impl Strategy<Value = SpotModel> {
    prop_oneof![Just(SpotModel::Off), Just(SpotModel::OpenGl), Just(SpotModel::Direct3D)]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, ..ProptestConfig::default() })]

    #[test]
    fn prop_safe_normalize_is_unit_or_zero(x in vec3()) {
        let n = safe_normalize(x);
        let l = n.dot(n);
        prop_assert!(n == V::ZERO || (l - 1.0).abs() < 1e-12, "{x:?} -> {n:?}");
    }

    #[test]
    fn prop_specular_within_unit_interval(n in unit(), l in unit(), o in unit(), s in prop_oneof![0.0f64..1000.0, Just(0.0), Just(1000.0)]) {
        for x in [phong_specular(n, l, o, s), blinn_specular(n, l, o, s)] {
            prop_assert!(x.is_finite() && (0.0..=1.0).contains(&x), "{x}");
        }
    }

    #[test]
    fn prop_spot_factors_within_unit_interval(cg in -1.0f64..=1.0, opening in 0.0f64..=360.0, c in prop_oneof![0.0f64..=500.0, Just(0.0), Just(500.0)]) {
        let cd = spot_cos_cutoff(opening);
        for x in [spot_factor_opengl(cg, cd, c), spot_factor_direct3d(cg, cd, c)] {
            prop_assert!(x.is_finite() && (0.0..=1.0).contains(&x), "{x}");
        }
        let x32 = spot_factor_direct3d(cg as f32, spot_cos_cutoff(opening as f32), c as f32);
        prop_assert!(x32.is_finite() && (0.0..=1.0).contains(&x32));
    }

    #[test]
    fn prop_light_components_finite_and_bounded(
        p in vec3(), n in vec3(), lp in vec3(), axis in unit(),
        amb in color(), dif in color(), spe in color(),
        shininess in prop_oneof![0.0f64..=1000.0, Just(0.0)],
        spot in spot_model(), exponent in 0.0f64..=500.0, opening in 0.0f64..=360.0, blinn in any::<bool>(),
    ) {
        let m = ShadingMaterial { emission: amb, ambient: dif, diffuse: spe, specular: amb, shininess };
        let light = ShadingLight { ambient: amb, diffuse: dif, specular: spe, position: lp, spot_axis: axis };
        let s = ShadingSettings { global_ambient: amb, blinn, spot, spot_exponent: exponent, cos_cutoff: spot_cos_cutoff(opening), d3d_exponent: D3D_STATEMENT };
        let c = light_components(p, n, &m, &[light, light, light], &s);
        for (term, bound) in [(c.emission, 1.0), (c.ambient, 4.0), (c.diffuse, 3.0), (c.specular, 3.0)] {
            prop_assert!(term.is_finite());
            for x in term.to_f64() {
                prop_assert!((0.0..=bound + 1e-12).contains(&x), "{term:?} over {bound}");
            }
        }
        let out = combine_components(&c, dif, 0.5);
        prop_assert!(out.is_finite());
        // The same inputs in f32: finite too.
        let to32 = |x: V| V3::<f32>::from_f64(x.to_f64());
        let m32 = ShadingMaterial { emission: to32(m.emission), ambient: to32(m.ambient), diffuse: to32(m.diffuse), specular: to32(m.specular), shininess: shininess as f32 };
        let l32 = ShadingLight { ambient: to32(amb), diffuse: to32(dif), specular: to32(spe), position: to32(lp), spot_axis: to32(axis) };
        let s32 = ShadingSettings { global_ambient: to32(amb), blinn, spot, spot_exponent: exponent as f32, cos_cutoff: spot_cos_cutoff(opening as f32), d3d_exponent: D3D_STATEMENT };
        let c32 = light_components(to32(p), to32(n), &m32, &[l32, l32, l32], &s32);
        prop_assert!(c32.ambient.is_finite() && c32.diffuse.is_finite() && c32.specular.is_finite());
    }

    #[test]
    fn prop_flat_face_inputs_finite(a in vec3(), b in vec3(), c in vec3()) {
        let (centroid, n) = flat_face_inputs([a, b, c]);
        prop_assert!(centroid.is_finite() && n.is_finite());
    }
}

#[test]
fn spot_direct3d_outer_edge_rounding_onto_the_inner_one_is_the_hard_cone() {
    // In f32, cos(0.005°) rounds to exactly 1, so cos δ^(1.01 + c/2) = 1 = cos δ: equal edges.
    let cd = spot_cos_cutoff(0.005f32);
    assert_eq!(cd, 1.0f32);
    assert_eq!(spot_direct3d_outer(cd, 0.0), cd, "the outer edge rounds onto the inner one");
    for cg in [1.0f32, 0.9999999, 0.5, -1.0] {
        assert_eq!(spot_factor_direct3d(cg, cd, 0.0), 0.0, "strict step at 1: dark, as OpenGL (cos γ {cg})");
    }
    // In f64 the same opening keeps two edges 3.8e-11 apart: a (very thin) band, no step.
    let cd64 = spot_cos_cutoff(0.005f64);
    let outer64 = spot_direct3d_outer(cd64, 0.0);
    assert!(outer64 < cd64 && cd64 < 1.0);
    assert_eq!(spot_factor_direct3d(1.0, cd64, 0.0), 1.0);
    let mid = spot_factor_direct3d(0.5 * (outer64 + cd64), cd64, 0.0);
    assert!((mid - 0.5).abs() < 1e-3, "half-way in the f64 band: {mid}");
    // c = 500 in f32 flushes the outer cosine of a 60° cone (0.5^251) to 0: a band to 90°.
    let c60 = spot_cos_cutoff(60.0f32);
    assert_eq!(spot_direct3d_outer(c60, 500.0), 0.0);
    assert!(spot_factor_direct3d(0.25f32, c60, 500.0) > 0.0 && spot_factor_direct3d(0.0f32, c60, 500.0) == 0.0);
}
