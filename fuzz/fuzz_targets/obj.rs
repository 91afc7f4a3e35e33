//! Fuzzes the OBJ loader (tobj plus Verity's validation and repair): any bytes give a mesh with
//! consistent attributes or an error, never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok((mesh, report)) = scene::Mesh::parse_obj(data) {
        let n = mesh.positions.len();
        assert_eq!(mesh.normals.len(), n);
        assert_eq!(mesh.uvs.len(), n);
        assert!(mesh.indices.iter().flatten().all(|&i| (i as usize) < n));
        assert!(mesh.positions.iter().flatten().all(|v| v.is_finite()));
        assert_eq!(report.triangles, mesh.indices.len());
        let _ = mesh.inflated(0.1);
    }
});
