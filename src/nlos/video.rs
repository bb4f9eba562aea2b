//! Floor videos as users save them, and the space-time picture of a 1D reconstruction.
//!
//! A video is `.npy` of shape `(T, H, W)` (grey) or `(T, H, W, 3)` (colour), any numeric dtype,
//! either order; or a folder of PNG frames (sorted by file name; 8- or 16-bit grey or colour).
//! Every frame must be the same size and every value finite; a refusal names the frame (and the
//! pixel) at fault. Values are kept as given (no rescaling).

use std::path::Path;

/// The most values a video may hold (`T H W C`): 2^26 (for example 256 frames of 512 x 512),
/// 512 MiB as `f64`; reading, simulating or reconstructing one peaks near three times that.
pub const MAX_VIDEO_VALUES: usize = 1 << 26;

/// A video, frame after frame, each frame row-major with the channels innermost.
#[derive(Debug, Clone, PartialEq)]
pub struct Video {
    /// Frames `T`.
    pub frames: usize,
    /// Height `H`.
    pub rows: usize,
    /// Width `W`.
    pub cols: usize,
    /// Channels: 1 (grey) or 3 (colour).
    pub channels: usize,
    /// `T H W C` values.
    pub values: Vec<f64>,
}

/// Why a video was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct VideoError(pub String);

impl Video {
    /// Check the sizes and that every value is finite (naming the first bad frame and pixel).
    pub fn new(
        frames: usize,
        rows: usize,
        cols: usize,
        channels: usize,
        values: Vec<f64>,
    ) -> Result<Video, VideoError> {
        if frames == 0 || rows == 0 || cols == 0 {
            return Err(VideoError(format!(
                "the video is empty ({frames} frames of {rows} x {cols})"
            )));
        }
        if channels != 1 && channels != 3 {
            return Err(VideoError(format!(
                "{channels} channels: a video is grey (T, H, W) or colour (T, H, W, 3)"
            )));
        }
        if frames * rows * cols * channels != values.len() {
            return Err(VideoError(format!(
                "{} values do not make {frames} frames of {rows} x {cols} x {channels}",
                values.len()
            )));
        }
        if let Some(at) = values.iter().position(|v| !v.is_finite()) {
            let per = rows * cols * channels;
            let (t, p) = (at / per, at % per / channels);
            return Err(VideoError(format!(
                "frame {t}, pixel (row {}, column {}) is {}: every value must be a finite number",
                p / cols,
                p % cols,
                crate::display::num(values[at])
            )));
        }
        Ok(Video {
            frames,
            rows,
            cols,
            channels,
            values,
        })
    }

    /// Channel `c` as a grey video (`T H W` values).
    pub fn channel(&self, c: usize) -> Vec<f64> {
        self.values.iter().skip(c).step_by(self.channels).copied().collect()
    }
}

/// Read a video from a `.npy` file or a folder of PNG frames (module docs).
pub fn read_video(path: &Path) -> Result<Video, VideoError> {
    if path.is_dir() {
        return read_png_folder(path);
    }
    let bytes = crate::io::read_limited(path, (MAX_VIDEO_VALUES as u64) * 8 + 4096)
        .map_err(|e| VideoError(format!("{}: {e}", path.display())))?;
    let (shape, values) = crate::mask::npy::parse_npy_nd(&bytes, MAX_VIDEO_VALUES, |s| match s {
        [_, _, _] => Ok(()),
        [_, _, _, 3] => Ok(()),
        s => Err(crate::mask::MaskError::Shape(format!(
            "the array has shape {s:?}; a video is (T, H, W) or (T, H, W, 3)"
        ))),
    })
    .map_err(|e| match e {
        crate::mask::MaskError::TooLarge { cells } => VideoError(format!(
            "{}: the video holds {cells} values, above the {MAX_VIDEO_VALUES} a video may hold",
            path.display()
        )),
        e => VideoError(format!("{}: {e}", path.display())),
    })?;
    let channels = if shape.len() == 4 { 3 } else { 1 };
    Video::new(shape[0], shape[1], shape[2], channels, values)
        .map_err(|e| VideoError(format!("{}: {e}", path.display())))
}

fn read_png_folder(dir: &Path) -> Result<Video, VideoError> {
    let mut names: Vec<std::path::PathBuf> = std::fs::read_dir(dir)
        .map_err(|e| VideoError(format!("{}: {e}", dir.display())))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x.eq_ignore_ascii_case("png")))
        .collect();
    names.sort();
    if names.is_empty() {
        return Err(VideoError(format!("{} holds no .png frames", dir.display())));
    }
    let mut values = vec![];
    let (mut size, mut channels) = (None, 1usize);
    for (t, name) in names.iter().enumerate() {
        let bytes = crate::io::read_limited(name, 256 << 20)
            .map_err(|e| VideoError(format!("frame {t} ({}): {e}", name.display())))?;
        let reader = image::io::Reader::with_format(std::io::Cursor::new(&bytes), image::ImageFormat::Png);
        let (w, h) = reader
            .into_dimensions()
            .map_err(|e| VideoError(format!("frame {t} ({}) is not a readable PNG: {e}", name.display())))?;
        let (w, h) = (w as usize, h as usize);
        // Bound the decoded size from the header before decoding.
        if (w * h * 3).saturating_mul(names.len()) > MAX_VIDEO_VALUES {
            return Err(VideoError(format!(
                "frame {t} ({}) is {w} x {h}: {} such frames exceed the {MAX_VIDEO_VALUES} values a video may hold",
                name.display(),
                names.len()
            )));
        }
        let img = image::load_from_memory_with_format(&bytes, image::ImageFormat::Png)
            .map_err(|e| VideoError(format!("frame {t} ({}) is not a readable PNG: {e}", name.display())))?;
        let colour = img.color().has_color();
        match size {
            None => {
                size = Some((h, w));
                channels = if colour { 3 } else { 1 };
            }
            Some(_) if (channels == 3) != colour => {
                return Err(VideoError(format!(
                    "frame {t} ({}) is {} but frame 0 is {}: every frame must be grey, or every frame colour",
                    name.display(),
                    if colour { "colour" } else { "grey" },
                    if channels == 3 { "colour" } else { "grey" }
                )))
            }
            Some((h0, w0)) if (h0, w0) != (h, w) => {
                return Err(VideoError(format!(
                    "frame {t} ({}) is {h} x {w} (rows x columns) but frame 0 is {h0} x {w0}: every frame must be the same size",
                    name.display()
                )))
            }
            _ => {}
        }
        if channels == 3 {
            values.extend(img.to_rgb16().into_raw().into_iter().map(|v| v as f64 / 257.0));
        } else {
            values.extend(img.to_luma16().into_raw().into_iter().map(|v| v as f64 / 257.0));
        }
    }
    let (h, w) = size.unwrap_or((0, 0));
    Video::new(names.len(), h, w, channels, values)
}

/// PNG bytes of a space-time picture: one row per frame (time down), one column per angular
/// bin (angle across, `0` to `90` degrees), grey from the smallest value (black) to the largest
/// (white), with labelled axes and a title.
pub fn space_time_png(rows: &[Vec<f64>], title: &str) -> Result<Vec<u8>, crate::plot::PlotError> {
    use plotters::prelude::*;
    let err = |e: &dyn std::fmt::Display| crate::plot::PlotError::Draw(e.to_string());
    crate::plot::ensure_font();
    let t = rows.len();
    let m = rows.first().map_or(0, |r| r.len());
    if t == 0 || m == 0 {
        return Err(crate::plot::PlotError::Data(
            "a space-time picture needs at least one frame and one bin".into(),
        ));
    }
    let (lo, hi) = rows
        .iter()
        .flatten()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
    let span = if hi > lo { hi - lo } else { 1.0 };
    let (cw, ch) = ((720 / m).clamp(1, 8) as i32, (480 / t).clamp(1, 8) as i32);
    let (left, top, bottom, right) = (70i32, 40i32, 50i32, 20i32);
    let (w, h) = (
        (left + m as i32 * cw + right) as u32,
        (top + t as i32 * ch + bottom) as u32,
    );
    let mut rgb = vec![255u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
        root.draw(&Text::new(title.to_string(), (left, 10), ("sans-serif", 14)))
            .map_err(|e| err(&e))?;
        for (ti, row) in rows.iter().enumerate() {
            for (j, &v) in row.iter().enumerate() {
                let g = (255.0 * ((v - lo) / span).clamp(0.0, 1.0)).round() as u8;
                let (x, y) = (left + j as i32 * cw, top + ti as i32 * ch);
                root.draw(&Rectangle::new([(x, y), (x + cw, y + ch)], RGBColor(g, g, g).filled()))
                    .map_err(|e| err(&e))?;
            }
        }
        let (x1, y1) = (left + m as i32 * cw, top + t as i32 * ch);
        root.draw(&Rectangle::new([(left - 1, top - 1), (x1, y1)], BLACK))
            .map_err(|e| err(&e))?;
        for deg in [0, 30, 60, 90] {
            let x = left + (deg as f64 / 90.0 * (m as i32 * cw) as f64) as i32;
            root.draw(&Text::new(format!("{deg}"), (x - 6, y1 + 4), ("sans-serif", 12)))
                .map_err(|e| err(&e))?;
        }
        root.draw(&Text::new(
            "angle around the corner (degrees)",
            (left, y1 + 22),
            ("sans-serif", 12),
        ))
        .map_err(|e| err(&e))?;
        root.draw(&Text::new("frame 0", (4, top), ("sans-serif", 12)))
            .map_err(|e| err(&e))?;
        root.draw(&Text::new(format!("frame {}", t - 1), (4, y1 - 12), ("sans-serif", 12)))
            .map_err(|e| err(&e))?;
        root.draw(&Text::new("time", (4, top + (y1 - top) / 2), ("sans-serif", 12)))
            .map_err(|e| err(&e))?;
        root.present().map_err(|e| err(&e))?;
    }
    let img = image::RgbImage::from_raw(w, h, rgb)
        .ok_or_else(|| crate::plot::PlotError::Draw("image buffer of the wrong size".into()))?;
    let mut out = std::io::Cursor::new(Vec::new());
    img.write_to(&mut out, image::ImageOutputFormat::Png)
        .map_err(|e| err(&e))?;
    Ok(out.into_inner())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn npy_videos_of_both_orders_and_bad_ones() {
        let values: Vec<f64> = (0..24).map(|v| v as f64).collect();
        let c = crate::mask::npy::f64_npy(&[2, 3, 4], &values);
        let dir = std::env::temp_dir().join(format!("umbra-video-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("c.npy");
        std::fs::write(&p, &c).unwrap();
        let v = read_video(&p).unwrap();
        assert_eq!((v.frames, v.rows, v.cols, v.channels), (2, 3, 4, 1));
        assert_eq!(v.values, values);
        // The same array in Fortran order: element (t, i, j) stored at t + 2 i + 6 j.
        let mut f = [0.0; 24];
        for t in 0..2 {
            for i in 0..3 {
                for j in 0..4 {
                    f[t + 2 * i + 6 * j] = values[t * 12 + i * 4 + j];
                }
            }
        }
        let data: Vec<u8> = f.iter().flat_map(|x| x.to_le_bytes()).collect();
        std::fs::write(&p, crate::mask::npy::npy_bytes("<f8", true, "(2, 3, 4)", &data)).unwrap();
        assert_eq!(read_video(&p).unwrap().values, values);
        // A 2D array is not a video; a NaN names its frame and pixel.
        std::fs::write(&p, crate::mask::npy::f64_npy(&[3, 4], &values[..12])).unwrap();
        assert!(read_video(&p).unwrap_err().to_string().contains("(T, H, W)"));
        let mut bad = values.clone();
        bad[13] = f64::NAN;
        std::fs::write(&p, crate::mask::npy::f64_npy(&[2, 3, 4], &bad)).unwrap();
        let e = read_video(&p).unwrap_err().to_string();
        assert!(e.contains("frame 1, pixel (row 0, column 1)"), "{e}");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
