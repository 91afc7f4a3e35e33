//! The lighting equation of the frame contract, once, generic over f32 and f64.
//!
//! Every function here has a WGSL twin of the same name in `realtime/src/shaders/lighting.wgsl`;
//! the reference calls these directly. All vectors are in view space. Every case where the
//! textbook formula is undefined has a defined value (see `docs/frame-contract.md`, "Defined
//! values"), so that no NaN or infinity can come out of finite inputs.

use crate::real::{Real, V3};

/// `dot(v, v)` below this is treated as a zero vector by [`safe_normalize`]. Chosen well above
/// f32's smallest normal (1.2e-38) so the GPU (which may flush denormals) and the CPU agree.
pub const NORMALIZE_MIN_LENGTH_SQUARED: f64 = 1e-30;

/// `normalize(v)`, defined as the zero vector where `dot(v, v) < 1e-30` (or is not finite).
pub fn safe_normalize<T: Real>(v: V3<T>) -> V3<T> {
    let d = v.dot(v);
    if !(d >= T::from_f64(NORMALIZE_MIN_LENGTH_SQUARED)) || !d.is_finite() {
        return V3::ZERO;
    }
    v.scale(T::ONE / d.sqrt())
}

/// `pow(x, e)` made total: `pow(x, 0) = 1` (also for `x = 0`), `pow(0, e) = 0` for `e ≠ 0`, and
/// a negative base takes the odd extension `−pow(−x, e)`. Exponents are never negative in
/// Verity (the scene file refuses them).
pub fn safe_pow<T: Real>(x: T, e: T) -> T {
    if e == T::ZERO {
        T::ONE
    } else if x == T::ZERO {
        T::ZERO
    } else if x < T::ZERO {
        -(-x).powf(e)
    } else {
        x.powf(e)
    }
}

/// `smoothstep(e0, e1, x)` made total: where `e0 ≥ e1` (equal edges, or the reversed edges of a
/// Direct3D cone of 90° or more) it is the strict step `x > e1 ? 1 : 0`, so that a degenerate
/// Direct3D spot is OpenGL's hard cone `cosγ > cosδ`.
pub fn spot_smoothstep<T: Real>(e0: T, e1: T, x: T) -> T {
    if e0 >= e1 {
        return if x > e1 { T::ONE } else { T::ZERO };
    }
    let t = ((x - e0) / (e1 - e0)).clamp(T::ZERO, T::ONE);
    t * t * (T::from_f64(3.0) - T::from_f64(2.0) * t)
}

/// `reflect(i, n) = i − 2·dot(n, i)·n`.
pub fn reflect<T: Real>(i: V3<T>, n: V3<T>) -> V3<T> {
    i - n.scale(T::from_f64(2.0) * n.dot(i))
}

/// Diffuse factor `max(dot(N, L), 0)`.
pub fn diffuse_factor<T: Real>(n: V3<T>, l: V3<T>) -> T {
    n.dot(l).max(T::ZERO)
}

/// Phong highlight `max(dot(reflect(−L, N), O), 0)^shininess`, 0 where `dot(N, L) ≤ 0`.
///
/// The cosine is also held at 1 from above: the dot product of two unit vectors rounds a few ulps
/// past 1 when they are nearly parallel, and a shininess of up to 1000 would carry that above 1.
pub fn phong_specular<T: Real>(n: V3<T>, l: V3<T>, o: V3<T>, shininess: T) -> T {
    if n.dot(l) <= T::ZERO {
        return T::ZERO;
    }
    safe_pow(reflect(-l, n).dot(o).clamp(T::ZERO, T::ONE), shininess)
}

/// Blinn highlight `max(dot(normalize(L + O), N), 0)^shininess`, 0 where `dot(N, L) ≤ 0`; the
/// cosine held at 1 from above as in [`phong_specular`].
pub fn blinn_specular<T: Real>(n: V3<T>, l: V3<T>, o: V3<T>, shininess: T) -> T {
    if n.dot(l) <= T::ZERO {
        return T::ZERO;
    }
    safe_pow(safe_normalize(l + o).dot(n).clamp(T::ZERO, T::ONE), shininess)
}

/// `cos(opening)` of a spot opening given in degrees.
pub fn spot_cos_cutoff<T: Real>(opening_degrees: T) -> T {
    (opening_degrees * T::from_f64(std::f64::consts::PI / 180.0)).cos()
}

/// OpenGL-style spot factor: 0 outside the cone (`cosγ ≤ cosδ`), inside `max(cosγ, 0)^c` (a
/// negative `cosγ`, possible only for openings past 90°, is clamped to 0 first).
pub fn spot_factor_opengl<T: Real>(cos_gamma: T, cos_delta: T, exponent: T) -> T {
    if cos_gamma <= cos_delta {
        return T::ZERO;
    }
    safe_pow(cos_gamma.max(T::ZERO), exponent)
}

/// Direct3D-style spot factor, as the assignment's annex B.2 writes it:
/// `spot_smoothstep(cosδ^(1.01 + c/2), cosδ, cosγ)`, evaluated for every `cosγ` (not gated by
/// the inner cone). For openings below 90° the outer edge `cosδ^(1.01 + c/2)` lies below the
/// inner one: 1 at and inside the inner cone (`cosγ ≥ cosδ`), 0 at and past the outer cone, a
/// smooth fall-off between that widens as `c` grows. Where the edges meet (opening 0° or 90°,
/// or `cosδ` so close to 1 that the power rounds onto it) or reverse (openings past 90°: the
/// outer edge of a negative `cosδ`, through [`safe_pow`]'s odd extension, lies above the inner
/// one), [`spot_smoothstep`]'s step makes it OpenGL's hard cone `cosγ > cosδ`.
pub fn spot_factor_direct3d<T: Real>(cos_gamma: T, cos_delta: T, exponent: T) -> T {
    spot_factor_direct3d_with(cos_gamma, cos_delta, exponent, D3D_STATEMENT)
}

/// [`spot_factor_direct3d`] with the outer cone's exponent `d3d[0] + d3d[1] · c` (the
/// statement's: [`D3D_STATEMENT`]).
pub fn spot_factor_direct3d_with<T: Real>(cos_gamma: T, cos_delta: T, exponent: T, d3d: [f64; 2]) -> T {
    let outer = spot_direct3d_outer_with(cos_delta, exponent, d3d);
    spot_smoothstep(outer, cos_delta, cos_gamma)
}

/// `cos θouter = cosδ^(1.01 + c/2)`: the cosine of the Direct3D spot's outer cone.
pub fn spot_direct3d_outer<T: Real>(cos_delta: T, exponent: T) -> T {
    spot_direct3d_outer_with(cos_delta, exponent, D3D_STATEMENT)
}

/// [`spot_direct3d_outer`] with the exponent `d3d[0] + d3d[1] · c`.
pub fn spot_direct3d_outer_with<T: Real>(cos_delta: T, exponent: T, d3d: [f64; 2]) -> T {
    safe_pow(cos_delta, T::from_f64(d3d[0]) + exponent * T::from_f64(d3d[1]))
}

/// Which spot model is evaluated, if any.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SpotModel {
    /// No spotlights: every spot factor is 1.
    Off,
    /// `cosγ^c` inside the cone.
    #[serde(rename = "opengl")]
    OpenGl,
    /// smoothstep between the outer and inner cone.
    #[serde(rename = "direct3d")]
    Direct3D,
}

impl SpotModel {
    /// All models, off first.
    pub const ALL: [SpotModel; 3] = [SpotModel::Off, SpotModel::OpenGl, SpotModel::Direct3D];

    /// Its name in options and files: `off`, `opengl`, `direct3d`.
    pub fn name(self) -> &'static str {
        match self {
            SpotModel::Off => "off",
            SpotModel::OpenGl => "opengl",
            SpotModel::Direct3D => "direct3d",
        }
    }
}

/// The material terms of the lighting block.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShadingMaterial<T> {
    /// Emitted colour.
    pub emission: V3<T>,
    /// Ambient reflectance.
    pub ambient: V3<T>,
    /// Diffuse reflectance.
    pub diffuse: V3<T>,
    /// Specular reflectance.
    pub specular: V3<T>,
    /// Specular exponent (≥ 0).
    pub shininess: T,
}

/// One light, in view space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShadingLight<T> {
    /// Ambient colour.
    pub ambient: V3<T>,
    /// Diffuse colour.
    pub diffuse: V3<T>,
    /// Specular colour.
    pub specular: V3<T>,
    /// `(view · (position, 1)).xyz`.
    pub position: V3<T>,
    /// `D = normalize(mat3(view) · −spot_direction)`: points from the cone back to the light.
    pub spot_axis: V3<T>,
}

/// The switches and spot parameters of the lighting block.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShadingSettings<T> {
    /// `light_model_ambient`.
    pub global_ambient: V3<T>,
    /// Blinn instead of Phong highlights.
    pub blinn: bool,
    /// Spot model.
    pub spot: SpotModel,
    /// Spot exponent `c` (≥ 0).
    pub spot_exponent: T,
    /// `cosδ`, from [`spot_cos_cutoff`].
    pub cos_cutoff: T,
    /// The Direct3D outer cone's exponent `base + slope · c`: the statement's `[1.01, ½]`
    /// ([`D3D_STATEMENT`]) unless a parameter sets them (`crate::formula::Formula`).
    pub d3d_exponent: [f64; 2],
}

/// The statement's Direct3D outer-cone exponent `1.01 + c/2`, as `[base, slope]`.
pub const D3D_STATEMENT: [f64; 2] = [1.01, 0.5];

/// The four components of the lighting equation, before the maps are applied.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Components<T> {
    /// `mat.emission`.
    pub emission: V3<T>,
    /// `mat.ambient · light_model_ambient + Σ spot_i · mat.ambient · ambient_i`.
    pub ambient: V3<T>,
    /// `Σ spot_i · mat.diffuse · diffuse_i · NdotL_i`.
    pub diffuse: V3<T>,
    /// `Σ spot_i · mat.specular · specular_i · spec_i`.
    pub specular: V3<T>,
}

impl<T: Real> Components<T> {
    /// `a·wa + b·wb + c·wc`: the barycentric blend that Gouraud interpolation computes.
    pub fn blend(c: [&Self; 3], w: [T; 3]) -> Self {
        let mix = |f: fn(&Self) -> V3<T>| {
            f(c[0]).scale(w[0]) + f(c[1]).scale(w[1]) + f(c[2]).scale(w[2])
        };
        Self {
            emission: mix(|c| c.emission),
            ambient: mix(|c| c.ambient),
            diffuse: mix(|c| c.diffuse),
            specular: mix(|c| c.specular),
        }
    }
}

/// The spot factor of one light at a point, `L` pointing from the point to the light.
pub fn spot_factor<T: Real>(l: V3<T>, light: &ShadingLight<T>, s: &ShadingSettings<T>) -> T {
    match s.spot {
        SpotModel::Off => T::ONE,
        SpotModel::OpenGl => spot_factor_opengl(l.dot(light.spot_axis), s.cos_cutoff, s.spot_exponent),
        SpotModel::Direct3D => {
            spot_factor_direct3d_with(l.dot(light.spot_axis), s.cos_cutoff, s.spot_exponent, s.d3d_exponent)
        }
    }
}

/// The four components at view-space point `p` with normal `n` (normalized here with
/// [`safe_normalize`]; pass it as interpolated).
pub fn light_components<T: Real>(
    p: V3<T>,
    n: V3<T>,
    mat: &ShadingMaterial<T>,
    lights: &[ShadingLight<T>],
    s: &ShadingSettings<T>,
) -> Components<T> {
    let n = safe_normalize(n);
    let o = safe_normalize(-p);
    let mut c = Components {
        emission: mat.emission,
        ambient: mat.ambient.mul_elem(s.global_ambient),
        diffuse: V3::ZERO,
        specular: V3::ZERO,
    };
    for light in lights {
        let l = safe_normalize(light.position - p);
        let spot = spot_factor(l, light, s);
        let spec = if s.blinn {
            blinn_specular(n, l, o, mat.shininess)
        } else {
            phong_specular(n, l, o, mat.shininess)
        };
        c.ambient = c.ambient + mat.ambient.mul_elem(light.ambient).scale(spot);
        c.diffuse = c.diffuse + mat.diffuse.mul_elem(light.diffuse).scale(spot * diffuse_factor(n, l));
        c.specular = c.specular + mat.specular.mul_elem(light.specular).scale(spot * spec);
    }
    c
}

/// The face normal `cross(v1 − v0, v2 − v0)` of view-space positions and the centroid at which
/// Flat shading evaluates a face. A degenerate face has the zero normal (so only emission and
/// ambient light it).
pub fn flat_face_inputs<T: Real>(v: [V3<T>; 3]) -> (V3<T>, V3<T>) {
    let third = T::ONE / T::from_f64(3.0);
    let centroid = (v[0] + v[1] + v[2]).scale(third);
    (centroid, safe_normalize((v[1] - v[0]).cross(v[2] - v[0])))
}

/// Final colour `emission + (ambient + diffuse) · diffuse_map.rgb + specular · specular_map`
/// (before the colour target clamps it). Without maps both factors are 1.
pub fn combine_components<T: Real>(c: &Components<T>, diffuse_map: V3<T>, specular_map: T) -> V3<T> {
    c.emission + (c.ambient + c.diffuse).mul_elem(diffuse_map) + c.specular.scale(specular_map)
}

/// Texels with alpha below this are discarded (diffuse maps, glass, textured unlit objects).
pub const ALPHA_DISCARD_THRESHOLD: f32 = 0.3;

#[cfg(test)]
#[path = "shading_tests.rs"]
mod tests;
