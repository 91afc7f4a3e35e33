//! Helpers: scenes from TOML text, a temporary folder per test, pixel rays computed
//! independently of the renderer, and the lighting equation in closed form.

use glam::DVec3;
use std::path::{Path, PathBuf};

/// A fresh temporary folder for test `name`.
pub fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("verity-reference-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

/// Parses scene TOML as if it were `dir/scene.toml`.
pub fn parse_scene(dir: &Path, text: &str) -> scene::Scene {
    scene::parse(&dir.join("scene.toml"), text).unwrap_or_else(|e| panic!("test scene does not parse: {e}"))
}

/// A bundled scene.
pub fn bundled(name: &str) -> scene::Scene {
    let path = scene::assets_dir().join("scenes").join(format!("{name}.toml"));
    scene::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

/// Renders with default settings (f64, 1 spp).
pub fn render(scene: &scene::Scene) -> reference::Frame {
    reference::render(scene, &reference::Settings::default()).unwrap_or_else(|e| panic!("render failed: {e}"))
}

/// The world-space ray through the centre of pixel `(x, y)`, computed from the scene's
/// camera matrices by unprojecting NDC (independently of the renderer's camera module).
pub fn pixel_ray(scene: &scene::Scene, x: u32, y: u32) -> (DVec3, DVec3) {
    let [w, h] = scene.size;
    let nx = 2.0 * (x as f64 + 0.5) / w as f64 - 1.0;
    let ny = 1.0 - 2.0 * (y as f64 + 0.5) / h as f64;
    let clip_from_world = scene.camera.clip_from_view(scene.aspect()) * scene.camera.view_from_world();
    let inv = clip_from_world.inverse();
    let a = inv.project_point3(DVec3::new(nx, ny, 0.0));
    let b = inv.project_point3(DVec3::new(nx, ny, 1.0));
    (scene.camera.eye(), (b - a).normalize())
}

/// Where the ray meets the plane `dot(n, p) = d`.
pub fn ray_plane(origin: DVec3, dir: DVec3, n: DVec3, d: f64) -> Option<DVec3> {
    let den = n.dot(dir);
    if den.abs() < 1e-300 {
        return None;
    }
    let t = (d - n.dot(origin)) / den;
    (t > 0.0).then(|| origin + dir * t)
}

/// Barycentrics of the point where the ray meets triangle `v` (its plane).
pub fn ray_triangle(origin: DVec3, dir: DVec3, v: [DVec3; 3]) -> Option<[f64; 3]> {
    let n = (v[1] - v[0]).cross(v[2] - v[0]);
    let p = ray_plane(origin, dir, n, n.dot(v[0]))?;
    let area = n.length_squared();
    let b1 = (p - v[0]).cross(v[2] - v[0]).dot(n) / area;
    let b2 = (v[1] - v[0]).cross(p - v[0]).dot(n) / area;
    Some([1.0 - b1 - b2, b1, b2])
}

/// One light in view space, for the closed form.
pub struct ClosedLight {
    pub ambient: DVec3,
    pub diffuse: DVec3,
    pub specular: DVec3,
    /// View-space position.
    pub position: DVec3,
    /// `D = normalize(mat3(view) · −spot_direction)`.
    pub axis: DVec3,
}

/// The lighting equation of the design, written out directly (not through `scene::shading`),
/// at view-space point `p` with unit normal `n`; no maps.
pub struct ClosedForm {
    pub emission: DVec3,
    pub ambient: DVec3,
    pub diffuse: DVec3,
    pub specular: DVec3,
    pub shininess: f64,
    pub global_ambient: DVec3,
    pub blinn: bool,
    pub spot: scene::SpotModel,
    pub spot_exponent: f64,
    pub cos_cutoff: f64,
    pub lights: Vec<ClosedLight>,
}

impl ClosedForm {
    /// From the scene's lighting block, lights moved to view space.
    pub fn of(scene: &scene::Scene) -> Self {
        let l = scene.lighting.as_ref().expect("lit scene");
        let v = scene.camera.view_from_world();
        let d3 = DVec3::from;
        ClosedForm {
            emission: d3(l.material.emission),
            ambient: d3(l.material.ambient),
            diffuse: d3(l.material.diffuse),
            specular: d3(l.material.specular),
            shininess: l.material.shininess,
            global_ambient: d3(l.global_ambient),
            blinn: l.blinn,
            spot: l.spot,
            spot_exponent: l.spot_exponent,
            cos_cutoff: l.spot_opening.to_radians().cos(),
            lights: l
                .lights
                .iter()
                .map(|li| ClosedLight {
                    ambient: d3(li.ambient),
                    diffuse: d3(li.diffuse),
                    specular: d3(li.specular),
                    position: v.transform_point3(d3(li.position)),
                    axis: v.transform_vector3(-li.spot_direction()).normalize(),
                })
                .collect(),
        }
    }

    /// The spot factor of light `l` at `p`.
    pub fn spot_factor(&self, l: &ClosedLight, p: DVec3) -> f64 {
        let cos_gamma = (l.position - p).normalize().dot(l.axis);
        // Annex B.2 of the assignment: OpenGL `cos(γ)^c` inside the cone, Direct3D
        // `smoothstep(cos(δ)^(1.01 + c/2), cos(δ), cos(γ))` for every γ (openings below 90°).
        match self.spot {
            scene::SpotModel::Off => 1.0,
            scene::SpotModel::OpenGl if cos_gamma <= self.cos_cutoff => 0.0,
            scene::SpotModel::OpenGl => cos_gamma.max(0.0).powf(self.spot_exponent),
            scene::SpotModel::Direct3D => {
                let (e0, e1) = (self.cos_outer(), self.cos_cutoff);
                let t = ((cos_gamma - e0) / (e1 - e0)).clamp(0.0, 1.0);
                t * t * (3.0 - 2.0 * t)
            }
        }
    }

    /// The cosine of the cone outside which the spot lights nothing: `cos(δ)` for OpenGL,
    /// `cos(δ)^(1.01 + c/2)` for Direct3D's outer cone.
    pub fn cos_outer(&self) -> f64 {
        match self.spot {
            scene::SpotModel::Direct3D => self.cos_cutoff.powf(1.01 + self.spot_exponent / 2.0),
            _ => self.cos_cutoff,
        }
    }

    /// `emission + ambient + diffuse + specular` at `p` with normal `n`.
    pub fn color(&self, p: DVec3, n: DVec3) -> DVec3 {
        let o = (-p).normalize();
        let mut c = self.emission + self.ambient * self.global_ambient;
        for l in &self.lights {
            let lv = (l.position - p).normalize();
            let spot = self.spot_factor(l, p);
            let ndotl = n.dot(lv).max(0.0);
            let spec = if n.dot(lv) <= 0.0 {
                0.0
            } else if self.blinn {
                (lv + o).normalize().dot(n).max(0.0).powf(self.shininess)
            } else {
                let r = -lv - n * (2.0 * n.dot(-lv));
                r.dot(o).max(0.0).powf(self.shininess)
            };
            c += spot * (self.ambient * l.ambient + self.diffuse * l.diffuse * ndotl + self.specular * l.specular * spec);
        }
        c
    }
}

/// Index of pixel `(x, y)`.
pub fn idx(scene: &scene::Scene, x: u32, y: u32) -> usize {
    (y * scene.size[0] + x) as usize
}
