//! `compare grade`: one build judged as a whole, requirement by requirement, as the statement's
//! grid does (E1–E22 with their points, annex B.1 and B.2).
//!
//! A build is a folder of its frames, one per mode (`<flat|gouraud|phong>-<phong|blinn>-<off|opengl|direct3d>.png`,
//! `stencil.png`; [`build`]). Each frame is explained ([`crate::explain`]: only the entries its
//! mode calls for are simulated), then the evidence adds up across frames ([`evidence`]): an
//! entry named in some frames and contradicted by others that show it is confined to the
//! shading model that names it, where it lives in the lighting equation that each model's
//! shader writes again, or rejected; each requirement is then *met*, *not met — named*, *not met
//! — not named*, *not shown by these frames* or *not checkable from frames*. [`run`] runs it and
//! writes the page ([`page`]).
//!
//! Several builds, a shard of them, the shards merged: [`class`]. Which frames to capture: [`plan`].
//!
//! The modules, lowest first: [`build`], [`evidence`], [`numbers`], [`page`], [`run`](mod@run), [`class`], [`plan`].

pub mod build;
pub mod evidence;
pub mod numbers;
pub mod page;
pub mod run;
pub mod class;
pub mod plan;

pub use self::evidence::{FrameGrade, Grade, GradeReport, RequirementGrade, Status};
pub use self::run::{grade, GradeError, GradeOptions};
