//! The mistakes of the lighting equation and its inputs: the same sum as
//! `scene::shading::light_components` with the one term, factor or input a mistake changes
//! ([`light_components`], [`shading_lights`], [`combine`]), and what Phong, Gouraud and Flat are
//! fed ([`vertex_normals`], [`flat_inputs`]). Without a mistake of the equation,
//! `scene::shading`'s own functions run.

use glam::{DMat4, DVec3};

use scene::mutants::Mutants;
use scene::shading::{
    diffuse_factor, flat_face_inputs, reflect, safe_normalize, safe_pow, spot_cos_cutoff, spot_factor, spot_smoothstep, Components, ShadingLight, ShadingMaterial,
    ShadingSettings,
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
    .with(NoEmission)
    .with(NNegated)
    .with(LNegated)
    .with(LNotNormalized)
    .with(ONegated)
    .with(ONotNormalized)
    .with(OAlongZ)
    .with(BlinnHalfLMinusO)
    .with(ReflectLNotNegated)
    .with(NoLightAmbient)
    .with(NoDiffuse)
    .with(NoSpecular)
    .with(EmissionPerLight)
    .with(GlobalAmbientPerLight)
    .with(DiffuseTwice)
    .with(SpecularTwice)
    .with(SpecularTimesNdotl)
    .with(AmbientTimesNdotl)
    .with(AttenuationInverseSquare)
    .with(AttenuationLinear)
    .with(SpotAppliedTwice)
    .with(SpecularMaterialDiffuse)
    .with(LightSpecularIsDiffuse)
    .with(LightAmbientIsDiffuse)
    .with(D3dLinearRamp)
    .with(D3dStepAtOuterCone)
    .with(D3dSmoothstepEdgesSwapped)
    .with(D3dExponentGrouped)
    .with(D3dExponentNoHalf)
    .with(OpenglConeInverted)
    .with(LightAmbientTwice)
    .with(SpotOnRunningSum)
    .with(OWorldSpace)
    .with(PWorldSpace)
    .with(LNormalizedPerVertex)
    .with(ONormalizedPerVertex);

/// The mistakes that interpolate a vector normalized per vertex (E19): Phong's fragment then
/// needs [`Point::interpolated`].
pub const PER_VERTEX_VECTORS: Mutants = Mutants::NONE.with(LNormalizedPerVertex).with(ONormalizedPerVertex);

/// Where the equation is evaluated: the view-space point, its world-space position (which only
/// the mistakes of the point's space read), and for Phong with [`PER_VERTEX_VECTORS`] the
/// vectors as interpolated from the vertices.
#[derive(Clone, Copy, Debug)]
pub struct Point<T: Real> {
    /// The view-space point P.
    pub view: V3<T>,
    /// Its world-space position.
    pub world: V3<T>,
    /// Each light's L and O, normalized per vertex and interpolated (Phong with
    /// [`PER_VERTEX_VECTORS`]; `None` otherwise).
    pub interpolated: Option<Interpolated<T>>,
}

impl<T: Real> Point<T> {
    /// A point with no interpolated vectors.
    pub fn at(view: V3<T>, world: V3<T>) -> Self {
        Point { view, world, interpolated: None }
    }
}

/// Vectors normalized per vertex and interpolated with a hit's barycentrics.
#[derive(Clone, Copy, Debug)]
pub struct Interpolated<T: Real> {
    /// Each light's L (up to the block's three).
    pub l: [V3<T>; 3],
    /// O.
    pub o: V3<T>,
}

impl<T: Real> Interpolated<T> {
    /// The vectors at the corners `v` (view space) of a triangle for `lights`, normalized there
    /// and blended with barycentrics `b`, as a GPU interpolates varyings.
    pub fn of(v: [V3<T>; 3], lights: &[ShadingLight<T>], b: [T; 3]) -> Self {
        let blend = |f: &dyn Fn(V3<T>) -> V3<T>| f(v[0]).scale(b[0]) + f(v[1]).scale(b[1]) + f(v[2]).scale(b[2]);
        let mut l = [V3::ZERO; 3];
        for (k, light) in lights.iter().enumerate().take(3) {
            l[k] = blend(&|p| safe_normalize(light.position - p));
        }
        Interpolated { l, o: blend(&|p| safe_normalize(-p)) }
    }
}

/// The settings with mistake `m` of the cutoff (cos δ of the opening in degrees taken as
/// radians, or of half the opening), for a scene whose opening is `opening` degrees.
pub fn settings<T: Real>(mut s: ShadingSettings<T>, opening: f64, m: Mutants) -> ShadingSettings<T> {
    if m.has(SpotCutoffInRadians) {
        s.cos_cutoff = T::from_f64(opening).cos();
    } else if m.has(SpotOpeningHalved) {
        s.cos_cutoff = spot_cos_cutoff(T::from_f64(opening * 0.5));
    }
    s
}

/// The Direct3D falloff between the outer cone `outer` and the cutoff `cos_delta` at `x` with
/// mistake `m`: the annex's smoothstep, a linear ramp, a step at the outer cone, or smoothstep
/// with its edges swapped as GLSL evaluates it.
fn d3d_falloff<T: Real>(outer: T, cos_delta: T, x: T, m: Mutants) -> T {
    if m.has(D3dLinearRamp) {
        if outer >= cos_delta {
            return if x > cos_delta { T::ONE } else { T::ZERO };
        }
        return ((x - outer) / (cos_delta - outer)).clamp(T::ZERO, T::ONE);
    }
    if m.has(D3dStepAtOuterCone) {
        return if x > outer { T::ONE } else { T::ZERO };
    }
    if m.has(D3dSmoothstepEdgesSwapped) {
        if outer == cos_delta {
            return if x > cos_delta { T::ZERO } else { T::ONE };
        }
        let t = ((x - cos_delta) / (outer - cos_delta)).clamp(T::ZERO, T::ONE);
        return t * t * (T::from_f64(3.0) - T::from_f64(2.0) * t);
    }
    spot_smoothstep(outer, cos_delta, x)
}

/// The Direct3D outer cone's exponent with mistake `m`: `base + slope·c`, `(base + c)·slope`
/// (grouped), or `base + c` (the halving forgotten).
fn d3d_exponent<T: Real>(c: T, d3d: [f64; 2], m: Mutants) -> T {
    let (base, slope) = (T::from_f64(d3d[0]), T::from_f64(d3d[1]));
    if m.has(D3dExponentGrouped) {
        (base + c) * slope
    } else if m.has(D3dExponentNoHalf) {
        base + c
    } else {
        base + c * slope
    }
}

/// The spot factor of one light with mistake `m` (`l` from the point to the light).
fn spot<T: Real>(l: V3<T>, light: &ShadingLight<T>, s: &ShadingSettings<T>, m: Mutants) -> T {
    let cos_gamma = l.dot(light.spot_axis);
    match s.spot {
        SpotModel::OpenGl if m.intersects(Mutants::NONE.with(OpenglNoExponent).with(OpenglConeInverted)) => {
            // The cone's test reversed, or its edge kept and the exponent forgotten.
            let inside = (cos_gamma > s.cos_cutoff) != m.has(OpenglConeInverted);
            if !inside {
                T::ZERO
            } else if m.has(OpenglNoExponent) {
                T::ONE
            } else {
                safe_pow(cos_gamma.max(T::ZERO), s.spot_exponent)
            }
        }
        SpotModel::Direct3D if m.intersects(D3D) => {
            let outer = safe_pow(s.cos_cutoff, d3d_exponent(s.spot_exponent, s.d3d_exponent, m));
            // The smoothstep evaluated only inside the inner cone: a hard disc.
            if m.has(D3dGated) {
                return if cos_gamma <= s.cos_cutoff { T::ZERO } else { spot_smoothstep(outer, s.cos_cutoff, cos_gamma) };
            }
            d3d_falloff(outer, s.cos_cutoff, cos_gamma, m)
        }
        _ => spot_factor(l, light, s),
    }
}

/// The mistakes of the Direct3D spot factor.
const D3D: Mutants =
    Mutants::NONE.with(D3dGated).with(D3dLinearRamp).with(D3dStepAtOuterCone).with(D3dSmoothstepEdgesSwapped).with(D3dExponentGrouped).with(D3dExponentNoHalf);

/// The spot factor with mistake or variant `m`, for a point with unit normal `n`: the course
/// code's `dot(D, N) ≥ 0` gate (variant `spot-facing-gate`) zeroes it where the surface faces
/// away from the spot's axis `D`.
fn gated_spot<T: Real>(l: V3<T>, n: V3<T>, light: &ShadingLight<T>, s: &ShadingSettings<T>, m: Mutants) -> T {
    if m.has(SpotFacingGate) && s.spot != SpotModel::Off && light.spot_axis.dot(n) < T::ZERO {
        return T::ZERO;
    }
    let f = spot(l, light, s, m);
    if m.has(SpotAppliedTwice) {
        f * f
    } else {
        f
    }
}

/// The highlight of one light with mistake `m`.
fn specular<T: Real>(n: V3<T>, l: V3<T>, o: V3<T>, shininess: T, blinn: bool, m: Mutants) -> T {
    // The N·L gate left out.
    if !m.has(SpecularWithoutNdotl) && n.dot(l) <= T::ZERO {
        return T::ZERO;
    }
    let cos = if blinn {
        let h = if m.has(BlinnHalfLMinusO) { l - o } else { l + o };
        (if m.has(BlinnHalfUnnormalized) { h } else { safe_normalize(h) }).dot(n)
    } else {
        let i = if m.has(ReflectLNotNegated) { l } else { -l };
        reflect(i, n).dot(o)
    };
    safe_pow(cos.max(T::ZERO), shininess)
}

/// `scene::shading::light_components` with mistakes `m` (the contract's own function where `m`
/// does not change the sum), at point `at`.
/// The order of the changes is the realtime renderer's (`shaders/lighting.wgsl`), so that
/// mistakes combine alike.
pub fn light_components<T: Real>(at: Point<T>, n: V3<T>, mat: &ShadingMaterial<T>, lights: &[ShadingLight<T>], s: &ShadingSettings<T>, m: Mutants) -> Components<T> {
    if !m.intersects(IN_EQUATION) {
        return scene::shading::light_components(at.view, n, mat, lights, s);
    }
    let (pw, vertex) = (at.world, at.interpolated.filter(|_| m.intersects(PER_VERTEX_VECTORS)));
    let p = if m.has(PWorldSpace) { pw } else { at.view };
    // Interpolated normals used as they arrive, never renormalized.
    let mut n = if m.has(NormalizeBeforeRaster) { n } else { safe_normalize(n) };
    if m.has(NNegated) {
        n = -n;
    }
    let mut o = if m.has(OAlongZ) {
        V3::new(T::ZERO, T::ZERO, T::ONE)
    } else if m.has(ONotNormalized) {
        -p
    } else if m.has(OWorldSpace) {
        safe_normalize(-pw)
    } else if let (true, Some(v)) = (m.has(ONormalizedPerVertex), vertex) {
        v.o
    } else {
        safe_normalize(-p)
    };
    if m.has(ONegated) {
        o = -o;
    }
    let shininess = if m.has(Shininess90pct) { T::from_f64(0.9) * mat.shininess } else { mat.shininess };
    let global = mat.ambient.mul_elem(s.global_ambient);
    let mut c = Components {
        emission: if m.has(NoEmission) || m.has(EmissionPerLight) { V3::ZERO } else { mat.emission },
        ambient: if m.has(NoGlobalAmbient) || m.has(GlobalAmbientPerLight) { V3::ZERO } else { global },
        diffuse: V3::ZERO,
        specular: V3::ZERO,
    };
    let twice = |on: bool| if on { T::from_f64(2.0) } else { T::ONE };
    for (k, light) in lights.iter().enumerate() {
        let d = light.position - p;
        let mut l = match vertex {
            Some(v) if m.has(LNormalizedPerVertex) => v.l[k.min(2)],
            _ if m.has(LNotNormalized) => d,
            _ => safe_normalize(d),
        };
        if m.has(LNegated) {
            l = -l;
        }
        let f = gated_spot(l, n, light, s, m);
        let spec = specular(n, l, o, shininess, s.blinn, m);
        let ndotl = diffuse_factor(n, l);
        let attenuation = if m.has(AttenuationInverseSquare) {
            T::ONE / d.dot(d)
        } else if m.has(AttenuationLinear) {
            T::ONE / d.dot(d).sqrt()
        } else {
            T::ONE
        };
        let ambient_spot = if m.has(AmbientNotSpotted) { T::ONE } else { f };
        let ambient_factor = if m.has(AmbientTimesNdotl) { ambient_spot * ndotl } else { ambient_spot };
        let light_ambient = if m.has(LightAmbientIsDiffuse) { light.diffuse } else { light.ambient };
        let specular_colour = if m.has(SpecularMaterialDiffuse) { mat.diffuse } else { mat.specular };
        let light_specular = if m.has(LightSpecularIsDiffuse) { light.diffuse } else { light.specular };
        let specular_factor = if m.has(SpecularTimesNdotl) { f * spec * ndotl } else { f * spec };
        if m.has(SpotOnRunningSum) {
            c = Components { emission: c.emission.scale(f), ambient: c.ambient.scale(f), diffuse: c.diffuse.scale(f), specular: c.specular.scale(f) };
        }
        if !m.has(NoLightAmbient) {
            c.ambient = c.ambient + mat.ambient.mul_elem(light_ambient).scale(ambient_factor * twice(m.has(LightAmbientTwice)) * attenuation);
        }
        if !m.has(NoDiffuse) {
            c.diffuse = c.diffuse + mat.diffuse.mul_elem(light.diffuse).scale(f * ndotl * twice(m.has(DiffuseTwice)) * attenuation);
        }
        if !m.has(NoSpecular) {
            c.specular = c.specular + specular_colour.mul_elem(light_specular).scale(specular_factor * twice(m.has(SpecularTwice)) * attenuation);
        }
        if m.has(EmissionPerLight) {
            c.emission = c.emission + mat.emission;
        }
        if m.has(GlobalAmbientPerLight) {
            c.ambient = c.ambient + global;
        }
    }
    c
}

/// The lights in view space with mistakes `m`: the spot axis without its minus, positions or
/// axes (or both) left in world space.
pub fn shading_lights<T: Real>(lighting: &Lighting, view_from_world: &DMat4, m: Mutants) -> Vec<ShadingLight<T>> {
    let mut lights = lighting.shading_lights::<T>(view_from_world);
    let spotted = lighting.spot != SpotModel::Off;
    for (light, l) in lights.iter_mut().zip(&lighting.lights) {
        let axis = |d: DVec3| V3::from_f64(safe_unit(d).to_array());
        let world_axis = m.has(WorldSpaceLights) || m.has(SpotAxisWorldSpace);
        if spotted {
            let dir = if m.has(SpotDirNotNegated) { l.spot_direction() } else { -l.spot_direction() };
            if world_axis {
                light.spot_axis = axis(dir);
            } else if m.has(SpotDirNotNegated) {
                light.spot_axis = axis(view_from_world.transform_vector3(dir));
            }
        }
        if m.has(WorldSpaceLights) || m.has(LightPositionWorldSpace) {
            light.position = V3::from_f64(l.position);
        }
    }
    lights
}

/// The final colour from the components and the maps, with mistakes `m` of shading model
/// `shading` (the contract's `emission + (ambient + diffuse)·D + specular·S` otherwise). The
/// maps are as read ([`read_maps`]).
pub fn combine<T: Real>(c: &Components<T>, d: V3<T>, s: T, shading: Shading, m: Mutants) -> V3<T> {
    // One summed colour per vertex: the fragment can only scale all of it by the map.
    if m.has(GouraudOneColour) && shading == Shading::Gouraud {
        return (c.emission + c.ambient + c.diffuse + c.specular).mul_elem(d);
    }
    let s = if m.has(SpecularMapIgnored) { T::ONE } else { s };
    if m.has(DiffuseMapOnAllTerms) {
        return (c.emission + c.ambient + c.diffuse + c.specular.scale(s)).mul_elem(d);
    }
    let specular = if m.has(DiffuseMapOnSpecular) { c.specular.scale(s).mul_elem(d) } else { c.specular.scale(s) };
    let emission = if m.has(DiffuseMapOnEmission) { c.emission.mul_elem(d) } else { c.emission };
    let lit = if m.has(DiffuseMapNotOnAmbient) { c.ambient + c.diffuse.mul_elem(d) } else { (c.ambient + c.diffuse).mul_elem(d) };
    let lit = if m.has(DiffuseMapIgnored) { c.ambient + c.diffuse } else { lit };
    let lit = if m.has(SpecularMapOnAmbient) { c.ambient.mul_elem(d).scale(s) + c.diffuse.mul_elem(d) } else { lit };
    let lit = if m.has(SpecularMapOnDiffuse) { lit.scale(s) } else { lit };
    emission + lit + specular
}

/// The maps as a build with mistakes `m` reads them (`diffuse` and `specular` as sampled, each
/// only where the material has that map): the diffuse map's red and blue swapped, its colour
/// decoded from sRGB (an sRGB upload: after filtering, as the realtime injection decodes it; a
/// driver decodes each texel before filtering, within the gate's bounds), the specular map
/// inverted.
pub fn read_maps(diffuse: Option<[f64; 4]>, specular: Option<f64>, m: Mutants) -> (Option<[f64; 4]>, Option<f64>) {
    let diffuse = diffuse.map(|d| if m.has(DiffuseMapBgr) { [d[2], d[1], d[0], d[3]] } else { d });
    let diffuse = diffuse.map(|d| if m.has(DiffuseMapSrgb) { [srgb_decode(d[0]), srgb_decode(d[1]), srgb_decode(d[2]), d[3]] } else { d });
    let specular = specular.map(|s| if m.has(SpecularMapInverted) { 1.0 - s } else { s });
    (diffuse, specular)
}

/// The sRGB transfer function's inverse (IEC 61966-2-1): an encoded value in 0..=1 to linear.
pub fn srgb_decode(v: f64) -> f64 {
    let v = v.clamp(0.0, 1.0);
    if v <= 0.04045 { v / 12.92 } else { ((v + 0.055) / 1.055).powf(2.4) }
}

/// The view-space vertex normals the lit shader interpolates, when mistake `m` changes them
/// (`None`: the contract's `normal_matrix · n`, unnormalized): the model-view 3×3 instead of
/// the normal matrix, the object's normals as stored, or the normal matrix's result normalized
/// per vertex.
pub fn vertex_normals(m: Mutants, view_from_object: &DMat4, object_normals: &[[f32; 3]], contract: &[DVec3]) -> Option<Vec<DVec3>> {
    let object = |n: &[f32; 3]| DVec3::new(n[0] as f64, n[1] as f64, n[2] as f64);
    if m.has(NoNormalMatrix) {
        Some(object_normals.iter().map(|n| view_from_object.transform_vector3(object(n))).collect())
    } else if m.has(NObjectSpace) {
        Some(object_normals.iter().map(object).collect())
    } else if m.has(NormalizeBeforeRaster) {
        Some(contract.iter().copied().map(safe_unit).collect())
    } else {
        None
    }
}

/// The point of a face (its corners `v`, in any space) where Flat shading evaluates it with
/// mistake `m`: the centroid, or a vertex instead.
pub fn flat_point<T: Real>(v: [V3<T>; 3], m: Mutants) -> V3<T> {
    if m.has(FlatVertex0NotCentroid) {
        v[0]
    } else if m.has(FlatLastVertexPosition) {
        v[2]
    } else {
        flat_face_inputs(v).0
    }
}

/// Where Flat shading evaluates a face (its view-space corners `v`, the normal-matrix normals
/// `n` of its vertices) with mistake `m`: the centroid and face normal, or a vertex's position
/// or normal instead, the vertex normals' average, or the cross product reversed.
pub fn flat_inputs<T: Real>(v: [V3<T>; 3], n: [V3<T>; 3], m: Mutants) -> (V3<T>, V3<T>) {
    let (_, normal) = flat_face_inputs(v);
    let p = flat_point(v, m);
    let normal = if m.has(FlatFirstVertexNormal) {
        safe_normalize(n[0])
    } else if m.has(FlatLastVertexNormal) {
        safe_normalize(n[2])
    } else if m.has(FlatAveragedNormal) {
        safe_normalize((n[0] + n[1] + n[2]).scale(T::ONE / T::from_f64(3.0)))
    } else if m.has(FlatNormalReversed) {
        safe_normalize((v[2] - v[0]).cross(v[1] - v[0]))
    } else {
        normal
    };
    (p, normal)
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
            assert_eq!(light_components(Point::at(p, p), n, &material(), &lights, &s, Mutants::NONE), want);
        }
    }

    #[test]
    fn terms_left_out_or_changed() {
        // A point lit head-on by a light on its normal, seen along the normal: N·L = 1, R·O = 1.
        let (p, n) = (V::new(0.0, 0.0, -2.0), V::new(0.0, 0.0, 1.0));
        let lights = [light(V::new(0.0, 0.0, 0.0), V::new(0.0, 0.0, 1.0))];
        let s = settings(SpotModel::Off);
        let c = |m| light_components(Point::at(p, p), n, &material(), &lights, &s, one(m));
        // emission 0.1; ambient 0.2·0.2 + 0.2·0.3 = 0.1; diffuse 0.5; specular 0.4.
        assert!((c(Mutant::NoEmission).emission.x - 0.0).abs() < 1e-15);
        assert!((c(Mutant::NoGlobalAmbient).ambient.x - 0.06).abs() < 1e-15, "only the light's 0.2·0.3");
        assert!((c(Mutant::Shininess90pct).specular.x - 0.4).abs() < 1e-12, "1^9 is still 1 head-on");
        // A light just below the surface's plane (N·L < 0) with the eye on the reflection's
        // side: p = (0, 2, −0.2), light at p + (0, 1, −0.1). L = (0, 1, −0.1)/√1.01,
        // reflect(−L, N) = (0, −1, −0.1)/√1.01, O = (0, −2, 0.2)/√4.04, R·O = 1.98/2.02.
        let p = V::new(0.0, 2.0, -0.2);
        let below = [light(V::new(0.0, 3.0, -0.3), V::new(0.0, 0.0, 1.0))];
        let contract = light_components(Point::at(p, p), n, &material(), &below, &s, Mutants::NONE);
        let wrong = light_components(Point::at(p, p), n, &material(), &below, &s, one(Mutant::SpecularWithoutNdotl));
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




    #[test]
    fn entries_that_completed_the_derivation() {
        // Head-on: N·L = 1, R·O = 1, the light 2 units away; material and light as above.
        let (p, n) = (V::new(0.0, 0.0, -2.0), V::new(0.0, 0.0, 1.0));
        let lights = [light(V::new(0.0, 0.0, 0.0), V::new(0.0, 0.0, 1.0))];
        let s = settings(SpotModel::Off);
        let c = |at: Point<f64>, m| light_components(at, n, &material(), &lights, &s, one(m));
        // A light's ambient twice: 0.2·0.2 (global) + 2·0.2·0.3.
        assert!((c(Point::at(p, p), Mutant::LightAmbientTwice).ambient.x - (0.04 + 0.12)).abs() < 1e-15);
        // O from the world-space point: the point at (0, 0, −2) in view space is (0, 0, 3) in
        // world space, so O = (0, 0, −1) = −N: R·O = −1, no highlight; the diffuse term stays.
        let world = V::new(0.0, 0.0, 3.0);
        let o = c(Point::at(p, world), Mutant::OWorldSpace);
        assert_eq!(o.specular.x, 0.0);
        assert!((o.diffuse.x - 0.5).abs() < 1e-15);
        // P in world space: L = light − (0, 0, 3) = −z, N·L = −1, no light; O = −z too.
        let pw = c(Point::at(p, world), Mutant::PWorldSpace);
        assert_eq!((pw.diffuse.x, pw.specular.x), (0.0, 0.0));
        assert!((pw.ambient.x - 0.1).abs() < 1e-15, "ambient and emission stay");
        // L normalized per vertex and interpolated: two corners whose L are unit and 90° apart,
        // halfway between them L has length cos 45° = √½, so N·L is √½ of the contract's 1.
        let corners = [V::new(-2.0, 0.0, -2.0), V::new(2.0, 0.0, -2.0), V::new(0.0, 0.0, -2.0)];
        let side = [light(V::new(0.0, 0.0, 0.0), V::new(0.0, 0.0, 1.0))];
        let interpolated = Interpolated::of(corners, &side, [0.5, 0.5, 0.0]);
        let half = std::f64::consts::FRAC_1_SQRT_2;
        assert!((interpolated.l[0].dot(interpolated.l[0]).sqrt() - half).abs() < 1e-15);
        let mut at = Point::at(p, p);
        at.interpolated = Some(interpolated);
        assert!((c(at, Mutant::LNormalizedPerVertex).diffuse.x - 0.5 * half).abs() < 1e-15);
        // O the same way: R·O = √½, raised to the shininess 10.
        assert!((c(at, Mutant::ONormalizedPerVertex).specular.x - 0.4 * half.powi(10)).abs() < 1e-15);
        // Without interpolated vectors (Gouraud, Flat) both are the contract.
        assert_eq!(c(Point::at(p, p), Mutant::LNormalizedPerVertex).diffuse.x, 0.5);
        // The spot factor on the sum so far: two lights, the first outside its cone (f = 0),
        // the second on its axis (f = 1). The first light's spot zeroes emission and global
        // ambient; the second's (1) keeps what follows.
        let st = settings(SpotModel::OpenGl);
        let two = [light(V::new(0.0, 0.0, 0.0), V::new(1.0, 0.0, 0.0)), light(V::new(0.0, 0.0, 0.0), V::new(0.0, 0.0, 1.0))];
        let run = light_components(Point::at(p, p), n, &material(), &two, &st, one(Mutant::SpotOnRunningSum));
        assert_eq!(run.emission.x, 0.0, "0.1 · f₁ = 0");
        assert!((run.ambient.x - 0.06).abs() < 1e-15, "only the second light's 0.2·0.3");
        // In the other order the first light's terms and the emission are kept by f₂ = 1,
        // then the second light (f = 0) zeroes all of it.
        let rev = [two[1], two[0]];
        let run = light_components(Point::at(p, p), n, &material(), &rev, &st, one(Mutant::SpotOnRunningSum));
        assert_eq!((run.emission.x, run.ambient.x, run.diffuse.x), (0.0, 0.0, 0.0));
        let contract = light_components(Point::at(p, p), n, &material(), &rev, &st, Mutants::NONE);
        assert!((contract.emission.x - 0.1).abs() < 1e-15 && (contract.diffuse.x - 0.5).abs() < 1e-15);
    }

    #[test]
    fn derived_terms_vectors_and_falloffs() {
        // Head-on as in terms_left_out_or_changed: N·L = 1, R·O = 1, the light 2 units away.
        let (p, n) = (V::new(0.0, 0.0, -2.0), V::new(0.0, 0.0, 1.0));
        let lights = [light(V::new(0.0, 0.0, 0.0), V::new(0.0, 0.0, 1.0))];
        let s = settings(SpotModel::Off);
        let c = |m| light_components(Point::at(p, p), n, &material(), &lights, &s, one(m));
        // ambient 0.2·0.2 (global) + 0.2·0.3 (the light's); diffuse 0.5·1·1; specular 0.4·1·1.
        assert!((c(Mutant::NoLightAmbient).ambient.x - 0.04).abs() < 1e-15);
        assert_eq!(c(Mutant::NoDiffuse).diffuse.x, 0.0);
        assert_eq!(c(Mutant::NoSpecular).specular.x, 0.0);
        assert!((c(Mutant::DiffuseTwice).diffuse.x - 1.0).abs() < 1e-15);
        assert!((c(Mutant::LightAmbientIsDiffuse).ambient.x - (0.04 + 0.2)).abs() < 1e-15, "the light's diffuse 1.0 on the ambient");
        assert!((c(Mutant::SpecularMaterialDiffuse).specular.x - 0.5).abs() < 1e-15, "mat.diffuse 0.5 on the specular");
        // 1/d² = 1/4 and 1/d = 1/2 on each of the light's terms, not on the global ambient.
        assert!((c(Mutant::AttenuationInverseSquare).diffuse.x - 0.125).abs() < 1e-15);
        assert!((c(Mutant::AttenuationLinear).ambient.x - (0.04 + 0.03)).abs() < 1e-15);
        // One light: the emission and the global ambient counted once per light are counted once.
        assert!((c(Mutant::EmissionPerLight).emission.x - 0.1).abs() < 1e-15);
        // −N: N·L = −1, nothing but ambient and emission.
        let neg = c(Mutant::NNegated);
        assert_eq!((neg.diffuse.x, neg.specular.x), (0.0, 0.0));
        // L from the light to the point: the same, and unnormalized L = 2·L̂: N·L = 2.
        assert_eq!(c(Mutant::LNegated).diffuse.x, 0.0);
        assert!((c(Mutant::LNotNormalized).diffuse.x - 1.0).abs() < 1e-15);
        // The Direct3D falloff at 21° with a 20° cutoff and c = 2 (outer cone cos20°^2.01): the
        // linear ramp t, the step 1 (inside the outer cone), the swapped edges 1 − the annex's
        // value (GLSL's smoothstep(cosδ, outer, x) ramps from cos δ up to the outer cone).
        let (cos_d, x) = ((20f64).to_radians().cos(), (21f64).to_radians().cos());
        let outer = cos_d.powf(2.01);
        let t = (x - outer) / (cos_d - outer);
        assert!((d3d_falloff(outer, cos_d, x, one(Mutant::D3dLinearRamp)) - t).abs() < 1e-15);
        assert_eq!(d3d_falloff(outer, cos_d, x, one(Mutant::D3dStepAtOuterCone)), 1.0);
        let annex = t * t * (3.0 - 2.0 * t);
        assert!((d3d_falloff(outer, cos_d, x, one(Mutant::D3dSmoothstepEdgesSwapped)) - (1.0 - annex)).abs() < 1e-12);
        assert_eq!(d3d_falloff(outer, cos_d, 1.0, one(Mutant::D3dSmoothstepEdgesSwapped)), 0.0, "dark on the axis");
        assert_eq!(d3d_falloff(outer, cos_d, 0.0, one(Mutant::D3dSmoothstepEdgesSwapped)), 1.0, "lit outside the outer cone");
        // The exponent's forms for c = 2: 1.01 + 1, (1.01 + 2)/2, 1.01 + 2.
        assert!((d3d_exponent(2.0f64, scene::shading::D3D_STATEMENT, Mutants::NONE) - 2.01).abs() < 1e-15);
        assert!((d3d_exponent(2.0f64, scene::shading::D3D_STATEMENT, one(Mutant::D3dExponentGrouped)) - 1.505).abs() < 1e-15);
        assert!((d3d_exponent(2.0f64, scene::shading::D3D_STATEMENT, one(Mutant::D3dExponentNoHalf)) - 3.01).abs() < 1e-15);
        // cos δ of 20 taken as radians, and of half the opening.
        let st = settings(SpotModel::OpenGl);
        assert!((super::settings(st, 20.0, one(Mutant::SpotCutoffInRadians)).cos_cutoff - (20f64).cos()).abs() < 1e-15);
        assert!((super::settings(st, 20.0, one(Mutant::SpotOpeningHalved)).cos_cutoff - (10f64).to_radians().cos()).abs() < 1e-15);
        // The maps: D = 0.5, S = 0.25 on emission 0.1, ambient 0.2, diffuse 0.3, specular 0.4.
        let comp = Components { emission: V::splat(0.1), ambient: V::splat(0.2), diffuse: V::splat(0.3), specular: V::splat(0.4) };
        let f = |m| combine(&comp, V::splat(0.5), 0.25, Shading::Phong, one(m)).x;
        assert!((f(Mutant::DiffuseMapNotOnAmbient) - (0.1 + 0.2 + 0.15 + 0.1)).abs() < 1e-15);
        assert!((f(Mutant::DiffuseMapOnAllTerms) - (0.1 + 0.2 + 0.3 + 0.1) * 0.5).abs() < 1e-15);
        assert!((f(Mutant::SpecularMapOnDiffuse) - (0.1 + 0.25 * 0.25 + 0.1)).abs() < 1e-15);
        // The specular map on the ambient term: 0.2·0.5·0.25 + 0.3·0.5; the diffuse map on no
        // term: 0.2 + 0.3 as they are.
        assert!((f(Mutant::SpecularMapOnAmbient) - (0.1 + 0.025 + 0.15 + 0.1)).abs() < 1e-15);
        assert!((f(Mutant::DiffuseMapIgnored) - (0.1 + 0.2 + 0.3 + 0.1)).abs() < 1e-15);
        assert_eq!(read_maps(Some([0.1, 0.2, 0.3, 1.0]), Some(0.25), one(Mutant::DiffuseMapBgr)), (Some([0.3, 0.2, 0.1, 1.0]), Some(0.25)));
        // sRGB's 50 % grey is 21.4 % linear (IEC 61966-2-1), its linear segment below 0.04045;
        // alpha as stored.
        let (d, s) = read_maps(Some([0.5, 0.02, 1.0, 0.5]), Some(0.25), one(Mutant::DiffuseMapSrgb));
        let d = d.expect("a diffuse map");
        assert!((d[0] - 0.214041).abs() < 1e-6 && (d[1] - 0.02 / 12.92).abs() < 1e-12 && d[2] == 1.0 && d[3] == 0.5 && s == Some(0.25), "{d:?}");
        assert_eq!(read_maps(None, Some(0.25), one(Mutant::SpecularMapInverted)), (None, Some(0.75)), "only a map that is there is read inverted");
        // Flat: the last vertex's normal, the average, the reversed cross product.
        let v = [V::new(0.0, 0.0, -2.0), V::new(1.0, 0.0, -2.0), V::new(0.0, 1.0, -2.0)];
        let nv = [V::new(1.0, 0.0, 0.0), V::new(0.0, 1.0, 0.0), V::new(0.0, 0.0, 2.0)];
        assert_eq!(flat_inputs(v, nv, one(Mutant::FlatLastVertexNormal)).1, V::new(0.0, 0.0, 1.0));
        assert_eq!(flat_inputs(v, nv, one(Mutant::FlatNormalReversed)).1, V::new(0.0, 0.0, -1.0));
        assert_eq!(flat_inputs(v, nv, one(Mutant::FlatLastVertexPosition)).0, v[2]);
        let avg = flat_inputs(v, nv, one(Mutant::FlatAveragedNormal)).1;
        assert!((avg - safe_normalize(V::new(1.0, 1.0, 2.0))).dot(V::splat(1.0)).abs() < 1e-12);
    }
}
