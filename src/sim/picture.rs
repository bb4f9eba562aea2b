//! Pictures of a run, so a user can look rather than read: 1D runs as three stacked line
//! panels (scene, observation, reconstruction over the scene in grey), 2D runs as three
//! greyscale images side by side (scene and reconstruction share one grey scale). PNG via
//! plotters' bitmap backend; no text is drawn, so no font is needed. Written atomically.

use plotters::prelude::*;
use std::path::Path;

fn range(v: &[f64]) -> (f64, f64) {
    let lo = v.iter().cloned().fold(f64::INFINITY, f64::min);
    let hi = v.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    if hi > lo {
        (lo, hi)
    } else {
        (lo - 1.0, lo + 1.0)
    }
}

/// PNG bytes of the 1D panels.
pub fn plot_1d(scene: &[f64], observation: &[f64], reconstruction: &[f64]) -> Result<Vec<u8>, String> {
    let (w, h) = (900u32, 600u32);
    let mut rgb = vec![0u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let panels = root.split_evenly((3, 1));
        let both: Vec<f64> = scene.iter().chain(reconstruction).copied().collect();
        let series: [(&[f64], (f64, f64), RGBColor); 3] = [
            (scene, range(&both), BLUE),
            (observation, range(observation), BLACK),
            (reconstruction, range(&both), RED),
        ];
        for (k, (panel, (v, (lo, hi), colour))) in panels.iter().zip(series).enumerate() {
            let mut chart = ChartBuilder::on(panel)
                .margin(8)
                .build_cartesian_2d(0f64..v.len().max(2) as f64 - 1.0, lo..hi)
                .map_err(|e| e.to_string())?;
            if k == 2 {
                chart
                    .draw_series(LineSeries::new(
                        scene.iter().enumerate().map(|(i, &y)| (i as f64, y)),
                        RGBColor(180, 180, 180),
                    ))
                    .map_err(|e| e.to_string())?;
            }
            chart
                .draw_series(LineSeries::new(
                    v.iter().enumerate().map(|(i, &y)| (i as f64, y)),
                    colour.stroke_width(2),
                ))
                .map_err(|e| e.to_string())?;
            panel
                .draw(&Rectangle::new([(0, 0), (w as i32 - 1, (h / 3) as i32 - 1)], BLACK))
                .map_err(|e| e.to_string())?;
        }
        root.present().map_err(|e| e.to_string())?;
    }
    encode(rgb, w, h)
}

/// PNG bytes of the three `n x n` images side by side (each pixel drawn as a square).
pub fn images_2d(n: usize, scene: &[f64], observation: &[f64], reconstruction: &[f64]) -> Result<Vec<u8>, String> {
    let both: Vec<f64> = scene.iter().chain(reconstruction).copied().collect();
    grey_panels(
        n,
        &[
            (scene, range(&both)),
            (observation, range(observation)),
            (reconstruction, range(&both)),
        ],
    )
}

/// `n x n` greyscale panels side by side, each with its own `(black, white)` levels.
fn grey_panels(n: usize, panes: &[(&[f64], (f64, f64))]) -> Result<Vec<u8>, String> {
    let cell = (256 / n).max(1);
    let (side, gap) = (n * cell, 8);
    let k = panes.len();
    let (w, h) = ((k * side + (k - 1) * gap) as u32, side as u32);
    let mut img = image::RgbImage::from_pixel(w, h, image::Rgb([255, 255, 255]));
    for (p, (v, (lo, hi))) in panes.iter().enumerate() {
        for (q, val) in v.iter().enumerate().take(n * n) {
            let g = (255.0 * ((val - lo) / (hi - lo)).clamp(0.0, 1.0)).round() as u8;
            let (r0, c0) = ((q / n) * cell, p * (side + gap) + (q % n) * cell);
            for dr in 0..cell {
                for dc in 0..cell {
                    img.put_pixel((c0 + dc) as u32, (r0 + dr) as u32, image::Rgb([g, g, g]));
                }
            }
        }
    }
    encode(img.into_raw(), w, h)
}

fn encode(rgb: Vec<u8>, w: u32, h: u32) -> Result<Vec<u8>, String> {
    let img = image::RgbImage::from_raw(w, h, rgb).ok_or("image buffer of the wrong size")?;
    let mut out = std::io::Cursor::new(Vec::new());
    img.write_to(&mut out, image::ImageOutputFormat::Png)
        .map_err(|e| e.to_string())?;
    Ok(out.into_inner())
}

/// Write the run's picture to `path` (atomically).
pub fn write(path: &Path, n: usize, two_d: bool, t: &super::run::Traces) -> Result<(), String> {
    let bytes = if two_d && t.scene.len() == n * n && t.observation.len() == n * n {
        images_2d(n, &t.scene, &t.observation, &t.reconstruction)?
    } else {
        plot_1d(&t.scene, &t.observation, &t.reconstruction)?
    };
    crate::io::atomic_write(path, &bytes).map_err(|e| format!("cannot write {}: {e}", path.display()))
}

/// PNG bytes of a 1D comparison: the scene on top, then one panel per reconstruction (drawn
/// over the scene in grey), all on the scene's scale.
pub fn compare_1d(scene: &[f64], recons: &[&[f64]]) -> Result<Vec<u8>, String> {
    let (w, ph) = (900u32, 180u32);
    let h = ph * (1 + recons.len() as u32);
    let mut rgb = vec![0u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let panels = root.split_evenly((1 + recons.len(), 1));
        let (lo, hi) = range(scene);
        let pad = 0.15 * (hi - lo);
        for (k, panel) in panels.iter().enumerate() {
            let mut chart = ChartBuilder::on(panel)
                .margin(6)
                .build_cartesian_2d(0f64..scene.len().max(2) as f64 - 1.0, lo - pad..hi + pad)
                .map_err(|e| e.to_string())?;
            let pts = |v: &[f64]| v.iter().enumerate().map(|(i, &y)| (i as f64, y)).collect::<Vec<_>>();
            if k == 0 {
                chart
                    .draw_series(LineSeries::new(pts(scene), BLUE.stroke_width(2)))
                    .map_err(|e| e.to_string())?;
            } else {
                chart
                    .draw_series(LineSeries::new(pts(scene), RGBColor(180, 180, 180)))
                    .map_err(|e| e.to_string())?;
                chart
                    .draw_series(LineSeries::new(pts(recons[k - 1]), RED.stroke_width(2)))
                    .map_err(|e| e.to_string())?;
            }
            panel
                .draw(&Rectangle::new([(0, 0), (w as i32 - 1, ph as i32 - 1)], BLACK))
                .map_err(|e| e.to_string())?;
        }
        root.present().map_err(|e| e.to_string())?;
    }
    encode(rgb, w, h)
}

/// PNG bytes of a 2D comparison: scene, then each reconstruction, side by side on one scale.
pub fn compare_2d(n: usize, scene: &[f64], recons: &[&[f64]]) -> Result<Vec<u8>, String> {
    let levels = range(scene);
    let panes: Vec<(&[f64], (f64, f64))> = std::iter::once(scene)
        .chain(recons.iter().copied())
        .map(|v| (v, levels))
        .collect();
    grey_panels(n, &panes)
}
