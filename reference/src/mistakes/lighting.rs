//! The mistakes of the lighting equation and its inputs: the same sum as
//! `scene::shading::light_components` with the one term, factor or input a mistake changes
//! ([`light_components`], [`shading_lights`], [`combine`]), and what Phong, Gouraud and Flat are
//! fed ([`vertex_normals`], [`flat_inputs`]). Without a mistake of the equation,
//! `scene::shading`'s own functions run.

use glam::{DMat4, DVec3};

use scene::mutants::Mutants;
use scene::shading::{
    blinn_specular, diffuse_factor, flat_face_inputs, phong_specular, reflect, safe_normalize, safe_pow, spot_direct3d_outer_with, spot_factor, spot_smoothstep,
    Components, ShadingLight, ShadingMaterial, ShadingSettings,
};
use scene::{Lighting, Real, Shading, SpotModel, V3};

use crate::mesh::safe_unit;

use scene::mutants::Mutant::*;

/// The mistakes that change the lighting equation's sum itself (not only its inputs).
const IN_EQUATION: Mutants = Mutants::NONE
    .with(NormalizeBeforeRaster)
    .with(D3dGated)
    .with(OpenglNoExponent)
    .with(BlinnHalfUnnormalized)
    .with(SpecularWithoutNdotl)
    .with(NoGlobalAmbient)
    .with(AmbientNotSpotted)
    .with(SpotFacingGate)
    .with(Shininess90pct)
    .with(NoEmission);

/// The spot factor of one light with mistake `m` (`l` from the point to the light).
fn spot<T: Real>(l: V3<T>, light: &ShadingLight<T>, s: &ShadingSettings<T>, m: Mutants) -> T {
    let cos_gamma = l.dot(light.spot_axis);
    match s.spot {
        // The cone's edge kept, the exponent forgotten.
        SpotModel::OpenGl if m.has(OpenglNoExponent) => {
            if cos_gamma <= s.cos_cutoff {
                T::ZERO
            } else {
                T::ONE
            }
        }
        // The smoothstep evaluated only inside the inner cone: a hard disc.
        SpotModel::Direct3D if m.has(D3dGated) => {
            if cos_gamma <= s.cos_cutoff {
                T::ZERO
            } else {
                spot_smoothstep(spot_direct3d_outer_with(s.cos_cutoff, s.spot_exponent, s.d3d_exponent), s.cos_cutoff, cos_gamma)
            }
        }
        _ => spot_factor(l, light, s),
    }
}

/// The spot factor with mistake or variant `m`, for a point with unit normal `n`: the course
/// code's `dot(D, N) ≥ 0` gate (variant `spot-facing-gate`) zeroes it where the surface faces
/// away from the spot's axis `D`.
fn gated_spot<T: Real>(l: V3<T>, n: V3<T>, light: &ShadingLight<T>, s: &ShadingSettings<T>, m: Mutants) -> T {
    if m.has(SpotFacingGate) && s.spot != SpotModel::Off && light.spot_axis.dot(n) < T::ZERO {
        return T::ZERO;
    }
    spot(l, light, s, m)
}

/// The highlight of one light with mistake `m`.
fn specular<T: Real>(n: V3<T>, l: V3<T>, o: V3<T>, shininess: T, blinn: bool, m: Mutants) -> T {
    let (gated, unnormalized) = (!m.has(SpecularWithoutNdotl), m.has(BlinnHalfUnnormalized));
    if gated && !unnormalized {
        return if blinn { blinn_specular(n, l, o, shininess) } else { phong_specular(n, l, o, shininess) };
    }
    // The N·L gate left out, or Blinn's half vector not normalized.
    if gated && n.dot(l) <= T::ZERO {
        return T::ZERO;
    }
    let cos = match (blinn, unnormalized) {
        (true, true) => (l + o).dot(n),
        (true, false) => safe_normalize(l + o).dot(n),
        (false, _) => reflect(-l, n).dot(o),
    };
    safe_pow(cos.max(T::ZERO), shininess)
}

/// `scene::shading::light_components` with mistake `m` (the contract's own function where `m`
/// does not change the sum).
pub fn light_components<T: Real>(p: V3<T>, n: V3<T>, mat: &ShadingMaterial<T>, lights: &[ShadingLight<T>], s: &ShadingSettings<T>, m: Mutants) -> Components<T> {
    if !m.intersects(IN_EQUATION) {
        return scene::shading::light_components(p, n, mat, lights, s);
    }
    // Interpolated normals used as they arrive, never renormalized.
    let n = if m.has(NormalizeBeforeRaster) { n } else { safe_normalize(n) };
    let o = safe_normalize(-p);
    let shininess = if m.has(Shininess90pct) { T::from_f64(0.9) * mat.shininess } else { mat.shininess };
    let mut c = Components {
        emission: if m.has(NoEmission) { V3::ZERO } else { mat.emission },
        ambient: if m.has(NoGlobalAmbient) { V3::ZERO } else { mat.ambient.mul_elem(s.global_ambient) },
        diffuse: V3::ZERO,
        specular: V3::ZERO,
    };
    for light in lights {
        let l = safe_normalize(light.position - p);
        let f = gated_spot(l, n, light, s, m);
        let spec = specular(n, l, o, shininess, s.blinn, m);
        let ambient_spot = if m.has(AmbientNotSpotted) { T::ONE } else { f };
        c.ambient = c.ambient + mat.ambient.mul_elem(light.ambient).scale(ambient_spot);
        c.diffuse = c.diffuse + mat.diffuse.mul_elem(light.diffuse).scale(f * diffuse_factor(n, l));
        c.specular = c.specular + mat.specular.mul_elem(light.specular).scale(f * spec);
    }
    c
}

/// The lights in view space with mistake `m`: the spot axis without its minus, or positions
/// and axes left in world space.
pub fn shading_lights<T: Real>(lighting: &Lighting, view_from_world: &DMat4, m: Mutants) -> Vec<ShadingLight<T>> {
    let mut lights = lighting.shading_lights::<T>(view_from_world);
    let spotted = lighting.spot != SpotModel::Off;
    for (light, l) in lights.iter_mut().zip(&lighting.lights) {
        let axis = |d: DVec3| V3::from_f64(safe_unit(d).to_array());
        if m.has(SpotDirNotNegated) && spotted {
            light.spot_axis = axis(view_from_world.transform_vector3(l.spot_direction()));
        }
        if m.has(WorldSpaceLights) {
            light.position = V3::from_f64(l.position);
            if spotted {
                light.spot_axis = axis(if m.has(SpotDirNotNegated) { l.spot_direction() } else { -l.spot_direction() });
            }
        }
    }
    lights
}

/// The final colour from the components and the maps, with mistake `m` of shading model
/// `shading` (the contract's `emission + (ambient + diffuse)·D + specular·S` otherwise).
pub fn combine<T: Real>(c: &Components<T>, d: V3<T>, s: T, shading: Shading, m: Mutants) -> V3<T> {
    // One summed colour per vertex: the fragment can only scale all of it by the map.
    if m.has(GouraudOneColour) && shading == Shading::Gouraud {
        return (c.emission + c.ambient + c.diffuse + c.specular).mul_elem(d);
    }
    let s = if m.has(SpecularMapIgnored) { T::ONE } else { s };
    let specular = if m.has(DiffuseMapOnSpecular) { c.specular.scale(s).mul_elem(d) } else { c.specular.scale(s) };
    let emission = if m.has(DiffuseMapOnEmission) { c.emission.mul_elem(d) } else { c.emission };
    emission + (c.ambient + c.diffuse).mul_elem(d) + specular
}

/// The view-space vertex normals the lit shader interpolates, when mistake `m` changes them
/// (`None`: the contract's `normal_matrix · n`, unnormalized): the model-view 3×3 instead of
/// the normal matrix, or the normal matrix's result normalized per vertex.
pub fn vertex_normals(m: Mutants, view_from_object: &DMat4, object_normals: &[[f32; 3]], contract: &[DVec3]) -> Option<Vec<DVec3>> {
    let transformed: Vec<DVec3> = if m.has(NoNormalMatrix) {
        object_normals.iter().map(|n| view_from_object.transform_vector3(DVec3::new(n[0] as f64, n[1] as f64, n[2] as f64))).collect()
    } else if m.has(NormalizeBeforeRaster) {
        contract.to_vec()
    } else {
        return None;
    };
    Some(if m.has(NormalizeBeforeRaster) { transformed.into_iter().map(safe_unit).collect() } else { transformed })
}

/// Where Flat shading evaluates a face (its view-space corners `v`, the normal-matrix normal
/// `n0` of its first vertex) with mistake `m`: the centroid and face normal, or the first
/// vertex's position or normal instead.
pub fn flat_inputs<T: Real>(v: [V3<T>; 3], n0: V3<T>, m: Mutants) -> (V3<T>, V3<T>) {
    let (centroid, normal) = flat_face_inputs(v);
    let p = if m.has(FlatVertex0NotCentroid) { v[0] } else { centroid };
    (p, if m.has(FlatFirstVertexNormal) { safe_normalize(n0) } else { normal })
}

#[cfg(test)]
mod tests {
    //! Each alternative evaluation against values worked out here from what the mistake does
    //! (not from the contract's functions), and the contract left alone without a mistake.
    use super::*;
    use scene::mutants::Mutant;

    type V = V3<f64>;

    fn one(m: Mutant) -> Mutants {
        Mutants::from(m)
    }

    fn material() -> ShadingMaterial<f64> {
        ShadingMaterial { emission: V::splat(0.1), ambient: V::splat(0.2), diffuse: V::splat(0.5), specular: V::splat(0.4), shininess: 10.0 }
    }

    fn light(position: V, axis: V) -> ShadingLight<f64> {
        ShadingLight { ambient: V::splat(0.3), diffuse: V::splat(1.0), specular: V::splat(1.0), position, spot_axis: axis }
    }

    fn settings(spot: SpotModel) -> ShadingSettings<f64> {
        ShadingSettings { global_ambient: V::splat(0.2), blinn: false, spot, spot_exponent: 2.0, cos_cutoff: (20f64).to_radians().cos(), d3d_exponent: scene::shading::D3D_STATEMENT }
    }

    #[test]
    fn without_a_mistake_the_contract_runs() {
        let (p, n) = (V::new(0.1, -0.2, -3.0), V::new(0.2, 0.3, 1.0));
        let lights = [light(V::new(1.0, 2.0, 0.0), V::new(0.3, 0.6, 0.7))];
        for spot in [SpotModel::Off, SpotModel::OpenGl, SpotModel::Direct3D] {
            let s = settings(spot);
            let want = scene::shading::light_components(p, n, &material(), &lights, &s);
            assert_eq!(light_components(p, n, &material(), &lights, &s, Mutants::NONE), want);
        }
    }

    #[test]
    fn terms_left_out_or_changed() {
        // A point lit head-on by a light on its normal, seen along the normal: N·L = 1, R·O = 1.
        let (p, n) = (V::new(0.0, 0.0, -2.0), V::new(0.0, 0.0, 1.0));
        let lights = [light(V::new(0.0, 0.0, 0.0), V::new(0.0, 0.0, 1.0))];
        let s = settings(SpotModel::Off);
        let c = |m| light_components(p, n, &material(), &lights, &s, one(m));
        // emission 0.1; ambient 0.2·0.2 + 0.2·0.3 = 0.1; diffuse 0.5; specular 0.4.
        assert!((c(Mutant::NoEmission).emission.x - 0.0).abs() < 1e-15);
        assert!((c(Mutant::NoGlobalAmbient).ambient.x - 0.06).abs() < 1e-15, "only the light's 0.2·0.3");
        assert!((c(Mutant::Shininess90pct).specular.x - 0.4).abs() < 1e-12, "1^9 is still 1 head-on");
        // A light just below the surface's plane (N·L < 0) with the eye on the reflection's
        // side: p = (0, 2, −0.2), light at p + (0, 1, −0.1). L = (0, 1, −0.1)/√1.01,
        // reflect(−L, N) = (0, −1, −0.1)/√1.01, O = (0, −2, 0.2)/√4.04, R·O = 1.98/2.02.
        let p = V::new(0.0, 2.0, -0.2);
        let below = [light(V::new(0.0, 3.0, -0.3), V::new(0.0, 0.0, 1.0))];
        let contract = light_components(p, n, &material(), &below, &s, Mutants::NONE);
        let wrong = light_components(p, n, &material(), &below, &s, one(Mutant::SpecularWithoutNdotl));
        assert_eq!(contract.specular.x, 0.0, "no highlight where N·L ≤ 0");
        assert!((wrong.specular.x - 0.4 * (1.98f64 / 2.02).powf(10.0)).abs() < 1e-12, "{}", wrong.specular.x);
        assert_eq!(wrong.diffuse.x, 0.0, "the diffuse term stays clamped");
    }

    #[test]
    fn spot_mistakes_follow_their_description() {
        let s = |spot| ShadingSettings { spot_exponent: 2.0, ..settings(spot) };
        let axis = V::new(0.0, 0.0, 1.0);
        let l_at = |deg: f64| V::new(deg.to_radians().sin(), 0.0, deg.to_radians().cos());
        let lt = light(V::ZERO, axis);
        // OpenGL without the exponent: 1 anywhere inside the 20° cone, 0 outside.
        assert_eq!(spot(l_at(10.0), &lt, &s(SpotModel::OpenGl), one(Mutant::OpenglNoExponent)), 1.0);
        assert_eq!(spot(l_at(25.0), &lt, &s(SpotModel::OpenGl), one(Mutant::OpenglNoExponent)), 0.0);
        // Direct3D gated by the inner cone: 0 in the band (21°, inside the outer cone
        // cos20°^(1.01 + 1) ≈ cos 28.6°), where the annex's factor is strictly between 0 and 1.
        let cos_d: f64 = (20f64).to_radians().cos();
        let outer = cos_d.powf(2.01);
        let x = (21f64).to_radians().cos();
        let t = ((x - outer) / (cos_d - outer)).clamp(0.0, 1.0);
        let annex = t * t * (3.0 - 2.0 * t);
        assert!(annex > 0.0 && annex < 1.0);
        assert!((spot(l_at(21.0), &lt, &s(SpotModel::Direct3D), Mutants::NONE) - annex).abs() < 1e-12);
        assert_eq!(spot(l_at(21.0), &lt, &s(SpotModel::Direct3D), one(Mutant::D3dGated)), 0.0);
        assert_eq!(spot(l_at(10.0), &lt, &s(SpotModel::Direct3D), one(Mutant::D3dGated)), 1.0);
    }

    #[test]
    fn maps_combined_wrongly() {
        let c = Components { emission: V::splat(0.1), ambient: V::splat(0.2), diffuse: V::splat(0.3), specular: V::splat(0.4) };
        let (d, sm) = (V::splat(0.5), 0.25);
        let f = |m| combine(&c, d, sm, Shading::Phong, one(m)).x;
        assert!((combine(&c, d, sm, Shading::Phong, Mutants::NONE).x - (0.1 + 0.5 * 0.5 + 0.4 * 0.25)).abs() < 1e-15);
        assert!((f(Mutant::SpecularMapIgnored) - (0.1 + 0.25 + 0.4)).abs() < 1e-15);
        assert!((f(Mutant::DiffuseMapOnSpecular) - (0.1 + 0.25 + 0.4 * 0.25 * 0.5)).abs() < 1e-15);
        assert!((f(Mutant::DiffuseMapOnEmission) - (0.05 + 0.25 + 0.1)).abs() < 1e-15);
        assert!((combine(&c, d, sm, Shading::Gouraud, one(Mutant::GouraudOneColour)).x - 1.0 * 0.5).abs() < 1e-15);
        assert!((combine(&c, d, sm, Shading::Phong, one(Mutant::GouraudOneColour)).x - 0.45).abs() < 1e-15, "Gouraud's alone");
    }



}
