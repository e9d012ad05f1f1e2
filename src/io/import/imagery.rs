//! Satellite imagery for a map's background: 16-bit bands stretched to 8 bits, PNG encoding.

use super::ImportError;

/// Lower percentile of the default contrast stretch.
pub const STRETCH_LOW_PERCENTILE: f64 = 2.0;
/// Upper percentile of the default contrast stretch.
pub const STRETCH_HIGH_PERCENTILE: f64 = 98.0;

/// Maps 16-bit samples linearly to 8 bits so that the `low`..`high` percentiles span 0..255.
///
/// Zero samples are taken as "no data": they stay 0 and do not count for the percentiles.
/// Samples below the low percentile clip to 0, above the high one to 255.
pub fn stretch_to_u8(samples: &[u16], low: f64, high: f64) -> Vec<u8> {
    let (lo, hi) = percentile_bounds(samples, low, high);
    let span = f64::from(hi.saturating_sub(lo).max(1));
    samples
        .iter()
        .map(|&v| {
            if v == 0 {
                0
            } else {
                ((f64::from(v.saturating_sub(lo)) / span) * 255.0)
                    .round()
                    .min(255.0) as u8
            }
        })
        .collect()
}

/// The sample values at two percentiles of the non-zero samples (by histogram).
pub fn percentile_bounds(samples: &[u16], low: f64, high: f64) -> (u16, u16) {
    let mut histogram = vec![0u64; 1 << 16];
    for &v in samples.iter().filter(|&&v| v != 0) {
        histogram[usize::from(v)] += 1;
    }
    let total: u64 = histogram.iter().sum();
    let at = |pct: f64| {
        let rank = ((pct / 100.0) * total as f64).ceil().max(1.0) as u64;
        let mut seen = 0;
        histogram.iter().position(|&n| {
            seen += n;
            seen >= rank
        })
    };
    let lo = at(low).unwrap_or(0) as u16;
    let hi = at(high).unwrap_or(usize::from(u16::MAX)) as u16;
    (lo, hi.max(lo))
}

/// An 8-bit grey image as PNG bytes, rows from the top.
pub fn encode_gray_png(width: u32, height: u32, pixels: &[u8]) -> Result<Vec<u8>, ImportError> {
    encode_png(width, height, pixels, png::ColorType::Grayscale)
}

/// An 8-bit RGBA image as PNG bytes, rows from the top.
pub fn encode_rgba_png(width: u32, height: u32, pixels: &[u8]) -> Result<Vec<u8>, ImportError> {
    encode_png(width, height, pixels, png::ColorType::Rgba)
}

fn encode_png(
    width: u32,
    height: u32,
    pixels: &[u8],
    color: png::ColorType,
) -> Result<Vec<u8>, ImportError> {
    let mut out = Vec::new();
    let mut encoder = png::Encoder::new(&mut out, width, height);
    encoder.set_color(color);
    encoder.set_depth(png::BitDepth::Eight);
    encoder.set_compression(png::Compression::High);
    let mut writer = encoder
        .write_header()
        .map_err(|e| ImportError::Image(e.to_string()))?;
    writer
        .write_image_data(pixels)
        .map_err(|e| ImportError::Image(e.to_string()))?;
    writer
        .finish()
        .map_err(|e| ImportError::Image(e.to_string()))?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percentiles_of_a_ramp_are_where_they_should_be() {
        let ramp: Vec<u16> = (1..=1000).collect();
        assert_eq!(percentile_bounds(&ramp, 2.0, 98.0), (20, 980));
        let out = stretch_to_u8(&ramp, 2.0, 98.0);
        assert_eq!((out[0], out[19], out[979], out[999]), (0, 0, 255, 255));
        assert_eq!(out[499], ((480.0 / 960.0) * 255.0_f64).round() as u8);
    }

    #[test]
    fn no_data_stays_black_and_a_flat_band_does_not_divide_by_zero() {
        assert_eq!(stretch_to_u8(&[0, 7, 7, 0], 2.0, 98.0), vec![0, 0, 0, 0]);
        assert!(stretch_to_u8(&[], 2.0, 98.0).is_empty());
    }

    #[test]
    fn png_encodes_and_decodes_back() {
        let pixels: Vec<u8> = (0..12).map(|i| i * 20).collect();
        let bytes = encode_gray_png(4, 3, &pixels).unwrap();
        let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
        let mut reader = decoder.read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size().unwrap()];
        let info = reader.next_frame(&mut buf).unwrap();
        assert_eq!((info.width, info.height), (4, 3));
        assert_eq!(&buf[..12], &pixels[..]);
    }
}
