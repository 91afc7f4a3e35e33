//! The WGSL structs that cross the CPU–GPU boundary have the Rust mirrors' layout, member by
//! member, as naga lays them out: the lighting block (336 bytes), the frame and object
//! uniforms, and the per-face components of Flat shading.

use std::mem::{offset_of, size_of};

use realtime::uniforms::{FrameUniform, ObjectUniform};
use scene::lighting::{LightRaw, LightingBlockRaw, MaterialRaw};

/// `(span, [(member, offset)])` of struct `name` in `source`.
fn layout(source: &str, name: &str) -> (u32, Vec<(String, u32)>) {
    let module = naga::front::wgsl::parse_str(source).unwrap_or_else(|e| panic!("{}", e.emit_to_string(source)));
    for (_, ty) in module.types.iter() {
        if ty.name.as_deref() == Some(name) {
            if let naga::TypeInner::Struct { members, span } = &ty.inner {
                return (*span, members.iter().map(|m| (m.name.clone().unwrap_or_default(), m.offset)).collect());
            }
        }
    }
    panic!("no struct {name} in the WGSL")
}

#[track_caller]
fn assert_layout(source: &str, name: &str, size: usize, offsets: &[(&str, usize)]) {
    let (span, members) = layout(source, name);
    assert_eq!(span as usize, size, "size of WGSL {name}: naga {span}, Rust {size}");
    let names: Vec<&str> = members.iter().map(|(n, _)| n.as_str()).collect();
    let expected: Vec<&str> = offsets.iter().map(|(n, _)| *n).collect();
    assert_eq!(names, expected, "members of WGSL {name} (field for field)");
    for ((member, got), (_, want)) in members.iter().zip(offsets) {
        assert_eq!(*got as usize, *want, "offset of {name}.{member}: naga {got}, Rust {want}");
    }
}

#[test]
fn lighting_block_wgsl_matches_rust_layout() {
    let src = realtime::shaders::LIGHTING;
    assert_layout(
        src,
        "LightingBlock",
        size_of::<LightingBlockRaw>(),
        &[
            ("material", offset_of!(LightingBlockRaw, material)),
            ("lights", offset_of!(LightingBlockRaw, lights)),
            ("light_model_ambient", offset_of!(LightingBlockRaw, light_model_ambient)),
            ("use_blinn", offset_of!(LightingBlockRaw, use_blinn)),
            ("use_spotlight", offset_of!(LightingBlockRaw, use_spotlight)),
            ("use_direct3d", offset_of!(LightingBlockRaw, use_direct3d)),
            ("spot_exponent", offset_of!(LightingBlockRaw, spot_exponent)),
            ("spot_opening_angle", offset_of!(LightingBlockRaw, spot_opening_angle)),
        ],
    );
    assert_eq!(size_of::<LightingBlockRaw>(), 336);
    assert_layout(
        src,
        "Material",
        size_of::<MaterialRaw>(),
        &[
            ("emission", offset_of!(MaterialRaw, emission)),
            ("ambient", offset_of!(MaterialRaw, ambient)),
            ("diffuse", offset_of!(MaterialRaw, diffuse)),
            ("specular", offset_of!(MaterialRaw, specular)),
            ("shininess", offset_of!(MaterialRaw, shininess)),
        ],
    );
    assert_layout(
        src,
        "Light",
        size_of::<LightRaw>(),
        &[
            ("ambient", offset_of!(LightRaw, ambient)),
            ("diffuse", offset_of!(LightRaw, diffuse)),
            ("specular", offset_of!(LightRaw, specular)),
            ("position", offset_of!(LightRaw, position)),
            ("spot_direction", offset_of!(LightRaw, spot_direction)),
        ],
    );
    // The array stride of `lights` is the Rust struct's size.
    let module = naga::front::wgsl::parse_str(src).expect("parse");
    let stride = module.types.iter().find_map(|(_, t)| match t.inner {
        naga::TypeInner::Array { stride, size: naga::ArraySize::Constant(n), .. } if n.get() == 3 => Some(stride),
        _ => None,
    });
    assert_eq!(stride, Some(size_of::<LightRaw>() as u32), "stride of lights: array<Light, 3>");
}

#[test]
fn uniforms_wgsl_match_rust_layout() {
    let src = realtime::shaders::COMMON;
    assert_layout(
        src,
        "Frame",
        size_of::<FrameUniform>(),
        &[
            ("clip_from_view", offset_of!(FrameUniform, clip_from_view)),
            ("view_from_world", offset_of!(FrameUniform, view_from_world)),
            ("view_depth_range", offset_of!(FrameUniform, view_depth_range)),
        ],
    );
    assert_layout(
        src,
        "Object",
        size_of::<ObjectUniform>(),
        &[
            ("clip_from_object", offset_of!(ObjectUniform, clip_from_object)),
            ("view_from_object", offset_of!(ObjectUniform, view_from_object)),
            ("normal_matrix", offset_of!(ObjectUniform, normal_matrix)),
            ("color", offset_of!(ObjectUniform, color)),
            ("halo_color", offset_of!(ObjectUniform, halo_color)),
            ("halo_thickness", offset_of!(ObjectUniform, halo_thickness)),
            ("object_id", offset_of!(ObjectUniform, object_id)),
            ("halo_bit", offset_of!(ObjectUniform, halo_bit)),
            ("marker", offset_of!(ObjectUniform, marker)),
        ],
    );
}

#[test]
fn flat_face_components_stride_matches_buffer() {
    let (span, _) = layout(realtime::shaders::LIGHTING, "FlatFace");
    assert_eq!(span as u64, realtime::flat::FACE_BYTES, "bytes per face of the Flat faces buffer");
}
