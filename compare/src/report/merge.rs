//! `compare merge`: the outputs of the shards of one run (`report --shard K/N`) combined into
//! the report of the whole run, and the counts a report's JSON holds.

use std::path::{Path, PathBuf};

use crate::report::run::{file_error, write_overview, FileError, OverviewError};

/// Why shards do not merge ([`merge`]).
#[derive(Debug, thiserror::Error)]
pub enum MergeError {
    /// No folders.
    #[error("merge: no shard folders given")]
    NoShards,
    /// A file or folder cannot be read or made.
    #[error(transparent)]
    File(#[from] FileError),
    /// A shard's `report.json` does not parse.
    #[error("{}: {source}", .path.display())]
    Parse {
        /// The file.
        path: PathBuf,
        /// Why.
        source: serde_json::Error,
    },
    /// The shards do not fit together (another run's shard, one missing or given twice, a
    /// case missing): the message says which.
    #[error("{0}")]
    Mismatch(String),
    /// The merged overview cannot be written.
    #[error(transparent)]
    Overview(#[from] OverviewError),
}

/// Pass, fail and error counts of a report's JSON (scene errors count as errors).
pub fn counts_of(json: &serde_json::Value) -> (usize, usize, usize) {
    let cases = json["cases"].as_array().map_or(&[][..], |v| &v[..]);
    let n = |s: &str| cases.iter().filter(|c| c["status"] == s).count();
    (n("pass"), n("fail"), n("error") + json["scene_errors"].as_array().map_or(0, |v| v.len()))
}

/// Combines the outputs of the shards of one run (`report --shard K/N` for every K, in any
/// order) into `out`: the case folders copied, `report.json` with every case in the order of an
/// unsharded run and the overview written. The cases' JSON is the unsharded run's (the shards
/// computed each case alone); `seconds` is the slowest shard's and `shards` says how many there
/// were. Refuses shards of different runs (shard counts, case totals, sizes or gating), a shard
/// given twice, a shard missing and a case missing or given twice.
pub fn merge(dirs: &[PathBuf], out: &Path) -> Result<serde_json::Value, MergeError> {
    use serde_json::Value;
    if dirs.is_empty() {
        return Err(MergeError::NoShards);
    }
    let mut shards: Vec<Value> = vec![];
    for d in dirs {
        let p = d.join("report.json");
        let text = std::fs::read_to_string(&p).map_err(file_error(&p))?;
        shards.push(serde_json::from_str(&text).map_err(|source| MergeError::Parse { path: p.clone(), source })?);
    }
    let first = &shards[0];
    let count = first["shard"]["count"].as_u64().ok_or_else(|| MergeError::Mismatch(format!("{}: not a shard (run with --shard K/N)", dirs[0].display())))? as usize;
    let total = first["total_cases"].as_u64().unwrap_or(0) as usize;
    let mut seen = vec![false; count];
    for (d, s) in dirs.iter().zip(&shards) {
        let what = d.display();
        if s["shard"]["count"].as_u64() != Some(count as u64) {
            return Err(MergeError::Mismatch(format!("{what}: shard of {} shards, the first folder's of {count}", s["shard"]["count"])));
        }
        for key in ["total_cases", "size", "gated", "scene_errors"] {
            if s[key] != first[key] {
                return Err(MergeError::Mismatch(format!("{what}: {key} {} differs from the first shard's {} (shards of different runs?)", s[key], first[key])));
            }
        }
        let k = s["shard"]["index"].as_u64().unwrap_or(0) as usize;
        if k == 0 || k > count || std::mem::replace(&mut seen[k - 1], true) {
            return Err(MergeError::Mismatch(format!("{what}: shard {k}/{count} given twice or out of range")));
        }
    }
    if let Some(k) = seen.iter().position(|s| !s) {
        return Err(MergeError::Mismatch(format!("shard {}/{count} missing", k + 1)));
    }
    std::fs::create_dir_all(out).map_err(file_error(out))?;
    // Each case with its text, as its shard wrote it.
    let mut cases: Vec<(Value, String)> = vec![];
    for (d, s) in dirs.iter().zip(&shards) {
        for c in s["cases"].as_array().map_or(&[][..], |v| &v[..]) {
            let rel = crate::report::page::case_dir(c);
            let p = d.join(&rel).join("case.json");
            let text = std::fs::read_to_string(&p).map_err(file_error(&p))?;
            copy_dir(&d.join(&rel), &out.join(&rel))?;
            cases.push((c.clone(), text.trim_end().to_string()));
        }
    }
    cases.sort_by_key(|c| c.0["index"].as_u64().unwrap_or(u64::MAX));
    let (cases, texts): (Vec<Value>, Vec<String>) = cases.into_iter().unzip();
    for (i, c) in cases.iter().enumerate() {
        if c["index"].as_u64() != Some(i as u64) {
            return Err(MergeError::Mismatch(format!("case {i} of {total} missing or given twice (found {} at its place)", crate::report::page::case_id(c))));
        }
    }
    if cases.len() != total {
        return Err(MergeError::Mismatch(format!("{} cases in the shards, the run has {total}", cases.len())));
    }
    let seconds = shards.iter().filter_map(|s| s["seconds"].as_f64()).fold(0.0, f64::max);
    let cost = out.join("cost/index.md");
    let mut merged = first.clone();
    merged["cases"] = Value::Array(vec![]);
    merged["seconds"] = seconds.into();
    merged["shard"] = Value::Null;
    merged["shards"] = count.into();
    merged["cost_study"] = if cost.exists() { "cost/index.md".into() } else { Value::Null };
    write_overview(out, &merged, &texts)?;
    merged["cases"] = Value::Array(cases);
    Ok(merged)
}

/// Copies the files of `from` (one level: a case folder) into `to`; nothing when they are the
/// same folder.
fn copy_dir(from: &Path, to: &Path) -> Result<(), FileError> {
    if !from.exists() {
        return Ok(());
    }
    if let (Ok(a), Ok(b)) = (from.canonicalize(), to.canonicalize()) {
        if a == b {
            return Ok(());
        }
    }
    std::fs::create_dir_all(to).map_err(file_error(to))?;
    for e in std::fs::read_dir(from).map_err(file_error(from))? {
        let e = e.map_err(file_error(from))?;
        if e.file_type().is_ok_and(|t| t.is_file()) {
            std::fs::copy(e.path(), to.join(e.file_name())).map_err(file_error(&e.path()))?;
        }
    }
    Ok(())
}
