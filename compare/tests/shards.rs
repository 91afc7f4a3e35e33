//! `compare report --shard K/N` and `compare merge` with the real renderers: the merged report
//! is the unsharded one (the same metrics, statuses and failures per case, the same verdict);
//! and the report's terminal output off a terminal is a line per scene, without the software
//! Vulkan driver's `XDG_RUNTIME_DIR` noise.

use std::path::PathBuf;
use std::process::Command;

fn temp(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("verity-shards-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn compare(args: &[&str]) -> (i32, String, String) {
    // As on a headless CI machine: no runtime directory, no display.
    let out = Command::new(env!("CARGO_BIN_EXE_compare")).args(args).env_remove("XDG_RUNTIME_DIR").env_remove("WAYLAND_DISPLAY").env_remove("DISPLAY").output().unwrap();
    (out.status.code().unwrap_or(-1), String::from_utf8_lossy(&out.stdout).into_owned(), String::from_utf8_lossy(&out.stderr).into_owned())
}

/// The cases of a report folder's JSON with what depends on the clock removed.
fn cases(dir: &std::path::Path) -> Vec<serde_json::Value> {
    let j: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.join("report.json")).unwrap()).unwrap();
    j["cases"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| {
            let mut c = c.clone();
            c["seconds"] = serde_json::Value::Null;
            // The reference's statistics hold its timings.
            c["plans"]["reference"] = serde_json::Value::Null;
            c
        })
        .collect()
}

#[test]
fn two_shards_merge_into_the_unsharded_report_with_its_verdict() {
    let scenes = scene::assets_dir().join("scenes/hard");
    let (a, b) = (scenes.join("halo-overlap.toml"), scenes.join("spot-opening-90.toml"));
    let (a, b) = (a.to_str().unwrap(), b.to_str().unwrap());
    let gate = scene::assets_dir().join("../compare/thresholds.toml");
    let gate = gate.to_str().unwrap();
    let (whole, s1, s2, merged) = (temp("whole"), temp("s1"), temp("s2"), temp("merged"));
    let (rc, stdout, stderr) = compare(&["report", a, b, "--gate", gate, "--out", whole.to_str().unwrap()]);
    assert!(!stderr.contains("XDG_RUNTIME_DIR"), "no runtime-directory noise: {stderr}");
    assert!(stderr.contains("scene hard/halo-overlap drawn") && stderr.contains("scene hard/spot-opening-90 drawn"), "a line per scene: {stderr}");
    assert!(stderr.contains("summed over the cases: realtime"), "the time per stage: {stderr}");
    assert!(stdout.contains("19 passed, 0 failed, 0 errors"), "{stdout}");
    for (k, d) in [("1/2", &s1), ("2/2", &s2)] {
        let (rc_k, out, err) = compare(&["report", a, b, "--gate", gate, "--shard", k, "--out", d.to_str().unwrap()]);
        assert_eq!(rc_k, 0, "{out}{err}");
        assert!(out.contains(if k == "1/2" { "10 passed" } else { "9 passed" }), "every other case: {out}");
    }
    let (rc_m, out, err) = compare(&["merge", s2.to_str().unwrap(), s1.to_str().unwrap(), "--out", merged.to_str().unwrap()]);
    assert_eq!((rc_m, rc), (0, 0), "one verdict: {out}{err}");
    assert!(out.contains("19 passed, 0 failed, 0 errors"), "{out}");
    assert_eq!(cases(&merged), cases(&whole), "the merged cases are the unsharded run's");
    assert!(std::fs::read_to_string(merged.join("index.html")).unwrap().contains("merged from 2 shards"));
    // A shard missing is an error (exit 2), not a smaller report.
    let (rc_bad, _, err) = compare(&["merge", s1.to_str().unwrap(), "--out", temp("bad").to_str().unwrap()]);
    assert_eq!(rc_bad, 2, "{err}");
    assert!(err.contains("shard 2/2 missing"), "{err}");
    for d in [whole, s1, s2, merged, temp("bad")] {
        std::fs::remove_dir_all(d).ok();
    }
}
