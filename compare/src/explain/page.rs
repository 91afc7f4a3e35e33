//! `compare explain --out DIR`: the page of an explanation (the verdict, what each named entry
//! breaks, the frame, the contract and the closest hypothesis with their FLIP maps, the ranking).

use std::path::Path;

use scene::mutants::Kind;

use crate::explain::fit::Fit;
use crate::measure::flip::FlipMap;
use crate::measure::frame::Frame;
use crate::report::page::esc;
use crate::explain::verdict::{Entry, ExplainError, Explanation, Verdict};

/// What an entry is, for the page: "E17, annex B.2: …" or "variant: … (…)".
pub(crate) fn entry_html(e: &Entry) -> String {
    match e.kind {
        Kind::Mistake => format!("<li><b>{}</b> — {}: {}</li>", esc(e.name), esc(e.breaks), esc(e.what)),
        Kind::Variant => format!("<li><b>{}</b> — a variant, not a mistake: {} <i>({})</i></li>", esc(e.name), esc(e.what), esc(e.breaks)),
    }
}

/// A fitted number, for the page: "spot.opening ≈ 19.0° (18.9–19.1) — the spot opening δ: …".
pub(crate) fn fit_html(f: &Fit) -> String {
    format!("<li><b>{} ≈ {}</b> — {}; the scene says {}: {}</li>", esc(&f.parameter), esc(&f.value_text()), esc(f.what), esc(&f.scene_text()), esc(&f.effect_text()))
}

/// Writes the page: the verdict in words, what each named entry breaks, the frame, the contract
/// and the closest hypothesis's reference, both FLIP maps, the folded ranking; and
/// `explain.json`.
pub(crate) fn write_page(out: &Path, e: &Explanation, frame: &Frame, contract: &scene::Image, contract_flip: &FlipMap, best: &scene::Image, best_flip: &FlipMap) -> Result<(), ExplainError> {
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| ExplainError::Write { path, source }
    };
    std::fs::create_dir_all(out).map_err(io(out))?;
    let [w, h] = e.size;
    let png = |name: &str, rgb: &[u8]| -> Result<(), ExplainError> {
        Ok(crate::measure::maps::write_rgb8_png(&out.join(name), w, h, rgb)?)
    };
    // The frame as given, the ignored rectangles outlined in magenta.
    let mut shown = frame.to_rgb8();
    for r in &e.ignored {
        let (x1, y1) = ((r.x + r.w).min(w) - 1, (r.y + r.h).min(h) - 1);
        for y in r.y..=y1 {
            for x in r.x..=x1 {
                let border = x < r.x + 2 || y < r.y + 2 || x + 2 > x1 || y + 2 > y1;
                if border {
                    let i = 3 * (y * w + x) as usize;
                    shown[i..i + 3].copy_from_slice(&[255, 0, 255]);
                }
            }
        }
    }
    png("frame.png", &shown)?;
    crate::report::compared::save_png(&out.join("contract.png"), contract, true)?;
    crate::report::compared::save_png(&out.join("closest.png"), best, true)?;
    png("flip-contract.png", &contract_flip.magma_rgb8())?;
    png("flip-closest.png", &best_flip.magma_rgb8())?;
    let json = serde_json::to_string_pretty(e).expect("an explanation serialises");
    std::fs::write(out.join("explain.json"), json + "\n").map_err(io(&out.join("explain.json")))?;
    let mut rows = String::new();
    for (i, row) in e.rows.iter().enumerate() {
        let hy = e.hypothesis_of(row);
        let regions: Vec<String> = hy.regions.iter().filter(|r| r.region != "all").map(|r| format!("{} {:.4}", r.region, r.flip_mean)).collect();
        let tag = if hy.variants_only() { " <small title='a choice the statement leaves open: not a mistake'>(variant)</small>" } else { "" };
        let name = if row.hypotheses.len() == 1 {
            format!("{}{tag}", esc(&hy.name))
        } else {
            format!("{}{tag} <details><summary>and {} more the frame cannot tell apart</summary>{}</details>", esc(&hy.name), row.hypotheses.len() - 1, esc(&row.hypotheses[1..].join(", ")))
        };
        let gate = if hy.passes { "passes".to_owned() } else { format!("<span title='{}'>fails</span>", esc(&hy.failures.join("; "))) };
        rows += &format!(
            "<tr{}><td>{}</td><td>{}</td><td>{}</td><td>{:.5}</td><td>{:.3} %</td><td>{:+.5}</td><td>{}</td></tr>\n",
            if i == 0 { " class=best" } else { "" },
            i + 1,
            name,
            gate,
            hy.flip_mean,
            hy.interior_within_tolerance * 100.0,
            hy.gain,
            esc(&regions.join(", "))
        );
    }
    let closest = &e.hypotheses[0];
    let mut entries: String = e.entries.iter().map(entry_html).collect();
    entries += &e.closest_fits().iter().map(|f| fit_html(f)).collect::<String>();
    let numbers = if e.fits_searched.is_empty() {
        String::new()
    } else if e.fits.is_empty() {
        format!(
            "<h2>Numbers</h2><p>No number of the scene fits beyond the noise floor: the frame's values are the scene's. Searched, the closest first:</p><ul>{}</ul>",
            e.fits_searched.iter().map(|s| format!("<li>{}</li>", esc(&s.summary()))).collect::<String>()
        )
    } else {
        let rows: String = e
            .fits
            .iter()
            .map(|f| {
                format!(
                    "<tr><td><b>{}</b></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{:.4} → {:.4}</td><td>{:.1} % → {:.1} %</td></tr>",
                    esc(&f.parameter),
                    esc(&f.value_text()),
                    esc(&f.scene_text()),
                    esc(&f.base),
                    esc(f.region),
                    f.flip_before,
                    f.flip_after,
                    100.0 * f.within_before,
                    100.0 * f.within_after
                )
            })
            .collect();
        format!(
            "<h2>Numbers fitted</h2><p>Each number of the scene, set to another value, on the contract and on the closest hypothesis of the catalogue: screened and searched on the frame at half size (a quarter for the numbers that move the whole frame), the best refined at full size, kept beyond the noise floor and where the region's FLIP improves; the interval holds every value within the floor of the best.</p>\
<table><tr><th>parameter</th><th>fitted (interval)</th><th>the scene says</th><th>on</th><th>region</th><th>FLIP before → after</th><th>within one step</th></tr>{rows}</table>"
        )
    };
    let why = match e.verdict {
        Verdict::Conforms if closest.variants.is_empty() => "The gate passes the frame against the contract: it is correct.".to_owned(),
        Verdict::Conforms => "The gate passes the frame against the contract with these variants — choices the statement leaves open, which a correct build may make:".to_owned(),
        Verdict::Explained => "The gate fails the frame against the contract, and passes it against the contract with these changes:".to_owned(),
        Verdict::NotExplained => {
            let located = if e.located.is_empty() {
                "<p><b>Not located</b>: no part of the equation alone (each term, each light's terms) draws a clear share of the difference.</p>".to_owned()
            } else {
                let rows: String = e
                    .located
                    .iter()
                    .map(|l| format!("<tr><td><b>{}</b></td><td>{}</td><td>{:.0} %</td><td>{}</td><td>{}</td><td>{}</td></tr>", esc(&l.component), esc(&l.words), 100.0 * l.share, esc(l.region), esc(l.channel), esc(l.requirement)))
                    .collect();
                format!("<h2>Not named — located</h2><p>No entry of the catalogue passes the frame. What differs, fitted on the terms of the equation the reference computes for this frame ({}):</p><table><tr><th>component</th><th>in words</th><th>of the difference</th><th>region</th><th>channel</th><th>requirement</th></tr>{rows}</table>", if e.located_from_closest { "from the closest hypothesis" } else if e.near { "from the contract" } else { "from the contract: no entry comes near" })
            };
            let closest = if e.near && (e.located.is_empty() || e.located_from_closest) {
                "The closest:".to_owned()
            } else if e.near {
                format!("The nearest set of the catalogue, {}, does not pass and is no answer: the difference is located from the contract.", esc(&closest.name))
            } else { format!("No entry of the catalogue comes near (the closest, {}, gains {:.0} % of the contract's FLIP), so none is offered as the cause.", esc(&closest.name), 100.0 * e.gain_share()) };
            format!("No hypothesis passes the gate (the contract fails: {}).</p>{located}<p>{closest}", esc(&e.contract().failures.join("; ")))
        }
    };
    let no_answer = e.verdict == Verdict::NotExplained && e.entries.is_empty();
    let tied = if e.tied.is_empty() || no_answer { String::new() } else { format!("<p>The frame cannot tell this from: {}.</p>", esc(&e.tied.join(", "))) };
    let ignored = if e.ignored.is_empty() {
        String::new()
    } else {
        format!(", {} ignored rectangle{} (taken from each reference)", e.ignored.len(), if e.ignored.len() > 1 { "s" } else { "" })
    };
    let envelope = if e.envelope { ", mipmapped textures within the driver's envelope (its level of detail and mip chain)" } else { "" };
    let page = format!(
        "<!doctype html><html><head><meta charset=utf-8><title>explain: {scene}</title><style>\
body{{font:14px system-ui,sans-serif;margin:1.5em;background:#fafafa;max-width:1200px}}\
.grid{{display:grid;grid-template-columns:repeat(3,minmax(0,360px));gap:0 1em}}figure{{margin:0 0 1em 0}}img{{width:100%;image-rendering:pixelated;border:1px solid #ccc}}table{{border-collapse:collapse}}\
td,th{{padding:2px 8px;border-bottom:1px solid #ddd;text-align:left;vertical-align:top}}tr.best{{background:#e6f4e6}}details{{display:inline}}summary{{color:#555;cursor:pointer}}\
.verdict{{font-size:1.3em}}</style></head><body>\
<h1>What explains {frame}?</h1><p class=verdict><b>{sentence}</b></p><p>{why}</p><ul>{entries}</ul>{tied}\
<p>Judged by the gate's bounds for <code>{case}</code>; scene <code>{scene}</code>, {w}×{h}, the reference {pattern}{envelope}{ignored}; {n} hypotheses in {secs:.1} s.</p>\
<div class=grid><figure><img src=frame.png alt=frame><figcaption>the frame{outlined}</figcaption></figure>\
<figure><img src=closest.png alt=closest><figcaption>the reference with {closest}</figcaption></figure>\
<figure><img src=flip-closest.png alt='FLIP closest'><figcaption>FLIP: frame vs {closest}</figcaption></figure>\
<div></div><figure><img src=contract.png alt=contract><figcaption>the reference (contract)</figcaption></figure>\
<figure><img src=flip-contract.png alt='FLIP contract'><figcaption>FLIP: frame vs the contract</figcaption></figure></div>\
<h2>Hypotheses, best first</h2><table><tr><th>rank</th><th>hypothesis</th><th>gate</th><th>FLIP mean</th><th>interior within 1/255</th>\
<th>gain over the contract</th><th>regions (FLIP mean)</th></tr>\n{rows}</table>{numbers}</body></html>\n",
        scene = esc(&e.scene),
        case = esc(&e.case),
        frame = esc(&e.frame.display().to_string()),
        sentence = esc(&e.sentence()),
        pattern = if e.msaa == 4 { "with 4× MSAA" } else { "at pixel centres" },
        outlined = if e.ignored.is_empty() { "" } else { " (ignored: outlined in magenta)" },
        closest = esc(&e.closest),
        n = e.hypotheses.len(),
        secs = e.seconds,
    );
    std::fs::write(out.join("index.html"), page).map_err(io(&out.join("index.html")))
}
