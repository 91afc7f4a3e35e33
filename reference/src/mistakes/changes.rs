//! What each entry of the catalogue changes of a frame ([`Changes`]): the layer it plugs into.

use scene::mutants::Mutant::*;
use scene::mutants::Mutants;

/// What of a frame an entry of the catalogue changes: the layer it plugs into. A hypothesis
/// renders again only the pixels whose contract depended on it ([`crate::Contract`]), so every
/// entry declares it here (the match is exhaustive: a new entry does not compile without).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Changes {
    /// The shading of lit surfaces: the lighting equation, its inputs, the maps.
    pub lit: bool,
    /// The shading of the light markers.
    pub markers: bool,
    /// The alpha test's threshold (discards in passes 1 and 2, and the glass's).
    pub alpha: bool,
    /// The logic of passes 2 and 4 (depth tests, stencil bits, their order with pass 3).
    pub halo_passes: bool,
    /// The halo meshes (the inflated geometry of pass 4).
    pub halo_meshes: bool,
    /// The logic of pass 3 (blend, depth writes, order).
    pub glass: bool,
    /// The glass's geometry (its culled triangles).
    pub glass_mesh: bool,
    /// The sky: its matrix, depth test, place in the order, faces.
    pub sky: bool,
}

impl Changes {
    /// What `m` changes.
    pub fn of(m: scene::mutants::Mutant) -> Changes {
        let none = Changes::default();
        match m {
            NormalizeBeforeRaster | NoNormalMatrix | SpotDirNotNegated | D3dGated | OpenglNoExponent | BlinnHalfUnnormalized | SpecularWithoutNdotl
            | NoGlobalAmbient | AmbientNotSpotted | SpotFacingGate | Shininess90pct | NoEmission | WorldSpaceLights | SpecularMapIgnored
            | DiffuseMapOnSpecular | DiffuseMapOnEmission | FlatFirstVertexNormal | FlatVertex0NotCentroid | GouraudOneColour | NNegated | NObjectSpace | LNegated
            | LNotNormalized | ONegated | ONotNormalized | OAlongZ | SpotAxisWorldSpace | LightPositionWorldSpace | BlinnHalfLMinusO | ReflectLNotNegated
            | NoLightAmbient | NoDiffuse | NoSpecular | EmissionPerLight | GlobalAmbientPerLight | DiffuseTwice | SpecularTwice
            | SpecularTimesNdotl | AmbientTimesNdotl | AttenuationInverseSquare | AttenuationLinear | SpotAppliedTwice | SpecularMaterialDiffuse
            | LightSpecularIsDiffuse | LightAmbientIsDiffuse | DiffuseMapNotOnAmbient | DiffuseMapOnAllTerms | SpecularMapOnDiffuse | SpecularMapInverted
            | SpecularMapOnAmbient | DiffuseMapIgnored
            | DiffuseMapBgr | DiffuseMapSrgb | D3dLinearRamp | D3dStepAtOuterCone | D3dSmoothstepEdgesSwapped | D3dExponentGrouped | D3dExponentNoHalf | SpotCutoffInRadians
            | SpotOpeningHalved | OpenglConeInverted | SpotModelsSwapped | BlinnPhongSwapped | PhongPerVertex | GouraudPerFragment | FlatLastVertexNormal
            | FlatAveragedNormal | FlatNormalReversed | FlatLastVertexPosition | LightAmbientTwice | SpotOnRunningSum | SpotFlagIgnoredOff | SpotFlagIgnoredOn
            | BlinnFlagIgnoredPhong | BlinnFlagIgnoredBlinn | D3dFlagIgnoredOpengl | D3dFlagIgnoredDirect3d | OWorldSpace | PWorldSpace | LNormalizedPerVertex
            | ONormalizedPerVertex => Changes { lit: true, ..none },
            MarkersLit => Changes { markers: true, ..none },
            // The glass's own discard reads the threshold too.
            AlphaThreshold05 | NoAlphaDiscard => Changes { alpha: true, glass: true, ..none },
            EnemyDepthAlways | AllyDepthLess | OneStencilBit | HalosBeforeGlass | AllyNoWriteOnDepthFail | HaloStencilInverted | HaloStencilReference1
            | HaloObjectsWriteMask0 => Changes { halo_passes: true, ..none },
            HaloThickness012 | HaloNormalUnnormalized | HaloScaledNotInflated => Changes { halo_meshes: true, ..none },
            GlassWritesDepth | GlassBlendAdditive | GlassBeforeOpaque | GlassDepthAlways | GlassBlendPremultiplied | GlassBlendFactorsSwapped | GlassBlendOff
            | GlassBeforeHaloObjects => Changes { glass: true, ..none },
            GlassCullsBack | GlassCullsFront => Changes { glass_mesh: true, ..none },
            SkyKeepsTranslation | SkyDepthLess | SkyAfterGlass | SkyFacesSwapped | SkyFlipped => Changes { sky: true, ..none },
        }
    }

    /// What the set `m` changes: the union of its entries'.
    pub fn of_set(m: Mutants) -> Changes {
        scene::mutants::Mutant::ALL.iter().filter(|&&e| m.has(e)).map(|&e| Changes::of(e)).fold(Changes::default(), |a, b| a | b)
    }

    /// What a parameter that reaches `r` changes (`scene::params::Param::reach`); `None` for
    /// one that changes the whole frame (a light that moves its marker, the camera): a
    /// hypothesis with it is rendered afresh.
    pub fn of_reach(r: scene::params::Reach) -> Option<Changes> {
        use scene::params::Reach;
        let none = Changes::default();
        match r {
            // A light's colour is its marker's too.
            Reach::Shading => Some(Changes { lit: true, markers: true, ..none }),
            // As the alpha-threshold mistake: the glass's own discard reads it too.
            Reach::AlphaTest => Some(Changes { alpha: true, glass: true, ..none }),
            Reach::HaloMeshes => Some(Changes { halo_meshes: true, ..none }),
            // The glass's discard and blend read its alpha as it is shaded (its Embree scene
            // only records the candidates): pass 3's blocks again.
            Reach::Glass => Some(Changes { glass: true, ..none }),
            Reach::Frame => None,
        }
    }

    /// Whether the frame's Embree scenes must be built again (a mesh changes).
    pub fn geometry(&self) -> bool {
        self.halo_meshes || self.glass_mesh
    }
}

impl std::ops::BitOr for Changes {
    type Output = Changes;

    /// The union: what either changes.
    fn bitor(self, b: Changes) -> Changes {
        Changes {
            lit: self.lit | b.lit,
            markers: self.markers | b.markers,
            alpha: self.alpha | b.alpha,
            halo_passes: self.halo_passes | b.halo_passes,
            halo_meshes: self.halo_meshes | b.halo_meshes,
            glass: self.glass | b.glass,
            glass_mesh: self.glass_mesh | b.glass_mesh,
            sky: self.sky | b.sky,
        }
    }
}
