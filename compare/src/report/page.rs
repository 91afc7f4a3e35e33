//! The report's pages, plain HTML, CSS and JavaScript written for the project, with no external
//! resource, readable offline from disk:
//! - `index.html`, the overview: pass / fail counts per scene, mode and effect region, every
//!   case worst first (by the bound it came closest to) with a thumbnail, a chart of each case's
//!   margin to its bounds, sorting and filtering by scene, mode and status;
//! - `SCENE/CASE/index.html`, one page per case: an image comparer (realtime, reference, FLIP
//!   and error map in one viewport, keys 1–4 and a swipe handle, wheel zoom to pixels, pan, and
//!   a probe of both colours, the error, the FLIP value and the masks under the cursor), the
//!   case's metrics and bounds.
//!
//! Both are written from the report's JSON (`report.json`, one object per case), so that
//! `compare merge` writes from shards the very pages a single run writes. A case page carries
//! its pixels as `data:` URIs: a canvas fed from those is not tainted, so the probe works on a
//! page opened from `file://` (images loaded from files would make `getImageData` throw).

use serde_json::Value;
use std::collections::BTreeMap;

const STYLE: &str = include_str!("assets/style.css");
const CASE_JS: &str = include_str!("assets/case.js");
const OVERVIEW_JS: &str = include_str!("assets/overview.js");

/// HTML-escapes text.
pub fn esc(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

fn head(title: &str) -> String {
    format!("<!doctype html><html lang=en><head><meta charset=utf-8><meta name=viewport content=\"width=device-width\"><title>{}</title><style>{STYLE}</style></head><body>", esc(title))
}

fn s<'a>(v: &'a Value, key: &str) -> &'a str {
    v[key].as_str().unwrap_or("")
}

fn f(v: &Value) -> Option<f64> {
    v.as_f64()
}

/// `scene/name` of a case object.
pub fn case_id(c: &Value) -> String {
    format!("{}/{}", s(&c["case"], "scene"), s(&c["case"], "name"))
}

/// The folder of a case, relative to the report (`scene/name`).
pub fn case_dir(c: &Value) -> String {
    case_id(c)
}

fn status_class(st: &str) -> &str {
    match st {
        "pass" => "pass",
        "fail" => "fail",
        _ => "error",
    }
}

fn region<'a>(c: &'a Value, name: &str) -> Option<&'a Value> {
    c["comparison"]["regions"].as_array()?.iter().find(|r| r["region"] == name)
}

/// The bound a case came closest to (highest use of its bound), if any bound applied.
pub fn closest(c: &Value) -> Option<&Value> {
    c["margins"].as_array()?.iter().max_by(|a, b| f(&a["usage"]).unwrap_or(0.0).total_cmp(&f(&b["usage"]).unwrap_or(0.0)))
}

/// How far through its bounds a case went, for sorting: an error first, then the largest use
/// of a bound (1 = at the bound, above 1 = over it).
fn usage_of(c: &Value) -> f64 {
    if c["status"] == "error" {
        return f64::INFINITY;
    }
    closest(c).and_then(|m| f(&m["usage"])).unwrap_or(0.0)
}

fn fmt_usage(u: f64) -> String {
    if u.is_infinite() {
        "∞".into()
    } else {
        format!("{:.1} %", 100.0 * u)
    }
}

fn opt(x: Option<f64>, digits: usize) -> String {
    x.map_or("–".into(), |v| format!("{v:.digits$}"))
}

/// The overview page (`index.html`) of a report's JSON.
pub fn overview(r: &Value) -> String {
    let empty = vec![];
    let cases = r["cases"].as_array().unwrap_or(&empty);
    let count = |st: &str| cases.iter().filter(|c| c["status"] == st).count();
    let scene_errors = r["scene_errors"].as_array().unwrap_or(&empty);
    let (pass, fail, error) = (count("pass"), count("fail"), count("error") + scene_errors.len());
    let mut h = head("Verity report");
    h += "<h1>Verity: realtime against reference</h1>";
    h += &format!(
        "<p id=totals data-pass={pass} data-fail={fail} data-error={error}><b>{pass} passed, {fail} failed, {error} errors</b> of {} cases, in {:.1} s{}.",
        cases.len(),
        f(&r["seconds"]).unwrap_or(0.0),
        match r["shards"].as_u64() {
            Some(n) => format!(" (merged from {n} shards; the time is the slowest shard's)"),
            None => String::new(),
        }
    );
    if let Some(sz) = r["size"].as_array() {
        h += &format!(" Size {}×{}.", sz[0], sz[1]);
    }
    if let Some(c) = r["cost_study"].as_str() {
        h += &format!(" Cost of accuracy: <a href=\"{}\">the study</a>.", esc(c));
    }
    h += " Where to look first: the top of the table below, sorted by how close each case came to its tightest bound (100 % = at the bound). Click a case for its comparer.</p>";
    for e in scene_errors {
        h += &format!("<p class=error>scene {}: {}</p>", esc(e[0].as_str().unwrap_or("")), esc(e[1].as_str().unwrap_or("")));
    }

    // Counts per scene, mode and region.
    let mut by_scene: BTreeMap<String, [usize; 3]> = BTreeMap::new();
    let mut by_mode: BTreeMap<String, [usize; 3]> = BTreeMap::new();
    let mut by_region: BTreeMap<String, [usize; 2]> = BTreeMap::new();
    let slot = |st: &Value| match st.as_str() {
        Some("pass") => 0,
        Some("fail") => 1,
        _ => 2,
    };
    for c in cases {
        let k = slot(&c["status"]);
        by_scene.entry(s(&c["case"], "scene").to_string()).or_default()[k] += 1;
        for m in c["modes"].as_array().unwrap_or(&empty) {
            by_mode.entry(m.as_str().unwrap_or("").to_string()).or_default()[k] += 1;
        }
        for reg in c["comparison"]["regions"].as_array().unwrap_or(&empty) {
            if reg["metrics"]["pixels"].as_u64().unwrap_or(0) == 0 {
                continue;
            }
            let name = s(reg, "region").to_string();
            let failed = c["failures"].as_array().unwrap_or(&empty).iter().any(|x| x["region"] == name.as_str());
            let e = by_region.entry(name).or_default();
            e[0] += 1;
            e[1] += failed as usize;
        }
    }
    let counts_table = |title: &str, id: &str, rows: &BTreeMap<String, [usize; 3]>| {
        let mut t = format!("<table id={id}><thead><tr><th>{title}</th><th>pass</th><th>fail</th><th>error</th></tr></thead><tbody>");
        for (k, [p, fl, e]) in rows {
            t += &format!(
                "<tr data-key=\"{0}\"><td>{0}</td><td{1}>{p}</td><td{2}>{fl}</td><td{3}>{e}</td></tr>",
                esc(k),
                if *p > 0 { " class=pass" } else { "" },
                if *fl > 0 { " class=fail" } else { "" },
                if *e > 0 { " class=error" } else { "" }
            );
        }
        t + "</tbody></table>"
    };
    h += "<h2>Counts</h2><div class=counts>";
    h += &counts_table("scene", "by-scene", &by_scene);
    h += &counts_table("mode", "by-mode", &by_mode);
    h += "<table id=by-region><thead><tr><th>effect region</th><th>cases with its pixels</th><th>failing a bound there</th></tr></thead><tbody>";
    for (k, [n, fl]) in &by_region {
        h += &format!("<tr data-key=\"{0}\"><td>{0}</td><td>{n}</td><td{1}>{fl}</td></tr>", esc(k), if *fl > 0 { " class=fail" } else { "" });
    }
    h += "</tbody></table></div>";

    // Worst first.
    let mut order: Vec<&Value> = cases.iter().collect();
    order.sort_by(|a, b| usage_of(b).total_cmp(&usage_of(a)));

    // The chart of margins.
    h += "<h2>Margin to the bounds</h2><p>Each bar is a case, worst first: the share of its tightest bound it used (the line is the bound; bars are cut at 150 %). Click a bar for the case.</p>";
    let n = order.len().max(1) as f64;
    let (cw, ch) = (1200.0, 140.0);
    let y = |u: f64| ch - 10.0 - (u.min(1.5) / 1.5) * (ch - 20.0);
    h += &format!("<svg id=chart viewBox=\"0 0 {cw} {ch}\" preserveAspectRatio=none role=img aria-label=\"margin of every case to its bounds\">");
    let bw = cw / n;
    for (i, c) in order.iter().enumerate() {
        let u = usage_of(c);
        let u = if u.is_finite() { u } else { 1.5 };
        let colour = match c["status"].as_str() {
            Some("pass") => "#4a7",
            Some("fail") => "#c33",
            _ => "#d90",
        };
        let id = case_id(c);
        h += &format!(
            "<a href=\"{}/index.html\"><rect x=\"{:.2}\" y=\"{:.2}\" width=\"{:.2}\" height=\"{:.2}\" fill=\"{colour}\"><title>{} {}</title></rect></a>",
            esc(&id),
            i as f64 * bw,
            y(u),
            (bw * 0.9).max(0.5),
            (ch - 10.0 - y(u)).max(0.5),
            esc(&id),
            fmt_usage(usage_of(c))
        );
    }
    h += &format!("<line x1=0 x2={cw} y1=\"{0:.2}\" y2=\"{0:.2}\" stroke=#000 stroke-dasharray=\"4 3\"/><text x=4 y=\"{1:.2}\" font-size=11>bound (100 %)</text></svg>", y(1.0), y(1.0) - 3.0);

    // Filters.
    let mut modes: Vec<&String> = by_mode.keys().collect();
    modes.sort();
    h += "<h2>Cases</h2><div id=filters><label>scene <select id=f-scene><option value=\"\">all</option>";
    for k in by_scene.keys() {
        h += &format!("<option>{}</option>", esc(k));
    }
    h += "</select></label><label>mode <select id=f-mode><option value=\"\">all</option>";
    for k in modes {
        h += &format!("<option>{}</option>", esc(k));
    }
    h += "</select></label><label>status <select id=f-status><option value=\"\">all</option><option>pass</option><option>fail</option><option>error</option></select></label>";
    h += "<label>name <input id=f-text type=search placeholder=\"part of the id\"></label><span id=shown></span></div>";

    // The table, worst first.
    h += "<table id=cases><thead><tr>\
<th data-key=rank data-type=number>rank</th><th data-key=image>image</th><th data-key=case>case</th><th data-key=scene>scene</th><th data-key=mode>mode</th><th data-key=status>status</th>\
<th data-key=usage data-type=number>closest to its bound</th><th data-key=flip data-type=number>FLIP mean</th><th data-key=interior data-type=number>interior within 1/255</th>\
<th data-key=iou data-type=number>min halo IoU</th><th data-key=realtime data-type=number>realtime s</th><th data-key=reference data-type=number>reference s</th><th data-key=why>failures</th></tr></thead><tbody>";
    for (rank, c) in order.iter().enumerate() {
        let id = case_id(c);
        let st = s(c, "status");
        let scene = s(&c["case"], "scene");
        let mode_list: Vec<&str> = c["modes"].as_array().unwrap_or(&empty).iter().filter_map(|m| m.as_str()).collect();
        let u = usage_of(c);
        let thumb = format!("{id}/realtime.png");
        let has_thumb = c["files"].as_array().is_some_and(|fs| fs.iter().any(|x| x.as_str() == Some(&thumb)));
        h += &format!(
            "<tr data-id=\"{0}\" data-scene=\"{1}\" data-modes=\"{2}\" data-status={st} data-order={3}><td data-sort={rank}>{4}</td><td>{5}</td><td><a href=\"{0}/index.html\">{6}</a></td><td>{1}</td><td>{7}</td><td class={8}>{st}</td>",
            esc(&id),
            esc(scene),
            esc(&mode_list.join(" ")),
            c["index"].as_u64().unwrap_or(rank as u64),
            rank + 1,
            if has_thumb { format!("<img src=\"{}\" alt=\"\" loading=lazy>", esc(&thumb)) } else { String::new() },
            esc(s(&c["case"], "name")),
            esc(&mode_list.join(", ")),
            status_class(st),
        );
        match closest(c) {
            Some(m) if st != "error" => {
                let pct = (u.min(1.0) * 60.0).max(1.0);
                h += &format!(
                    "<td data-sort=\"{u}\" title=\"{} over {}: {} against {}\"><span class=\"bar{}\" style=\"width:{pct:.0}px\"></span> {} <small>{}</small></td>",
                    esc(s(m, "metric")),
                    esc(s(m, "region")),
                    opt(f(&m["value"]), 6),
                    opt(f(&m["bound"]), 6),
                    if u > 1.0 { " over" } else { "" },
                    fmt_usage(u),
                    esc(s(m, "metric"))
                );
            }
            _ if st == "error" => h += &format!("<td data-sort=\"{}\">error</td>", f64::MAX),
            _ => h += "<td data-sort=\"0\">no bound</td>",
        }
        let flip = region(c, "all").and_then(|a| f(&a["flip"]["mean"]));
        let interior = region(c, "interior").and_then(|a| f(&a["metrics"]["over_tolerance"])).map(|o| 100.0 * (1.0 - o));
        let iou = c["comparison"]["halos"].as_array().and_then(|hs| hs.iter().filter_map(|x| f(&x["iou"])).reduce(f64::min));
        let num = |x: Option<f64>, text: String| format!("<td data-sort=\"{}\">{text}</td>", x.map_or(String::new(), |v| v.to_string()));
        h += &num(flip, opt(flip, 5));
        h += &num(interior, interior.map_or("–".into(), |v| format!("{v:.3} %")));
        h += &num(iou, opt(iou, 5));
        for who in ["realtime", "reference"] {
            let t = f(&c["seconds"][who]);
            h += &num(t, opt(t, 3));
        }
        let why: Vec<String> = c["failures"]
            .as_array()
            .unwrap_or(&empty)
            .iter()
            .map(|x| esc(s(x, "message")))
            .chain(c["error"].as_str().map(esc))
            .collect();
        h += &format!("<td class=why>{}</td></tr>", why.join("<br>"));
    }
    h += "</tbody></table>";
    h += "<p>Metrics compare the realtime frame (test) with the reference. <em>interior</em> pixels are away from every object, halo and glass boundary; a bound's use is value ÷ bound for an upper bound, (1 − value) ÷ (1 − bound) for a lower bound on a share (IoU, interior pixels within one step). Full figures: <a href=\"report.json\">report.json</a>.</p>";
    h += &format!("<script>{OVERVIEW_JS}</script></body></html>\n");
    h
}

/// The pixels a case page carries: PNG files' bytes (RGB or RGBA) and the FLIP map quantised to
/// 8 bits as a grey PNG.
pub struct CasePixels {
    /// Frame width.
    pub width: u32,
    /// Frame height.
    pub height: u32,
    /// `realtime.png`.
    pub realtime: Vec<u8>,
    /// `reference.png`.
    pub reference: Vec<u8>,
    /// The FLIP map, round(255 · value), grey.
    pub flip: Vec<u8>,
    /// `realtime-masks.png`.
    pub realtime_masks: Vec<u8>,
    /// `reference-masks.png`.
    pub reference_masks: Vec<u8>,
}

/// Standard base64 with padding.
pub fn base64(bytes: &[u8]) -> String {
    const A: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [chunk[0], *chunk.get(1).unwrap_or(&0), *chunk.get(2).unwrap_or(&0)];
        let n = (b[0] as u32) << 16 | (b[1] as u32) << 8 | b[2] as u32;
        out.push(A[(n >> 18) as usize & 63] as char);
        out.push(A[(n >> 12) as usize & 63] as char);
        out.push(if chunk.len() > 1 { A[(n >> 6) as usize & 63] as char } else { '=' });
        out.push(if chunk.len() > 2 { A[n as usize & 63] as char } else { '=' });
    }
    out
}

/// FLIP's magma colour map as 256 RGB triples (the colours of `flip.png`).
pub fn magma() -> Vec<u8> {
    let ramp: Vec<f32> = (0..256).map(|i| i as f32 / 255.0).collect();
    nv_flip::FlipImageFloat::with_data(256, 1, &ramp).apply_color_lut(&nv_flip::magma_lut()).to_vec()
}

/// The page of one case (`SCENE/CASE/index.html`); `pixels` none: no comparer (a case that
/// errored before both frames were drawn).
pub fn case_page(c: &Value, pixels: Option<&CasePixels>) -> String {
    let empty = vec![];
    let id = case_id(c);
    let st = s(c, "status");
    let up = "../".repeat(id.split('/').count());
    let mut h = head(&format!("{id}: Verity"));
    h += &format!(
        "<div class=case-head><h1>{}</h1><span class=\"badge {}\" id=status>{st}</span><a href=\"{up}index.html\">← overview</a><a href=\"{up}report.json\">report.json</a></div>",
        esc(&id),
        status_class(st)
    );
    if let Some(e) = c["error"].as_str() {
        h += &format!("<p class=error>{}</p>", esc(e));
    }
    // What the gate said: beside the comparer when there is one, so that the viewport fits a
    // laptop screen below the title.
    let mut verdict = String::new();
    let fails = c["failures"].as_array().unwrap_or(&empty);
    if !fails.is_empty() {
        verdict += "<ul id=failures>";
        for x in fails {
            verdict += &format!("<li class=fail>{} (region {})</li>", esc(s(x, "message")), esc(s(x, "region")));
        }
        verdict += "</ul>";
    }
    if let Some(m) = closest(c) {
        verdict += &format!(
            "<p id=closest>Closest to its bound: <b>{}</b> over <i>{}</i> = {} against {} ({} of the bound).</p>",
            esc(s(m, "metric")),
            esc(s(m, "region")),
            opt(f(&m["value"]), 6),
            opt(f(&m["bound"]), 6),
            fmt_usage(f(&m["usage"]).unwrap_or(0.0))
        );
    }
    if let Some(note) = c["bounds"]["note"].as_str() {
        verdict += &format!("<p>Bounds: {}</p>", esc(note));
    }
    if pixels.is_none() {
        h += &verdict;
    }
    if let Some(px) = pixels {
        let uri = |b: &[u8]| format!("data:image/png;base64,{}", base64(b));
        let data = serde_json::json!({
            "width": px.width,
            "height": px.height,
            "heat_full_scale": 16,
            "magma": magma(),
            "images": {
                "realtime": uri(&px.realtime),
                "reference": uri(&px.reference),
                "flip": uri(&px.flip),
                "rtmasks": uri(&px.realtime_masks),
                "refmasks": uri(&px.reference_masks),
            },
        });
        h += "<div id=comparer><div id=viewport tabindex=0><canvas id=view></canvas><div id=handle title=\"drag: left of it the first view, right of it the second\"></div><span class=label id=label-a></span><span class=label id=label-b></span></div><div id=side>";
        h += "<p><button data-view=0>1 realtime</button><button data-view=1>2 reference</button><button data-view=2>3 FLIP</button><button data-view=3>4 error</button> <button id=swipe>swipe</button> <button id=fit>fit</button></p>";
        h += "<p class=keys><kbd>1</kbd>–<kbd>4</kbd> view · <kbd>Shift</kbd>+<kbd>1</kbd>–<kbd>4</kbd> view right of the handle · drag the handle to swipe, <kbd>S</kbd> halves · wheel zooms to pixels · drag pans · <kbd>F</kbd> fits · arrows move the probe</p>";
        h += "<table id=probe><tbody><tr><td>pixel</td><td id=p-xy>move the mouse over the image</td></tr><tr><td>realtime (8-bit)</td><td id=p-rt></td></tr><tr><td>reference (8-bit)</td><td id=p-ref></td></tr><tr><td>error (realtime − reference, steps)</td><td id=p-err></td></tr><tr><td>FLIP (to 1/255)</td><td id=p-flip></td></tr><tr><td>realtime masks</td><td id=p-mrt></td></tr><tr><td>reference masks</td><td id=p-mref></td></tr></tbody></table>";
        h += &format!("<p class=keys>FLIP map in magma (black 0, white 1); error map: the largest channel error, one step visibly red, white from 16 steps. {} × {} pixels.</p>", px.width, px.height);
        h += &verdict;
        h += "</div></div>";
        let json = data.to_string().replace("</", "<\\/");
        h += &format!("<script id=verity-data type=application/json>{json}</script><script>{CASE_JS}</script>");
    }
    // Files.
    let files = c["files"].as_array().unwrap_or(&empty);
    if !files.is_empty() {
        h += "<p>Files: ";
        let links: Vec<String> = files
            .iter()
            .filter_map(|x| x.as_str())
            .map(|p| {
                let name = p.rsplit('/').next().unwrap_or(p);
                format!("<a href=\"{}\">{}</a>", esc(name), esc(name))
            })
            .collect();
        h += &links.join(" · ");
        h += " (signed.exr: test − reference per channel, for tev).</p>";
    }
    // Metrics.
    if let Some(regions) = c["comparison"]["regions"].as_array() {
        h += "<h2>Metrics per region</h2><table id=regions><tr><th>region</th><th>pixels</th><th>max |R|</th><th>max |G|</th><th>max |B|</th><th>MAE</th><th>RMSE</th><th>PSNR</th><th>over</th><th>FLIP mean</th><th>median</th><th>p95</th><th>p99</th><th>max</th></tr>";
        for r in regions {
            let m = &r["metrics"];
            let ch = |k: usize| {
                let c = &m["channels"][k];
                format!("{} @({},{})", opt(f(&c["max_abs"]), 4), c["max_at"][0], c["max_at"][1])
            };
            let fl = |k: &str| opt(f(&r["flip"][k]), 5);
            h += &format!(
                "<tr data-region=\"{}\"><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
                esc(s(r, "region")),
                esc(s(r, "region")),
                m["pixels"],
                ch(0),
                ch(1),
                ch(2),
                opt(f(&m["mean_abs"]), 6),
                opt(f(&m["rmse"]), 6),
                f(&m["psnr"]).map_or("∞".into(), |p| format!("{p:.2}")),
                f(&m["over_tolerance"]).map_or("–".into(), |o| format!("{:.3} %", 100.0 * o)),
                fl("mean"),
                fl("median"),
                fl("p95"),
                fl("p99"),
                fl("max")
            );
        }
        h += "</table>";
    }
    if let Some(halos) = c["comparison"]["halos"].as_array().filter(|x| !x.is_empty()) {
        h += "<table id=halos><tr><th>halo bit</th><th>IoU</th><th>both</th><th>only realtime</th><th>only reference</th></tr>";
        for x in halos {
            h += &format!("<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>", x["bit"], opt(f(&x["iou"]), 5), x["both"], x["only_test"], x["only_reference"]);
        }
        h += "</table>";
    }
    if let Some(ms) = c["margins"].as_array().filter(|x| !x.is_empty()) {
        h += "<h2>Bounds</h2><table id=margins><tr><th>metric</th><th>region</th><th>value</th><th>bound</th><th>use of the bound</th></tr>";
        for m in ms {
            let u = f(&m["usage"]).unwrap_or(0.0);
            h += &format!(
                "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td class={}>{}</td></tr>",
                esc(s(m, "metric")),
                esc(s(m, "region")),
                opt(f(&m["value"]), 6),
                opt(f(&m["bound"]), 6),
                if u > 1.0 { "fail" } else { "pass" },
                fmt_usage(u)
            );
        }
        h += "</table>";
    }
    h += "</body></html>\n";
    h
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_matches_the_rfc_examples() {
        for (a, b) in [("", ""), ("f", "Zg=="), ("fo", "Zm8="), ("foo", "Zm9v"), ("foob", "Zm9vYg=="), ("fooba", "Zm9vYmE="), ("foobar", "Zm9vYmFy")] {
            assert_eq!(base64(a.as_bytes()), b);
        }
    }

    #[test]
    fn magma_has_256_colours_from_dark_to_light() {
        let m = magma();
        assert_eq!(m.len(), 768);
        assert!(m[0] as u32 + m[1] as u32 + m[2] as u32 <= 30);
        assert!(m[765] as u32 + m[766] as u32 + m[767] as u32 >= 600);
    }
}
