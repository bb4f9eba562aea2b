//! Pictures of blind deconvolution: a labelled montage of images (occluders, frames,
//! reconstructions), each scaled to its own range, black lowest and white highest; and a
//! single frame as an 8-bit grey PNG.

use super::model::Image;
use crate::plot::PlotError;

fn encode(w: u32, h: u32, rgb: Vec<u8>) -> Result<Vec<u8>, PlotError> {
    let img =
        image::RgbImage::from_raw(w, h, rgb).ok_or_else(|| PlotError::Draw("image buffer of the wrong size".into()))?;
    let mut out = std::io::Cursor::new(Vec::new());
    img.write_to(&mut out, image::ImageOutputFormat::Png)
        .map_err(|e| PlotError::Draw(e.to_string()))?;
    Ok(out.into_inner())
}

fn grey_levels(x: &Image) -> Vec<u8> {
    let (lo, hi) = x
        .data
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
    let span = if hi > lo { hi - lo } else { 1.0 };
    x.data
        .iter()
        .map(|&v| (255.0 * ((v - lo) / span).clamp(0.0, 1.0)).round() as u8)
        .collect()
}

/// One image as an 8-bit grey PNG, scaled to its range (read back, a folder of these is a grey
/// video).
pub fn frame_png(x: &Image) -> Result<Vec<u8>, PlotError> {
    let img = image::GrayImage::from_raw(x.cols as u32, x.rows as u32, grey_levels(x))
        .ok_or_else(|| PlotError::Draw("image buffer of the wrong size".into()))?;
    let mut out = std::io::Cursor::new(Vec::new());
    img.write_to(&mut out, image::ImageOutputFormat::Png)
        .map_err(|e| PlotError::Draw(e.to_string()))?;
    Ok(out.into_inner())
}

/// A montage: each `(label, image)` in a row of panels, magnified to about 160 pixels, with its
/// label above it and `title` on top.
pub fn montage_png(title: &str, panels: &[(String, Image)]) -> Result<Vec<u8>, PlotError> {
    use plotters::prelude::*;
    crate::plot::ensure_font();
    if panels.is_empty() || panels.iter().any(|(_, x)| x.data.is_empty()) {
        return Err(PlotError::Data("a montage needs at least one non-empty image".into()));
    }
    let scale = |x: &Image| (160 / x.rows.max(x.cols)).clamp(1, 16) as i32;
    let (pad, top) = (16i32, 56i32);
    let widths: Vec<i32> = panels.iter().map(|(_, x)| x.cols as i32 * scale(x)).collect();
    let height = panels.iter().map(|(_, x)| x.rows as i32 * scale(x)).max().unwrap_or(1);
    let w = (pad + widths.iter().map(|w| w + pad).sum::<i32>()).max(360) as u32;
    let h = (top + height + pad) as u32;
    let mut rgb = vec![255u8; (w * h * 3) as usize];
    {
        let err = |e: &dyn std::fmt::Display| PlotError::Draw(e.to_string());
        let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
        root.draw(&Text::new(title.to_string(), (pad, 8), ("sans-serif", 14)))
            .map_err(|e| err(&e))?;
        let mut x0 = pad;
        for ((label, x), pw) in panels.iter().zip(&widths) {
            root.draw(&Text::new(label.clone(), (x0, 32), ("sans-serif", 12)))
                .map_err(|e| err(&e))?;
            let s = scale(x);
            let g = grey_levels(x);
            for r in 0..x.rows {
                for c in 0..x.cols {
                    let v = g[r * x.cols + c];
                    let (px, py) = (x0 + c as i32 * s, top + r as i32 * s);
                    root.draw(&Rectangle::new(
                        [(px, py), (px + s, py + s)],
                        RGBColor(v, v, v).filled(),
                    ))
                    .map_err(|e| err(&e))?;
                }
            }
            root.draw(&Rectangle::new(
                [(x0 - 1, top - 1), (x0 + pw, top + x.rows as i32 * s)],
                BLACK,
            ))
            .map_err(|e| err(&e))?;
            x0 += pw + pad;
        }
        root.present().map_err(|e| err(&e))?;
    }
    encode(w, h, rgb)
}
