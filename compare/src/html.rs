//! The report's HTML page: self-contained (inline CSS, no scripts, no fonts fetched), images
//! referenced beside it, a summary table and one section per case.

use crate::report::{CaseResult, Report, Status};

fn esc(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

fn status_cell(s: Status) -> &'static str {
    match s {
        Status::Pass => "<td class=pass>pass</td>",
        Status::Fail => "<td class=fail>fail</td>",
        Status::Error => "<td class=error>error</td>",
    }
}

fn anchor(c: &CaseResult) -> String {
    c.case.id().replace(['/', ' '], "-")
}

fn figure(c: &CaseResult, file: &str, caption: &str) -> String {
    let path = format!("{}/{}/{}", c.case.scene, c.case.name, file);
    if c.files.contains(&path) {
        format!("<figure><img src=\"{0}\" alt=\"{1}\" loading=lazy><figcaption>{1}</figcaption></figure>", esc(&path), esc(caption))
    } else {
        String::new()
    }
}

/// The page.
pub fn page(r: &Report) -> String {
    let (pass, fail, error) = r.counts();
    let mut h = String::from(
        "<!doctype html><html lang=en><head><meta charset=utf-8><title>Verity report</title><style>\
body{font-family:system-ui,sans-serif;margin:2em;color:#222}table{border-collapse:collapse;margin:1em 0}\
td,th{border:1px solid #ccc;padding:2px 6px;text-align:right;font-variant-numeric:tabular-nums}th{background:#eee}\
td:first-child,th:first-child{text-align:left}.pass{background:#d6f5d6}.fail{background:#f8d0d0}.error{background:#f5e0a0}\
figure{display:inline-block;margin:4px}img{width:256px;image-rendering:pixelated;border:1px solid #aaa}\
section{border-top:2px solid #888;margin-top:2em}code{background:#f4f4f4}</style></head><body>",
    );
    h += "<h1>Verity: realtime against reference</h1>";
    h += &format!("<p>{pass} passed, {fail} failed, {error} errors, in {:.1} s.", r.seconds);
    if let Some(s) = r.size {
        h += &format!(" Size {}×{}.", s[0], s[1]);
    }
    if let Some(c) = &r.cost_study {
        h += &format!(" Cost of accuracy: <a href=\"{}\">the study</a>.", esc(c));
    }
    h += "</p><p>Metrics compare the realtime frame (test) with the reference. <em>interior</em> pixels are away from every object, halo and glass boundary; <em>over</em> is the share of pixels with a channel more than one 8-bit step off.</p>";
    for (p, e) in &r.scene_errors {
        h += &format!("<p class=error>scene {}: {}</p>", esc(p), esc(e));
    }
    h += "<table><tr><th>case</th><th>status</th><th>FLIP mean</th><th>interior within 1/255</th><th>min halo IoU</th><th>object id mismatch</th><th>realtime s</th><th>reference s</th><th>failures</th></tr>";
    for c in &r.cases {
        h += &format!("<tr><td><a href=\"#{}\">{}</a></td>{}", anchor(c), esc(&c.case.id()), status_cell(c.status));
        match &c.comparison {
            Some(cmp) => {
                let flip = cmp.region("all").map_or(f64::NAN, |a| a.flip.mean);
                let interior = cmp.region("interior").map_or(f64::NAN, |a| 100.0 * (1.0 - a.metrics.over_tolerance));
                let iou = cmp.halos.iter().map(|h| h.iou).fold(f64::NAN, f64::min);
                let iou = if cmp.halos.is_empty() { "–".to_string() } else { format!("{iou:.5}") };
                h += &format!("<td>{flip:.5}</td><td>{interior:.3} %</td><td>{iou}</td><td>{}</td>", cmp.object_mismatch_pixels.unwrap_or(0));
            }
            None => h += "<td>–</td><td>–</td><td>–</td><td>–</td>",
        }
        for r in ["realtime", "reference"] {
            h += &format!("<td>{}</td>", c.seconds.get(r).and_then(|v| v.as_f64()).map_or("–".into(), |s| format!("{s:.3}")));
        }
        let why: Vec<String> = c.failures.iter().map(|f| esc(&f.message)).chain(c.error.iter().map(|e| esc(e))).collect();
        h += &format!("<td style=text-align:left>{}</td></tr>", why.join("<br>"));
    }
    h += "</table>";
    for c in &r.cases {
        h += &format!("<section id=\"{}\"><h2>{}</h2>", anchor(c), esc(&c.case.id()));
        if let Some(note) = &c.bounds.note {
            h += &format!("<p>Bounds: {}</p>", esc(note));
        }
        if let Some(e) = &c.error {
            h += &format!("<p class=error>{}</p>", esc(e));
        }
        h += &figure(c, "realtime.png", "realtime");
        h += &figure(c, "reference.png", "reference");
        h += &figure(c, "flip.png", "FLIP (magma)");
        h += &figure(c, "abs.png", "absolute error (white = 16 steps)");
        h += &figure(c, "realtime-masks-view.png", "realtime masks (objects, halos, glass)");
        h += &figure(c, "reference-masks-view.png", "reference masks (objects, halos, glass)");
        if c.files.iter().any(|f| f.ends_with("realtime-masks.png")) {
            h += &format!(
                "<p>Mask data (R object + 1, G halo bit + 1, B glass object + 1): <a href=\"{0}/{1}/realtime-masks.png\">realtime</a>, <a href=\"{0}/{1}/reference-masks.png\">reference</a>.</p>",
                esc(&c.case.scene),
                esc(&c.case.name)
            );
        }
        if c.files.iter().any(|f| f.ends_with("signed.exr")) {
            h += &format!("<p>Signed error (test − reference): <a href=\"{}/{}/signed.exr\">signed.exr</a> (open with tev).</p>", esc(&c.case.scene), esc(&c.case.name));
        }
        if let Some(cmp) = &c.comparison {
            h += "<table><tr><th>region</th><th>pixels</th><th>max |R|</th><th>max |G|</th><th>max |B|</th><th>MAE</th><th>RMSE</th><th>PSNR</th><th>over</th><th>FLIP mean</th><th>median</th><th>p95</th><th>p99</th><th>max</th></tr>";
            for r in &cmp.regions {
                let m = &r.metrics;
                let ch = |k: usize| format!("{:.4} @({},{})", m.channels[k].max_abs, m.channels[k].max_at[0], m.channels[k].max_at[1]);
                h += &format!(
                    "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{:.6}</td><td>{:.6}</td><td>{}</td><td>{:.3} %</td><td>{:.5}</td><td>{:.5}</td><td>{:.5}</td><td>{:.5}</td><td>{:.5}</td></tr>",
                    r.region, m.pixels, ch(0), ch(1), ch(2), m.mean_abs, m.rmse,
                    m.psnr.map_or("∞".into(), |p| format!("{p:.2}")), 100.0 * m.over_tolerance,
                    r.flip.mean, r.flip.median, r.flip.p95, r.flip.p99, r.flip.max
                );
            }
            h += "</table>";
            if !cmp.halos.is_empty() {
                h += "<table><tr><th>halo bit</th><th>IoU</th><th>both</th><th>only realtime</th><th>only reference</th></tr>";
                for x in &cmp.halos {
                    h += &format!("<tr><td>{}</td><td>{:.5}</td><td>{}</td><td>{}</td><td>{}</td></tr>", x.bit, x.iou, x.both, x.only_test, x.only_reference);
                }
                h += "</table>";
            }
        }
        h += "</section>";
    }
    h += "</body></html>\n";
    h
}
