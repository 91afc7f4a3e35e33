//! The mistakes of the geometry: the halo meshes' inflation and the alpha test's threshold
//! (a property of each query: one frame's Embree scenes serve every threshold).

use scene::mutants::Mutant::*;
use scene::mutants::Mutants;
use scene::Mesh;

/// The highest threshold [`alpha_threshold`] gives (the alpha-threshold mistake's): the frame's
/// Embree scenes install an alpha test wherever a texture can discard below it, so that one
/// geometry serves the contract and every mistake (the threshold is the query's).
pub const HIGHEST_ALPHA_THRESHOLD: f64 = 0.5;

/// The alpha below which a texel is discarded with mistake `m` (`None`: nothing is), in a
/// scene whose formula says `threshold` (`scene::Formula::alpha_threshold`, the statement's
/// 0.3 unless a parameter sets it; rounded to f32, as the GPU compares).
pub fn alpha_threshold(threshold: f64, m: Mutants) -> Option<f64> {
    if m.has(NoAlphaDiscard) {
        None
    } else if m.has(AlphaThreshold05) {
        Some(0.5)
    } else {
        Some(threshold as f32 as f64)
    }
}

/// The halo mesh of `mesh` inflated by `thickness` with mistake `m`: along the normal as
/// stored, or by 1.2 times the thickness (the contract: `Mesh::inflated`).
pub fn inflated(mesh: &Mesh, thickness: f32, m: Mutants) -> Mesh {
    let thickness = if m.has(HaloThickness012) { 1.2 * thickness } else { thickness };
    let mut out = mesh.clone();
    if m.has(HaloScaledNotInflated) {
        for p in out.positions.iter_mut() {
            for c in p.iter_mut() {
                *c *= 1.0 + thickness;
            }
        }
        return out;
    }
    if !m.has(HaloNormalUnnormalized) {
        return mesh.inflated(thickness);
    }
    for (p, n) in out.positions.iter_mut().zip(&mesh.normals) {
        for k in 0..3 {
            p[k] += n[k] * thickness;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use scene::mutants::Mutant;

    /// The statement's threshold.
    const T: f64 = scene::Formula::STATEMENT.alpha_threshold;

    fn one(m: Mutant) -> Mutants {
        Mutants::from(m)
    }

    #[test]
    fn alpha_and_halo_meshes() {
        assert_eq!(alpha_threshold(T, Mutants::NONE), Some(0.3f32 as f64));
        assert_eq!(alpha_threshold(T, one(Mutant::AlphaThreshold05)), Some(0.5));
        assert_eq!(alpha_threshold(T, one(Mutant::NoAlphaDiscard)), None);
        let (mut mesh, _) = Mesh::parse_obj(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\n".as_slice()).unwrap();
        // Normals as stored may be of any length (a mesh built in code, a loader that does not
        // normalize).
        for n in &mut mesh.normals {
            *n = [0.0, 0.0, 2.0];
        }
        let z = |m: Mutants| inflated(&mesh, 0.1, m).positions[0][2];
        assert!((z(Mutants::NONE) - 0.1).abs() < 1e-7, "along the unit normal");
        assert!((z(one(Mutant::HaloThickness012)) - 0.12).abs() < 1e-7);
        assert!((z(one(Mutant::HaloNormalUnnormalized)) - 0.2).abs() < 1e-7, "along the stored normal of length 2");
    }

    #[test]
    fn no_alpha_threshold_is_above_the_highest() {
        let thresholds: Vec<f64> = Mutant::ALL.iter().filter_map(|&m| alpha_threshold(T, Mutants::NONE.with(m))).collect();
        assert!(thresholds.iter().all(|&t| t <= HIGHEST_ALPHA_THRESHOLD), "{thresholds:?}");
        assert!(thresholds.contains(&HIGHEST_ALPHA_THRESHOLD), "the bound is one of the thresholds, not a guess above them");
        let (_, fitted) = scene::Param::AlphaThreshold.range(T);
        assert!(fitted <= HIGHEST_ALPHA_THRESHOLD, "the fitted threshold stays within what the geometry's alpha tests serve");
    }
}
