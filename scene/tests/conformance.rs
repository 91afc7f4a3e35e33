//! Conformance with the assignment statement (INF2705 TP3, annex B), independent of the
//! frame contract's own code.
//!
//! Two renderers built from one contract agree on its mistakes, so these tests never call the
//! project's shading functions to get an expected value: each expectation is written out here
//! from the annex's formulas, in plain f64 arithmetic, at chosen angles.
//!
//! - B.1: Phong `reflect(−L, N)·O`, Blinn `normalize(L + O)·N`, raised to the shininess.
//! - B.2: OpenGL `cos(γ)^c` inside the cone (`cos γ > cos δ`); Direct3D
//!   `smoothstep(cos(δ)^(1.01 + c/2), cos(δ), cos(γ))`, with GLSL's smoothstep
//!   `t = clamp((x − e0)/(e1 − e0), 0, 1)`, `t²(3 − 2t)`.
//! - Part 2 of the statement: the spot multiplies its light's intensity (ambient, diffuse and
//!   specular), no attenuation, the diffuse map on ambient and diffuse only, the specular map on
//!   the specular term.

use scene::real::V3;
use scene::shading::{
    blinn_specular, combine_components, light_components, phong_specular, spot_factor_direct3d, spot_factor_opengl, Components,
    ShadingLight, ShadingMaterial, ShadingSettings, SpotModel,
};

type V = V3<f64>;

fn v(x: f64, y: f64, z: f64) -> V {
    V::new(x, y, z)
}

/// cos of an angle in degrees.
fn cosd(deg: f64) -> f64 {
    deg.to_radians().cos()
}

/// GLSL's smoothstep, written out (the annex's Direct3D factor uses it with e0 < e1).
fn glsl_smoothstep(e0: f64, e1: f64, x: f64) -> f64 {
    let t = ((x - e0) / (e1 - e0)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// The annex's Direct3D factor for an opening δ and exponent c, at angle γ off the spot axis.
fn annex_direct3d(gamma_deg: f64, delta_deg: f64, c: f64) -> f64 {
    let cos_inner = cosd(delta_deg);
    let cos_outer = cosd(delta_deg).powf(1.01 + c / 2.0);
    glsl_smoothstep(cos_outer, cos_inner, cosd(gamma_deg))
}

/// The outer cone's half-angle in degrees: `acos(cos(δ)^(1.01 + c/2))`.
fn outer_angle(delta_deg: f64, c: f64) -> f64 {
    cosd(delta_deg).powf(1.01 + c / 2.0).acos().to_degrees()
}

fn assert_close(got: f64, want: f64, tol: f64, what: &str) {
    assert!((got - want).abs() <= tol, "{what}: got {got}, the annex gives {want} (difference {:e})", (got - want).abs());
}

#[test]
fn direct3d_spot_is_one_at_and_inside_the_inner_edge() {
    for (delta, c) in [(20.0, 1.0), (20.0, 10.0), (45.0, 0.0), (60.0, 500.0)] {
        for gamma in [0.0, delta / 2.0, delta * 0.999] {
            assert_eq!(spot_factor_direct3d(cosd(gamma), cosd(delta), c), 1.0, "δ {delta}° c {c}: γ {gamma}° is inside the inner cone");
        }
        // At the inner edge itself the annex's smoothstep has t = 1.
        assert_eq!(spot_factor_direct3d(cosd(delta), cosd(delta), c), 1.0, "δ {delta}° c {c}: on the inner edge");
    }
}

#[test]
fn direct3d_spot_is_zero_at_and_past_the_outer_edge() {
    for (delta, c) in [(20.0, 1.0), (20.0, 10.0), (45.0, 0.0), (30.0, 4.0)] {
        let outer = outer_angle(delta, c);
        let cos_outer = cosd(delta).powf(1.01 + c / 2.0);
        assert_eq!(spot_factor_direct3d(cos_outer, cosd(delta), c), 0.0, "δ {delta}° c {c}: on the outer edge ({outer:.3}°)");
        for gamma in [outer + 0.01, outer + 1.0, 89.0, 120.0, 180.0] {
            assert_eq!(spot_factor_direct3d(cosd(gamma), cosd(delta), c), 0.0, "δ {delta}° c {c}: γ {gamma}° is past the outer edge");
        }
    }
}

#[test]
fn direct3d_spot_band_widens_with_the_exponent() {
    // The issue's figures: δ = 20° gives an outer edge near 24.4° for c = 1 and 46° for c = 10.
    let o1 = outer_angle(20.0, 1.0);
    let o10 = outer_angle(20.0, 10.0);
    assert!((24.3..24.6).contains(&o1), "c = 1: outer edge {o1}°");
    assert!((46.0..47.0).contains(&o10), "c = 10: outer edge {o10}°");
    // Just past the inner edge the factor is below 1 and falls faster for the narrower band.
    let f1 = spot_factor_direct3d(cosd(22.0), cosd(20.0), 1.0);
    let f10 = spot_factor_direct3d(cosd(22.0), cosd(20.0), 10.0);
    assert!(0.0 < f1 && f1 < f10 && f10 < 1.0, "γ 22°: c = 1 {f1}, c = 10 {f10}");
}

#[test]
fn direct3d_spot_equals_the_written_out_smoothstep_between_the_edges() {
    for (delta, c) in [(20.0, 1.0), (20.0, 10.0), (45.0, 0.0), (30.0, 4.0), (20.0, 500.0)] {
        let outer = outer_angle(delta, c);
        // Half-way in cos: exactly 1/2 by symmetry of the smoothstep.
        let cos_mid = 0.5 * (cosd(delta) + cosd(delta).powf(1.01 + c / 2.0));
        assert_close(spot_factor_direct3d(cos_mid, cosd(delta), c), 0.5, 1e-12, &format!("δ {delta}° c {c}: half-way"));
        for k in 1..10 {
            let gamma = delta + (outer - delta) * k as f64 / 10.0;
            let got = spot_factor_direct3d(cosd(gamma), cosd(delta), c);
            let want = annex_direct3d(gamma, delta, c);
            assert!(0.0 < got && got < 1.0, "δ {delta}° c {c}: γ {gamma}° lies strictly between the edges, factor {got}");
            assert_close(got, want, 1e-12, &format!("δ {delta}° c {c}: γ {gamma}°"));
        }
    }
}

#[test]
fn direct3d_spot_in_f32_follows_the_annex() {
    for gamma in [21.0f64, 22.0, 23.0, 24.0] {
        let got = spot_factor_direct3d(cosd(gamma) as f32, cosd(20.0) as f32, 1.0f32) as f64;
        assert_close(got, annex_direct3d(gamma, 20.0, 1.0), 2e-4, &format!("f32, γ {gamma}°"));
    }
}

#[test]
fn opengl_spot_just_inside_and_just_outside() {
    let (delta, c) = (20.0, 3.0);
    let inside = cosd(delta - 0.01);
    assert_close(spot_factor_opengl(inside, cosd(delta), c), inside.powf(c), 1e-12, "just inside");
    assert_eq!(spot_factor_opengl(cosd(delta + 0.01), cosd(delta), c), 0.0, "just outside");
    assert_eq!(spot_factor_opengl(cosd(delta), cosd(delta), c), 0.0, "on the edge: cos γ > cos δ fails");
    assert_close(spot_factor_opengl(cosd(5.0), cosd(delta), c), cosd(5.0).powf(3.0), 1e-12, "deep inside");
}

#[test]
fn phong_and_blinn_highlights_follow_annex_b1() {
    // N up, L 30° to one side, O 40° to the other, in the plane y–z... written out by hand.
    let n = v(0.0, 1.0, 0.0);
    let l = v(30f64.to_radians().sin(), 30f64.to_radians().cos(), 0.0);
    let o = v(-(40f64.to_radians().sin()), 40f64.to_radians().cos(), 0.0);
    let shininess = 20.0;
    // reflect(−L, N) = −L + 2 (N·L) N: the mirror of L, 30° on O's side; R·O = cos(10°).
    let r_dot_o = 10f64.to_radians().cos();
    assert_close(phong_specular(n, l, o, shininess), r_dot_o.powf(shininess), 1e-12, "Phong");
    // normalize(L + O) bisects L and O: 5° to O's side of N; B·N = cos(5°).
    let b_dot_n = 5f64.to_radians().cos();
    assert_close(blinn_specular(n, l, o, shininess), b_dot_n.powf(shininess), 1e-12, "Blinn");
    // Light below the surface: no highlight in either model.
    let below = v(0.6, -0.8, 0.0);
    assert_eq!(phong_specular(n, below, o, shininess), 0.0);
    assert_eq!(blinn_specular(n, below, o, shininess), 0.0);
}

/// A view-space point on a plane facing the camera, lit by one spot whose axis makes angle γ with
/// the direction from the light to the point.
fn one_spot(gamma_deg: f64) -> (V, V, ShadingLight<f64>) {
    let p = v(0.0, 0.0, -4.0);
    let n = v(0.0, 0.0, 1.0);
    let position = v(0.0, 0.0, -2.0);
    // L = (0, 0, 1) from the point to the light; D, the axis from the cone back to the light,
    // is L turned by γ about x.
    let g = gamma_deg.to_radians();
    let spot_axis = v(0.0, g.sin(), g.cos());
    let light = ShadingLight { ambient: v(0.1, 0.2, 0.3), diffuse: v(0.9, 0.6, 0.3), specular: v(0.5, 0.4, 0.2), position, spot_axis };
    (p, n, light)
}

#[test]
fn spot_scales_the_lights_ambient_diffuse_and_specular_terms() {
    let mat = ShadingMaterial { emission: v(0.05, 0.0, 0.02), ambient: v(0.3, 0.3, 0.3), diffuse: v(0.7, 0.6, 0.5), specular: v(1.0, 1.0, 1.0), shininess: 10.0 };
    let global = v(0.2, 0.2, 0.2);
    for (model, gamma) in [(SpotModel::Direct3D, 22.0), (SpotModel::Direct3D, 10.0), (SpotModel::Direct3D, 30.0), (SpotModel::OpenGl, 10.0), (SpotModel::OpenGl, 25.0)] {
        let (delta, c) = (20.0, 1.0);
        let (p, n, light) = one_spot(gamma);
        let s = ShadingSettings { global_ambient: global, blinn: false, spot: model, spot_exponent: c, cos_cutoff: cosd(delta), d3d_exponent: scene::shading::D3D_STATEMENT };
        let got = light_components(p, n, &mat, &[light], &s);
        let spot = match model {
            SpotModel::Direct3D => annex_direct3d(gamma, delta, c),
            _ if cosd(gamma) > cosd(delta) => cosd(gamma).powf(c),
            _ => 0.0,
        };
        // L = N = O = (0, 0, 1): N·L = 1, reflect(−L, N)·O = 1, so the highlight is 1.
        let want_ambient = [0.3 * 0.2 + spot * 0.3 * 0.1, 0.3 * 0.2 + spot * 0.3 * 0.2, 0.3 * 0.2 + spot * 0.3 * 0.3];
        let want_diffuse = [spot * 0.7 * 0.9, spot * 0.6 * 0.6, spot * 0.5 * 0.3];
        let want_specular = [spot * 0.5, spot * 0.4, spot * 0.2];
        for (i, ch) in ["r", "g", "b"].iter().enumerate() {
            let what = |term: &str| format!("{model:?} γ {gamma}°: {term}.{ch} (spot factor {spot})");
            assert_close(got.ambient.to_f64()[i], want_ambient[i], 1e-12, &what("ambient"));
            assert_close(got.diffuse.to_f64()[i], want_diffuse[i], 1e-12, &what("diffuse"));
            assert_close(got.specular.to_f64()[i], want_specular[i], 1e-12, &what("specular"));
        }
        assert_eq!(got.emission, mat.emission, "the spot never touches emission");
    }
}

#[test]
fn lightmaps_touch_only_their_terms() {
    let c = Components { emission: v(0.1, 0.2, 0.3), ambient: v(0.2, 0.1, 0.0), diffuse: v(0.4, 0.5, 0.6), specular: v(0.3, 0.3, 0.3) };
    let map = v(0.5, 0.25, 1.0);
    let got = combine_components(&c, map, 0.4).to_f64();
    // emission + (ambient + diffuse) · diffuse_map.rgb + specular · specular_map.r
    let want = [0.1 + (0.2 + 0.4) * 0.5 + 0.3 * 0.4, 0.2 + (0.1 + 0.5) * 0.25 + 0.3 * 0.4, 0.3 + (0.0 + 0.6) * 1.0 + 0.3 * 0.4];
    for i in 0..3 {
        assert_close(got[i], want[i], 1e-12, &format!("channel {i}"));
    }
}
