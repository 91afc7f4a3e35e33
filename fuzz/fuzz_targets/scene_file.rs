//! Fuzzes the scene-file parser: any bytes, parsed as if they were a file beside the bundled
//! scenes (so relative mesh and texture paths resolve), must give a scene or an error, never a
//! panic.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        let path = scene::assets_dir().join("scenes/fuzz.toml");
        if let Ok(s) = scene::parse(&path, text) {
            // A scene that loads must also give its effects and lighting block without panicking.
            let _ = scene::Effects::of(&s);
            if let Some(l) = &s.lighting {
                let _ = l.to_raw();
            }
            for i in 0..s.objects.len() {
                let _ = s.view_from_object(i);
            }
        }
    }
});
