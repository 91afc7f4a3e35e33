//! Property tests of scene validation: the bundled lighting scene with random values put into
//! its numeric fields (extremes, NaN and infinities included) either loads with every value
//! within its documented range, or fails with an error that names a line and a field. Never a
//! panic.

use proptest::prelude::*;

fn text() -> String {
    std::fs::read_to_string(scene::assets_dir().join("scenes/lighting.toml")).unwrap()
}

fn number() -> impl Strategy<Value = String> {
    prop_oneof![
        (-1e4f64..1e4).prop_map(|v| format!("{v:?}")),
        (0f64..=1.0).prop_map(|v| format!("{v:?}")),
        (-2i64..2000).prop_map(|v| v.to_string()),
        Just("nan".to_string()),
        Just("inf".to_string()),
        Just("-inf".to_string()),
        Just("-0.0".to_string()),
        Just("1e308".to_string()),
        Just("-1e-320".to_string()),
        Just("\"text\"".to_string()),
        Just("[]".to_string()),
    ]
}

/// The fields the property rewrites (each `key = value` line of the lighting scene).
const FIELDS: [&str; 9] = ["shininess", "spot_exponent", "spot_opening", "scroll_level", "pitch", "yaw", "scale", "segments", "global_ambient"];

proptest! {
    #![proptest_config(ProptestConfig { cases: 600, ..ProptestConfig::default() })]

    #[test]
    fn scene_validation_accepts_only_values_in_range(field in 0..FIELDS.len(), value in number(), which in 0usize..4) {
        let t = text();
        let key = FIELDS[field];
        // Replace the `which`-th occurrence of `key = ...` (wrapping) with the random value.
        let hits: Vec<usize> = t.match_indices(&format!("{key} = ")).map(|(i, _)| i).collect();
        prop_assume!(!hits.is_empty());
        let at = hits[which % hits.len()];
        let value_start = at + key.len() + 3;
        let rest = &t[value_start..];
        let end = if rest.starts_with('[') { rest.find(']').unwrap() + 1 } else { rest.find([',', '\n', ' ', '}']).unwrap() };
        let edited = format!("{}{}{}", &t[..value_start], value, &rest[end..]);
        match scene::parse(&scene::assets_dir().join("scenes/prop.toml"), &edited) {
            Ok(s) => {
                let l = s.lighting.as_ref().unwrap();
                prop_assert!(l.material.shininess >= 0.0 && l.material.shininess.is_finite());
                prop_assert!((0.0..=500.0).contains(&l.spot_exponent));
                prop_assert!((0.0..=360.0).contains(&l.spot_opening));
                prop_assert!(l.global_ambient.iter().all(|c| (0.0..=1.0).contains(c)));
                prop_assert_eq!(l.lights.len(), 3);
                prop_assert!(s.camera.near > 0.0 && s.camera.far > s.camera.near);
                for o in &s.objects {
                    prop_assert!(o.transform.scale.iter().all(|v| v.is_finite()));
                }
                if let scene::CameraRig::Orbit { scroll_level, pitch, yaw, .. } = s.camera.rig {
                    prop_assert!((1..=12).contains(&scroll_level) && (-89.0..=89.0).contains(&pitch) && yaw.is_finite());
                }
            }
            Err(e) => {
                prop_assert!(e.line.is_some(), "{e}");
                prop_assert!(e.field.is_some(), "{e}");
            }
        }
    }
}
