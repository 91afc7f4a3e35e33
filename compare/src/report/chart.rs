//! The cost-of-accuracy chart: error (FLIP mean) against time per frame, both on log scales,
//! one mark per setting, the Pareto front drawn as a line and its points labelled. SVG or PNG
//! by extension; text uses a font compiled into the binary (egui's Ubuntu Light), so nothing
//! depends on the machine's fonts (egui's Ubuntu Light for titles and axes, Hack for the point
//! labels).
//!
//! Only the front is labelled (a full grid has 40 settings per scene: labelling all of them
//! buries the chart), so the marks themselves say what the others are: colour is the shading
//! model (or the reference's precision), a filled mark is MSAA 1 (or f64), a ring MSAA 4 (or
//! f32), circles are realtime and triangles the reference. Labels are placed beside their
//! point where they overlap no other label or mark and stay inside the plot, further off with
//! a leader line where the points crowd. The best reference's error against itself is 0, which
//! a log axis cannot show, and errors of a few pixels in a million (f32 against f64 at the best
//! sample count) would stretch the axis over decades of nothing: errors below a floor (a third
//! of the smallest error above 1e-5, to one digit) sit on a dashed line named as such.

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::Path;

use scene::Shading;

use crate::report::study::{Precision, Row, Setting};

fn ensure_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        // The bytes are 'static and a valid TrueType font.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, epaint_default_fonts::UBUNTU_LIGHT);
        // The point labels are setting names: monospace keeps their glyphs evenly spaced.
        let _ = plotters::style::register_font("monospace", FontStyle::Normal, epaint_default_fonts::HACK_REGULAR);
    });
}

/// A chart that cannot be drawn: `{path}: {why}` (plotters' message).
#[derive(Debug, thiserror::Error)]
#[error("{}: {reason}", .path.display())]
pub struct ChartError {
    /// The chart's file.
    pub path: std::path::PathBuf,
    /// What plotters reported.
    pub reason: String,
}

/// Draws the chart of `rows` into `path` (`.svg` or `.png`).
pub fn draw(path: &Path, title: &str, rows: &[Row]) -> Result<(), ChartError> {
    ensure_font();
    let err = |e: &dyn std::fmt::Display| ChartError { path: path.to_path_buf(), reason: e.to_string() };
    let svg = path.extension().is_some_and(|e| e == "svg");
    if svg {
        let root = SVGBackend::new(path, (1100, 750)).into_drawing_area();
        plot(&root, title, rows).map_err(|e| err(&e))?;
        root.present().map_err(|e| err(&e))
    } else {
        let root = BitMapBackend::new(path, (1100, 750)).into_drawing_area();
        plot(&root, title, rows).map_err(|e| err(&e))?;
        root.present().map_err(|e| err(&e))
    }
}

/// How a row is marked: its legend entry, colour, fill and shape.
#[derive(Clone, Copy, PartialEq)]
struct Mark {
    name: &'static str,
    color: RGBColor,
    filled: bool,
    triangle: bool,
}

const FLAT: RGBColor = RGBColor(230, 130, 20);
const GOURAUD: RGBColor = RGBColor(40, 150, 60);
const PHONG: RGBColor = RGBColor(30, 90, 200);
const UNLIT: RGBColor = RGBColor(110, 110, 110);
const REFERENCE: RGBColor = RGBColor(200, 30, 30);

fn mark(s: &Setting) -> Mark {
    match *s {
        Setting::Realtime { shading, msaa, .. } => {
            let one = msaa <= 1;
            let (color, name) = match (shading, one) {
                (Some(Shading::Flat), true) => (FLAT, "realtime flat, msaa 1"),
                (Some(Shading::Flat), false) => (FLAT, "realtime flat, msaa 4"),
                (Some(Shading::Gouraud), true) => (GOURAUD, "realtime gouraud, msaa 1"),
                (Some(Shading::Gouraud), false) => (GOURAUD, "realtime gouraud, msaa 4"),
                (Some(Shading::Phong), true) => (PHONG, "realtime phong, msaa 1"),
                (Some(Shading::Phong), false) => (PHONG, "realtime phong, msaa 4"),
                (None, true) => (UNLIT, "realtime, msaa 1"),
                (None, false) => (UNLIT, "realtime, msaa 4"),
            };
            Mark { name, color, filled: one, triangle: false }
        }
        Setting::Reference { precision, .. } => {
            let f64 = precision == Precision::F64;
            Mark { name: if f64 { "reference f64" } else { "reference f32" }, color: REFERENCE, filled: f64, triangle: true }
        }
    }
}

/// A triangle's outline around its point, in pixels (plotters fills every `TriangleMarker`).
fn triangle_outline() -> Vec<(i32, i32)> {
    vec![(0, -7), (6, 4), (-6, 4), (0, -7)]
}

/// A pixel rectangle `[x0, y0, x1, y1]`.
type Rect = [i32; 4];

fn overlaps(a: &Rect, b: &Rect) -> bool {
    a[0] < b[2] && b[0] < a[2] && a[1] < b[3] && b[1] < a[3]
}

/// An axis number: plain decimals from 0.001 up (no float noise such as `9.999999999e-5`),
/// else one significant digit in scientific notation.
fn tick(v: f64) -> String {
    if v >= 1e-3 {
        let s = format!("{v:.6}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        let e = v.log10().floor() as i32;
        let m = (v / 10f64.powi(e)).round();
        if m >= 10.0 {
            format!("1e{}", e + 1)
        } else {
            format!("{m}e{e}")
        }
    }
}

fn plot<DB: DrawingBackend>(root: &DrawingArea<DB, plotters::coord::Shift>, title: &str, rows: &[Row]) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    root.fill(&WHITE)?;
    const VISIBLE: f64 = 1e-5;
    let smallest = rows.iter().map(|r| r.flip_mean).filter(|&e| e >= VISIBLE).fold(f64::INFINITY, f64::min);
    // A third of the smallest, rounded down to one significant digit (it is named in the chart).
    let floor = if smallest.is_finite() {
        let v = smallest / 3.0;
        let e = 10f64.powf(v.log10().floor());
        (v / e).floor() * e
    } else {
        VISIBLE
    };
    let floored = rows.iter().any(|r| r.flip_mean < floor);
    let pts: Vec<(f64, f64)> = rows.iter().map(|r| (r.median_ms.max(1e-3), r.flip_mean.max(floor))).collect();
    let (tmin, tmax) = pts.iter().fold((f64::INFINITY, 0f64), |(a, b), p| (a.min(p.0), b.max(p.0)));
    let (emin, emax) = pts.iter().fold((f64::INFINITY, 0f64), |(a, b), p| (a.min(p.1), b.max(p.1)));
    // Reach out to the next power of ten when it is near (plotters labels a log axis at its
    // decades: without one inside the range an axis has no numbers); room on the right for the
    // labels of the slowest points, above for the legend.
    let (down, up) = (10f64.powf(emin.log10().floor()), 10f64.powf(emax.log10().ceil()));
    let lo = if down >= emin / 8.0 { (down / 1.25).min(emin / 2.0) } else { emin / 2.0 };
    let hi = if up <= emax * 8.0 { up.max(emax * 3.0) } else { emax * 3.0 };
    let mut chart = ChartBuilder::on(root)
        .caption(format!("{title}: error against time per frame"), ("sans-serif", 26))
        .margin(20)
        .x_label_area_size(55)
        .y_label_area_size(80)
        .build_cartesian_2d((tmin / 1.6..tmax * 2.5).log_scale(), (lo..hi).log_scale())?;
    chart
        .configure_mesh()
        .x_desc("time per frame, ms (log scale)")
        .y_desc("FLIP mean against the best reference (log scale)")
        .label_style(("sans-serif", 16))
        .y_label_formatter(&|v| tick(*v))
        .x_label_formatter(&|v| tick(*v))
        .axis_desc_style(("sans-serif", 18))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;
    if floored {
        chart.draw_series(DashedLineSeries::new([(tmin / 1.6, floor), (tmax * 2.5, floor)], 6, 4, RGBColor(150, 150, 150).stroke_width(1)))?;
    }

    let mut marks: Vec<Mark> = vec![];
    for r in rows {
        let m = mark(&r.setting);
        if !marks.contains(&m) {
            marks.push(m);
        }
    }
    for m in &marks {
        let own: Vec<(f64, f64)> = rows.iter().zip(&pts).filter(|(r, _)| mark(&r.setting) == *m).map(|(_, p)| *p).collect();
        let (m, fill, line) = (*m, m.color.filled(), m.color.stroke_width(2));
        match (m.triangle, m.filled) {
            (true, true) => chart.draw_series(own.iter().map(|p| TriangleMarker::new(*p, 7, fill)))?.legend(move |p| TriangleMarker::new(p, 7, fill)),
            (true, false) => chart
                .draw_series(own.iter().map(|p| EmptyElement::at(*p) + PathElement::new(triangle_outline(), line)))?
                .legend(move |p| EmptyElement::at(p) + PathElement::new(triangle_outline(), line)),
            (false, true) => chart.draw_series(own.iter().map(|p| Circle::new(*p, 6, fill)))?.legend(move |p| Circle::new(p, 6, fill)),
            (false, false) => chart.draw_series(own.iter().map(|p| Circle::new(*p, 6, line)))?.legend(move |p| Circle::new(p, 6, line)),
        }
        .label(m.name);
    }
    let mut front: Vec<((f64, f64), &str)> = rows.iter().zip(&pts).filter(|(r, _)| r.pareto).map(|(r, p)| (*p, r.label.as_str())).collect();
    front.sort_by(|a, b| a.0 .0.total_cmp(&b.0 .0));
    chart
        .draw_series(LineSeries::new(front.iter().map(|(p, _)| *p), BLACK.stroke_width(2)))?
        .label("Pareto front (labelled)")
        .legend(|(x, y)| PathElement::new(vec![(x - 10, y), (x + 10, y)], BLACK.stroke_width(2)));
    chart
        .configure_series_labels()
        .border_style(BLACK)
        .background_style(WHITE.mix(0.9))
        .label_font(("sans-serif", 15))
        .position(SeriesLabelPosition::UpperRight)
        .draw()?;

    // Labels, placed in pixels: beside the point, clear of every mark and placed label.
    let (xr, yr) = chart.plotting_area().get_pixel_range();
    let font: TextStyle = ("monospace", 14).into_font().into();
    let grey: TextStyle = ("sans-serif", 15).into_font().color(&RGBColor(120, 120, 120));
    let mut taken: Vec<Rect> = pts
        .iter()
        .map(|p| {
            let (x, y) = chart.backend_coord(p);
            [x - 8, y - 8, x + 8, y + 8]
        })
        .collect();
    // The legend's corner (upper right), roughly: keep labels out of it.
    taken.push([xr.end - 260, yr.start, xr.end, yr.start + 30 + 22 * (marks.len() as i32 + 1)]);
    if floored {
        let (_, y) = chart.backend_coord(&(tmin, floor));
        let text = format!("error below {} (0: the best reference against itself)", tick(floor));
        let text = text.as_str();
        let (w, h) = root.estimate_text_size(text, &font)?;
        let at = (xr.start + 6, y - h as i32 - 3);
        root.draw(&Text::new(text, at, grey))?;
        taken.push([at.0, at.1, at.0 + w as i32, at.1 + h as i32]);
    }
    for (p, label) in &front {
        let (x, y) = chart.backend_coord(p);
        let (w, h) = root.estimate_text_size(label, &font)?;
        // The estimate runs short of the drawn text by up to a tenth: pad it.
        let (w, h) = (w as i32 * 23 / 20 + 4, h as i32 + 2);
        // (anchor x, top y, which side of the anchor the text lies on): beside the point first
        // (the first eight), then further off in eight directions with a leader line. Text left
        // of its point is right-aligned so that it ends next to the point.
        let (l, c, r) = (HPos::Left, HPos::Center, HPos::Right);
        let mut candidates = vec![
            (x + 11, y - h - 2, l),
            (x + 11, y + 2, l),
            (x - 11, y - h - 2, r),
            (x - 11, y + 2, r),
            (x + 12, y - h / 2, l),
            (x - 12, y - h / 2, r),
            (x, y - h - 10, c),
            (x, y + 10, c),
        ];
        for d in [1, 2, 3, 4] {
            let (dx, dy) = (10 + 14 * d, (h + 6) * d);
            candidates.extend([
                (x + dx, y - h - dy, l),
                (x + dx, y + dy, l),
                (x - dx, y - h - dy, r),
                (x - dx, y + dy, r),
                (x, y - h - dy - 8, c),
                (x, y + dy + 8, c),
                (x + dx + 8, y - h / 2, l),
                (x - dx - 8, y - h / 2, r),
            ]);
        }
        let inside = |r: &Rect| r[0] >= xr.start && r[2] <= xr.end && r[1] >= yr.start && r[3] <= yr.end;
        let rect = |(ax, top, side): (i32, i32, HPos)| {
            let x0 = match side {
                HPos::Left => ax,
                HPos::Center => ax - w / 2,
                HPos::Right => ax - w,
            };
            [x0, top, x0 + w, top + h]
        };
        // The first place that is free; failing that, the one that covers least.
        let covered = |q: &Rect| -> i32 {
            taken.iter().filter(|t| overlaps(t, q)).map(|t| (q[2].min(t[2]) - q[0].max(t[0])) * (q[3].min(t[3]) - q[1].max(t[1]))).sum()
        };
        let k = (0..candidates.len())
            .find(|&k| inside(&rect(candidates[k])) && covered(&rect(candidates[k])) == 0)
            .or_else(|| (0..candidates.len()).filter(|&k| inside(&rect(candidates[k]))).min_by_key(|&k| covered(&rect(candidates[k]))))
            .unwrap_or(0);
        let (ax, top, side) = candidates[k];
        let r = rect(candidates[k]);
        if k >= 8 {
            let ly = if top > y { r[1] } else { r[3] };
            root.draw(&PathElement::new(vec![(x, y), (ax, ly)], RGBColor(160, 160, 160).stroke_width(1)))?;
        }
        root.draw(&Text::new(label.to_string(), (ax, top), font.clone().pos(Pos::new(side, VPos::Top))))?;
        taken.push(r);
    }
    Ok(())
}
