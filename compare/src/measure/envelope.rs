//! The driver's freedom as a bound: a reference frame that comes with an envelope (the lowest
//! and highest colour per pixel and channel a conformant implementation may draw there,
//! `reference::render_envelope`) is compared through its point nearest to the test frame. A
//! test pixel inside the envelope then agrees exactly; one outside it is measured from the
//! envelope's nearest edge, in every metric alike (the interior share, FLIP, each region), for
//! the gate, `compare explain` and `compare grade`.

use scene::Image;

/// Per pixel and colour channel, `test` clamped to `[min(low, reference), max(high,
/// reference)]`: the colour of the envelope nearest to the test's (the reference's own is
/// inside the envelope by construction, up to each end's rounding, so it widens the envelope
/// where that rounding put it a step outside). Alpha is the reference's. All four images are
/// RGBA8 of one size.
pub fn nearest(test: &Image, reference: &Image, low: &Image, high: &Image) -> Image {
    assert!(
        [test, low, high].iter().all(|i| (i.width, i.height) == (reference.width, reference.height)),
        "the envelope and both frames have one size"
    );
    let mut out = reference.clone();
    for (i, o) in out.rgba.iter_mut().enumerate() {
        if i % 4 == 3 {
            continue;
        }
        let (lo, hi) = (low.rgba[i].min(*o), high.rgba[i].max(*o));
        *o = test.rgba[i].clamp(lo, hi);
    }
    out
}

/// The envelope's ends as offsets from the frame they were rendered around (`low − frame`,
/// `high − frame`, per pixel and colour channel, alpha 0), so that one envelope, measured once
/// on the contract's frame, can bound the frames of hypotheses that leave the mipmapped
/// lookups alone (`compare explain`): [`apply_offsets`] carries it to another frame.
pub fn offsets(frame: &Image, low: &Image, high: &Image) -> Vec<[i16; 2]> {
    frame.rgba.iter().zip(low.rgba.iter().zip(&high.rgba)).enumerate().map(|(i, (&c, (&l, &h)))| if i % 4 == 3 { [0, 0] } else { [l.min(c) as i16 - c as i16, h.max(c) as i16 - c as i16] }).collect()
}

/// [`nearest`] for a frame `reference` whose envelope is the one of [`offsets`] moved onto it:
/// `test` clamped to `[reference + low, reference + high]` (within 0..=255) per channel.
pub fn apply_offsets(test: &[u8], reference: &[u8], offsets: &[[i16; 2]]) -> Vec<u8> {
    assert!(test.len() == reference.len() && offsets.len() == reference.len(), "one size");
    reference
        .iter()
        .zip(test)
        .zip(offsets)
        .map(|((&r, &t), &[lo, hi])| {
            let (lo, hi) = ((r as i16 + lo).clamp(0, 255) as u8, (r as i16 + hi).clamp(0, 255) as u8);
            t.clamp(lo, hi)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn one(c: [u8; 3]) -> Image {
        Image { width: 1, height: 1, rgba: vec![c[0], c[1], c[2], 255] }
    }

    #[test]
    fn a_test_pixel_inside_the_envelope_is_the_reference_and_outside_its_nearest_edge() {
        let (reference, low, high) = (one([100, 100, 100]), one([90, 95, 100]), one([110, 100, 120]));
        // Red inside (105 in 90..=110), green above (130 > 100), blue below (80 < 100).
        let got = nearest(&one([105, 130, 80]), &reference, &low, &high);
        assert_eq!(got.rgba, vec![105, 100, 100, 255]);
    }

    #[test]
    fn an_end_rounded_past_the_reference_widens_to_it() {
        // The low end one step above the reference (each end is rounded on its own).
        let got = nearest(&one([99, 0, 0]), &one([99, 0, 0]), &one([100, 0, 0]), &one([104, 0, 0]));
        assert_eq!(got.rgba[0], 99);
    }

    #[test]
    fn offsets_moved_onto_the_same_frame_are_nearest() {
        let (reference, low, high, test) = (one([100, 10, 250]), one([90, 10, 240]), one([110, 12, 255]), one([120, 11, 200]));
        let o = offsets(&reference, &low, &high);
        assert_eq!(o[..3], [[-10, 10], [0, 2], [-10, 5]]);
        assert_eq!(apply_offsets(&test.rgba, &reference.rgba, &o), nearest(&test, &reference, &low, &high).rgba);
        // Moved onto a brighter frame, clamped to 255.
        assert_eq!(apply_offsets(&[255, 0, 0, 255], &[250, 0, 0, 255], &o)[0], 255);
    }
}
