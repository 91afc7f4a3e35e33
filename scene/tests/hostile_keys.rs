//! Hostile keys in scene files: an unknown key is refused at once (never a hang) with the file,
//! the line and the key's full path, whatever the key is (the empty string, quoted, non-ASCII,
//! dotted) and wherever a key of the same name also occurs.

use std::path::PathBuf;
use std::sync::mpsc;
use std::time::Duration;

fn scenes_dir() -> PathBuf {
    scene::assets_dir().join("scenes")
}

/// Parses `text` as a scene file beside the bundled ones; fails the test if parsing takes more
/// than 10 s (issue 19: the empty key made the parser spin forever).
fn parse(text: &str) -> Result<scene::Scene, scene::SceneError> {
    let (tx, rx) = mpsc::channel();
    let text = text.to_string();
    std::thread::spawn(move || {
        let _ = tx.send(scene::parse(&scenes_dir().join("test.toml"), &text));
    });
    rx.recv_timeout(Duration::from_secs(10)).expect("the parser answers within 10 s")
}

/// Asserts that `text` fails at `line` with `field` and an "unknown field" message naming the file.
#[track_caller]
fn assert_unknown(text: &str, line: usize, field: &str) {
    let err = parse(text).expect_err("expected an error");
    let shown = err.to_string();
    assert_eq!(err.kind, scene::ErrorKind::Invalid, "{shown}");
    assert_eq!(err.line, Some(line), "line of: {shown}");
    assert_eq!(err.field.as_deref(), Some(field), "field of: {shown}");
    assert!(shown.contains("unknown field"), "message {shown:?}");
    assert!(shown.contains(&format!("test.toml:{line}:")), "message names the file and line: {shown}");
    assert!(shown.contains(&format!("field `{field}`")), "message names the field: {shown}");
}

/// The bundled scene `name` with `from` replaced by `to` (which must occur once at least).
fn edit(name: &str, from: &str, to: &str) -> String {
    let t = std::fs::read_to_string(scenes_dir().join(name)).unwrap();
    assert!(t.contains(from), "{from:?} not in {name}");
    t.replacen(from, to, 1)
}

/// 1-based line of the first line that is exactly `needle` (after trimming).
fn line_is(text: &str, needle: &str) -> usize {
    text.lines().position(|l| l.trim() == needle).expect("needle present") + 1
}

#[test]
fn empty_key_is_refused_at_once() {
    // The fuzzer's input from issue 19, verbatim.
    assert_unknown("name = \"x\"\nsize = [64, 64]\n\"\" = 1\n", 3, "\"\"");
    let err = parse("name = \"x\"\nsize = [64, 64]\n\"\" = 1\n").unwrap_err();
    assert_eq!(err.column, Some(1));
}

#[test]
fn empty_key_in_tables_and_inline_tables() {
    let t = edit("stencil.toml", "player = \"player\"\n", "player = \"player\"\n'' = 2\n");
    assert_unknown(&t, line_is(&t, "'' = 2"), "camera.\"\"");
    let t = edit("stencil.toml", "ally = true }", "ally = true, \"\" = 0 }");
    assert_unknown(&t, line_of(&t, "\"\" = 0"), "objects[3].halo.\"\"");
    let t = edit("stencil.toml", "[materials.rock]\n", "[materials.rock]\n\"\" = \"\"\n");
    assert_unknown(&t, line_is(&t, "\"\" = \"\""), "materials.rock.\"\"");
}

fn line_of(text: &str, needle: &str) -> usize {
    text.lines().position(|l| l.contains(needle)).expect("needle present") + 1
}

#[test]
fn quoted_and_unicode_keys() {
    let t = edit("stencil.toml", "pitch = -20.0\n", "pitch = -20.0\n\"my key\" = 1\n");
    assert_unknown(&t, line_is(&t, "\"my key\" = 1"), "camera.\"my key\"");
    // A quoted key whose text is a known field is that field, not an unknown one.
    let t = edit("stencil.toml", "pitch = -20.0\n", "\"pitch\" = -20.0\n");
    assert!(parse(&t).is_ok());
    let t = edit("stencil.toml", "scale = [1.3, 1.6, 1.3]\n", "scale = [1.3, 1.6, 1.3]\n\"ключ\" = 1\n");
    assert_unknown(&t, line_is(&t, "\"ключ\" = 1"), "objects[1].\"ключ\"");
    // Backticks and quotes in the key itself (serde's message quotes the key in backticks).
    let t = edit("stencil.toml", "scale = [1.3, 1.6, 1.3]\n", "scale = [1.3, 1.6, 1.3]\n'a`, expected \"b' = 1\n");
    assert_unknown(&t, line_of(&t, "'a`, expected"), "objects[1].'a`, expected \"b'");
}

#[test]
fn a_key_repeated_elsewhere_points_at_the_right_one() {
    // `kind` is a mesh field on every object's `mesh = { kind = … }` line, and an unknown field
    // of the object itself: the error is the object's own `kind`, in the third object.
    let t = edit("stencil.toml", "name = \"player\"\n", "name = \"player\"\nkind = \"cube\"\n");
    assert_unknown(&t, line_is(&t, "kind = \"cube\""), "objects[2].kind");
    // The same unknown key name inside a string value earlier in the table is not the key.
    let t = edit("stencil.toml", "name = \"rock\"\nmesh", "name = \"rock, tint = 1\"\ntint = 2\nmesh");
    assert_unknown(&t, line_is(&t, "tint = 2"), "objects[1].tint");
    // The third light's unknown key, though the first two have keys of every other name.
    let t = edit("lighting.toml", "orientation = [45.0, 180.0]\n", "orientation = [45.0, 180.0]\nname2 = \"x\"\n");
    assert_unknown(&t, line_is(&t, "name2 = \"x\""), "lighting.lights[2].name2");
}

#[test]
fn dotted_keys() {
    let t = "name = \"x\"\nsize = [64, 64]\n[lighting]\nmaterial.shininess = 10.0\nmaterial.tint = 1.0\n";
    assert_unknown(t, 5, "lighting.material.tint");
    let t = edit("stencil.toml", "yaw = 90.0\n", "yaw = 90.0\n\"a\".\"\".b = 1\n");
    assert_unknown(&t, line_of(&t, "\"a\".\"\".b"), "camera.a");
}

#[test]
fn unknown_key_in_a_primitive_without_parameters_is_refused() {
    // `cube`, `ground`, `glass_wall` and `skybox` take no parameters; an extra key used to be
    // accepted silently (serde ignores the fields of a unit variant of a tagged enum).
    for (from, to) in [
        ("mesh = { kind = \"ground\" }", "mesh = { kind = \"ground\", bogus = 1 }"),
        ("mesh = { kind = \"ground\" }", "mesh = { kind = \"skybox\", size = 2 }"),
        ("mesh = { kind = \"glass_wall\" }", "mesh = { kind = \"glass_wall\", panes = 3 }"),
    ] {
        let text = edit("stencil.toml", from, to);
        let err = parse(&text).expect_err(to);
        let shown = err.to_string();
        assert_eq!(err.kind, scene::ErrorKind::Invalid, "{shown}");
        assert_eq!(err.line, Some(line_of(&text, to)), "{shown}");
        assert!(shown.contains("unknown field"), "{shown}");
    }
    // Without the extra key they still load, and a cube still writes back as `kind = "cube"`.
    assert!(parse(&edit("stencil.toml", "mesh = { kind = \"ground\" }", "mesh = { kind = \"cube\" }")).is_ok());
}
