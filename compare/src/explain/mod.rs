//! `compare explain`: which known mistakes (and which variants) explain a frame that differs
//! from the contract.
//!
//! Given a frame of a scene (Verity's realtime renderer's, or another program's screenshot at
//! the scene's size and camera), the reference renders the scene under the contract and under
//! every entry of the catalogue (`scene::mutants`) that can change it ([`scene::mutants::Mutant::applies_to`]:
//! only the effects the scene calls for are simulated), each as its own alternative evaluation
//! (`reference::mistakes`). The catalogue holds mistakes and **variants** (the choices the
//! statement leaves open): a variant is searched like a mistake but reported apart.
//!
//! **Explained means: the gate passes.** A hypothesis explains the frame exactly when the gate,
//! with the scene's bounds in the thresholds file (`compare/thresholds.toml` by default), would
//! pass the frame against that hypothesis's reference: the whole frame's FLIP mean, the
//! interior within one step, and every region's bound (`lit`, `glass`, `halos`, and
//! `highlights`, where the specular term is a visible share of the colour). Halo IoU and object
//! ids need the frame's own masks, which a screenshot has not, so they are not checked here.
//! The verdict:
//! - **conforms**: the contract passes, or the contract with variants only (a correct frame;
//!   its variants are named), exit 0;
//! - **explained**: a hypothesis with mistakes passes (the fewest mistakes that do), exit 0;
//! - **not explained**: nothing passes (the closest by FLIP is shown), exit 1.
//!
//! The search: the contract and every single entry; when none passes, a beam search over
//! combinations of up to [`search::MAX_ENTRIES`] entries ((`search`): the [`search::BEAM`] closest sets of each
//! size grow by one entry, pruned by the regions each entry changes and by the choices a build
//! makes once; the closest set also by two entries at once where they work together,
//! [`crate::explain::predict`]), until a set passes; then the best passing set is checked for a mistake
//! the frame shows that it leaves out (`search`). Hypotheses whose frames agree (FLIP within
//! [`verdict::TIE`] and the same verdict) are folded into one row: the frame cannot tell them apart.
//!
//! The regions are the contract's (its mask frame for both sides), so a frame from any program
//! can be explained. Pixels under `--ignore` rectangles (a UI panel over the frame) are taken
//! from each hypothesis's reference before it is compared, so they count in no region and
//! spread no FLIP error into their neighbours. With `msaa = 4` the reference renders the GPU's
//! 4× MSAA pattern (the original's framebuffer), so that edges compare edge for edge.

//!
//! The modules, lowest first: [`score`] (the judge), [`fit`] and [`minimize`] (numbers fitted),
//! [`predict`] (pairs predicted), [`verdict`] (the answer and its types), [`moves`] (the lights' moves fitted to a
//! difference), [`locate`] (where an unexplained frame differs), [`search`] (the beam
//! search), [`page`] (the page), [`screen`] (a build's earlier answers tried first), [`run`] (the run), [`bench`](mod@bench) (what the benches share).

pub mod score;
pub mod minimize;
pub mod fit;
pub mod predict;
pub mod verdict;
pub mod render;
pub mod moves;
pub mod locate;
pub mod search;
pub mod page;
pub mod screen;
pub mod run;
pub mod bench;

pub use self::fit::{Fit, FitValue, Searched};
pub use self::run::{bundled_thresholds, check_frame, check_frame_file, explain, explain_frame, ExplainOptions, FrameJudge};
pub use self::score::RegionScore;
pub use self::verdict::{Entry, ExplainError, Explanation, Hypothesis, Located, Rect, Row, Shown, Verdict, NEAR, SHOWS, TABLE_ROWS, TIE};
