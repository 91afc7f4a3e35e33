//! `compare`'s modules form one-way layers: four subsystems, each above the one it reads —
//! measuring frames, then the report and gate, then explaining, then grading — and the mutation run and the
//! viewer on top. Read from the sources by the workspace's `layers` check; a new module must be
//! placed in [`LAYERS`], and an import that goes up a layer fails with its file and line.

use layers::Layers;

/// Lowest first. Modules on one line share a layer and must not import each other.
const LAYERS: Layers = Layers {
    layers: &[
        &["root"],
        // measure: frames and what is measured of them.
        &["measure::frame"],
        &["measure::metrics", "measure::maps", "measure::flip", "measure::envelope"],
        &["measure::masks"],
        &["measure::images"],
        // report: both renderers over the bundled scenes, gated; the cost study.
        &["report::gate", "report::page"],
        &["report::cases"],
        &["report::compared"],
        &["report::run"],
        &["report::merge"],
        &["report::study"],
        &["report::chart"],
        &["report::cost"],
        &["report::backends"],
        // explain: the mistakes behind a wrong frame.
        &["explain::score", "explain::minimize", "explain::predict"],
        &["explain::fit"],
        &["explain::verdict"],
        &["explain::render", "explain::moves"],
        &["explain::locate"],
        &["explain::search", "explain::page"],
        &["explain::screen"],
        &["explain::run"],
        &["explain::bench"],
        // grade: one build, requirement by requirement.
        &["grade::build"],
        &["grade::evidence"],
        &["grade::numbers"],
        &["grade::page"],
        &["grade::run"],
        &["grade::class", "grade::plan"],
        // Above the subsystems.
        &["mutants"],
        &["view"],
    ],
    namespaces: &["measure", "report", "explain", "grade"],
    families: &["explain::locate"], // the location and its basis's shifts (`locate::shifts`) are one module
};

#[test]
fn the_compare_modules_import_only_lower_layers() {
    layers::assert_one_way(env!("CARGO_MANIFEST_DIR"), &LAYERS);
}
