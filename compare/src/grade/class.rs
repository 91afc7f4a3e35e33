//! A class of builds: several folders graded in one call (`compare grade DIR DIR …`), or a shard
//! of them (`--shard K/N`: every N-th build from the K-th, so that a CI matrix or a batch
//! scheduler spreads a class over machines), and the shards merged (`compare grade-merge`):
//! each build's page in a folder of its own and one table of every build's grid.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::grade::evidence::{GradeReport, Status};
use crate::grade::run::{grade, GradeError, GradeOptions};
use crate::report::cases::Shard;
use crate::report::page::esc;

/// One build's line of the class table.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ClassRow {
    /// The build (its folder's name).
    pub build: String,
    /// Each requirement and its verdict (`met`, `not_met_named`, …), in the grid's order.
    pub verdicts: Vec<(String, String)>,
    /// The build's mistakes.
    pub mistakes: Vec<String>,
    /// Whether no requirement is found not met.
    pub passes: bool,
    /// Seconds to grade it.
    pub seconds: f64,
}

impl ClassRow {
    fn of(build: &str, r: &GradeReport) -> Self {
        let code = |s: Status| serde_json::to_value(s).ok().and_then(|v| v.as_str().map(str::to_owned)).unwrap_or_default();
        ClassRow {
            build: build.to_owned(),
            verdicts: r.grade.requirements.iter().map(|q| (q.requirement.to_owned(), code(q.verdict))).collect(),
            mistakes: r.grade.held.iter().map(|h| h.mistake.to_owned()).collect(),
            passes: r.grade.passes(),
            seconds: r.seconds,
        }
    }
}

/// A class's grades: `class.json`.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Class {
    /// The shard this holds (none: the whole class).
    pub shard: Option<(usize, usize)>,
    /// Builds in the whole class.
    pub builds: usize,
    /// This shard's builds, in the class's order.
    pub rows: Vec<ClassRow>,
}

/// Why a class has no grade or its shards no merge.
#[derive(Debug, thiserror::Error)]
pub enum ClassError {
    /// A build's grade failed.
    #[error("{}: {source}", .build.display())]
    Build {
        /// The build's folder.
        build: PathBuf,
        /// Why.
        source: GradeError,
    },
    /// Two builds of one name.
    #[error("two builds are named {0:?}: each build's page is a folder of its name")]
    SameName(String),
    /// A file of the class cannot be written or read.
    #[error("{}: {why}", .path.display())]
    File {
        /// The file or folder.
        path: PathBuf,
        /// Why.
        why: String,
    },
    /// Shards that do not make one class.
    #[error("the shards do not make one class: {0}")]
    Mismatch(String),
}

fn file(path: &Path) -> impl FnOnce(std::io::Error) -> ClassError + '_ {
    move |e| ClassError::File { path: path.to_path_buf(), why: e.to_string() }
}

fn name_of(dir: &Path) -> String {
    dir.file_name().map_or_else(|| dir.display().to_string(), |n| n.to_string_lossy().into_owned())
}

/// Grades `dirs` (the shard `shard` of them), each with the scenes, sample pattern, ignored
/// rectangles and gate of `opts` (its `dir`, `out` and `progress` are not used): each build's
/// page under `out/<build>/`, the class table in `out/index.html` and `out/class.json`, written
/// through a staging folder. The builds' grades, in order; `progress` per build.
pub fn grade_class(dirs: &[PathBuf], shard: Option<Shard>, opts: &GradeOptions, out: Option<&Path>, progress: &mut dyn FnMut(usize, usize, &str)) -> Result<(Class, Vec<GradeReport>), ClassError> {
    let mine: Vec<&PathBuf> = dirs.iter().enumerate().filter(|(i, _)| shard.is_none_or(|s| s.takes(*i))).map(|(_, d)| d).collect();
    let mut names: Vec<String> = vec![];
    for d in &mine {
        let n = name_of(d);
        if names.contains(&n) {
            return Err(ClassError::SameName(n));
        }
        names.push(n);
    }
    let staging = out.map(|o| o.with_file_name(format!(".{}.partial-{}", name_of(o), std::process::id())));
    if let Some(s) = &staging {
        let _ = std::fs::remove_dir_all(s);
        std::fs::create_dir_all(s).map_err(file(s))?;
    }
    let (mut rows, mut reports) = (vec![], vec![]);
    for (k, (d, name)) in mine.iter().zip(&names).enumerate() {
        progress(k, mine.len(), name);
        let build_out = staging.as_ref().map(|s| s.join(name));
        let mut each = GradeOptions { dir: d, lighting: opts.lighting, stencil: opts.stencil, msaa: opts.msaa, ignore: opts.ignore, thresholds: opts.thresholds, out: build_out.as_deref(), progress: &mut |_, _, _| {}, thorough: opts.thorough };
        let r = grade(&mut each).map_err(|source| ClassError::Build { build: d.to_path_buf(), source })?;
        rows.push(ClassRow::of(name, &r));
        reports.push(r);
    }
    let class = Class { shard: shard.map(|s| (s.index, s.count)), builds: dirs.len(), rows };
    if let (Some(out), Some(s)) = (out, &staging) {
        write_class(s, &class)?;
        if out.exists() {
            std::fs::remove_dir_all(out).map_err(file(out))?;
        }
        std::fs::rename(s, out).map_err(file(out))?;
    }
    Ok((class, reports))
}

fn write_class(dir: &Path, class: &Class) -> Result<(), ClassError> {
    let json = serde_json::to_string_pretty(class).expect("the class serializes");
    let p = dir.join("class.json");
    std::fs::write(&p, json + "\n").map_err(file(&p))?;
    let p = dir.join("index.html");
    std::fs::write(&p, html(class)).map_err(file(&p))
}

/// Merges the output folders of `compare grade … --shard K/N --out` (every K of one N) into
/// `out`: the builds' folders copied, the class table of them all.
pub fn merge(shards: &[PathBuf], out: &Path) -> Result<Class, ClassError> {
    let mut parts: Vec<(PathBuf, Class)> = vec![];
    for d in shards {
        let p = d.join("class.json");
        let text = std::fs::read_to_string(&p).map_err(file(&p))?;
        let c: Class = serde_json::from_str(&text).map_err(|e| ClassError::File { path: p.clone(), why: e.to_string() })?;
        parts.push((d.clone(), c));
    }
    let count = parts.first().and_then(|(_, c)| c.shard.map(|s| s.1)).ok_or_else(|| ClassError::Mismatch("the first folder is not a shard".into()))?;
    let mut seen = vec![false; count];
    for (d, c) in &parts {
        match c.shard {
            Some((k, n)) if n == count && (1..=n).contains(&k) && !seen[k - 1] => seen[k - 1] = true,
            _ => return Err(ClassError::Mismatch(format!("{} is not one more shard of {count}", d.display()))),
        }
        if c.builds != parts[0].1.builds {
            return Err(ClassError::Mismatch(format!("{} grades a class of {} builds, the first of {}", d.display(), c.builds, parts[0].1.builds)));
        }
    }
    if let Some(k) = seen.iter().position(|s| !s) {
        return Err(ClassError::Mismatch(format!("shard {}/{count} is missing", k + 1)));
    }
    let staging = out.with_file_name(format!(".{}.partial-{}", name_of(out), std::process::id()));
    let _ = std::fs::remove_dir_all(&staging);
    std::fs::create_dir_all(&staging).map_err(file(&staging))?;
    // The class's order: build i is shard (i mod N) + 1's (i div N)-th.
    let mut rows: Vec<(usize, ClassRow)> = vec![];
    for (d, c) in &parts {
        let (k, n) = c.shard.expect("checked");
        for (j, row) in c.rows.iter().enumerate() {
            copy_tree(&d.join(&row.build), &staging.join(&row.build))?;
            rows.push((j * n + k - 1, row.clone()));
        }
    }
    rows.sort_by_key(|(i, _)| *i);
    let class = Class { shard: None, builds: parts[0].1.builds, rows: rows.into_iter().map(|(_, r)| r).collect() };
    if class.rows.len() != class.builds {
        return Err(ClassError::Mismatch(format!("{} builds in the shards, the class has {}", class.rows.len(), class.builds)));
    }
    write_class(&staging, &class)?;
    if out.exists() {
        std::fs::remove_dir_all(out).map_err(file(out))?;
    }
    std::fs::rename(&staging, out).map_err(file(out))?;
    Ok(class)
}

fn copy_tree(from: &Path, to: &Path) -> Result<(), ClassError> {
    if !from.exists() {
        return Ok(());
    }
    std::fs::create_dir_all(to).map_err(file(to))?;
    for e in std::fs::read_dir(from).map_err(file(from))? {
        let e = e.map_err(file(from))?;
        let (src, dst) = (e.path(), to.join(e.file_name()));
        if e.file_type().is_ok_and(|t| t.is_dir()) {
            copy_tree(&src, &dst)?;
        } else {
            std::fs::copy(&src, &dst).map_err(file(&src))?;
        }
    }
    Ok(())
}

/// The class table: a row per build, a column per requirement.
pub fn table(class: &Class) -> String {
    let Some(first) = class.rows.first() else { return "no build\n".into() };
    let short = |v: &str| match v {
        "met" => "ok",
        "not_met_named" => "NO",
        "not_met_unnamed" => "no?",
        "not_shown" => "-",
        _ => ".",
    };
    let mut t = format!("{:<24}", "build");
    for (r, _) in &first.verdicts {
        t += &format!(" {r:>4}");
    }
    t += "  mistakes\n";
    for row in &class.rows {
        t += &format!("{:<24}", row.build);
        for (_, v) in &row.verdicts {
            t += &format!(" {:>4}", short(v));
        }
        t += &format!("  {}\n", row.mistakes.join(", "));
    }
    t + "ok met, NO not met (named), no? not met (not named), - not shown, . not checkable\n"
}

fn html(class: &Class) -> String {
    let colour = |v: &str| match v {
        "met" => "#cfe8cf",
        "not_met_named" | "not_met_unnamed" => "#f3c4c4",
        "not_shown" => "#efe9c9",
        _ => "#e4e4e4",
    };
    let mut head = String::from("<tr><th>build</th>");
    if let Some(first) = class.rows.first() {
        for (r, _) in &first.verdicts {
            head += &format!("<th>{}</th>", esc(r));
        }
    }
    head += "<th>mistakes</th><th>time</th></tr>";
    let mut rows = String::new();
    for row in &class.rows {
        rows += &format!("<tr><td><a href='{0}/index.html'>{0}</a></td>", esc(&row.build));
        for (r, v) in &row.verdicts {
            rows += &format!("<td style='background:{}' title='{}: {}'>{}</td>", colour(v), esc(r), esc(v), esc(&v.replace('_', " ")));
        }
        rows += &format!("<td>{}</td><td>{:.1} s</td></tr>", esc(&row.mistakes.join(", ")), row.seconds);
    }
    format!(
        "<!doctype html><html><head><meta charset=utf-8><title>grades</title><style>body{{font:13px system-ui,sans-serif;margin:1.5em;background:#fafafa}}\
table{{border-collapse:collapse}}td,th{{padding:2px 5px;border:1px solid #ddd;font-size:12px}}</style></head><body>\
<h1>Grades of {} builds</h1><table>{head}{rows}</table></body></html>",
        class.rows.len()
    )
}
