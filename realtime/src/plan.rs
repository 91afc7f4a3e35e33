//! The frame plan: what a frame runs, pass by pass, built from the scene's [`Effects`] and
//! nothing else. The renderer executes the plan it returns (each draw's pipeline comes from
//! the draw's [`PipelineKey`]), so the plan printed by `realtime render --plan` and asserted by
//! the tests is the frame that ran, not a description beside it.

use scene::{Effects, LightingEffect, MaterialKind, Pass, Scene, Shading, SpotModel, View};
use serde::Serialize;
use std::fmt;

use crate::formats::COLOR_FORMAT;
use crate::mutants::{Inject, Mutant, Mutants};
use crate::shaders::Maps;
// The state vocabulary, also at its old path here (`realtime::plan::StatePlan`, …).
pub use crate::state::{Blend, Compare, Cull, DrawRole, MaskChannel, StatePlan, StencilOp, StencilPlan};

impl DrawRole {
    /// The fixed-function state of the frame contract for this role.
    pub fn state(self) -> StatePlan {
        match self {
            DrawRole::Opaque | DrawRole::LightMarker => crate::opaque::state(),
            DrawRole::HaloObject { bit, ally } => crate::halo::object_state(bit, ally),
            DrawRole::Glass => crate::glass::state(),
            DrawRole::Halo { bit, ally } => crate::halo::halo_state(bit, ally),
        }
    }
}

/// What the fragment stage computes; selects the shader module, its entry points, its
/// bindings and its pipeline constants.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum ShaderKind {
    /// The lighting equation with the block's material.
    Lit {
        /// Shading model.
        shading: Shading,
        /// Blinn highlights (`USE_BLINN`).
        blinn: bool,
        /// Spot model (`SPOT_MODEL`).
        spot: SpotModel,
        /// The maps this object's material binds.
        maps: Maps,
    },
    /// `texture × colour`.
    Unlit {
        /// Samples a texture (else the colour alone, with no texture binding).
        textured: bool,
        /// Writes the texture alpha for blending (`GLASS`).
        glass: bool,
    },
    /// One flat colour on the inflated mesh.
    Halo,
}

impl ShaderKind {
    /// `(vertex, fragment)` entry points for `view`: the unlit and Gouraud draws of a surface
    /// view have entry points of their own (with the normal and spot-factor varyings the
    /// views need, which colour pipelines then do not carry).
    pub fn entry_points(&self, view: View) -> (&'static str, &'static str) {
        match self {
            ShaderKind::Lit { shading: Shading::Phong, .. } => ("vs_phong", "fs_phong"),
            ShaderKind::Lit { shading: Shading::Gouraud, .. } if view.is_surface() => ("vs_gouraud_view", "fs_gouraud_view"),
            ShaderKind::Lit { shading: Shading::Gouraud, .. } => ("vs_gouraud", "fs_gouraud"),
            ShaderKind::Unlit { .. } if view.is_surface() => ("vs_unlit_view", "fs_unlit_view"),
            ShaderKind::Lit { shading: Shading::Flat, .. } => ("vs_flat", "fs_flat"),
            ShaderKind::Unlit { .. } => ("vs_unlit", "fs_unlit"),
            ShaderKind::Halo => ("vs_halo", "fs_halo"),
        }
    }

    /// Pipeline-overridable constants (WGSL `override`) this pipeline sets for `view`.
    /// `VIEW` is set only for a surface view (its default is the colour; the stencil view
    /// draws the colour frame and reads the stencil after it).
    pub fn constants(&self, view: View) -> Vec<Constant> {
        let mut c = match *self {
            // Flat's fragment stage only reads per-face results: the lighting constants belong
            // to the compute pass.
            ShaderKind::Lit { shading: Shading::Flat, .. } => vec![],
            ShaderKind::Lit { blinn, spot, .. } => lighting_constants(blinn, spot),
            ShaderKind::Unlit { glass, .. } => vec![Constant { name: "GLASS", value: glass as u32 as f64 }],
            ShaderKind::Halo => return vec![],
        };
        if view.is_surface() {
            c.push(Constant { name: "VIEW", value: view.code() as f64 });
        }
        c
    }

    /// Short description, e.g. `lit phong (diffuse map, specular map)`.
    pub fn describe(&self) -> String {
        match *self {
            ShaderKind::Lit { shading, blinn, spot, maps } => {
                let mut parts = vec![if blinn { "blinn" } else { "phong highlights" }.to_string()];
                parts.push(format!("spot {}", spot_name(spot)));
                if maps.diffuse {
                    parts.push("diffuse map".into());
                }
                if maps.specular {
                    parts.push("specular map".into());
                }
                format!("lit {} ({})", shading.name(), parts.join(", "))
            }
            ShaderKind::Unlit { textured: true, .. } => "unlit textured".into(),
            ShaderKind::Unlit { textured: false, .. } => "unlit colour".into(),
            ShaderKind::Halo => "inflated mesh, flat colour".into(),
        }
    }
}

/// The pipeline constants of the lighting equation.
pub fn lighting_constants(blinn: bool, spot: SpotModel) -> Vec<Constant> {
    let spot = match spot {
        SpotModel::Off => 0.0,
        SpotModel::OpenGl => 1.0,
        SpotModel::Direct3D => 2.0,
    };
    vec![Constant { name: "USE_BLINN", value: blinn as u32 as f64 }, Constant { name: "SPOT_MODEL", value: spot }]
}

/// `constants` with `MUTANT` set for a mistake injected through it, and the annex's constants
/// where `formula` (the bits of `scene::Formula`) is not the statement's (else unchanged:
/// without an injection or a parameter set no pipeline sets them, and their WGSL defaults are
/// the contract).
pub fn with_mutant(mut constants: Vec<Constant>, inject: Mutants, formula: FormulaBits) -> Vec<Constant> {
    // The WGSL's `M_*` constants are bit indices into MUTANT_0..MUTANT_3 (`mistake(M_*)`).
    let mut words = [0u32; MUTANT_WORDS];
    for code in inject.iter().filter_map(Mutant::constant) {
        words[code as usize / 32] |= 1 << (code % 32);
    }
    if words != [0; MUTANT_WORDS] {
        for (k, w) in words.iter().enumerate() {
            constants.push(Constant { name: MUTANT_CONSTANTS[k], value: *w as f64 });
        }
    }
    if formula != scene::Formula::STATEMENT.bits() {
        let [base, slope, alpha, bias] = formula.map(f64::from_bits);
        constants.extend([
            Constant { name: "D3D_EXPONENT_BASE", value: base },
            Constant { name: "D3D_EXPONENT_SLOPE", value: slope },
            Constant { name: "ALPHA_DISCARD_THRESHOLD", value: alpha },
            Constant { name: "LOD_BIAS", value: bias },
        ]);
    }
    constants
}

/// How many 32-bit words of injected mistakes the WGSL declares (`MUTANT_0` …).
pub const MUTANT_WORDS: usize = 4;

/// The names of the WGSL's words of injected mistakes.
pub const MUTANT_CONSTANTS: [&str; MUTANT_WORDS] = ["MUTANT_0", "MUTANT_1", "MUTANT_2", "MUTANT_3"];

/// The bits of a scene's `scene::Formula` (the annex's constants), which a pipeline is
/// specialised with: part of its key.
pub type FormulaBits = [u64; 4];

/// What tells one Flat compute pipeline from another: Blinn, the spot model, an injected
/// mistake, the annex's constants.
pub type ComputeKey = (bool, SpotModel, Mutants, FormulaBits);

/// Lower-case name of a spot model.
pub fn spot_name(spot: SpotModel) -> &'static str {
    match spot {
        SpotModel::Off => "off",
        SpotModel::OpenGl => "opengl",
        SpotModel::Direct3D => "direct3d",
    }
}

/// A pipeline-overridable constant and its value.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Constant {
    /// WGSL name.
    pub name: &'static str,
    /// Value (WGSL takes every scalar as f64 here).
    pub value: f64,
}

/// Everything that tells one render pipeline from another.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct PipelineKey {
    /// Shader.
    pub shader: ShaderKind,
    /// Role (which gives the fixed-function state).
    pub role: DrawRole,
    /// Colour target format.
    pub color_format: wgpu::TextureFormat,
    /// Depth target format.
    pub depth_format: wgpu::TextureFormat,
    /// Whether the mask target is attached.
    pub masks: bool,
    /// MSAA samples per pixel of every attachment (1: no multisampling).
    pub samples: u32,
    /// What the frame shows (`scene::view`).
    pub view: View,
    /// The mistakes (and variants) of the catalogue injected into this pipeline (none: the
    /// contract).
    pub inject: Mutants,
    /// The annex's constants (`scene::Formula::bits`; the statement's but where a parameter
    /// sets one).
    pub formula: FormulaBits,
}

impl PipelineKey {
    /// The fixed-function state: the role's, as the contract gives it, changed only by an
    /// injected mistake of pipeline state.
    pub fn state(&self) -> StatePlan {
        let mut s = self.role.state();
        for m in self.inject.iter() {
            crate::mutants::change_state(m, self.role, &mut s);
        }
        s
    }

    /// `(vertex, fragment)` entry points: the shader's for the view, or Phong's with each
    /// light's L and O interpolated from the vertices where a mistake of those is injected
    /// (`l-normalized-per-vertex`, `o-normalized-per-vertex`).
    pub fn entry_points(&self) -> (&'static str, &'static str) {
        use scene::mutants::Mutant::{LNormalizedPerVertex, ONormalizedPerVertex};
        let vectors = self.inject.has(LNormalizedPerVertex) || self.inject.has(ONormalizedPerVertex);
        match self.shader {
            ShaderKind::Lit { shading: Shading::Phong, .. } if vectors => ("vs_phong_vertex_vectors", "fs_phong_vertex_vectors"),
            shader => shader.entry_points(self.view),
        }
    }

    /// The pipeline constants: the shader's for the view, and `MUTANT` where a mistake of the
    /// catalogue is injected through it.
    pub fn constants(&self) -> Vec<Constant> {
        with_mutant(self.shader.constants(self.view), self.inject, self.formula)
    }

    /// Whether the draw writes the colour target: in a surface view glass and halos (which
    /// own no depth) write none, so the view shows the depth owner behind them.
    pub fn writes_color(&self) -> bool {
        !(self.view.is_surface() && matches!(self.role, DrawRole::Glass | DrawRole::Halo { .. }))
    }

    /// The pipeline's label: what it draws.
    pub fn label(&self) -> String {
        let mut s = format!("{}: {}", self.role.label(), self.shader.describe());
        if self.masks {
            s += " +masks";
        }
        if self.color_format != COLOR_FORMAT {
            s += &format!(" [{:?}]", self.color_format);
        }
        if self.samples > 1 {
            s += &format!(" msaa{}", self.samples);
        }
        if !self.inject.is_empty() {
            s += &format!(" inject {}", self.inject);
        }
        if self.view.is_surface() {
            s += &format!(" view {}", self.view);
            if !self.writes_color() {
                s += " (no colour writes)";
            }
        }
        s
    }
}

/// One draw of the frame.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DrawPlan {
    /// What it draws, e.g. `halo: enemy in view (object 5, bit 1)`.
    pub label: String,
    /// The label of its pipeline.
    pub pipeline: String,
    /// Object index in the scene.
    pub object: usize,
    /// Object name.
    pub object_name: String,
    /// Triangles drawn.
    pub triangles: u32,
    /// Shader.
    pub shader: ShaderKind,
    /// Vertex entry point.
    pub vertex_entry: &'static str,
    /// Fragment entry point.
    pub fragment_entry: &'static str,
    /// Pipeline constants.
    pub constants: Vec<Constant>,
    /// Textures it samples (names), in binding order.
    pub textures: Vec<String>,
    /// Fixed-function state.
    pub state: StatePlan,
    /// The pipeline's key (not serialised).
    #[serde(skip)]
    pub key: PipelineKey,
}

/// One step of the frame contract: its draws, in file order.
#[derive(Clone, Debug, PartialEq)]
pub struct PassPlan {
    /// The step of the contract (serialised as its `step` number and `name`).
    pub pass: Pass,
    /// Draws.
    pub draws: Vec<DrawPlan>,
}

impl Serialize for PassPlan {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let mut s = serializer.serialize_struct("PassPlan", 3)?;
        s.serialize_field("step", &self.pass.step())?;
        s.serialize_field("name", self.pass.name())?;
        s.serialize_field("draws", &self.draws)?;
        s.end()
    }
}

/// One object's dispatch of the Flat compute pass.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FaceDispatch {
    /// Object index.
    pub object: usize,
    /// Object name.
    pub object_name: String,
    /// Faces (one invocation each).
    pub faces: u32,
    /// Workgroups of [`crate::flat::WORKGROUP_SIZE`].
    pub workgroups: u32,
}

/// The compute pass of Flat shading (before the render pass).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ComputePlan {
    /// Label of the pass and its pipeline.
    pub label: String,
    /// Pipeline constants.
    pub constants: Vec<Constant>,
    /// One dispatch per lit flat object.
    pub dispatches: Vec<FaceDispatch>,
    /// `(blinn, spot)` the pipeline is specialised for (not serialised).
    #[serde(skip)]
    pub key: ComputeKey,
}

/// The formats and size a frame is drawn into.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PlanTargets {
    /// Size in pixels.
    pub size: [u32; 2],
    /// Colour format.
    pub color_format: wgpu::TextureFormat,
    /// Depth (and stencil) format.
    pub depth_format: wgpu::TextureFormat,
    /// Mask target attached.
    pub masks: bool,
    /// MSAA samples per pixel (1: none; above 1 the colour is resolved into a single-sample
    /// target at the end of the pass, and no mask target can be attached).
    pub samples: u32,
    /// What the frame shows (`scene::view`; debug views are single-sample).
    pub view: View,
    /// The mistakes (and variants) of the catalogue injected into the frame (none: the
    /// contract).
    pub inject: Mutants,
}

/// The whole frame: one optional compute pass, then one render pass with one clear and the
/// steps of the contract in order (steps without draws are left out).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FramePlan {
    /// Scene name.
    pub scene: String,
    /// Size in pixels.
    pub size: [u32; 2],
    /// Colour target format.
    pub color_format: String,
    /// Depth target format.
    pub depth_format: String,
    /// Whether the depth target has a stencil aspect (only with halos).
    pub stencil: bool,
    /// Whether the mask target (Rgba8Uint) is attached.
    pub masks: bool,
    /// MSAA samples per pixel of the colour and depth targets (1: none). Above 1 the colour
    /// is resolved into a single-sample target of the same format at the end of the pass.
    pub samples: u32,
    /// Clear colour.
    pub clear_color: [f64; 4],
    /// Lighting specialisation, when something is lit.
    pub lighting: Option<LightingEffect>,
    /// Whether any pipeline blends (only with glass).
    pub blending: bool,
    /// Whether any pipeline samples a texture.
    pub samples_textures: bool,
    /// The Flat compute pass, when lit objects are Flat shaded.
    pub compute: Option<ComputePlan>,
    /// What the frame shows (`color`, or a debug view).
    pub view: View,
    /// Render passes: 1 (every step shares one pass and one clear), 2 for the stencil view
    /// (a full-screen pass reads the stencil after the frame).
    pub render_passes: u32,
    /// The steps, in order.
    pub passes: Vec<PassPlan>,
    /// The sky's draw and where it goes among the steps (`crate::sky`), when the scene has a
    /// sky and the frame shows colour.
    pub sky: Option<crate::sky::SkyPlan>,
    /// Settings of the scene that change nothing in this frame, each with why (e.g. the
    /// Direct3D box checked with spotlights off).
    pub notes: Vec<String>,
}

impl FramePlan {
    /// The plan of `scene` drawn into `targets`.
    pub fn build(scene: &Scene, targets: &PlanTargets) -> FramePlan {
        let effects = Effects::of(scene);
        let mut passes = vec![];
        let mut flat_objects = vec![];
        let mut draw = |i: usize, role: DrawRole, shader: ShaderKind| {
            let key = PipelineKey {
                shader,
                role,
                color_format: targets.color_format,
                depth_format: targets.depth_format,
                masks: targets.masks,
                samples: targets.samples,
                view: targets.view,
                inject: targets.inject,
                formula: scene.formula.bits(),
            };
            let o = &scene.objects[i];
            if matches!(shader, ShaderKind::Lit { shading: Shading::Flat, .. }) && !flat_objects.contains(&i) {
                flat_objects.push(i);
            }
            let (vertex_entry, fragment_entry) = shader.entry_points(targets.view);
            let label = match role {
                DrawRole::Halo { bit, .. } | DrawRole::HaloObject { bit, .. } => {
                    format!("{}: {} (object {i}, bit {bit})", role.pass().draw_name(), o.name)
                }
                _ => format!("{}: {} (object {i})", role.pass().draw_name(), o.name),
            };
            DrawPlan {
                label,
                pipeline: key.label(),
                object: i,
                object_name: o.name.clone(),
                triangles: scene.meshes[o.mesh].mesh.indices.len() as u32,
                shader,
                vertex_entry,
                fragment_entry,
                constants: key.constants(),
                textures: textures_of(scene, i, shader),
                state: key.state(),
                key,
            }
        };
        // The lighting modes the injected mistakes draw (a mode's flag read the wrong way).
        let drawn = |l: LightingEffect| {
            let (shading, blinn, spot) = scene::mutants::modes(l.shading, l.blinn, l.spot, targets.inject);
            LightingEffect { shading, blinn, spot }
        };
        let material_shader = |i: usize, glass: bool| -> ShaderKind {
            match scene.material_of(i).kind {
                MaterialKind::Lit { diffuse_map, specular_map } => {
                    // A visible lit object makes `effects.lighting` present.
                    let l = drawn(effects.lighting.unwrap_or(LightingEffect { shading: Shading::Phong, blinn: false, spot: SpotModel::Off }));
                    ShaderKind::Lit {
                        shading: l.shading,
                        blinn: l.blinn,
                        spot: l.spot,
                        maps: Maps { diffuse: diffuse_map.is_some(), specular: specular_map.is_some() },
                    }
                }
                MaterialKind::Unlit { texture, .. } => ShaderKind::Unlit { textured: texture.is_some(), glass },
            }
        };

        // The `one-stencil-bit` mistake gives every halo object bit 0.
        let bit = |b: u32| if targets.inject.has(Mutant::OneStencilBit) { 0 } else { b };
        let opaque: Vec<_> = effects.opaque.iter().map(|&i| draw(i, DrawRole::Opaque, material_shader(i, false))).collect();
        let halo_objects: Vec<_> = effects
            .halos
            .iter()
            .map(|h| draw(h.object, DrawRole::HaloObject { bit: bit(h.bit), ally: h.ally }, material_shader(h.object, false)))
            .collect();
        let glass: Vec<_> = effects.glass.iter().map(|&i| draw(i, DrawRole::Glass, material_shader(i, true))).collect();
        let halos: Vec<_> = effects
            .halos
            .iter()
            .map(|h| draw(h.object, DrawRole::Halo { bit: bit(h.bit), ally: h.ally }, ShaderKind::Halo))
            .collect();
        // The `markers-lit` variant draws the markers through the lit shader (no maps), as the
        // original's skeleton does; the contract draws them unlit.
        let marker_shader = match (targets.inject.has(Mutant::MarkersLit), effects.lighting.map(drawn)) {
            (true, Some(l)) => ShaderKind::Lit { shading: l.shading, blinn: l.blinn, spot: l.spot, maps: Maps { diffuse: false, specular: false } },
            _ => ShaderKind::Unlit { textured: false, glass: false },
        };
        let markers: Vec<_> = effects.light_markers.iter().map(|&i| draw(i, DrawRole::LightMarker, marker_shader)).collect();
        let mut steps = vec![(Pass::Opaque, opaque), (Pass::HaloObjects, halo_objects), (Pass::Glass, glass), (Pass::Halos, halos), (Pass::LightMarkers, markers)];
        // Mistakes of draw order: the steps keep their numbers, in the wrong order.
        targets.inject.change_order(&mut steps);
        for (pass, draws) in steps {
            if !draws.is_empty() {
                passes.push(PassPlan { pass, draws });
            }
        }

        let compute = effects.lighting.map(drawn).filter(|_| !flat_objects.is_empty()).map(|l| ComputePlan {
            label: format!("flat: per-face components ({}, spot {})", if l.blinn { "blinn" } else { "phong highlights" }, spot_name(l.spot)),
            constants: with_mutant(lighting_constants(l.blinn, l.spot), targets.inject, scene.formula.bits()),
            dispatches: flat_objects
                .iter()
                .map(|&i| {
                    let faces = scene.meshes[scene.objects[i].mesh].mesh.indices.len() as u32;
                    FaceDispatch {
                        object: i,
                        object_name: scene.objects[i].name.clone(),
                        faces,
                        workgroups: faces.div_ceil(crate::flat::WORKGROUP_SIZE),
                    }
                })
                .collect(),
            key: (l.blinn, l.spot, targets.inject, scene.formula.bits()),
        });

        let order: Vec<Pass> = passes.iter().map(|p| p.pass).collect();
        let sky = crate::sky::plan(scene, targets.inject, targets.view, &order);
        let blending = passes.iter().flat_map(|p| &p.draws).any(|d| d.state.blend.is_some());
        let samples_textures = passes.iter().flat_map(|p| &p.draws).any(|d| !d.textures.is_empty());
        FramePlan {
            scene: scene.name.clone(),
            size: targets.size,
            color_format: format!("{:?}", targets.color_format),
            depth_format: format!("{:?}", targets.depth_format),
            stencil: targets.depth_format.has_stencil_aspect(),
            masks: targets.masks,
            samples: targets.samples,
            clear_color: scene.clear_color,
            lighting: effects.lighting,
            blending,
            samples_textures,
            compute,
            view: targets.view,
            render_passes: if targets.view == View::Stencil { 2 } else { 1 },
            passes,
            sky,
            notes: notes(scene),
        }
    }

    /// Every draw, in order.
    pub fn draws(&self) -> impl Iterator<Item = &DrawPlan> {
        self.passes.iter().flat_map(|p| &p.draws)
    }

    /// The step `pass`, if it has draws.
    pub fn pass(&self, pass: Pass) -> Option<&PassPlan> {
        self.passes.iter().find(|p| p.pass == pass)
    }
}

/// What [`FramePlan::notes`] says of `scene`.
fn notes(scene: &Scene) -> Vec<String> {
    let mut notes = vec![];
    if scene.lighting.as_ref().is_some_and(|l| l.direct3d_has_no_effect()) {
        notes.push("direct3d = true has no effect: spotlights are off (spotlight = false), so no spot model is evaluated".into());
    }
    notes
}

/// Names of the textures a draw samples, as its shader binds them.
fn textures_of(scene: &Scene, i: usize, shader: ShaderKind) -> Vec<String> {
    let name = |t: Option<usize>| t.map(|t| scene.textures[t].name.clone());
    match (shader, &scene.material_of(i).kind) {
        (ShaderKind::Lit { .. }, MaterialKind::Lit { diffuse_map, specular_map }) => {
            [name(*diffuse_map).map(|n| format!("diffuse map {n}")), name(*specular_map).map(|n| format!("specular map {n}"))]
                .into_iter()
                .flatten()
                .collect()
        }
        (ShaderKind::Unlit { textured: true, .. }, MaterialKind::Unlit { texture, .. }) => name(*texture).into_iter().collect(),
        _ => vec![],
    }
}

impl fmt::Display for FramePlan {
    /// A human-readable table.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "frame plan of scene {:?}, {}x{}", self.scene, self.size[0], self.size[1])?;
        writeln!(
            f,
            "  targets: colour {}{}, depth {}{}",
            self.color_format,
            if self.masks { " + mask Rgba8Uint" } else { "" },
            self.depth_format,
            if self.stencil { " (stencil for halos)" } else { " (no stencil)" }
        )?;
        if self.samples > 1 {
            writeln!(f, "  msaa: {} samples per pixel, colour resolved into a single-sample {}", self.samples, self.color_format)?;
        } else {
            writeln!(f, "  msaa: off (1 sample per pixel)")?;
        }
        match self.lighting {
            None => writeln!(f, "  lighting: none")?,
            Some(l) => writeln!(
                f,
                "  lighting: {} shading, {} highlights, spot {}",
                l.shading.name(),
                if l.blinn { "blinn" } else { "phong" },
                spot_name(l.spot)
            )?,
        }
        writeln!(f, "  blending: {}, textures sampled: {}", yes(self.blending), yes(self.samples_textures))?;
        for note in &self.notes {
            writeln!(f, "  note: {note}")?;
        }
        match &self.compute {
            None => writeln!(f, "compute pass: none")?,
            Some(c) => {
                writeln!(f, "compute pass: {}  constants {}", c.label, constants(&c.constants))?;
                for d in &c.dispatches {
                    writeln!(f, "  {} (object {}): {} faces, {} workgroups", d.object_name, d.object, d.faces, d.workgroups)?;
                }
            }
        }
        let [r, g, b, a] = if self.view.is_surface() { [0.0, 0.0, 0.0, 1.0] } else { self.clear_color };
        writeln!(f, "render pass 1: clear colour ({r}, {g}, {b}, {a}), depth 1{}", if self.stencil { ", stencil 0" } else { "" })?;
        let sky = |f: &mut fmt::Formatter<'_>, i: usize| -> fmt::Result {
            match &self.sky {
                Some(s) if s.before == i => {
                    writeln!(f, "  sky (after {}): the cube map centred on the eye at the far plane, 36 vertices", s.after.name())?;
                    writeln!(f, "        pipeline  {}", s.pipeline)
                }
                _ => Ok(()),
            }
        };
        for (i, p) in self.passes.iter().enumerate() {
            sky(f, i)?;
            writeln!(f, "  {}. {}", p.pass.step(), p.pass.name())?;
            for d in &p.draws {
                writeln!(f, "     {:<44} {} tris", d.label, d.triangles)?;
                writeln!(f, "        pipeline  {}", d.pipeline)?;
                writeln!(f, "        entries   {} / {}  constants {}", d.vertex_entry, d.fragment_entry, constants(&d.constants))?;
                if !d.textures.is_empty() {
                    writeln!(f, "        textures  {}", d.textures.join(", "))?;
                }
                writeln!(f, "        state     {}", d.state)?;
            }
        }
        sky(f, self.passes.len())?;
        if self.view == View::Stencil {
            writeln!(
                f,
                "render pass 2: view stencil: one full-screen triangle reads the stencil aspect and writes each bit's colour{}",
                if self.stencil { "" } else { " (no stencil aspect: cleared to black)" }
            )?;
        } else if self.view.is_surface() {
            writeln!(f, "view {}: every draw writes the view instead of its colour; glass and halos write no colour", self.view)?;
        }
        Ok(())
    }
}

fn yes(b: bool) -> &'static str {
    if b {
        "yes"
    } else {
        "no"
    }
}

fn constants(c: &[Constant]) -> String {
    if c.is_empty() {
        return "none".into();
    }
    c.iter().map(|c| format!("{}={}", c.name, c.value)).collect::<Vec<_>>().join(" ")
}
