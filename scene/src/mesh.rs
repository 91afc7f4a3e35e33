//! Triangle meshes: OBJ loading through `tobj`, validation and repair, and the shared vertex
//! layout both renderers read. A loaded mesh carries a [`MeshReport`] that says what was found
//! and what was repaired, so a user sees why a frame looks the way it does.

use std::path::Path;

/// An indexed triangle mesh, counter-clockwise front faces, unit vertex normals (or exactly zero
/// where a zero-length normal could not be repaired).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    /// Object-space positions.
    pub positions: Vec<[f32; 3]>,
    /// Object-space normals, one per position.
    pub normals: Vec<[f32; 3]>,
    /// Texture coordinates, one per position (0 where the source had none).
    pub uvs: Vec<[f32; 2]>,
    /// Triangles.
    pub indices: Vec<[u32; 3]>,
}

/// What validation found in a mesh and what it repaired.
#[derive(Clone, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct MeshReport {
    /// Vertices after loading.
    pub vertices: usize,
    /// Triangles after loading.
    pub triangles: usize,
    /// The source had no normals: all were computed, area-weighted.
    pub computed_normals: bool,
    /// Zero-length source normals replaced by the area-weighted normal.
    pub repaired_zero_normals: usize,
    /// Zero-length normals that could not be repaired (every adjacent face degenerate): left zero.
    pub unrepaired_zero_normals: usize,
    /// Triangles of zero area (kept: they draw nothing; Flat gives them the zero normal).
    pub degenerate_triangles: usize,
    /// The source had no texture coordinates (all set to 0).
    pub missing_uvs: bool,
}

impl MeshReport {
    /// Whether anything was repaired or is suspicious.
    pub fn is_clean(&self) -> bool {
        !self.computed_normals
            && self.repaired_zero_normals == 0
            && self.unrepaired_zero_normals == 0
            && self.degenerate_triangles == 0
            && !self.missing_uvs
    }
}

/// Why a mesh was refused.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum MeshError {
    /// The file could not be read or parsed as OBJ.
    #[error("cannot load OBJ: {0}")]
    Obj(String),
    /// The mesh has no triangles.
    #[error("the mesh has no triangles")]
    Empty,
    /// Some positions, normals or uvs are NaN or infinite.
    #[error("{count} non-finite values (NaN or infinity) in {what}")]
    NonFinite {
        /// "positions", "normals" or "uvs".
        what: &'static str,
        /// How many components.
        count: usize,
    },
    /// Indices past the last vertex.
    #[error("{count} indices out of range (only {vertices} vertices)")]
    IndexOutOfRange {
        /// How many indices.
        count: usize,
        /// Vertex count.
        vertices: usize,
    },
    /// Attribute arrays of different lengths.
    #[error("{what} has {got} entries for {vertices} vertices")]
    AttributeCount {
        /// Which attribute.
        what: &'static str,
        /// Its length.
        got: usize,
        /// Vertex count.
        vertices: usize,
    },
}

/// What loading does with the source's vertex normals.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum NormalPolicy {
    /// Normalize them; replace zero-length ones by the area-weighted normal (the default).
    #[default]
    Repair,
    /// Keep them exactly as written (zero and near-zero lengths included): for the hard cases
    /// that test what the renderers do with such normals. Missing normals are still computed.
    AsIs,
}

/// `dot(n, n)` below this counts as a zero-length normal.
const ZERO_NORMAL_LENGTH_SQUARED: f32 = 1e-12;

fn sub(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn cross(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}
fn len2(a: [f32; 3]) -> f32 {
    a[0] * a[0] + a[1] * a[1] + a[2] * a[2]
}
fn normalized(a: [f32; 3]) -> Option<[f32; 3]> {
    let l2 = len2(a);
    (l2 >= ZERO_NORMAL_LENGTH_SQUARED && l2.is_finite()).then(|| {
        let s = 1.0 / l2.sqrt();
        [a[0] * s, a[1] * s, a[2] * s]
    })
}

impl Mesh {
    /// Validates and repairs raw attributes: refuses non-finite values, out-of-range indices
    /// and mismatched attribute counts; computes missing normals (area-weighted), repairs
    /// zero-length ones, normalizes the rest, counts degenerate triangles.
    pub fn from_parts(
        positions: Vec<[f32; 3]>,
        normals: Option<Vec<[f32; 3]>>,
        uvs: Option<Vec<[f32; 2]>>,
        indices: Vec<[u32; 3]>,
    ) -> Result<(Mesh, MeshReport), MeshError> {
        let n = positions.len();
        if indices.is_empty() {
            return Err(MeshError::Empty);
        }
        let non_finite = |it: &mut dyn Iterator<Item = f32>| it.filter(|v| !v.is_finite()).count();
        let count = non_finite(&mut positions.iter().flatten().copied());
        if count > 0 {
            return Err(MeshError::NonFinite { what: "positions", count });
        }
        let out_of_range = indices.iter().flatten().filter(|&&i| i as usize >= n).count();
        if out_of_range > 0 {
            return Err(MeshError::IndexOutOfRange { count: out_of_range, vertices: n });
        }
        let mut report = MeshReport { vertices: n, triangles: indices.len(), ..Default::default() };
        if let Some(normals) = &normals {
            if normals.len() != n {
                return Err(MeshError::AttributeCount { what: "normals", got: normals.len(), vertices: n });
            }
            let count = non_finite(&mut normals.iter().flatten().copied());
            if count > 0 {
                return Err(MeshError::NonFinite { what: "normals", count });
            }
        }
        let uvs = match uvs {
            Some(uvs) => {
                if uvs.len() != n {
                    return Err(MeshError::AttributeCount { what: "uvs", got: uvs.len(), vertices: n });
                }
                let count = non_finite(&mut uvs.iter().flatten().copied());
                if count > 0 {
                    return Err(MeshError::NonFinite { what: "uvs", count });
                }
                uvs
            }
            None => {
                report.missing_uvs = true;
                vec![[0.0; 2]; n]
            }
        };

        // Area-weighted vertex normals: the sum of the unnormalized face normals around a vertex.
        let mut weighted = vec![[0.0f32; 3]; n];
        for tri in &indices {
            let [a, b, c] = tri.map(|i| positions[i as usize]);
            let f = cross(sub(b, a), sub(c, a));
            if len2(f) == 0.0 {
                report.degenerate_triangles += 1;
            }
            for &i in tri {
                let w = &mut weighted[i as usize];
                for k in 0..3 {
                    w[k] += f[k];
                }
            }
        }
        let normals = match normals {
            None => {
                report.computed_normals = true;
                weighted
                    .iter()
                    .map(|&w| {
                        normalized(w).unwrap_or_else(|| {
                            report.unrepaired_zero_normals += 1;
                            [0.0; 3]
                        })
                    })
                    .collect()
            }
            Some(src) => src
                .iter()
                .zip(&weighted)
                .map(|(&s, &w)| match normalized(s) {
                    Some(v) => v,
                    None => match normalized(w) {
                        Some(v) => {
                            report.repaired_zero_normals += 1;
                            v
                        }
                        None => {
                            report.unrepaired_zero_normals += 1;
                            [0.0; 3]
                        }
                    },
                })
                .collect(),
        };
        Ok((Mesh { positions, normals, uvs, indices }, report))
    }

    /// Loads an OBJ file (all its models merged, triangulated, single index).
    pub fn load_obj(path: &Path) -> Result<(Mesh, MeshReport), MeshError> {
        Self::load_obj_with(path, NormalPolicy::Repair)
    }

    /// Loads an OBJ file with the given normal policy.
    pub fn load_obj_with(path: &Path, policy: NormalPolicy) -> Result<(Mesh, MeshReport), MeshError> {
        let opts = tobj::LoadOptions { triangulate: true, single_index: true, ..Default::default() };
        let (models, _materials) = tobj::load_obj(path, &opts).map_err(|e| MeshError::Obj(e.to_string()))?;
        let (mut mesh, report) = Self::from_tobj(models.clone())?;
        if policy == NormalPolicy::AsIs && !report.computed_normals {
            // Validation passed on the same data: only the normals differ.
            mesh.normals = models.into_iter().flat_map(|m| m.mesh.normals.chunks_exact(3).map(|n| [n[0], n[1], n[2]]).collect::<Vec<_>>()).collect();
        }
        Ok((mesh, report))
    }


    /// Parses OBJ text (for tests and fuzzing; material libraries are ignored).
    pub fn parse_obj(text: &[u8]) -> Result<(Mesh, MeshReport), MeshError> {
        let opts = tobj::LoadOptions { triangulate: true, single_index: true, ..Default::default() };
        let mut reader = std::io::BufReader::new(text);
        let (models, _) = tobj::load_obj_buf(&mut reader, &opts, |_| Err(tobj::LoadError::OpenFileFailed))
            .map_err(|e| MeshError::Obj(e.to_string()))?;
        Self::from_tobj(models)
    }

    fn from_tobj(models: Vec<tobj::Model>) -> Result<(Mesh, MeshReport), MeshError> {
        let (mut positions, mut normals, mut uvs, mut indices) = (vec![], vec![], vec![], vec![]);
        let (mut all_normals, mut all_uvs) = (true, true);
        for m in &models {
            let mesh = &m.mesh;
            let base = positions.len() as u64;
            let count = mesh.positions.len() / 3;
            positions.extend(mesh.positions.chunks_exact(3).map(|p| [p[0], p[1], p[2]]));
            if mesh.normals.len() == count * 3 {
                normals.extend(mesh.normals.chunks_exact(3).map(|p| [p[0], p[1], p[2]]));
            } else {
                all_normals = false;
            }
            if mesh.texcoords.len() == count * 2 {
                uvs.extend(mesh.texcoords.chunks_exact(2).map(|p| [p[0], p[1]]));
            } else {
                all_uvs = false;
            }
            for t in mesh.indices.chunks_exact(3) {
                // Offsets past u32 become out-of-range indices, reported by validation.
                let idx = |i: u32| u32::try_from(base + i as u64).unwrap_or(u32::MAX);
                indices.push([idx(t[0]), idx(t[1]), idx(t[2])]);
            }
        }
        Self::from_parts(positions, all_normals.then_some(normals), all_uvs.then_some(uvs), indices)
    }

    /// A copy with every vertex moved by `distance` along its (unit or zero) normal: the halo's
    /// inflated mesh, as the reference builds it and the realtime vertex shader computes it.
    /// The direction is `safe_normalize(normal)` (zero for a zero normal: the vertex stays).
    pub fn inflated(&self, distance: f32) -> Mesh {
        let mut m = self.clone();
        for (p, n) in m.positions.iter_mut().zip(&self.normals) {
            let d = crate::shading::safe_normalize(crate::real::V3::new(n[0], n[1], n[2]));
            p[0] += d.x * distance;
            p[1] += d.y * distance;
            p[2] += d.z * distance;
        }
        m
    }

    /// A copy with every triangle's winding reversed and normals flipped (a mesh seen from
    /// inside, such as the skybox).
    pub fn flipped(&self) -> Mesh {
        let mut m = self.clone();
        for t in &mut m.indices {
            t.swap(1, 2);
        }
        for n in &mut m.normals {
            *n = n.map(|v| -v);
        }
        m
    }

    /// Object-space bounding box `(min, max)`.
    pub fn bounds(&self) -> ([f32; 3], [f32; 3]) {
        let mut lo = [f32::INFINITY; 3];
        let mut hi = [f32::NEG_INFINITY; 3];
        for p in &self.positions {
            for k in 0..3 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        (lo, hi)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TRI: &str = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nvt 0 0\nvt 1 0\nvt 0 1\nf 1/1/1 2/2/1 3/3/1\n";

    #[test]
    fn obj_parse_triangle_has_attributes() {
        let (m, r) = Mesh::parse_obj(TRI.as_bytes()).unwrap();
        assert_eq!(m.indices.len(), 1);
        assert_eq!(m.normals, vec![[0.0, 0.0, 1.0]; 3]);
        assert!(r.is_clean(), "{r:?}");
    }

    #[test]
    fn obj_missing_normals_are_computed_area_weighted() {
        // Two triangles sharing vertex 0: a big one in z=0 and a small one in x=0.
        let obj = "v 0 0 0\nv 2 0 0\nv 0 2 0\nv 0 0 -0.1\nf 1 2 3\nf 1 3 4\n";
        let (m, r) = Mesh::parse_obj(obj.as_bytes()).unwrap();
        assert!(r.computed_normals && r.missing_uvs);
        let n0 = m.normals[0];
        // Weighted by area, the big face (+z, area 2) dominates the small one (−x·..., area 0.1).
        assert!(n0[2] > 0.99 && n0[0] < 0.0, "{n0:?}");
        assert!((len2(n0) - 1.0).abs() < 1e-6);
    }

    #[test]
    fn obj_zero_normals_repaired_and_counted() {
        let obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 0\nvn 0 0 2\nf 1//1 2//2 3//2\n";
        let (m, r) = Mesh::parse_obj(obj.as_bytes()).unwrap();
        assert_eq!(r.repaired_zero_normals, 1, "{r:?}");
        assert!(m.normals.iter().all(|n| (len2(*n) - 1.0).abs() < 1e-6), "{:?}", m.normals);
    }

    #[test]
    fn obj_normals_as_is_keeps_zero_and_short_normals() {
        let dir = std::env::temp_dir().join(format!("verity-asis-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("m.obj");
        std::fs::write(&p, "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 0\nvn 0 0 1e-20\nvn 0 0 2\nf 1//1 2//2 3//3\n").unwrap();
        let (m, r) = Mesh::load_obj_with(&p, NormalPolicy::AsIs).unwrap();
        assert_eq!(m.normals, vec![[0.0, 0.0, 0.0], [0.0, 0.0, 1e-20], [0.0, 0.0, 2.0]]);
        assert_eq!(r.repaired_zero_normals, 2, "the report still says what repair would have done");
        let (m, _) = Mesh::load_obj(&p).unwrap();
        assert!(m.normals.iter().all(|n| (len2(*n) - 1.0).abs() < 1e-6));
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn obj_degenerate_triangles_counted() {
        let obj = "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 4\n";
        let (m, r) = Mesh::parse_obj(obj.as_bytes()).unwrap();
        assert_eq!(r.degenerate_triangles, 1);
        // Vertex 2 only touches the degenerate face: its normal cannot be computed.
        assert_eq!(r.unrepaired_zero_normals, 1);
        assert_eq!(m.normals[2], [0.0; 3]);
    }

    #[test]
    fn obj_out_of_range_index_is_an_error() {
        let err = Mesh::from_parts(vec![[0.0; 3]; 3], None, None, vec![[0, 1, 7]]).unwrap_err();
        assert_eq!(err, MeshError::IndexOutOfRange { count: 1, vertices: 3 });
    }

    #[test]
    fn obj_non_finite_is_an_error() {
        let err = Mesh::from_parts(vec![[0.0, f32::NAN, 0.0], [1.0; 3], [0.0; 3]], None, None, vec![[0, 1, 2]]).unwrap_err();
        assert_eq!(err, MeshError::NonFinite { what: "positions", count: 1 });
        let obj = "v 0 0 0\nv 1 0 inf\nv 0 1 0\nf 1 2 3\n";
        assert!(matches!(Mesh::parse_obj(obj.as_bytes()), Err(MeshError::NonFinite { .. }) | Err(MeshError::Obj(_))));
    }

    #[test]
    fn obj_empty_and_garbage_are_errors_not_panics() {
        assert!(Mesh::parse_obj(b"").is_err());
        assert!(Mesh::parse_obj(b"f 1 2 3\n").is_err());
        assert!(Mesh::parse_obj(b"v a b c\nf 1 2 3\n").is_err());
        assert!(Mesh::parse_obj(&[0xff, 0xfe, 0x00, 0x41]).is_err());
    }

    #[test]
    fn suzanne_loads_with_documented_counts() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/models/suzanne.obj");
        let (m, r) = Mesh::load_obj(&path).unwrap();
        assert_eq!(m.indices.len(), 968);
        assert!(!r.computed_normals && !r.missing_uvs && r.degenerate_triangles == 0, "{r:?}");
        // Normals were written with 4 decimals: they are unit after loading.
        assert!(m.normals.iter().all(|n| (len2(*n) - 1.0).abs() < 1e-5));
        let (lo, hi) = m.bounds();
        assert!((hi[0] - 1.367).abs() < 2e-3 && (lo[1] + 0.984).abs() < 2e-3 && (hi[2] - 0.852).abs() < 2e-3, "{lo:?} {hi:?}");
    }

    #[test]
    fn inflated_moves_along_normals() {
        let (m, _) = Mesh::parse_obj(TRI.as_bytes()).unwrap();
        let h = m.inflated(0.1);
        for (a, b) in m.positions.iter().zip(&h.positions) {
            assert!((b[2] - a[2] - 0.1).abs() < 1e-7 && a[0] == b[0] && a[1] == b[1]);
        }
    }
}
