//! Both renderers over the bundled scenes, compared and gated: the bounds, the cases, the run
//! and its pages, shards and their merge, and the study of what accuracy costs in time.

pub mod gate;
pub mod page;
pub mod cases;
pub mod compared;
pub mod run;
pub mod merge;
pub mod study;
pub mod cost;
pub mod chart;
pub mod backends;

pub use self::cases::{cases_of, mode_name, view_cases_of, Case, CaseRenderer, CaseSet, RenderError, Rendered, Shard, ShardError};
pub use self::compared::{compare_rendered, masks_view, Compared, ComparedError, PngWriteError, Side};
pub use self::merge::{counts_of, merge, MergeError};
pub use self::run::{margins, run, run_shard, CaseResult, Margin, Report, ReportOptions, Status};
