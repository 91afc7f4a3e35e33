//! The cost-of-accuracy chart: error (FLIP mean) against time per frame, both on log scales,
//! one mark per setting (realtime circles, reference triangles), the Pareto front drawn as a
//! line and its points labelled. SVG or PNG by extension; text uses a font compiled into the
//! binary (egui's Ubuntu Light), so nothing depends on the machine's fonts.

use plotters::prelude::*;
use std::path::Path;

use crate::cost::{Row, Setting};

fn ensure_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        // The bytes are 'static and a valid TrueType font.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, epaint_default_fonts::UBUNTU_LIGHT);
    });
}

/// Draws the chart of `rows` into `path` (`.svg` or `.png`).
pub fn draw(path: &Path, title: &str, rows: &[Row]) -> Result<(), String> {
    ensure_font();
    let err = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    let svg = path.extension().is_some_and(|e| e == "svg");
    if svg {
        let root = SVGBackend::new(path, (1000, 700)).into_drawing_area();
        plot(&root, title, rows).map_err(|e| err(&e))?;
        root.present().map_err(|e| err(&e))
    } else {
        let root = BitMapBackend::new(path, (1000, 700)).into_drawing_area();
        plot(&root, title, rows).map_err(|e| err(&e))?;
        root.present().map_err(|e| err(&e))
    }
}

fn plot<DB: DrawingBackend>(root: &DrawingArea<DB, plotters::coord::Shift>, title: &str, rows: &[Row]) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    root.fill(&WHITE)?;
    // Zero error (the best reference against itself) cannot sit on a log axis: floor it.
    let floor = 1e-5;
    let pts: Vec<(f64, f64)> = rows.iter().map(|r| (r.median_ms.max(1e-3), r.flip_mean.max(floor))).collect();
    let (tmin, tmax) = pts.iter().fold((f64::INFINITY, 0f64), |(a, b), p| (a.min(p.0), b.max(p.0)));
    let (emin, emax) = pts.iter().fold((f64::INFINITY, 0f64), |(a, b), p| (a.min(p.1), b.max(p.1)));
    let mut chart = ChartBuilder::on(root)
        .caption(format!("{title}: error against time per frame"), ("sans-serif", 24))
        .margin(20)
        .x_label_area_size(50)
        .y_label_area_size(70)
        .build_cartesian_2d((tmin / 1.5..tmax * 1.5).log_scale(), (emin / 1.5..emax * 1.5).log_scale())?;
    chart
        .configure_mesh()
        .x_desc("time per frame (ms, log)")
        .y_desc("FLIP mean against the best reference (log)")
        .label_style(("sans-serif", 14))
        .draw()?;
    let realtime: Vec<(f64, f64)> = rows.iter().zip(&pts).filter(|(r, _)| matches!(r.setting, Setting::Realtime { .. })).map(|(_, p)| *p).collect();
    let reference: Vec<(f64, f64)> = rows.iter().zip(&pts).filter(|(r, _)| matches!(r.setting, Setting::Reference { .. })).map(|(_, p)| *p).collect();
    chart
        .draw_series(realtime.iter().map(|p| Circle::new(*p, 5, BLUE.filled())))?
        .label("realtime")
        .legend(|(x, y)| Circle::new((x, y), 5, BLUE.filled()));
    chart
        .draw_series(reference.iter().map(|p| TriangleMarker::new(*p, 6, RED.filled())))?
        .label("reference")
        .legend(|(x, y)| TriangleMarker::new((x, y), 6, RED.filled()));
    let mut front: Vec<((f64, f64), &str)> = rows.iter().zip(&pts).filter(|(r, _)| r.pareto).map(|(r, p)| (*p, r.label.as_str())).collect();
    front.sort_by(|a, b| a.0 .0.partial_cmp(&b.0 .0).expect("finite"));
    chart
        .draw_series(LineSeries::new(front.iter().map(|(p, _)| *p), BLACK.stroke_width(2)))?
        .label("Pareto front")
        .legend(|(x, y)| PathElement::new(vec![(x - 10, y), (x + 10, y)], BLACK.stroke_width(2)));
    chart.draw_series(front.iter().map(|(p, label)| Text::new(label.to_string(), *p, ("sans-serif", 13).into_font())))?;
    chart.configure_series_labels().border_style(BLACK).background_style(WHITE.mix(0.9)).position(SeriesLabelPosition::UpperRight).draw()?;
    Ok(())
}
