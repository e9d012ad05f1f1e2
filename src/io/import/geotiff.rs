//! Single-band GeoTIFF tiles (8- or 16-bit, uncompressed, LZW or Deflate) with their
//! georeferencing: the samples, the north-west corner and the pixel size. Native only: the
//! `tiff` crate is not built for the page.

#[cfg(not(target_arch = "wasm32"))]
use super::ImportError;

/// A single-band GeoTIFF: samples and its north-west corner and pixel size.
#[derive(Clone, Debug, PartialEq)]
pub struct GeoTiff {
    /// Columns.
    pub width: u32,
    /// Rows.
    pub height: u32,
    /// Samples, row by row from the north; 8-bit samples are scaled to 16 bits.
    pub samples: Vec<u16>,
    /// Projected coordinates of the top-left corner of the top-left pixel.
    pub corner: (f64, f64),
    /// Pixel size east and south, in CRS units (finite, `> 0`).
    pub pixel: (f64, f64),
    /// The EPSG code of the projected CRS, when the tile names one.
    pub epsg: Option<u16>,
}

/// Decodes a GeoTIFF tile, its size checked against [`crate::limits`] before decoding.
#[cfg(not(target_arch = "wasm32"))]
pub fn read_geotiff(bytes: &[u8]) -> Result<GeoTiff, ImportError> {
    /// TIFF tags of GeoTIFF georeferencing.
    const TAG_MODEL_PIXEL_SCALE: u16 = 33550;
    const TAG_MODEL_TIEPOINT: u16 = 33922;
    const TAG_GEO_KEY_DIRECTORY: u16 = 34735;
    /// GeoKey `ProjectedCSTypeGeoKey`: the EPSG code of a projected CRS.
    const GEOKEY_PROJECTED_CS: u16 = 3072;
    use tiff::decoder::{Decoder, DecodingResult};
    use tiff::tags::Tag;
    let err = |e: tiff::TiffError| ImportError::Image(format!("TIFF: {e}"));
    let mut d = Decoder::new(std::io::Cursor::new(bytes)).map_err(err)?;
    let (width, height) = d.dimensions().map_err(err)?;
    crate::limits::check_image(width.into(), height.into())
        .map_err(|e| ImportError::Image(format!("TIFF: {e}")))?;
    let n = width as usize * height as usize;
    let samples = match d.read_image().map_err(err)? {
        DecodingResult::U16(v) if v.len() == n => v,
        DecodingResult::U8(v) if v.len() == n => v.into_iter().map(|b| u16::from(b) << 8).collect(),
        _ => {
            return Err(ImportError::Image(
                "TIFF: expected one band of 8- or 16-bit samples".into(),
            ));
        }
    };
    let scale = d
        .get_tag_f64_vec(Tag::Unknown(TAG_MODEL_PIXEL_SCALE))
        .map_err(|_| ImportError::Image("TIFF: no GeoTIFF ModelPixelScale tag".into()))?;
    let tie = d
        .get_tag_f64_vec(Tag::Unknown(TAG_MODEL_TIEPOINT))
        .map_err(|_| ImportError::Image("TIFF: no GeoTIFF ModelTiepoint tag".into()))?;
    if scale.len() < 2 || tie.len() < 6 {
        return Err(ImportError::Image(
            "TIFF: malformed GeoTIFF georeferencing tags".into(),
        ));
    }
    let scale_ok = scale[..2].iter().all(|s| s.is_finite() && *s > 0.0);
    if !(scale_ok && tie[..6].iter().all(|t| t.is_finite())) {
        return Err(ImportError::Image(format!(
            "TIFF: the GeoTIFF pixel scale must be finite and > 0 and the tie point finite, got scale {:?} and tie point {:?}",
            &scale[..2],
            &tie[..6]
        )));
    }
    let keys = d
        .get_tag_u16_vec(Tag::Unknown(TAG_GEO_KEY_DIRECTORY))
        .unwrap_or_default();
    let epsg = keys
        .chunks_exact(4)
        .skip(1)
        .find(|k| k[0] == GEOKEY_PROJECTED_CS)
        .map(|k| k[3]);
    // The tie point maps raster (i, j) to (X, Y); the corner is raster (0, 0).
    let corner = (tie[3] - tie[0] * scale[0], tie[4] + tie[1] * scale[1]);
    Ok(GeoTiff {
        width,
        height,
        samples,
        corner,
        pixel: (scale[0], scale[1]),
        epsg,
    })
}
