//! Sets of the catalogue's entries ([`Mutants`]: what a renderer is asked to make together)
//! and what a set decides of a frame: the lighting modes it draws, the glass's blend, the
//! order of the steps, the sky's place.

use serde::Serialize;
use std::fmt;

use super::Mutant;

/// A set of the catalogue's mistakes (what a renderer is asked to make together; empty: the
/// contract).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct Mutants(u128);

impl Mutants {
    /// No mistake: the contract.
    pub const NONE: Mutants = Mutants(0);

    /// The set of `mistakes`.
    pub fn of(mistakes: &[Mutant]) -> Mutants {
        mistakes.iter().fold(Mutants::NONE, |s, &m| s.with(m))
    }

    /// This set and `m`.
    pub const fn with(self, m: Mutant) -> Mutants {
        Mutants(self.0 | 1 << m as u128)
    }

    /// Whether `m` is in the set.
    pub const fn has(self, m: Mutant) -> bool {
        self.0 & (1 << m as u128) != 0
    }

    /// Whether the two sets share a mistake.
    pub const fn intersects(self, other: Mutants) -> bool {
        self.0 & other.0 != 0
    }

    /// Whether the set is empty (the contract).
    pub fn is_empty(self) -> bool {
        self.0 == 0
    }

    /// How many entries it holds.
    pub fn len(self) -> usize {
        self.0.count_ones() as usize
    }

    /// The set without `m`.
    pub const fn without(self, m: Mutant) -> Mutants {
        Mutants(self.0 & !(1 << m as u128))
    }

    /// The entries of both sets.
    pub const fn union(self, other: Mutants) -> Mutants {
        Mutants(self.0 | other.0)
    }

    /// The mistakes of the set, in catalogue order.
    pub fn iter(self) -> impl Iterator<Item = Mutant> {
        Mutant::ALL.iter().copied().filter(move |&m| self.has(m))
    }
}

impl Serialize for Mutants {
    /// The names, in catalogue order.
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_seq(self.iter().map(|m| m.name()))
    }
}

impl From<Mutant> for Mutants {
    fn from(m: Mutant) -> Mutants {
        Mutants::NONE.with(m)
    }
}

impl fmt::Display for Mutants {
    /// The names joined by `+`, or `contract` for the empty set.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.is_empty() {
            return f.write_str("contract");
        }
        let names: Vec<&str> = self.iter().map(|m| m.name()).collect();
        f.write_str(&names.join("+"))
    }
}

/// The lighting modes a build with mistakes `m` draws where the scene asks for `shading`,
/// `blinn` and `spot`: a mode's flag read the wrong way, the other pipeline bound
/// (`phong-per-vertex`, `gouraud-per-fragment`, `blinn-phong-swapped`, `spot-models-swapped`),
/// or never read (`spot-flag-ignored-*`, `d3d-flag-ignored-*`, `blinn-flag-ignored-*`).
pub fn modes(shading: crate::Shading, blinn: bool, spot: crate::SpotModel, m: Mutants) -> (crate::Shading, bool, crate::SpotModel) {
    use crate::{Shading, SpotModel};
    let shading = match shading {
        Shading::Phong if m.has(Mutant::PhongPerVertex) => Shading::Gouraud,
        Shading::Gouraud if m.has(Mutant::GouraudPerFragment) => Shading::Phong,
        s => s,
    };
    let spot = match spot {
        _ if m.has(Mutant::SpotFlagIgnoredOff) => SpotModel::Off,
        SpotModel::Off if m.has(Mutant::SpotFlagIgnoredOn) => SpotModel::OpenGl,
        SpotModel::Direct3D if m.has(Mutant::D3dFlagIgnoredOpengl) => SpotModel::OpenGl,
        SpotModel::OpenGl if m.has(Mutant::D3dFlagIgnoredDirect3d) => SpotModel::Direct3D,
        SpotModel::OpenGl if m.has(Mutant::SpotModelsSwapped) => SpotModel::Direct3D,
        SpotModel::Direct3D if m.has(Mutant::SpotModelsSwapped) => SpotModel::OpenGl,
        s => s,
    };
    let blinn = if m.has(Mutant::BlinnFlagIgnoredPhong) {
        false
    } else if m.has(Mutant::BlinnFlagIgnoredBlinn) {
        true
    } else {
        blinn != m.has(Mutant::BlinnPhongSwapped)
    };
    (shading, blinn, spot)
}

/// How the glass is blended over what is behind it (`src` its colour, `α` its alpha).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum GlassBlend {
    /// `src·α + dst·(1 − α)`: the contract.
    Over,
    /// `src·α + dst` (`glass-blend-additive`).
    Additive,
    /// `src + dst·(1 − α)` (`glass-blend-premultiplied`).
    Premultiplied,
    /// `src·(1 − α) + dst·α` (`glass-blend-factors-swapped`).
    FactorsSwapped,
    /// `src`: blending off (`glass-blend-off`).
    Replace,
}

impl Mutants {
    /// The glass's blend with these mistakes (one answer to the choice: the first in
    /// catalogue order).
    pub fn glass_blend(self) -> GlassBlend {
        if self.has(Mutant::GlassBlendAdditive) {
            GlassBlend::Additive
        } else if self.has(Mutant::GlassBlendPremultiplied) {
            GlassBlend::Premultiplied
        } else if self.has(Mutant::GlassBlendFactorsSwapped) {
            GlassBlend::FactorsSwapped
        } else if self.has(Mutant::GlassBlendOff) {
            GlassBlend::Replace
        } else {
            GlassBlend::Over
        }
    }

    /// Reorders a frame's steps as the mistakes of draw order in `self` do (the steps keep
    /// their numbers, in the wrong order): the glass after the halos, before the opaque objects,
    /// or between the plain objects and the halo objects. Both renderers draw their steps in
    /// this order.
    pub fn change_order<T>(self, steps: &mut Vec<(crate::Pass, T)>) {
        use crate::Pass;
        let at = |steps: &Vec<(Pass, T)>, p: Pass| steps.iter().position(|(q, _)| *q == p);
        let Some(g) = at(steps, Pass::Glass) else { return };
        let target = if self.has(Mutant::HalosBeforeGlass) {
            at(steps, Pass::Halos).map(|h| h + 1)
        } else if self.has(Mutant::GlassBeforeOpaque) {
            Some(0)
        } else if self.has(Mutant::GlassBeforeHaloObjects) {
            at(steps, Pass::HaloObjects)
        } else {
            None
        };
        if let Some(t) = target {
            let glass = steps.remove(g);
            steps.insert(if t > g { t - 1 } else { t }, glass);
        }
    }

    /// The step the sky follows in a frame with these mistakes: the scene's `after`, or the
    /// glass with `sky-after-glass`.
    pub fn sky_after(self, scene_after: crate::Pass) -> crate::Pass {
        if self.has(Mutant::SkyAfterGlass) {
            crate::Pass::Glass
        } else {
            scene_after
        }
    }
}
