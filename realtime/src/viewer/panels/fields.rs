//! What every part of the panel shares: the widgets of a colour and a vector with their hover
//! hints, and the values as scripts write them (`set PANEL.FIELD VALUE`) with why one does not
//! parse or apply. Below the parts, which import it; the panel's module re-exports it.

/// A colour as three channels in 0..=1 (the values the renderer writes, no sRGB conversion):
/// a swatch with a picker, then one drag value per channel.
pub fn color_ui(ui: &mut egui::Ui, label: &str, rgb: &mut [f64; 3], hint: &str) -> egui::Response {
    ui.horizontal(|ui| {
        // The swatch shows the channel values as stored bytes: what the frame shows.
        ui.spacing_mut().interact_size.x = 28.0;
        let mut bytes = rgb.map(|c| (c.clamp(0.0, 1.0) * 255.0).round() as u8);
        let mut response = egui::widgets::color_picker::color_edit_button_srgb(ui, &mut bytes).on_hover_text(hint);
        if response.changed() {
            *rgb = bytes.map(|b| b as f64 / 255.0);
        }
        for (c, name) in rgb.iter_mut().zip(["red", "green", "blue"]) {
            let r = ui
                .add(egui::DragValue::new(c).range(0.0..=1.0).speed(0.005).fixed_decimals(2))
                .on_hover_text(format!("{hint} ({name}, 0..1)"));
            response |= r;
        }
        ui.label(label);
        response
    })
    .inner
}

/// Three numbers (a position) as drag values.
pub fn vec3_ui(ui: &mut egui::Ui, label: &str, v: &mut [f64; 3], speed: f64, hint: &str) -> egui::Response {
    ui.horizontal(|ui| {
        let mut response = ui.add(egui::DragValue::new(&mut v[0]).speed(speed).min_decimals(2).max_decimals(3)).on_hover_text(format!("{hint} (x)"));
        response |= ui.add(egui::DragValue::new(&mut v[1]).speed(speed).min_decimals(2).max_decimals(3)).on_hover_text(format!("{hint} (y)"));
        response |= ui.add(egui::DragValue::new(&mut v[2]).speed(speed).min_decimals(2).max_decimals(3)).on_hover_text(format!("{hint} (z)"));
        ui.label(label);
        response
    })
    .inner
}

// ---- values as scripts write them ----------------------------------------------------------

/// Why a script value does not parse (the value as written).
#[derive(Clone, Debug, thiserror::Error, PartialEq)]
pub enum ValueError {
    /// Not a truth value.
    #[error("expected true or false, got {0:?}")]
    Bool(String),
    /// Not a number.
    #[error("expected a number, got {0:?}")]
    Number(String),
    /// A number that is not finite or not within `range`.
    #[error("{value} is out of range {}..={}", .range.start(), .range.end())]
    OutOfRange {
        /// The number.
        value: f64,
        /// Where it must lie.
        range: std::ops::RangeInclusive<f64>,
    },
    /// Another count of comma-separated numbers than `expected`.
    #[error("expected {expected} comma-separated numbers, got {got} in {value:?}")]
    Count {
        /// How many there must be.
        expected: usize,
        /// How many there are.
        got: usize,
        /// The value as written.
        value: String,
    },
}

/// Why a script's `set PANEL.FIELD VALUE` does not apply to a panel.
#[derive(Debug, thiserror::Error)]
pub enum SetError {
    /// The value does not parse.
    #[error(transparent)]
    Value(#[from] ValueError),
    /// A shading model that does not parse.
    #[error(transparent)]
    Shading(#[from] scene::overrides::ParseError),
    /// A view name that does not parse.
    #[error(transparent)]
    View(#[from] scene::view::UnknownView),
    /// None of the named choices.
    #[error("expected {expected}, got {got:?}")]
    Choice {
        /// The choices, in words.
        expected: &'static str,
        /// The value as written.
        got: String,
    },
    /// `lighting.lightmaps` on a scene without lightmaps.
    #[error("this scene has no lightmaps")]
    NoLightmaps,
    /// A field of the panel that nothing in this scene uses.
    #[error("this scene has nothing that {0} changes")]
    NothingToChange(String),
    /// A field the panel does not have (`fields`: the ones it has).
    #[error("no field {field:?}: {fields}")]
    NoField {
        /// The field as written.
        field: String,
        /// The panel's fields, comma-separated.
        fields: &'static str,
    },
    /// A field the panel `panel` does not have, named with the panel (`no field frame.x: view`).
    #[error("no field {panel}.{field}: {fields}")]
    NoPanelField {
        /// The panel's script prefix.
        panel: &'static str,
        /// The field as written.
        field: String,
        /// The panel's fields, comma-separated.
        fields: &'static str,
    },
    /// An [`crate::viewer::Extension`]'s own error.
    #[error(transparent)]
    Other(Box<dyn std::error::Error + Send + Sync>),
}

/// `true`/`false` (also on/off, 1/0).
pub fn parse_bool(s: &str) -> Result<bool, ValueError> {
    match s.trim().to_ascii_lowercase().as_str() {
        "true" | "on" | "1" | "yes" => Ok(true),
        "false" | "off" | "0" | "no" => Ok(false),
        _ => Err(ValueError::Bool(s.to_string())),
    }
}

/// A finite number within `range`.
pub fn parse_number(s: &str, range: std::ops::RangeInclusive<f64>) -> Result<f64, ValueError> {
    let v: f64 = s.trim().parse().map_err(|_| ValueError::Number(s.to_string()))?;
    if !v.is_finite() || !range.contains(&v) {
        return Err(ValueError::OutOfRange { value: v, range });
    }
    Ok(v)
}

/// `N` comma-separated numbers (`1,2,3` or `1, 2, 3`), each within `range`.
pub fn parse_numbers<const N: usize>(s: &str, range: std::ops::RangeInclusive<f64>) -> Result<[f64; N], ValueError> {
    let parts: Vec<f64> = s.split(',').map(|p| parse_number(p, range.clone())).collect::<Result<_, _>>()?;
    parts.try_into().map_err(|p: Vec<f64>| ValueError::Count { expected: N, got: p.len(), value: s.to_string() })
}

/// A colour: three channels in 0..=1.
pub fn parse_color(s: &str) -> Result<[f64; 3], ValueError> {
    parse_numbers::<3>(s, 0.0..=1.0)
}

/// Any finite number.
pub const ANY: std::ops::RangeInclusive<f64> = f64::MIN..=f64::MAX;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_parse_as_scripts_write_them() {
        assert_eq!(parse_bool("On"), Ok(true));
        assert!(parse_bool("maybe").is_err());
        assert_eq!(parse_numbers::<3>("1, 2,3", ANY), Ok([1.0, 2.0, 3.0]));
        assert!(parse_numbers::<3>("1,2", ANY).is_err());
        assert!(parse_color("0.5,0.5,2").is_err());
        assert!(parse_number("nan", ANY).is_err());
    }
}
