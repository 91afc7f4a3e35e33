//! What `compare explain` answers: the hypotheses tried, their scores, the verdict (conforms,
//! explained, not explained), the table it prints and the ranking and folding of the rows.

use serde::Serialize;
use std::path::PathBuf;

use scene::mutants::{Kind, Mutant, Mutants};

use crate::explain::fit::{Fit, FitValue, Searched};
use crate::explain::score::RegionScore;
use crate::measure::frame::FrameError;
use crate::report::gate::Bounds;

/// Hypotheses whose FLIP means differ by at most this much (and that the gate judges alike)
/// are tied: the frame cannot tell them apart (e.g. a spot axis reversed, or lights left in
/// world space, when either way the cones point away from everything seen; or the many
/// mistakes that change nothing in this frame, tied with the contract).
pub const TIE: f64 = 1e-5;

/// A rectangle of the frame to leave out (`--ignore X,Y,W,H`: a UI panel over the frame).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct Rect {
    /// Left column.
    pub x: u32,
    /// Top row.
    pub y: u32,
    /// Width.
    pub w: u32,
    /// Height.
    pub h: u32,
}

impl Rect {
    /// Parses `X,Y,W,H` (pixels, from the top-left corner; W and H at least 1).
    pub fn parse(s: &str) -> Result<Rect, String> {
        let v: Vec<u32> = s.split(',').map(|p| p.trim().parse::<u32>()).collect::<Result<_, _>>().map_err(|_| format!("{s:?}: expected X,Y,W,H in whole pixels, e.g. 0,0,320,400"))?;
        match v[..] {
            [x, y, w, h] if w > 0 && h > 0 => Ok(Rect { x, y, w, h }),
            [_, _, _, _] => Err(format!("{s:?}: the width and height must be at least 1")),
            _ => Err(format!("{s:?}: expected four numbers X,Y,W,H")),
        }
    }

    /// Whether pixel `(x, y)` is inside.
    pub fn contains(&self, x: u32, y: u32) -> bool {
        x >= self.x && y >= self.y && x - self.x < self.w && y - self.y < self.h
    }
}

impl std::fmt::Display for Rect {
    /// `X,Y,W,H`, as `--ignore` takes it.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{},{},{},{}", self.x, self.y, self.w, self.h)
    }
}

/// One entry of the catalogue a hypothesis holds, as a student reads it.
#[derive(Clone, Debug, Serialize)]
pub struct Entry {
    /// Its name (`--inject NAME`).
    pub name: &'static str,
    /// Mistake or variant.
    pub kind: Kind,
    /// The requirement it breaks (E1–E22, annex B); for a variant, what the statement leaves
    /// open.
    pub breaks: &'static str,
    /// What it is, in words.
    pub what: &'static str,
}

impl Entry {
    pub(crate) fn of(m: Mutant) -> Entry {
        Entry { name: m.name(), kind: m.kind(), breaks: m.breaks(), what: m.models() }
    }
}

/// What one entry of the catalogue, alone, changes of the contract's frame
/// ([`Explanation::shows`]).
#[derive(Clone, Debug, Serialize)]
pub struct Shown {
    /// The entry's name.
    pub entry: &'static str,
    /// The share of the pixels compared that it moves by more than one step.
    pub changed: f64,
}

/// One hypothesis: the contract, or the contract with one or two entries of the catalogue.
#[derive(Clone, Debug, Serialize)]
pub struct Hypothesis {
    /// `contract`, an entry's name, or two joined by `+`.
    pub name: String,
    /// The mistakes it holds (empty for the contract and for variants alone).
    pub mistakes: Vec<Mutant>,
    /// The variants it holds.
    pub variants: Vec<Mutant>,
    /// Whether the gate passes the frame against this hypothesis's reference.
    pub passes: bool,
    /// The gate's failures when it does not (`lit.flip_mean = 0.021 is 0.006 above …`).
    pub failures: Vec<String>,
    /// FLIP mean over the whole frame.
    pub flip_mean: f64,
    /// Share of interior pixels within one 8-bit step.
    pub interior_within_tolerance: f64,
    /// How much better than the contract it explains the frame: the contract's FLIP mean minus
    /// its own (positive: better).
    pub gain: f64,
    /// Per region.
    pub regions: Vec<RegionScore>,
    /// Numbers set to other values than the scene's (fitted: [`crate::explain::fit`]); empty for a
    /// hypothesis of the catalogue alone.
    pub fits: Vec<FitValue>,
    /// Seconds to render and compare it.
    pub seconds: f64,
    /// It passes, but it leaves out an entry the frame shows: the same set with one more entry
    /// also passes and brings more pixels within one step, losing none (`search::grow`). It ranks
    /// after the passing sets that are complete.
    pub incomplete: bool,
}

impl Hypothesis {
    /// Whether it holds variants and no mistake (a correct frame's other conventions).
    pub fn variants_only(&self) -> bool {
        self.mistakes.is_empty() && self.fits.is_empty() && !self.variants.is_empty()
    }

    /// How many things it says are off: its mistakes and its fitted numbers (a number off is
    /// a mistake too).
    pub fn faults(&self) -> usize {
        self.mistakes.len() + self.fits.len()
    }

    /// Its mistakes, variants and fitted numbers, counted.
    pub fn size(&self) -> usize {
        self.mistakes.len() + self.variants.len() + self.fits.len()
    }

    /// The name of its entries of the catalogue alone (`contract` without any): the
    /// hypothesis its fits were fitted on.
    pub fn base_name(&self) -> String {
        Mutants::of(&self.members()).to_string()
    }

    /// Its mistakes and variants, in catalogue order.
    pub fn members(&self) -> Vec<Mutant> {
        let mut v: Vec<Mutant> = self.mistakes.iter().chain(&self.variants).copied().collect();
        v.sort_by_key(|&m| m as usize);
        v
    }
}

/// A row of the folded ranking: hypotheses the frame cannot tell apart, the first standing
/// for them.
#[derive(Clone, Debug, Serialize)]
pub struct Row {
    /// The hypotheses' names, the representative first.
    pub hypotheses: Vec<String>,
    /// The representative's FLIP mean.
    pub flip_mean: f64,
    /// Whether the gate passes them.
    pub passes: bool,
    /// Whether they pass but leave out an entry the frame shows ([`Hypothesis::incomplete`]).
    pub incomplete: bool,
}

/// What the frame is, in the gate's words.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// The contract, or the contract with variants only, passes: a correct frame.
    Conforms,
    /// A hypothesis with mistakes passes: the frame holds them.
    Explained,
    /// No hypothesis passes.
    NotExplained,
}

/// What `explain` found.
#[derive(Clone, Debug, Serialize)]
pub struct Explanation {
    /// The frame explained.
    pub frame: PathBuf,
    /// The scene's name.
    pub scene: String,
    /// The gate's case whose bounds apply (`scene/mode`).
    pub case: String,
    /// Width and height.
    pub size: [u32; 2],
    /// The reference's sample pattern: 1 (pixel centres) or 4 (4× MSAA).
    pub msaa: u32,
    /// Rectangles left out of the comparison.
    pub ignored: Vec<Rect>,
    /// The gate's bounds the hypotheses are judged by.
    pub bounds: Bounds,
    /// Conforms, explained, or not explained.
    pub verdict: Verdict,
    /// Whether the verdict is not [`Verdict::NotExplained`].
    pub explained: bool,
    /// The closest hypothesis's name.
    pub closest: String,
    /// Its mistakes and variants, as a student reads them.
    pub entries: Vec<Entry>,
    /// The others that explain the frame as well as the closest one (FLIP mean within
    /// [`TIE`], the same verdict): entries this frame cannot tell apart.
    pub tied: Vec<String>,
    /// Whether combinations were tried (no single hypothesis passed): the beam search.
    pub pairs_tried: bool,
    /// What each entry of the catalogue tried alone changes of the contract's frame: its share
    /// of the pixels left in (not ignored) that differ by more than one step on some channel, for
    /// every entry that applies to the scene — whether this frame could show it ([`SHOWS`]).
    pub shows: Vec<Shown>,
    /// Whether the scene samples a mipmapped texture, so that every reference was compared
    /// through its colour nearest to the frame's within the driver's envelope
    /// (docs/frame-contract.md, "The driver's freedom").
    pub envelope: bool,
    /// Every hypothesis tried, best first (the contract among them, as `contract`).
    pub hypotheses: Vec<Hypothesis>,
    /// The ranking folded: hypotheses that tie in one row.
    pub rows: Vec<Row>,
    /// The numbers fitted beyond the noise floor (each on its base hypothesis: the contract, or
    /// the closest entries of the catalogue), best first; the closest hypothesis's are
    /// [`Explanation::closest_fits`].
    pub fits: Vec<Fit>,
    /// Every number the fits searched (after the screening), with what the search found,
    /// those that reached the noise floor or not, the largest gain for its floor first.
    pub fits_searched: Vec<Searched>,
    /// Where nothing explains the frame: the parts of the equation its difference from the
    /// closest hypothesis (or the contract, where none comes near) lies in, the largest first
    /// (empty: explained, or not located).
    pub located: Vec<Located>,
    /// Whether `located` is the difference from the closest hypothesis (else from the contract).
    pub located_from_closest: bool,
    /// Where nothing explains the frame: whether the closest hypothesis comes near it (gains at
    /// least [`NEAR`] of the contract's FLIP mean); if not, no entry is offered as its cause.
    pub near: bool,
    /// Seconds locating took (0 where the frame is explained).
    pub locate_seconds: f64,
    /// Seconds in all.
    pub seconds: f64,
}

/// One part of the equation that differs, where nothing of the catalogue explains a frame
/// (`explain::locate`).
#[derive(Clone, Debug, Serialize)]
pub struct Located {
    /// The component (`specular`, `light 2 diffuse`).
    pub component: String,
    /// The share of the difference it explains (added to those before it).
    pub share: f64,
    /// For a term, the frame's term as a multiple of the base's: 1 + the fitted coefficient (0:
    /// missing, 2: counted twice); for a number's step, the change of the number; for a
    /// gradient, the shift in pixels; for another shading model's frame, the share of the way
    /// to it.
    pub factor: f64,
    /// The region fitted (`lit`).
    pub region: &'static str,
    /// The channels (`rgb`, or one of `r`, `g`, `b`).
    pub channel: &'static str,
    /// The requirement it governs.
    pub requirement: &'static str,
    /// In words.
    pub words: String,
}

/// The share of the contract's FLIP mean a closest hypothesis must gain to be offered as near
/// a frame nothing explains.
pub const NEAR: f64 = 0.1;

impl Explanation {
    /// The closest hypothesis's gain as a share of the contract's FLIP mean.
    pub fn gain_share(&self) -> f64 {
        let c = self.contract().flip_mean;
        if c > 0.0 {
            (c - self.hypotheses[0].flip_mean) / c
        } else {
            0.0
        }
    }

    /// The contract's hypothesis.
    pub fn contract(&self) -> &Hypothesis {
        self.hypotheses.iter().find(|h| h.size() == 0).expect("the contract is always tried")
    }

    /// The fits of hypothesis `h`, as reported.
    pub fn fits_of(&self, h: &Hypothesis) -> Vec<&Fit> {
        let base = h.base_name();
        h.fits.iter().filter_map(|v| self.fits.iter().find(|f| f.base == base && f.parameter == v.parameter)).collect()
    }

    /// The closest hypothesis's fits.
    pub fn closest_fits(&self) -> Vec<&Fit> {
        self.fits_of(&self.hypotheses[0])
    }

    /// The hypothesis standing for `row` (its first).
    pub fn hypothesis_of(&self, row: &Row) -> &Hypothesis {
        self.hypotheses.iter().find(|h| h.name == row.hypotheses[0]).expect("a row's hypotheses are tried")
    }

    /// `row` as the table and the viewer's panel name it: its first hypothesis, `[variant]`
    /// when it holds variants alone, and how many more it stands for.
    pub fn row_label(&self, row: &Row) -> String {
        let h = self.hypothesis_of(row);
        let tag = if h.variants_only() { " [variant]" } else { "" };
        match row.hypotheses.len() {
            1 => format!("{}{tag}", h.name),
            n => format!("{}{tag} (= {} more)", h.name, n - 1),
        }
    }

    /// The verdict in a sentence: "conforms, with the variant ambient-not-spotted".
    pub fn sentence(&self) -> String {
        let best = &self.hypotheses[0];
        let names = |v: &[Mutant]| v.iter().map(|m| m.name()).collect::<Vec<_>>().join(", ");
        let with_variants = if best.variants.is_empty() {
            String::new()
        } else {
            format!(", with the variant{} {}", if best.variants.len() > 1 { "s" } else { "" }, names(&best.variants))
        };
        let fits: Vec<String> = self.closest_fits().iter().map(|f| f.sentence()).collect();
        let by = match (best.mistakes.is_empty(), fits.is_empty()) {
            (false, true) => names(&best.mistakes),
            (true, false) => fits.join("; "),
            _ => format!("{} and {}", names(&best.mistakes), fits.join("; ")),
        };
        match self.verdict {
            Verdict::Conforms => format!("conforms{with_variants}"),
            Verdict::Explained => format!("explained by {by}{with_variants}"),
            Verdict::NotExplained => {
                let closest = if self.near && (self.located.is_empty() || self.located_from_closest) {
                    format!("closest {}", best.name)
                } else if self.near {
                    format!("the nearest set of the catalogue, {}, does not pass and is no answer", best.name)
                } else { format!("no entry of the catalogue comes near (the closest, {}, gains {:.0} % of the contract's FLIP)", best.name, 100.0 * self.gain_share()) };
                if self.located.is_empty() {
                    format!("not explained, not located: no hypothesis passes the gate and no part of the equation alone draws the difference; {closest}")
                } else {
                    let parts: Vec<String> = self.located.iter().map(|l| format!("{} ({:.0} % of the difference; {})", l.words, 100.0 * l.share, l.requirement)).collect();
                    format!("not named — located: {}; {closest}", parts.join("; "))
                }
            }
        }
    }

    /// The short table `compare explain` prints: the verdict, what each named entry is, and the
    /// folded ranking.
    pub fn table(&self) -> String {
        self.table_first(usize::MAX)
    }

    /// [`Explanation::table`] with its first `rows` ranked rows, then how many more there are
    /// (`compare explain` shows [`TABLE_ROWS`]; `--all` every row).
    pub fn table_first(&self, rows: usize) -> String {
        let best = &self.hypotheses[0];
        let c = self.contract();
        let mut s = format!(
            "{}: FLIP {:.4}, {:.2} % within 1/255; the contract: FLIP {:.4}{}\n",
            self.sentence(),
            best.flip_mean,
            best.interior_within_tolerance * 100.0,
            c.flip_mean,
            if c.passes { String::new() } else { format!(" (fails: {})", c.failures.join("; ")) }
        );
        for e in &self.entries {
            s += &format!("  {}: {} — {}\n", e.name, if e.kind == Kind::Variant { format!("variant ({})", e.breaks) } else { e.breaks.to_owned() }, e.what);
        }
        if self.verdict == Verdict::Explained {
            s += "  (or any mistake that draws this frame: one the catalogue lacks that draws it is not told from these)\n";
        }
        for l in &self.located {
            s += &format!("  located: {} — {:.0} % of the difference, {} region, {} ({})\n", l.words, 100.0 * l.share, l.region, l.channel, l.requirement);
        }
        for f in self.closest_fits() {
            s += &format!("  {}: {} (fitted on {}, {} renders{})\n", f.parameter, f.what, f.base, f.evaluations, if f.full_size { ", refined at full size" } else { " on a reduced frame" });
        }
        if !self.tied.is_empty() && !(self.verdict == Verdict::NotExplained && self.entries.is_empty()) {
            s += &format!("  the frame cannot tell it from: {}\n", self.tied.join(", "));
        }
        if self.closest_fits().is_empty() {
            s += &match (self.fits.first(), self.fits_searched.is_empty()) {
                (Some(f), _) => format!("  a fit beyond the noise floor, not the closest: {} (on {})\n", f.sentence(), f.base),
                (None, false) => format!("  no number fits beyond the noise floor; the closest: {}\n", self.fits_searched[0].summary()),
                (None, true) => String::new(),
            };
        }
        s += &format!("{:<4} {:<44} {:>8} {:>9} {:>9} {:>5}  regions (FLIP)\n", "rank", "hypothesis", "FLIP", "interior", "gain", "gate");
        for (i, row) in self.rows.iter().enumerate().take(rows) {
            let h = self.hypothesis_of(row);
            let regions: Vec<String> = h.regions.iter().filter(|r| r.region != "all").map(|r| format!("{} {:.4}", r.region, r.flip_mean)).collect();
            s += &format!(
                "{:<4} {:<44} {:>8.5} {:>8.3}% {:>+9.5} {:>5}  {}\n",
                i + 1,
                self.row_label(row),
                h.flip_mean,
                h.interior_within_tolerance * 100.0,
                h.gain,
                if h.passes { "pass" } else { "fail" },
                regions.join(", ")
            );
        }
        if self.rows.len() > rows {
            let more = self.rows.len() - rows;
            s += &format!("… {more} more row{} (--all shows every row)\n", if more == 1 { "" } else { "s" });
        }
        s
    }
}

/// The ranked rows `compare explain` prints before it says how many more there are.
pub const TABLE_ROWS: usize = 10;

/// Why a frame cannot be explained.
#[derive(Debug, thiserror::Error)]
pub enum ExplainError {
    /// The frame cannot be read.
    #[error("cannot read the frame: {0}")]
    Frame(FrameError),
    /// The frame is not the scene's size.
    #[error("{} is {}x{}, the scene renders {}x{}: save the frame at the scene's size (or pass --size WxH); a window's screenshot must be its drawing area alone, without its title bar or borders", .path.display(), .frame[0], .frame[1], .scene[0], .scene[1])]
    Size {
        /// The frame.
        path: PathBuf,
        /// Its size.
        frame: [u32; 2],
        /// The scene's.
        scene: [u32; 2],
    },
    /// Every pixel the comparison looks at has one colour.
    #[error("{} is blank: every pixel outside the ignored rectangles is ({}, {}, {}); a window captured before it drew, or a screenshot of another window?", .path.display(), .rgb[0], .rgb[1], .rgb[2])]
    Blank {
        /// The frame.
        path: PathBuf,
        /// Its one colour, 8-bit.
        rgb: [u8; 3],
    },
    /// The ignored rectangles leave nothing to compare, or one lies outside the frame.
    #[error("--ignore {rect}: {why}")]
    Ignore {
        /// The rectangle as given.
        rect: String,
        /// Why.
        why: String,
    },
    /// The reference failed.
    #[error("the reference ({hypothesis}): {source}")]
    Reference {
        /// The hypothesis it rendered.
        hypothesis: String,
        /// Why.
        source: reference::Error,
    },
    /// The page or its pictures cannot be written.
    #[error("{}: {source}", .path.display())]
    Write {
        /// The file or folder.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A picture of the page cannot be encoded.
    #[error(transparent)]
    Png(#[from] crate::report::PngWriteError),
    /// An error map of the page cannot be written.
    #[error(transparent)]
    Map(#[from] crate::measure::maps::MapWriteError),
}

// The frame's error is part of the message, not its source: a chain printed whole (`{:#}`)
// then says the cause once.
impl From<FrameError> for ExplainError {
    fn from(e: FrameError) -> Self {
        ExplainError::Frame(e)
    }
}

pub(crate) fn hypothesis(set: Vec<Mutant>, regions: Vec<RegionScore>, failures: Vec<String>, seconds: f64) -> Hypothesis {
    let of = |name: &str| regions.iter().find(|r| r.region == name);
    let (variants, mistakes) = set.iter().partition(|m| m.is_variant());
    Hypothesis {
        name: Mutants::of(&set).to_string(),
        flip_mean: of("all").map_or(0.0, |r| r.flip_mean),
        interior_within_tolerance: of("interior").map_or(1.0, |r| r.within_tolerance),
        gain: 0.0,
        passes: failures.is_empty(),
        failures,
        mistakes,
        variants,
        regions,
        fits: vec![],
        seconds,
        incomplete: false,
    }
}

/// Best first. Hypotheses the gate passes come first, the fewest mistakes first (a mistake is
/// named only when the frame needs it), then the lowest FLIP mean; one within [`TIE`] of the
/// best of its group with fewer entries goes before it (a variant is named only when the frame
/// tells it from the contract). The others follow by FLIP mean, then mean error, then the
/// fewest entries (the contract before an entry that changes nothing in this frame).
pub(crate) fn rank(h: &mut [Hypothesis]) {
    let mae = |h: &Hypothesis| h.regions.first().map_or(0.0, |r| r.mean_abs);
    let group = |h: &Hypothesis| if h.passes && !h.incomplete { (0, h.faults()) } else if h.passes { (1, 0) } else { (2, 0) };
    h.sort_by(|a, b| group(a).cmp(&group(b)).then(a.flip_mean.total_cmp(&b.flip_mean)).then(mae(a).total_cmp(&mae(b))).then(a.size().cmp(&b.size())));
    // Within the best group, the fewest entries among those tied with its best.
    let g = group(&h[0]);
    let best = h[0].flip_mean;
    if let Some(i) = (0..h.len()).take_while(|&i| group(&h[i]) == g && h[i].flip_mean - best <= TIE).min_by_key(|&i| (h[i].size(), i)) {
        h[..=i].rotate_right(1);
    }
}

/// The ranking folded into rows: each hypothesis joins the row of the first one before it with
/// the same gate verdict and a FLIP mean within [`TIE`].
pub(crate) fn fold(h: &[Hypothesis]) -> Vec<Row> {
    let mut rows: Vec<Row> = vec![];
    for x in h {
        // An incomplete set is told apart from the larger one that supersedes it (by the pixels
        // it brings within one step), however close their FLIP means.
        match rows.iter_mut().find(|r| r.passes == x.passes && r.incomplete == x.incomplete && (x.flip_mean - r.flip_mean).abs() <= TIE) {
            Some(r) => r.hypotheses.push(x.name.clone()),
            None => rows.push(Row { hypotheses: vec![x.name.clone()], flip_mean: x.flip_mean, passes: x.passes, incomplete: x.incomplete }),
        }
    }
    rows
}

/// An entry *shows* in a frame when it moves at least this share of the frame's pixels by more
/// than one 8-bit step (64 pixels of 800×800): the one rule of what a frame holds, for explain's
/// completeness check ([`more_within`](super::search::more_within)) and for the measures of what a frame shows.
pub const SHOWS: f64 = 1e-4;
