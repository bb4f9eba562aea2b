//! Writing masks as users load them: `.npy` (`uint8`, shape `(n,)` or `(rows, cols)`, C order;
//! `numpy.load` reads it), `.png` (open cells white, closed black, each cell a square of pixels),
//! `.csv` (comma-separated rows) and any other name as text (space-separated rows, which
//! `numpy.loadtxt` and `umbra mask check` read). Files are written atomically.

use super::{Mask, MaskError};

/// Pixels per cell in a PNG: cells are enlarged to make the image about 512 pixels across
/// (at least one pixel per cell).
pub fn png_scale(mask: &Mask) -> u32 {
    (512 / mask.rows.max(mask.cols).max(1)).max(1) as u32
}

/// The bytes of a mask file in the format its extension names.
pub fn encode(path: &std::path::Path, mask: &Mask) -> Result<Vec<u8>, MaskError> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .unwrap_or_default();
    match ext.as_str() {
        "npy" => Ok(super::npy::to_npy(mask)),
        "png" => {
            let s = png_scale(mask);
            let (w, h) = (mask.cols as u32 * s, mask.rows as u32 * s);
            let img = image::GrayImage::from_fn(w, h, |x, y| {
                let cell = mask.cells[(y / s) as usize * mask.cols + (x / s) as usize];
                image::Luma([if cell == 1 { 255 } else { 0 }])
            });
            let mut out = std::io::Cursor::new(Vec::new());
            img.write_to(&mut out, image::ImageOutputFormat::Png)
                .map_err(|e| MaskError::Write(format!("cannot encode the PNG: {e}")))?;
            Ok(out.into_inner())
        }
        _ => {
            let sep = if ext == "csv" { "," } else { " " };
            let mut s = String::with_capacity(mask.cells.len() * 2 + mask.rows);
            for row in mask.cells.chunks(mask.cols) {
                let line: Vec<&str> = row.iter().map(|&b| if b == 1 { "1" } else { "0" }).collect();
                s.push_str(&line.join(sep));
                s.push('\n');
            }
            Ok(s.into_bytes())
        }
    }
}

/// Write a mask atomically in the format its extension names (see [`encode`]).
pub fn write_mask(path: &std::path::Path, mask: &Mask) -> Result<(), MaskError> {
    let bytes = encode(path, mask)?;
    crate::io::atomic_write(path, &bytes).map_err(|e| MaskError::Write(format!("cannot write {}: {e}", path.display())))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_and_npy_read_back() {
        let m = Mask::new(3, 4, vec![1, 0, 1, 1, 0, 0, 1, 0, 1, 1, 1, 0]).unwrap();
        for name in ["m.txt", "m.csv"] {
            let bytes = encode(std::path::Path::new(name), &m).unwrap();
            assert_eq!(
                super::super::parse_text(std::str::from_utf8(&bytes).unwrap()).unwrap(),
                m
            );
        }
        let bytes = encode(std::path::Path::new("m.npy"), &m).unwrap();
        assert_eq!(super::super::npy::parse_npy(&bytes).unwrap(), m);
        let png = encode(std::path::Path::new("m.png"), &m).unwrap();
        let img = image::load_from_memory(&png).unwrap().to_luma8();
        let s = png_scale(&m);
        assert_eq!((img.width(), img.height()), (4 * s, 3 * s));
        assert_eq!(img.get_pixel(0, 0).0[0], 255);
        assert_eq!(img.get_pixel(s, 0).0[0], 0);
    }
}
