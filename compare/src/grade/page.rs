//! The grade's page: the grid first (requirement, points, verdict, the evidence: each frame
//! behind it with its reference and FLIP map), then the frames, each linking explain's own page.

use std::path::Path;

use crate::grade::evidence::{GradeReport, Status};
use crate::report::page::esc;

/// The page's HTML for `r` (frames' pages under `frames/<mode>/`, as `crate::grade::run`
/// writes them).
pub fn html(r: &GradeReport, with_frames: bool) -> String {
    let colour = |s: Status| match s {
        Status::Met => "#e6f4e6",
        Status::NotMetNamed | Status::NotMetUnnamed => "#fbe3e3",
        Status::NotShown => "#f4f0dc",
        Status::NotCheckable => "#eeeeee",
    };
    let mut rows = String::new();
    for q in &r.grade.requirements {
        let points = q.points.map_or("—".to_owned(), |p| p.to_string());
        let mut evidence = String::new();
        if with_frames {
            // A requirement not met shows where the frame leaves the contract; one met, the
            // frame against the reference that explains it.
            let (reference, flip, against) = match q.verdict {
                Status::NotMetNamed | Status::NotMetUnnamed => ("contract", "flip-contract", "the contract"),
                _ => ("closest", "flip-closest", "its explanation"),
            };
            for f in q.frames.iter().take(3) {
                evidence += &format!(
                    "<figure><a href='frames/{f}/index.html'><img src='frames/{f}/frame.png' alt='{f}'><img src='frames/{f}/{reference}.png' alt='{against}'><img src='frames/{f}/{flip}.png' alt='FLIP'></a><figcaption>{f}: frame, {against}, FLIP</figcaption></figure>",
                    f = esc(f)
                );
            }
            if q.frames.len() > 3 {
                evidence += &format!("<p>and {} more</p>", q.frames.len() - 3);
            }
        }
        rows += &format!(
            "<tr style='background:{}'><td><b>{}</b></td><td>{points}</td><td>{}</td><td>{}</td><td class=ev>{evidence}</td></tr>",
            colour(q.verdict),
            esc(q.requirement),
            q.verdict.words(),
            esc(&q.why)
        );
    }
    let mut frames = String::new();
    for f in &r.frames {
        let link = if with_frames { format!("<a href='frames/{0}/index.html'>{0}</a>", esc(&f.mode)) } else { esc(&f.mode) };
        frames += &format!("<tr><td>{link}</td><td>{}</td><td>{}</td><td>{}</td><td>{:.1} s</td></tr>", esc(&f.verdict), esc(&f.named.join(", ")), esc(&f.closest), f.seconds);
    }
    let numbers: String = r
        .grade
        .numbers
        .iter()
        .map(|n| {
            let reqs = if n.requirements.is_empty() { "no requirement of the grid: a number of the scene or of the capture".to_owned() } else { n.requirements.join(", ") };
            format!("<li><b>{}</b>: {}, one value for the build — fitted on {}, explains {} ({})</li>", esc(&n.sentence()), esc(n.what), esc(&n.fitted_on), esc(&n.frames.join(", ")), esc(&reqs))
        })
        .collect();
    let held = if r.grade.held.is_empty() && numbers.is_empty() {
        "<p>No mistake of the catalogue is held by every frame that shows it.</p>".to_owned()
    } else if r.grade.held.is_empty() {
        format!("<ul>{numbers}</ul>")
    } else {
        let items: String = r
            .grade
            .held
            .iter()
            .map(|h| {
                let confined = if h.confined_to.is_empty() { String::new() } else { format!(" — in {} only", h.confined_to.iter().map(|s| format!("{s:?}")).collect::<Vec<_>>().join(" and ")) };
                format!("<li><b>{}</b>{confined}: {} ({})</li>", esc(h.mistake), esc(h.what), esc(&h.frames.join(", ")))
            })
            .collect();
        format!("<ul>{items}{numbers}</ul>")
    };
    let rejected: String = r
        .grade
        .rejected
        .iter()
        .map(|x| format!("<li><b>{}</b>: named by {}, ruled out by {} (they show it and are explained without it)</li>", esc(x.mistake), esc(&x.named_by.join(", ")), esc(&x.contradicted_by.join(", "))))
        .collect();
    let rejected = if rejected.is_empty() { String::new() } else { format!("<h2>Named by some frames, ruled out by others</h2><ul>{rejected}</ul>") };
    let (met, not_met) = r.grade.requirements.iter().fold((0, 0), |(a, b), q| match q.verdict {
        Status::Met => (a + 1, b),
        Status::NotMetNamed | Status::NotMetUnnamed => (a, b + 1),
        _ => (a, b),
    });
    format!(
        "<!doctype html><html><head><meta charset=utf-8><title>grade: {build}</title><style>\
body{{font:14px system-ui,sans-serif;margin:1.5em;background:#fafafa;max-width:1300px}}table{{border-collapse:collapse}}\
td,th{{padding:3px 8px;border-bottom:1px solid #ddd;text-align:left;vertical-align:top}}\
.ev figure{{display:inline-block;margin:0 .5em .3em 0}}.ev img{{width:80px;border:1px solid #ccc;image-rendering:pixelated}}.ev figcaption{{font-size:11px;color:#555}}</style></head><body>\
<h1>The grade of {build}</h1><p>{n} frames; {met} requirements met, {not_met} not met; {secs:.1} s.</p>\
<table><tr><th>requirement</th><th>points</th><th>verdict</th><th>why</th><th>evidence</th></tr>{rows}</table>\
<h2>The build's mistakes</h2>{held}{rejected}\
<h2>The frames</h2><table><tr><th>frame</th><th>verdict</th><th>mistakes named</th><th>closest</th><th>time</th></tr>{frames}</table>\
</body></html>",
        build = esc(&r.build.display().to_string()),
        n = r.frames.len(),
        secs = r.seconds,
    )
}

/// Writes the page into `dir` (`index.html`).
pub fn write(dir: &Path, r: &GradeReport, with_frames: bool) -> std::io::Result<()> {
    std::fs::write(dir.join("index.html"), html(r, with_frames))
}
