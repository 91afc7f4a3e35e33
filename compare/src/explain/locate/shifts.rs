//! A term's image-space shifts over the lit object ([`Shifts`]): a part of the location's basis.

use super::{Change, Component};

/// The image-space shifts of a term's image over the lit object: its x and y gradients (and
/// its Laplacian: a spread), central differences where both neighbours are on the object.
pub(super) struct Shifts<'a> {
    pub(super) width: usize,
    pub(super) object: &'a [bool],
}

impl Shifts<'_> {
    pub(super) fn of(&self, rgb: &[[f64; 3]], name: &str, what: &str, requirement: &'static str, spread: bool) -> Vec<Component> {
        let (w, n) = (self.width, rgb.len());
        let on = |i: usize| self.object.get(i).copied().unwrap_or(false);
        let central = |i: usize, step: usize, ok: bool| -> [f64; 3] {
            if !ok || !on(i) || i < step || i + step >= n || !on(i - step) || !on(i + step) {
                return [0.0; 3];
            }
            let (a, b) = (rgb[i - step], rgb[i + step]);
            [0.5 * (b[0] - a[0]), 0.5 * (b[1] - a[1]), 0.5 * (b[2] - a[2])]
        };
        let dx: Vec<[f64; 3]> = (0..n).map(|i| central(i, 1, i % w != 0 && i % w != w - 1)).collect();
        let dy: Vec<[f64; 3]> = (0..n).map(|i| central(i, w, true)).collect();
        let mut out = vec![];
        for (axis, g) in [("x", dx), ("y", dy)] {
            if g.iter().any(|p| p.iter().any(|&c| c != 0.0)) {
                out.push(Component { component: format!("{name} shifted along {axis}"), what: format!("{what}, along {axis}"), requirement, rgb: g, change: Change::Shift });
            }
        }
        if spread {
            let lap: Vec<[f64; 3]> = (0..n)
                .map(|i| {
                    let inside = i % w != 0 && i % w != w - 1 && i >= w && i + w < n && [i, i - 1, i + 1, i - w, i + w].iter().all(|&j| on(j));
                    if !inside {
                        return [0.0; 3];
                    }
                    let c = |k: usize| rgb[i - 1][k] + rgb[i + 1][k] + rgb[i - w][k] + rgb[i + w][k] - 4.0 * rgb[i][k];
                    [c(0), c(1), c(2)]
                })
                .collect();
            if lap.iter().any(|p| p.iter().any(|&c| c != 0.0)) {
                out.push(Component { component: format!("{name} spread"), what: format!("{what}: spread or narrowed"), requirement, rgb: lap, change: Change::Toward });
            }
        }
        out
    }
}
