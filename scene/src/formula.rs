//! The constants of the annex's formulas ([`Formula`]): the statement's values, which every
//! scene starts with ([`crate::Scene::formula`]) and a parameter may set (`crate::params`). A
//! module of its own so that the model, which holds them, the lighting, which reads them, and
//! the parameters, which set them, all reach it from above.

/// The constants of the annex's formulas that a frame depends on, as the statement gives them
/// ([`Formula::STATEMENT`], the default of every scene). A build that misreads one draws the
/// frame of another value; `compare explain` fits them like the scene's values.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Formula {
    /// The constant term of the Direct3D outer cone's exponent, `cosδ^(1.01 + c/2)`: 1.01.
    pub d3d_exponent_base: f64,
    /// The factor of `c` in that exponent: ½.
    pub d3d_exponent_slope: f64,
    /// Texels with alpha below this are discarded (part 2: 0.3).
    pub alpha_threshold: f64,
    /// Added to every mipmapped texture's level of detail (0: the GPU's own, as the statement's
    /// samplers leave it).
    pub lod_bias: f64,
}

impl Formula {
    /// The statement's constants.
    pub const STATEMENT: Formula = Formula { d3d_exponent_base: 1.01, d3d_exponent_slope: 0.5, alpha_threshold: crate::shading::ALPHA_DISCARD_THRESHOLD as f64, lod_bias: 0.0 };

    /// The bits of each constant, for keys that must tell two formulas apart (pipelines).
    pub fn bits(&self) -> [u64; 4] {
        [self.d3d_exponent_base.to_bits(), self.d3d_exponent_slope.to_bits(), self.alpha_threshold.to_bits(), self.lod_bias.to_bits()]
    }
}

impl Default for Formula {
    fn default() -> Self {
        Formula::STATEMENT
    }
}
