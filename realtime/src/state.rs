//! The vocabulary of pipeline state: what a draw is for ([`DrawRole`]) and the fixed-function
//! state the frame contract gives it ([`StatePlan`]: depth, culling, blending, stencil, the
//! mask channel), as plain values the passes, the catalogue of mistakes and the plan share.
//!
//! It sits below all of them: each pass module ([`crate::opaque`], [`crate::halo`],
//! [`crate::glass`]) builds its step's state from these words, [`crate::mutants`] changes them
//! as a mistake does, and [`crate::plan`] composes them into each draw's pipeline key; the
//! renderer translates them into wgpu's. Nothing here knows a pass.

use scene::Pass;
use serde::Serialize;
use std::fmt;

/// A depth or stencil comparison.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Compare {
    /// Passes where the new value is less.
    Less,
    /// Always passes.
    Always,
    /// Passes where equal (stencil: `(stencil & read_mask) == (reference & read_mask)`).
    Equal,
    /// Passes where not equal: only with the `halo-stencil-inverted` mistake injected.
    NotEqual,
}

/// A stencil operation.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum StencilOp {
    /// Leaves the value.
    Keep,
    /// Writes the reference (through the write mask).
    Replace,
}

/// Face culling.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Cull {
    /// Back faces culled (front faces are counter-clockwise).
    Back,
    /// Both sides drawn.
    None,
    /// Front faces culled: only with the `glass-culls-front` mistake injected.
    Front,
}

/// Colour blending.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Blend {
    /// `src·α + dst·(1 − α)`, for colour and alpha alike.
    AlphaOver,
    /// `src·α + dst`: only with the `glass-blend-additive` mistake injected.
    Additive,
    /// `src + dst·(1 − α)`: only with `glass-blend-premultiplied`.
    Premultiplied,
    /// `src·(1 − α) + dst·α`: only with `glass-blend-factors-swapped`.
    FactorsSwapped,
}

/// Which channel of the mask target a draw writes (with A = 255).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum MaskChannel {
    /// R = object index + 1 (opaque objects, halo objects, light markers).
    Object,
    /// G = halo stencil bit + 1.
    Halo,
    /// B = glass object index + 1.
    Glass,
}

/// The stencil state of a pipeline (front and back faces alike).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
pub struct StencilPlan {
    /// Comparison of `reference & read_mask` with `stencil & read_mask`.
    pub compare: Compare,
    /// Reference value the draw sets.
    pub reference: u32,
    /// Read mask.
    pub read_mask: u32,
    /// Write mask.
    pub write_mask: u32,
    /// Where the stencil test fails.
    pub fail_op: StencilOp,
    /// Where the stencil test passes and the depth test fails.
    pub depth_fail_op: StencilOp,
    /// Where both pass.
    pub pass_op: StencilOp,
}

/// The fixed-function state of a pipeline.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
pub struct StatePlan {
    /// Depth comparison.
    pub depth_compare: Compare,
    /// Depth writes.
    pub depth_write: bool,
    /// Culling; front faces are counter-clockwise.
    pub cull: Cull,
    /// Blending of the colour target, if any.
    pub blend: Option<Blend>,
    /// Stencil test, if any (only halo pipelines have one).
    pub stencil: Option<StencilPlan>,
    /// The mask target's channel this pipeline writes.
    pub mask: MaskChannel,
}

/// What a draw is for: the step of the frame contract it belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(tag = "role", rename_all = "snake_case")]
pub enum DrawRole {
    /// Step 1: an opaque object without a halo.
    Opaque,
    /// Step 2: an object with a halo, marking its stencil bit.
    HaloObject {
        /// Its stencil bit.
        bit: u32,
        /// Ally (replaces on depth failure too) or enemy.
        ally: bool,
    },
    /// Step 3: glass.
    Glass,
    /// Step 4: the halo itself.
    Halo {
        /// The object's stencil bit.
        bit: u32,
        /// Ally (depth test always) or enemy (depth test less).
        ally: bool,
    },
    /// Step 5: a light marker.
    LightMarker,
}

impl DrawRole {
    /// The step of the frame contract this role's draws belong to.
    pub fn pass(self) -> Pass {
        match self {
            DrawRole::Opaque => Pass::Opaque,
            DrawRole::HaloObject { .. } => Pass::HaloObjects,
            DrawRole::Glass => Pass::Glass,
            DrawRole::Halo { .. } => Pass::Halos,
            DrawRole::LightMarker => Pass::LightMarkers,
        }
    }

    /// How a pipeline label names the role, e.g. `halo object: ally (bit 0)`.
    pub(crate) fn label(self) -> String {
        let who = |ally: bool| if ally { "ally" } else { "enemy" };
        match self {
            DrawRole::Opaque => "opaque".into(),
            DrawRole::HaloObject { bit, ally } => format!("halo object: {} (bit {bit})", who(ally)),
            DrawRole::Glass => "glass".into(),
            DrawRole::Halo { bit, ally } => format!("halo: {} (bit {bit})", who(ally)),
            DrawRole::LightMarker => "light marker".into(),
        }
    }
}

fn compare_name(c: Compare) -> &'static str {
    match c {
        Compare::Less => "less",
        Compare::Always => "always",
        Compare::Equal => "equal",
        Compare::NotEqual => "not-equal",
    }
}

fn op_name(o: StencilOp) -> &'static str {
    match o {
        StencilOp::Keep => "keep",
        StencilOp::Replace => "replace",
    }
}

impl fmt::Display for StatePlan {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "depth {} write {}, cull {}",
            compare_name(self.depth_compare),
            if self.depth_write { "on" } else { "off" },
            match self.cull {
                Cull::Back => "back",
                Cull::None => "none",
                Cull::Front => "front",
            }
        )?;
        match self.blend {
            Some(Blend::AlphaOver) => write!(f, ", blend src·α + dst·(1−α)")?,
            Some(Blend::Additive) => write!(f, ", blend src·α + dst")?,
            Some(Blend::Premultiplied) => write!(f, ", blend src + dst·(1−α)")?,
            Some(Blend::FactorsSwapped) => write!(f, ", blend src·(1−α) + dst·α")?,
            None => {}
        }
        match self.stencil {
            None => write!(f, ", no stencil"),
            Some(s) => write!(
                f,
                ", stencil {} ref {:#04x} read {:#04x} write {:#04x} fail {} depth-fail {} pass {}",
                compare_name(s.compare),
                s.reference,
                s.read_mask,
                s.write_mask,
                op_name(s.fail_op),
                op_name(s.depth_fail_op),
                op_name(s.pass_op)
            ),
        }
    }
}
