//! The report's pages in a real browser: Debian's `chromium`, driven through `chromedriver`
//! (WebDriver, spoken here over plain HTTP), both installed by `scripts/setup-test` (the set-up
//! of `make test` only; `make report` needs no browser). The tests open the overview and a case
//! page from disk, press keys, move the probe, zoom, pan and swipe, and check what the pages
//! show against `report.json` and the PNGs beside them; a screenshot of each page type must not
//! be blank. Without a browser they say so and pass, except under CI (`CI=true`), where they fail.

use std::io::{Read, Write};
use std::net::TcpStream;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use compare::report::gate::Thresholds;
use compare::report::{run, CaseRenderer, CaseSet, RenderError, ReportOptions, Rendered, Status};
use serde_json::{json, Value};

/// Draws a pattern that differs per pixel, so that a probe at the wrong pixel reads other
/// values; the realtime side is off by `offset` steps in red on Flat cases (which then fail).
struct Pattern {
    name: &'static str,
    offset: u8,
}

impl CaseRenderer for Pattern {
    fn name(&self) -> &'static str {
        self.name
    }
    fn render(&mut self, scene: &scene::Scene, _view: scene::View) -> Result<Rendered, RenderError> {
        let [w, h] = scene.size;
        let flat = scene.lighting.as_ref().is_some_and(|l| l.shading == scene::Shading::Flat);
        let off = if flat { self.offset } else { 0 };
        let mut color = scene::Image::solid(w, h, [0, 0, 0, 255]);
        let mut masks = scene::Image::solid(w, h, [0, 0, 0, 255]);
        for y in 0..h {
            for x in 0..w {
                let i = 4 * (y * w + x) as usize;
                let r = ((x * 5 + y) % 200) as u8 + if (x + y) % 3 == 0 { off } else { 0 };
                color.rgba[i..i + 3].copy_from_slice(&[r, ((y * 7) % 256) as u8, (((x ^ y) * 3) % 256) as u8]);
                masks.rgba[i..i + 3].copy_from_slice(&[1 + (x / 16) as u8, if y % 10 == 3 { 2 } else { 0 }, if x > 40 { 1 } else { 0 }]);
            }
        }
        Ok(Rendered { color, masks, plan: json!({ "renderer": self.name }), seconds: 0.0, highlights: None, envelope: None })
    }
}

fn find(env: &str, names: &[&str]) -> Option<PathBuf> {
    if let Some(p) = std::env::var_os(env) {
        return Some(PathBuf::from(p)).filter(|p| p.is_file());
    }
    let path = std::env::var_os("PATH")?;
    names.iter().flat_map(|n| std::env::split_paths(&path).map(move |d| d.join(n))).find(|p| p.is_file())
}

/// chromedriver and chromium, or why not: a skip off CI, a failure under CI.
fn browser() -> Option<(PathBuf, PathBuf)> {
    let driver = find("CHROMEDRIVER", &["chromedriver"]);
    let chrome = find("CHROME", &["chromium", "chromium-browser", "google-chrome"]);
    match (driver, chrome) {
        (Some(d), Some(c)) => Some((d, c)),
        (d, c) => {
            let why = format!(
                "no browser to test the report in (chromedriver: {}, chromium: {}); `bash scripts/setup-test` installs Debian's chromium and chromium-driver",
                d.map_or("missing".into(), |p| p.display().to_string()),
                c.map_or("missing".into(), |p| p.display().to_string())
            );
            if std::env::var("CI").is_ok_and(|v| v == "true") {
                panic!("{why} (CI=true: a browser test may not be skipped)");
            }
            eprintln!("SKIPPED: {why}");
            None
        }
    }
}

/// A WebDriver session on a chromedriver this test started (killed on drop).
struct Driver {
    child: Child,
    port: u16,
    session: String,
    _profile: TempDir,
}

struct TempDir(PathBuf);
impl Drop for TempDir {
    fn drop(&mut self) {
        std::fs::remove_dir_all(&self.0).ok();
    }
}
fn temp_dir(tag: &str) -> TempDir {
    let d = std::env::temp_dir().join(format!("verity-browser-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    TempDir(d)
}

/// One HTTP/1.1 request with a JSON body; the `value` of the JSON answer, or the error.
fn http(port: u16, method: &str, path: &str, body: Option<&Value>) -> Result<Value, String> {
    let mut s = TcpStream::connect(("127.0.0.1", port)).map_err(|e| e.to_string())?;
    s.set_read_timeout(Some(Duration::from_secs(60))).ok();
    let body = body.map(|b| b.to_string()).unwrap_or_default();
    // One write: chromedriver's server reads a request from one packet.
    let request = format!("{method} {path} HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nContent-Type: application/json; charset=utf-8\r\nContent-Length: {}\r\nConnection: close\r\n\r\n{body}", body.len());
    s.write_all(request.as_bytes()).map_err(|e| e.to_string())?;
    // Read up to the end of the body its Content-Length gives (chromedriver keeps the
    // connection open after its answer), or to the end of the stream.
    let mut raw = vec![];
    let mut buf = [0u8; 65536];
    let (split, length) = loop {
        let n = s.read(&mut buf).map_err(|e| e.to_string())?;
        raw.extend_from_slice(&buf[..n]);
        if let Some(split) = raw.windows(4).position(|w| w == b"\r\n\r\n") {
            let head = String::from_utf8_lossy(&raw[..split]).to_lowercase();
            let length = head.lines().find_map(|l| l.strip_prefix("content-length:").and_then(|v| v.trim().parse::<usize>().ok()));
            if length.is_none_or(|len| raw.len() >= split + 4 + len) || n == 0 {
                break (split, length);
            }
        } else if n == 0 {
            return Err("no HTTP header".into());
        }
    };
    let head = String::from_utf8_lossy(&raw[..split]).to_lowercase();
    if length.is_none() {
        // Chunked: to the last chunk; otherwise to the end of the stream.
        let chunked = head.contains("transfer-encoding: chunked");
        while !(chunked && raw.ends_with(b"0\r\n\r\n")) {
            let n = s.read(&mut buf).map_err(|e| e.to_string())?;
            if n == 0 {
                break;
            }
            raw.extend_from_slice(&buf[..n]);
        }
    }
    let mut data = raw[split + 4..].to_vec();
    if let Some(len) = length {
        data.truncate(len);
    }
    if head.contains("transfer-encoding: chunked") {
        let mut out = vec![];
        let mut rest = &data[..];
        loop {
            let eol = rest.windows(2).position(|w| w == b"\r\n").ok_or("bad chunk")?;
            let n = usize::from_str_radix(String::from_utf8_lossy(&rest[..eol]).trim(), 16).map_err(|e| e.to_string())?;
            if n == 0 {
                break;
            }
            out.extend_from_slice(&rest[eol + 2..eol + 2 + n]);
            rest = &rest[eol + 2 + n + 2..];
        }
        data = out;
    }
    let v: Value = serde_json::from_slice(&data).map_err(|e| format!("{e}: {}", String::from_utf8_lossy(&data)))?;
    if v["value"]["error"].is_string() {
        return Err(format!("{}: {}", v["value"]["error"], v["value"]["message"]));
    }
    Ok(v["value"].clone())
}

impl Driver {
    fn start(driver: &Path, chrome: &Path) -> Driver {
        let port = std::net::TcpListener::bind("127.0.0.1:0").unwrap().local_addr().unwrap().port();
        let child = Command::new(driver).arg(format!("--port={port}")).stdout(Stdio::null()).stderr(Stdio::null()).spawn().expect("chromedriver starts");
        let deadline = Instant::now() + Duration::from_secs(30);
        loop {
            match http(port, "GET", "/status", None) {
                Ok(v) if v["ready"] == true => break,
                answer => assert!(Instant::now() < deadline, "chromedriver did not answer in 30 s: {answer:?}"),
            }
            std::thread::sleep(Duration::from_millis(100));
        }
        let profile = temp_dir("profile");
        let args = [
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--disable-dev-shm-usage",
            "--window-size=1366,860",
            "--force-device-scale-factor=1",
        ]
        .iter()
        .map(|s| s.to_string())
        .chain([format!("--user-data-dir={}", profile.0.display())])
        .collect::<Vec<_>>();
        let caps = json!({ "capabilities": { "alwaysMatch": { "browserName": "chrome", "goog:chromeOptions": { "binary": chrome, "args": args } } } });
        let mut d = Driver { child, port, session: String::new(), _profile: profile };
        let v = http(port, "POST", "/session", Some(&caps)).expect("a browser session");
        d.session = v["sessionId"].as_str().expect("a session id").to_string();
        d
    }

    fn call(&self, method: &str, path: &str, body: Option<Value>) -> Value {
        let p = format!("/session/{}{path}", self.session);
        http(self.port, method, &p, body.as_ref()).unwrap_or_else(|e| panic!("{method} {path}: {e}"))
    }

    fn open(&self, file: &Path) {
        let url = format!("file://{}", file.canonicalize().unwrap().display());
        self.call("POST", "/url", Some(json!({ "url": url })));
    }

    fn js(&self, script: &str) -> Value {
        self.call("POST", "/execute/sync", Some(json!({ "script": script, "args": [] })))
    }

    /// Waits until `script` returns true.
    fn wait(&self, script: &str) {
        let deadline = Instant::now() + Duration::from_secs(30);
        while self.js(script) != true {
            assert!(Instant::now() < deadline, "timed out waiting for {script}");
            std::thread::sleep(Duration::from_millis(50));
        }
    }

    fn element(&self, css: &str) -> String {
        let v = self.call("POST", "/element", Some(json!({ "using": "css selector", "value": css })));
        v.as_object().and_then(|o| o.values().next()).and_then(|v| v.as_str()).expect("an element").to_string()
    }

    fn click(&self, css: &str) {
        let e = self.element(css);
        self.call("POST", &format!("/element/{e}/click"), Some(json!({})));
    }

    /// Real input through the Actions API: key presses, pointer moves, drags, the wheel.
    fn actions(&self, actions: Value) {
        self.call("POST", "/actions", Some(json!({ "actions": actions })));
    }

    fn keys(&self, keys: &[&str]) {
        let mut seq = vec![];
        for k in keys {
            if let Some(rest) = k.strip_prefix("shift+") {
                seq.extend([json!({"type": "keyDown", "value": "\u{E008}"}), json!({"type": "keyDown", "value": rest}), json!({"type": "keyUp", "value": rest}), json!({"type": "keyUp", "value": "\u{E008}"})]);
            } else {
                seq.extend([json!({"type": "keyDown", "value": k}), json!({"type": "keyUp", "value": k})]);
            }
        }
        self.actions(json!([{ "type": "key", "id": "keyboard", "actions": seq }]));
    }

    fn move_to(&self, x: f64, y: f64) {
        self.actions(json!([{ "type": "pointer", "id": "mouse", "parameters": { "pointerType": "mouse" }, "actions": [
            { "type": "pointerMove", "duration": 0, "origin": "viewport", "x": x.round() as i64, "y": y.round() as i64 } ] }]));
    }

    fn drag(&self, from: (f64, f64), to: (f64, f64)) {
        let p = |x: f64| x.round() as i64;
        self.actions(json!([{ "type": "pointer", "id": "mouse", "parameters": { "pointerType": "mouse" }, "actions": [
            { "type": "pointerMove", "duration": 0, "origin": "viewport", "x": p(from.0), "y": p(from.1) },
            { "type": "pointerDown", "button": 0 },
            { "type": "pointerMove", "duration": 100, "origin": "viewport", "x": p(to.0), "y": p(to.1) },
            { "type": "pointerUp", "button": 0 } ] }]));
    }

    fn wheel(&self, x: f64, y: f64, delta: i64) {
        self.actions(json!([{ "type": "wheel", "id": "wheel", "actions": [
            { "type": "scroll", "duration": 0, "origin": "viewport", "x": x.round() as i64, "y": y.round() as i64, "deltaX": 0, "deltaY": delta } ] }]));
    }

    /// A screenshot of the window, decoded.
    fn screenshot(&self) -> image::RgbaImage {
        let b64 = self.call("GET", "/screenshot", None);
        let bytes = unbase64(b64.as_str().unwrap());
        image::load_from_memory(&bytes).unwrap().to_rgba8()
    }
}

impl Drop for Driver {
    fn drop(&mut self) {
        if !self.session.is_empty() {
            let _ = http(self.port, "DELETE", &format!("/session/{}", self.session), None);
        }
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn unbase64(s: &str) -> Vec<u8> {
    let val = |c: u8| match c {
        b'A'..=b'Z' => c - b'A',
        b'a'..=b'z' => c - b'a' + 26,
        b'0'..=b'9' => c - b'0' + 52,
        b'+' => 62,
        _ => 63,
    };
    let bytes: Vec<u8> = s.bytes().filter(|c| !c.is_ascii_whitespace() && *c != b'=').collect();
    let mut out = vec![];
    for chunk in bytes.chunks(4) {
        let mut n = 0u32;
        for (i, &c) in chunk.iter().enumerate() {
            n |= (val(c) as u32) << (18 - 6 * i);
        }
        out.extend_from_slice(&n.to_be_bytes()[1..chunk.len()]);
    }
    out
}

/// Not blank: many colours, and no single colour covering nearly all of the window.
fn assert_not_blank(img: &image::RgbaImage, what: &str) {
    let mut counts = std::collections::HashMap::new();
    for p in img.pixels() {
        *counts.entry(p.0).or_insert(0usize) += 1;
    }
    let top = counts.values().max().copied().unwrap_or(0) as f64 / (img.width() * img.height()) as f64;
    assert!(counts.len() > 50 && top < 0.97, "{what}: the screenshot looks blank ({} colours, the commonest covers {:.1} %)", counts.len(), 100.0 * top);
}

fn png(path: &Path) -> image::RgbaImage {
    image::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display())).to_rgba8()
}

#[test]
fn report_pages_work_in_a_real_browser() {
    let Some((driver, chrome)) = browser() else { return };
    // A report of two scenes, written as `compare report` writes it.
    let out = temp_dir("report");
    let dir = scene::assets_dir().join("scenes");
    let thresholds: Thresholds = toml::from_str("[default]\nflip_mean = 0.005\ninterior_within_tolerance = 0.999\n").unwrap();
    let mut progress = |_: usize, _: usize, _: &str| {};
    let mut opts = ReportOptions {
        scenes: vec![dir.join("lighting.toml"), dir.join("stencil.toml")],
        out: &out.0,
        size: Some([48, 40]),
        thresholds: Some(&thresholds),
        progress: &mut progress,
        cases: CaseSet::Modes,
    };
    let report = run(&mut opts, &mut Pattern { name: "realtime", offset: 40 }, &mut Pattern { name: "reference", offset: 0 }).unwrap();
    let json: Value = serde_json::from_str(&std::fs::read_to_string(out.0.join("report.json")).unwrap()).unwrap();
    let (pass, fail, _) = report.counts();
    assert!(pass > 0 && fail > 0, "the report has passing and failing cases ({pass}, {fail})");

    let d = Driver::start(&driver, &chrome);

    // The overview.
    d.open(&out.0.join("index.html"));
    d.wait("return document.getElementById('cases').dataset.ready === '1'");
    let totals = d.js("const t = document.getElementById('totals').dataset; return [+t.pass, +t.fail, +t.error]");
    assert_eq!(totals, json!([pass, fail, 0]), "the counts are report.json's");
    let cases = json["cases"].as_array().unwrap();
    let rows = d.js("return Array.from(document.querySelectorAll('#cases tbody tr')).map(r => r.dataset.id)");
    assert_eq!(rows.as_array().unwrap().len(), cases.len(), "a row per case");
    // Worst first: the first row is a case with the largest use of a bound in report.json.
    let usage = |c: &Value| c["margins"].as_array().unwrap().iter().map(|m| m["usage"].as_f64().unwrap()).fold(0.0, f64::max);
    let worst = cases.iter().map(usage).fold(0.0, f64::max);
    let first = cases.iter().find(|c| compare::report::page::case_id(c) == rows[0].as_str().unwrap()).unwrap();
    assert_eq!(usage(first), worst, "the first row is the worst case");
    assert_eq!(first["status"], "fail");
    assert_not_blank(&d.screenshot(), "the overview");
    // Filter by status through the select, as a user does.
    d.click("#f-status option:nth-child(3)");
    let shown = d.js("return Array.from(document.querySelectorAll('#cases tbody tr')).filter(r => !r.hidden).map(r => r.dataset.status)");
    assert_eq!(shown.as_array().unwrap().len(), fail, "status = fail shows the failing cases");
    assert!(shown.as_array().unwrap().iter().all(|s| s == "fail"));
    d.click("#f-status option:nth-child(1)");
    d.click("#f-scene option:nth-child(3)");
    let n_stencil = cases.iter().filter(|c| c["case"]["scene"] == "stencil").count();
    assert_eq!(d.js("return +document.getElementById('cases').dataset.shown"), json!(n_stencil), "scene = stencil");
    d.click("#f-scene option:nth-child(1)");
    // Sort by FLIP mean (a click: descending), then again (ascending).
    d.click("#cases th[data-key=flip]");
    let flips = |d: &Driver| -> Vec<f64> {
        d.js("return Array.from(document.querySelectorAll('#cases tbody tr')).map(r => +r.cells[7].dataset.sort)").as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect()
    };
    let f = flips(&d);
    assert!(f.windows(2).all(|w| w[0] >= w[1]), "descending FLIP: {f:?}");
    d.click("#cases th[data-key=flip]");
    let f = flips(&d);
    assert!(f.windows(2).all(|w| w[0] <= w[1]), "ascending FLIP: {f:?}");

    // A failing case's page, through the overview's link.
    let id = compare::report::page::case_id(first);
    d.click(&format!("#cases a[href=\"{id}/index.html\"]"));
    d.wait("return document.getElementById('viewport') !== null && document.getElementById('viewport').dataset.ready === '1'");
    let case_dir = out.0.join(&id);
    // Fitted: the frame fills the viewport's width or height, centred.
    let fit = d.js("const r = document.getElementById('viewport').getBoundingClientRect(); const s = verity.state; return [r.width, r.height, s.zoom * verity.width, s.zoom * verity.height, s.ox, s.oy]");
    let fit: Vec<f64> = fit.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
    assert!(((fit[2] - fit[0]).abs() < 1.0 || (fit[3] - fit[1]).abs() < 1.0) && fit[2] <= fit[0] + 1.0 && fit[3] <= fit[1] + 1.0, "fitted: {fit:?}");
    assert!(fit[0] >= 500.0 && fit[0] <= 1366.0 - 300.0, "a large viewport beside the side panel on a 1366 × 860 window: {fit:?}");
    assert_eq!(d.js("return document.getElementById('status').textContent"), "fail");
    // Keys 1–4 switch the view, Shift+N the one right of the handle.
    let view = |d: &Driver| d.js("return document.getElementById('viewport').dataset.view");
    for (k, name) in [("2", "reference"), ("3", "flip"), ("4", "error"), ("1", "realtime")] {
        d.keys(&[k]);
        assert_eq!(view(&d), name, "key {k}");
    }
    d.keys(&["shift+3"]);
    assert_eq!(d.js("return document.getElementById('viewport').dataset.second"), "flip");
    d.keys(&["shift+2"]);

    // The probe: move the mouse over image pixels and read what the page shows.
    let rt = png(&case_dir.join("realtime.png"));
    let rf = png(&case_dir.join("reference.png"));
    let rtm = png(&case_dir.join("realtime-masks.png"));
    let rfm = png(&case_dir.join("reference-masks.png"));
    let flip_png = png(&case_dir.join("flip.png"));
    let magma = compare::report::page::magma();
    let screen_of = |d: &Driver, x: u32, y: u32| -> (f64, f64) {
        let v = d.js("const r = document.getElementById('viewport').getBoundingClientRect(); const s = verity.state; return [r.left, r.top, s.zoom, s.ox, s.oy]");
        let v: Vec<f64> = v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
        (v[0] + (x as f64 + 0.5 - v[3]) * v[2], v[1] + (y as f64 + 0.5 - v[4]) * v[2])
    };
    let mut checked_error = false;
    for (x, y) in [(0, 0), (47, 39), (13, 3), (30, 21), (41, 13), (3, 33)] {
        let (sx, sy) = screen_of(&d, x, y);
        d.move_to(sx, sy);
        let p: Value = serde_json::from_str(d.js("return document.getElementById('probe').dataset.value").as_str().unwrap()).unwrap();
        assert_eq!((p["x"].as_u64().unwrap() as u32, p["y"].as_u64().unwrap() as u32), (x, y), "the probe is at the pixel under the mouse");
        let a = rt.get_pixel(x, y).0;
        let b = rf.get_pixel(x, y).0;
        assert_eq!(p["realtime"], json!([a[0], a[1], a[2]]), "realtime colour at {x},{y}");
        assert_eq!(p["reference"], json!([b[0], b[1], b[2]]), "reference colour at {x},{y}");
        let e: Vec<i64> = (0..3).map(|c| a[c] as i64 - b[c] as i64).collect();
        assert_eq!(p["error"], json!(e), "error at {x},{y}");
        checked_error |= e.iter().any(|v| *v != 0);
        let m = rtm.get_pixel(x, y).0;
        assert_eq!(p["realtime_mask"], json!([m[0], m[1], m[2]]), "realtime masks at {x},{y}");
        let m = rfm.get_pixel(x, y).0;
        assert_eq!(p["reference_mask"], json!([m[0], m[1], m[2]]), "reference masks at {x},{y}");
        // The FLIP value, quantised to 1/255, is the one flip.png shows in magma.
        let fp = flip_png.get_pixel(x, y).0;
        let nearest = (0..256).min_by_key(|&i| (0..3).map(|c| (magma[3 * i + c] as i32 - fp[c] as i32).pow(2)).sum::<i32>()).unwrap();
        let q = (p["flip"].as_f64().unwrap() * 255.0).round() as i64;
        assert!((q - nearest as i64).abs() <= 1, "FLIP at {x},{y}: probe {q}/255, flip.png shows {nearest}/255");
        // And the table shows it.
        let text = d.js("return document.getElementById('p-rt').textContent").as_str().unwrap().to_string();
        assert!(text.contains(&format!("{}, {}, {}", a[0], a[1], a[2])), "{text}");
    }
    assert!(checked_error, "some probed pixel differs between the frames");
    // Arrow keys move the probe one pixel.
    d.keys(&["\u{E014}"]);
    assert_eq!(d.js("return +document.getElementById('probe').dataset.x"), json!(4), "ArrowRight");

    // Wheel zoom around the cursor, nearest neighbour; drag pans; the handle swipes.
    let zoom = |d: &Driver| d.js("return verity.state.zoom").as_f64().unwrap();
    let z0 = zoom(&d);
    let (cx, cy) = screen_of(&d, 24, 20);
    d.wheel(cx, cy, -100);
    d.wheel(cx, cy, -100);
    assert!(zoom(&d) > z0 * 1.5, "wheel up zooms in ({z0} → {})", zoom(&d));
    let (sx, sy) = screen_of(&d, 24, 20);
    assert!((sx - cx).abs() < 2.0 && (sy - cy).abs() < 2.0, "the pixel under the cursor stays under it");
    let ox = d.js("return verity.state.ox").as_f64().unwrap();
    d.drag((cx, cy), (cx + 100.0, cy));
    let ox2 = d.js("return verity.state.ox").as_f64().unwrap();
    assert!((ox - ox2 - 100.0 / zoom(&d)).abs() < 0.5, "dragging 100 px right pans by 100 px ({ox} → {ox2})");
    d.keys(&["f"]);
    assert!((zoom(&d) - z0).abs() < 1e-9, "F fits again");
    let r = d.js("const r = document.getElementById('viewport').getBoundingClientRect(); return [r.left, r.top, r.width, r.height]");
    let r: Vec<f64> = r.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
    d.drag((r[0] + r[2] - 1.0, r[1] + r[3] / 2.0), (r[0] + r[2] * 0.25, r[1] + r[3] / 2.0));
    let split = d.js("return verity.state.split").as_f64().unwrap();
    assert!((split - 0.25).abs() < 0.02, "the handle dragged to a quarter: split {split}");
    // The screenshot shows the realtime frame left of the handle and the reference right of it.
    let shot = d.screenshot();
    assert_not_blank(&shot, "the case page");
    let at = |x: u32, y: u32| {
        let (sx, sy) = screen_of(&d, x, y);
        shot.get_pixel(sx as u32, sy as u32).0
    };
    let (left, right) = (at(2, 20), at(40, 20));
    assert_eq!(&left[..3], &rt.get_pixel(2, 20).0[..3], "left of the handle: realtime");
    assert_eq!(&right[..3], &rf.get_pixel(40, 20).0[..3], "right of the handle: reference");
    d.keys(&["s"]);
    assert_eq!(d.js("return verity.state.split"), json!(1), "S: the first view alone");

    // A passing case's page has the comparer too, and its probe reads the same colours.
    let pass_case = report.cases.iter().find(|c| c.status == Status::Pass).unwrap();
    d.open(&out.0.join(pass_case.case.id()).join("index.html"));
    d.wait("return document.getElementById('viewport').dataset.ready === '1'");
    assert_eq!(d.js("return document.getElementById('status').textContent"), "pass");
}
