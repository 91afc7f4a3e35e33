// The lighting block as bound for lit pipelines, and the view-space inputs of the equation.

@group(2) @binding(0) var<uniform> block: LightingBlock;

// The block's lights moved into view space (positions by view_from_world; spot axes
// D = safe_normalize(mat3(view_from_world) · −spot_direction), only with a spot model).
fn view_light(l: Light) -> ShadingLight {
    let m = frame.view_from_world;
    var axis = vec3<f32>(0.0);
    if SPOT_MODEL != SPOT_OFF {
        let rot = mat3x3<f32>(m[0].xyz, m[1].xyz, m[2].xyz);
        var dir = -l.spot_direction;
        if mistake(M_SPOT_DIR_NOT_NEGATED) {
            dir = l.spot_direction;
        }
        axis = safe_normalize(rot * dir);
        if mistake(M_WORLD_SPACE_LIGHTS) || mistake(M_SPOT_AXIS_WORLD_SPACE) {
            axis = safe_normalize(dir);
        }
    }
    var position = (m * vec4<f32>(l.position, 1.0)).xyz;
    if mistake(M_WORLD_SPACE_LIGHTS) || mistake(M_LIGHT_POSITION_WORLD_SPACE) {
        position = l.position;
    }
    return ShadingLight(l.ambient, l.diffuse, l.specular, position, axis);
}

// An object normal in view space, `normal_matrix · n`, not normalized (E19: that is done after
// rasterization).
fn object_normal_view(n: vec3<f32>) -> vec3<f32> {
    if mistake(M_NO_NORMAL_MATRIX) {
        let m = object.view_from_object;
        return mat3x3<f32>(m[0].xyz, m[1].xyz, m[2].xyz) * n;
    }
    if mistake(M_N_OBJECT_SPACE) {
        return n;
    }
    if mistake(M_NORMALIZE_BEFORE_RASTER) {
        return safe_normalize(object.normal_matrix * n);
    }
    return object.normal_matrix * n;
}

fn view_lights() -> array<ShadingLight, 3> {
    return array<ShadingLight, 3>(view_light(block.lights[0]), view_light(block.lights[1]), view_light(block.lights[2]));
}

fn block_settings() -> ShadingSettings {
    var cos_cutoff = 1.0;
    if SPOT_MODEL != SPOT_OFF {
        cos_cutoff = spot_cos_cutoff(block.spot_opening_angle);
        // The opening in degrees taken as radians, or read as the cone's full angle.
        if mistake(M_SPOT_CUTOFF_IN_RADIANS) {
            cos_cutoff = cos(block.spot_opening_angle);
        } else if mistake(M_SPOT_OPENING_HALVED) {
            cos_cutoff = spot_cos_cutoff(block.spot_opening_angle * 0.5);
        }
    }
    return ShadingSettings(block.light_model_ambient, block.spot_exponent, cos_cutoff);
}

// The spot factor of each light at view-space point `p` (1 with the spot model off): what the
// spot views show.
fn view_spots(p: vec3<f32>) -> vec3<f32> {
    let lights = view_lights();
    let s = block_settings();
    return vec3<f32>(
        spot_factor(safe_normalize(lights[0].position - p), lights[0], s),
        spot_factor(safe_normalize(lights[1].position - p), lights[1], s),
        spot_factor(safe_normalize(lights[2].position - p), lights[2], s),
    );
}

// The world-space position of view-space point `p`: the view matrix is rigid (a rotation R and
// a translation t), so world = Rᵀ·(p − t). Only the mistakes of the point's space read it.
fn world_of_view(p: vec3<f32>) -> vec3<f32> {
    let m = frame.view_from_world;
    let r = mat3x3<f32>(m[0].xyz, m[1].xyz, m[2].xyz);
    return transpose(r) * (p - m[3].xyz);
}

// The four components at a view-space point with the block's material and lights.
fn block_components(p: vec3<f32>, n: vec3<f32>) -> Components {
    var pw = p;
    if mistake(M_O_WORLD_SPACE) || mistake(M_P_WORLD_SPACE) {
        pw = world_of_view(p);
    }
    return light_components_at(p, pw, n, block.material, view_lights(), block_settings());
}
