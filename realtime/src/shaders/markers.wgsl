// What the drawn object changes in the lit equation, for the lit draw modules (Phong, Gouraud,
// Flat): composed after common.wgsl (the object uniform) and lighting.wgsl (Components, MUTANT).

// The components of the object being drawn: a light marker lit by the `markers-lit` variant
// takes its light's diffuse colour (its unlit colour) as the emission, the model's material for
// the rest.
fn object_components(c: Components) -> Components {
    var out = c;
    if mistake(M_MARKERS_LIT) && object.marker != 0u {
        out.emission = object.color.rgb;
    }
    return out;
}
