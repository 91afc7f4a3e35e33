//! Texture sampling as the GPU samples an `Rgba8Unorm` texture with the texture's sampler
//! state ([`scene::texture::Sampler`]: filter, mipmaps, addressing) — including the level of
//! detail, which a GPU derives from the 2×2 pixel quad a fragment is shaded in.
//!
//! - Values are `texel / 255`; addressing wraps (`i mod size`) or clamps to the edge texels
//!   (`clamp(i, 0, size − 1)`), per the sampler.
//! - Linear (bilinear): texel centres at `(i + 0.5) / size`, i.e. `x = u·w − 0.5`, weights
//!   `fract(x)`. Nearest: texel `⌊u·w⌋`.
//! - No mipmaps: level 0, whatever the footprint (`GL_LINEAR` minification; the original's
//!   lightmaps, rock, monkeys, glass and sky). The quad's derivatives are then not needed and
//!   not computed.
//! - Linear mipmaps (trilinear): `λ = log2(ρ)`, `ρ = max(|∂uv/∂x · size|, |∂uv/∂y · size|)`
//!   (lengths of the derivative vectors in texels), clamped to `[0, levels − 1]`; the two levels
//!   `⌊λ⌋` and `⌊λ⌋ + 1` blended by `fract(λ)`. Nearest mipmap: level `⌈λ + ½⌉ − 1` (Vulkan's
//!   rounding). A non-finite derivative (a neighbour ray parallel to the triangle's plane)
//!   takes the coarsest level, the limit of a growing footprint.
//! - Derivatives: the GPU's fine derivatives within the quad. For pixel `(x, y)` and the
//!   triangle it samples, with quad origin `(x0, y0) = (x & !1, y & !1)`:
//!   `ddx = uv(x0 + 1, y) − uv(x0, y)`, `ddy = uv(x, y0 + 1) − uv(x, y0)`, where `uv(i, j)` is
//!   the triangle's uv at the point where the ray through pixel centre `(i, j)` meets the
//!   triangle's *plane* (barycentrics extrapolated outside the triangle, as helper lanes do).
//!   Sub-pixel samples use their pixel's derivatives. Each neighbour evaluation counts as one
//!   texture-derivative ray in the stats (counted by the callers, with the lookups).
//!
//! Implementation-defined on a GPU and chosen here: exact f64 filter weights (hardware rounds
//! them to a few bits of sub-texel precision), the exact `log2` (no LOD approximation or
//! quantization), fine rather than coarse derivatives, and no anisotropic filtering.

use scene::texture::{Filter, Mipmaps, Wrap};
use scene::{Image, Texture};

pub use crate::counts::TextureCounters;

/// Texel `(x, y)` of `level` with repeat addressing, as `texel / 255`.
#[inline]
pub fn texel(level: &Image, x: i64, y: i64) -> [f64; 4] {
    let (w, h) = (level.width as i64, level.height as i64);
    let i = ((y.rem_euclid(h) * w + x.rem_euclid(w)) * 4) as usize;
    let p = &level.rgba[i..i + 4];
    // `c / 255`, correctly rounded, as the unorm conversion is specified.
    [p[0] as f64 / 255.0, p[1] as f64 / 255.0, p[2] as f64 / 255.0, p[3] as f64 / 255.0]
}

#[inline]
fn lerp4(a: [f64; 4], b: [f64; 4], t: f64) -> [f64; 4] {
    [a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t, a[2] + (b[2] - a[2]) * t, a[3] + (b[3] - a[3]) * t]
}

/// `floor(x)` without a libm call (the baseline x86-64 target has no SSE4.1 `roundsd`).
#[inline]
fn floor(x: f64) -> f64 {
    // Beyond 2^52 every f64 is an integer (and NaN falls through).
    if x.is_nan() || x.abs() >= 4_503_599_627_370_496.0 {
        return x;
    }
    let t = x as i64 as f64;
    if t > x {
        t - 1.0
    } else {
        t
    }
}

/// Texel columns (or rows) `⌊x⌋` and `⌊x⌋ + 1` for a floored coordinate `x0`, wrapped
/// (`mod n`; a mask for power-of-two sizes) or clamped to `0..n`.
#[inline(always)]
fn texel_pair(x0: f64, n: u32, wrap: Wrap) -> (usize, usize) {
    // A saturating cast keeps absurd coordinates finite; wrapping brings them in range.
    let i = x0 as i64;
    match wrap {
        Wrap::ClampToEdge => {
            let last = n as i64 - 1;
            (i.clamp(0, last) as usize, i.saturating_add(1).clamp(0, last) as usize)
        }
        Wrap::Repeat if n.is_power_of_two() => {
            let m = n as i64 - 1;
            ((i & m) as usize, (i.wrapping_add(1) & m) as usize)
        }
        Wrap::Repeat => {
            let a = i.rem_euclid(n as i64) as usize;
            (a, if a + 1 == n as usize { 0 } else { a + 1 })
        }
    }
}

/// One level filtered at `uv`, in texel units (0..=255): bilinear (texel centres at
/// `(i + 0.5) / size`, the four texels weighted by `fract`) or nearest (texel `⌊u·w⌋`),
/// addressed by `wrap`.
#[inline(always)]
fn filter_texels(level: &Image, uv: [f64; 2], filter: Filter, wrap: Wrap) -> [f64; 4] {
    let finite = |v: f64| if v.is_finite() { v } else { 0.0 };
    let w = level.width as usize;
    let px = |x: usize, y: usize| {
        let i = (y * w + x) * 4;
        let p: [u8; 4] = level.rgba[i..i + 4].try_into().expect("4 bytes");
        p.map(f64::from)
    };
    if filter == Filter::Nearest {
        let (xa, _) = texel_pair(floor(finite(uv[0]) * level.width as f64), level.width, wrap);
        let (ya, _) = texel_pair(floor(finite(uv[1]) * level.height as f64), level.height, wrap);
        return px(xa, ya);
    }
    let x = finite(uv[0]) * level.width as f64 - 0.5;
    let y = finite(uv[1]) * level.height as f64 - 0.5;
    let (x0, y0) = (floor(x), floor(y));
    let (fx, fy) = (x - x0, y - y0);
    let (xa, xb) = texel_pair(x0, level.width, wrap);
    let (ya, yb) = texel_pair(y0, level.height, wrap);
    let top = lerp4(px(xa, ya), px(xb, ya), fx);
    let bottom = lerp4(px(xa, yb), px(xb, yb), fx);
    lerp4(top, bottom, fy)
}

/// Bilinear filter of one level at `uv` with repeat addressing, in texel units.
#[inline(always)]
fn bilinear_texels(level: &Image, uv: [f64; 2]) -> [f64; 4] {
    filter_texels(level, uv, Filter::Linear, Wrap::Repeat)
}

#[inline]
fn unorm(v: [f64; 4]) -> [f64; 4] {
    [v[0] / 255.0, v[1] / 255.0, v[2] / 255.0, v[3] / 255.0]
}

/// Bilinear sample of one level at `uv` (texel centres at `(i + 0.5) / size`, wrapping): the
/// four texels weighted by `fract`, then `/ 255` (so a weight of 1 returns `c / 255` exactly).
#[inline]
pub fn bilinear(level: &Image, uv: [f64; 2]) -> [f64; 4] {
    unorm(bilinear_texels(level, uv))
}

/// The level of detail `λ` for uv derivatives `ddx`, `ddy` (see the module docs); 0 for a
/// texture sampled without mipmaps.
pub fn lod(texture: &Texture, ddx: [f64; 2], ddy: [f64; 2]) -> f64 {
    lod_biased(texture, ddx, ddy, 0.0)
}

/// [`lod`] with `bias` added before the clamp to the chain's levels, as a GPU adds a sampler's
/// or `textureSampleBias`'s (`scene::Formula::lod_bias`, 0 unless a parameter sets it).
pub fn lod_biased(texture: &Texture, ddx: [f64; 2], ddy: [f64; 2], bias: f64) -> f64 {
    if !texture.sampler.uses_lod() {
        return 0.0;
    }
    let (w, h) = texture.size();
    let (w, h) = (w as f64, h as f64);
    let max = (texture.levels.len() - 1) as f64;
    // Squared lengths: log2(ρ) = log2(ρ²) / 2, one logarithm and no square root.
    let len2 = |d: [f64; 2]| (d[0] * w) * (d[0] * w) + (d[1] * h) * (d[1] * h);
    let (rx2, ry2) = (len2(ddx), len2(ddy));
    if !(rx2.is_finite() && ry2.is_finite()) {
        return max;
    }
    let rho2 = rx2.max(ry2);
    if rho2 <= 1.0 && bias <= 0.0 {
        return 0.0;
    }
    (0.5 * rho2.log2() + bias).clamp(0.0, max)
}

/// `texture` sampled at `uv` and level of detail `lod` (from [`lod`]) with its sampler state:
/// filter, mipmaps, addressing.
pub fn sample(texture: &Texture, uv: [f64; 2], lod: f64) -> [f64; 4] {
    let sampler = texture.sampler;
    let last = texture.levels.len() - 1;
    let lod = lod.clamp(0.0, last as f64);
    let one = |level: usize| filter_texels(&texture.levels[level], uv, sampler.filter, sampler.wrap);
    match sampler.mipmaps {
        Mipmaps::None => unorm(one(0)),
        // ⌈λ + ½⌉ − 1: λ = 0.5 still takes level 0.
        Mipmaps::Nearest => unorm(one(((lod + 0.5).ceil() - 1.0).max(0.0) as usize)),
        Mipmaps::Linear => {
            let d = floor(lod);
            let f = lod - d;
            let d = d as usize;
            let a = one(d);
            if f == 0.0 || d >= last {
                return unorm(a);
            }
            unorm(lerp4(a, one(d + 1), f))
        }
    }
}


pub use crate::settings::Bound;

/// How far the level of detail may stray from the range of `ρ`'s allowed approximations, either
/// way: the implementation's `log2` and the fixed-point fraction between two levels (Vulkan's
/// `mipmapPrecisionBits` is at least 4; half a step of 4 bits is 1/32, doubled for the `log2`).
pub const LOD_PRECISION: f64 = 1.0 / 16.0;

/// How far a texture coordinate may stray, in texels of the level, either way: filter weights of
/// 4 bits of sub-texel precision (Vulkan's `subTexelPrecisionBits` minimum), rounded: half a
/// step of 1/16.
pub const SUBTEXEL_PRECISION: f64 = 1.0 / 32.0;

/// The range `[λ_lo, λ_hi]` of levels of detail an implementation may take for a pixel whose
/// quad has the uv differences `ddx` (of its two rows) and `ddy` (of its two columns): OpenGL
/// lets `ρ` be any continuous, monotone `f` with `max(m_u, m_v) ≤ f ≤ m_u + m_v`
/// (`m_u = max(|∂u/∂x|, |∂u/∂y|)`, `m_v` alike, in texels), from fine or coarse derivatives
/// (either row, either column), and `λ` carries [`LOD_PRECISION`]; then `bias`, and the clamp to
/// the chain. A non-finite derivative takes the coarsest level, as [`lod`] does.
pub fn lod_range(texture: &Texture, ddx: [[f64; 2]; 2], ddy: [[f64; 2]; 2], bias: f64) -> [f64; 2] {
    let (w, h) = texture.size();
    let (w, h) = (w as f64, h as f64);
    let max = (texture.levels.len() - 1) as f64;
    let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
    for dx in ddx {
        for dy in ddy {
            let mu = (dx[0] * w).abs().max((dy[0] * w).abs());
            let mv = (dx[1] * h).abs().max((dy[1] * h).abs());
            if !(mu.is_finite() && mv.is_finite()) {
                return [max, max];
            }
            lo = lo.min(mu.max(mv));
            hi = hi.max(mu + mv);
        }
    }
    let log = |r: f64| if r > 0.0 { r.log2() } else { f64::NEG_INFINITY };
    let clamp = |l: f64| l.clamp(0.0, max);
    [clamp(log(lo) - LOD_PRECISION + bias), clamp(log(hi) + LOD_PRECISION + bias)]
}

/// Per channel, the lowest and highest value one level filtered at `uv` may take with
/// [`SUBTEXEL_PRECISION`], in texel units: the filter evaluated at each coordinate within the
/// precision's box that can hold an extreme (its corners and, for a linear filter, the texel
/// centres inside it, where the piecewise-bilinear filter has its kinks).
fn level_range(level: &Image, uv: [f64; 2], filter: Filter, wrap: Wrap) -> ([f64; 4], [f64; 4]) {
    let axis = |u: f64, n: u32| -> Vec<f64> {
        let n = n as f64;
        let (a, b) = (u - SUBTEXEL_PRECISION / n, u + SUBTEXEL_PRECISION / n);
        let mut at = vec![a, b];
        if filter == Filter::Linear && u.is_finite() {
            // Texel centres (k + ½) / n strictly inside (a, b).
            let k = floor(b * n - 0.5);
            let centre = (k + 0.5) / n;
            if centre > a && centre < b {
                at.push(centre);
            }
        }
        at
    };
    let (us, vs) = (axis(uv[0], level.width), axis(uv[1], level.height));
    let (mut lo, mut hi) = ([f64::INFINITY; 4], [f64::NEG_INFINITY; 4]);
    for &u in &us {
        for &v in &vs {
            let c = filter_texels(level, [u, v], filter, wrap);
            for k in 0..4 {
                lo[k] = lo[k].min(c[k]);
                hi[k] = hi[k].max(c[k]);
            }
        }
    }
    (lo, hi)
}

/// `texture` (mipmapped) sampled at `uv` taking the `bound` end of what an implementation may
/// return for levels of detail in `lods` (from [`lod_range`]): per colour channel the lowest
/// ([`Bound::Low`]) or highest ([`Bound::High`]) value over the levels of detail, the sub-texel
/// precision and (where the caller passes the chain of [`bound_chain`]) the chain's rounding.
/// Trilinear filtering is linear in the fraction between two levels, so its extremes over the
/// range lie at the range's ends and at the whole levels inside it. Alpha is the contract's
/// (at `contract_lod`, exact weights): it decides coverage, not an interval of colour.
/// [`Bound::Contract`] is [`sample`] at `contract_lod`.
pub fn sample_bound(texture: &Texture, uv: [f64; 2], lods: [f64; 2], contract_lod: f64, bound: Bound) -> [f64; 4] {
    let contract = sample(texture, uv, contract_lod);
    let pick: fn(f64, f64) -> f64 = match bound {
        Bound::Contract => return contract,
        Bound::Low => f64::min,
        Bound::High => f64::max,
    };
    let sampler = texture.sampler;
    let last = texture.levels.len() - 1;
    let mut levels: Vec<(usize, [f64; 4])> = vec![];
    let mut level = |d: usize| -> [f64; 4] {
        if let Some(&(_, v)) = levels.iter().find(|(k, _)| *k == d) {
            return v;
        }
        let (lo, hi) = level_range(&texture.levels[d], uv, sampler.filter, sampler.wrap);
        let v = if bound == Bound::Low { lo } else { hi };
        levels.push((d, v));
        v
    };
    let mut out = [f64::NAN; 3];
    let mut take = |v: [f64; 4]| {
        for k in 0..3 {
            out[k] = if out[k].is_nan() { v[k] } else { pick(out[k], v[k]) };
        }
    };
    let [lo, hi] = lods;
    match sampler.mipmaps {
        Mipmaps::None => take(level(0)),
        Mipmaps::Nearest => {
            let nearest = |l: f64| (((l + 0.5).ceil() - 1.0).max(0.0) as usize).min(last);
            for d in nearest(lo)..=nearest(hi) {
                take(level(d));
            }
        }
        Mipmaps::Linear => {
            let mut knots = vec![lo, hi];
            let mut k = floor(lo) + 1.0;
            while k < hi {
                knots.push(k);
                k += 1.0;
            }
            for l in knots {
                let d = floor(l);
                let f = l - d;
                let d = d as usize;
                let a = level(d);
                if f == 0.0 || d >= last {
                    take(a);
                } else {
                    take(lerp4(a, level(d + 1), f));
                }
            }
        }
    }
    [out[0] / 255.0, out[1] / 255.0, out[2] / 255.0, contract[3]]
}

/// `texture` with its generated levels (1 and up) rebuilt at the `bound` end of the chain's
/// rounding: each texel of level `k` the 2×2 box mean of level `k − 1` (the same footprint as
/// `scene::Image::downsample`), rounded down ([`Bound::Low`]) or up ([`Bound::High`]) instead of
/// to the nearest, from the previous bound level; alpha kept from the contract's chain. The
/// contract's chain (rounded to the nearest at every level) lies between the two, level by
/// level. `glGenerateMipmap` names no filter: the bound holds for a box filter that rounds
/// either way, the filter the specification recommends and Mesa uses; a driver with another
/// filter shape is outside it and shows as a difference.
pub fn bound_chain(texture: &Texture, bound: Bound) -> Texture {
    let add = match bound {
        Bound::Contract => return texture.clone(),
        Bound::Low => 0,
        Bound::High => 3,
    };
    let mut levels = vec![texture.levels[0].clone()];
    for k in 1..texture.levels.len() {
        let mut next = levels[k - 1].downsample_adding(add);
        // Alpha decides coverage: the contract's.
        for (a, &c) in next.rgba.iter_mut().zip(&texture.levels[k].rgba).skip(3).step_by(4) {
            *a = c;
        }
        levels.push(next);
    }
    Texture { levels, ..texture.clone() }
}
