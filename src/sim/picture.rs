//! Pictures of a run, for a user to look at or put in a paper: 1D runs as stacked line panels,
//! 2D runs as greyscale images side by side, each panel titled (with its MSE per pixel against
//! the scene where it is a reconstruction), with axis labels and, for images, a colour bar of
//! the grey scale. Text is drawn with the font of [`crate::plot::ensure_font`]. PNG, written
//! atomically.

use crate::plot::PlotError;
use plotters::prelude::*;
use std::path::Path;

/// One panel: a title and the values drawn.
pub struct Panel<'a> {
    /// Title (drawn above the panel; in image rows, split into lines at `": "`).
    pub title: String,
    /// Values (length `n` for 1D, `n * n` row-major for 2D).
    pub values: &'a [f64],
    /// 1D: draw the reference (the scene) in grey under this panel, on its scale.
    pub over_reference: bool,
    /// 1D: palette index of the line.
    pub colour: usize,
}

impl<'a> Panel<'a> {
    /// A panel drawn on its own.
    pub fn new(title: impl Into<String>, values: &'a [f64]) -> Panel<'a> {
        Panel {
            title: title.into(),
            values,
            over_reference: false,
            colour: 0,
        }
    }

    /// A reconstruction: drawn in red over the reference.
    pub fn over(title: impl Into<String>, values: &'a [f64]) -> Panel<'a> {
        Panel {
            over_reference: true,
            colour: 3,
            ..Panel::new(title, values)
        }
    }
}

/// A number in four significant digits, for titles and labels.
pub fn short(x: f64) -> String {
    let a = x.abs();
    if a == 0.0 {
        "0".into()
    } else if (1e-2..1e4).contains(&a) {
        let digits = (3 - a.log10().floor() as i32).max(0) as usize;
        format!("{x:.digits$}")
    } else {
        format!("{x:.3e}")
    }
}

fn range(v: &[f64]) -> (f64, f64) {
    let lo = v.iter().cloned().fold(f64::INFINITY, f64::min);
    let hi = v.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    if hi > lo {
        (lo, hi)
    } else {
        (lo - 1.0, lo + 1.0)
    }
}

/// Mean squared error per pixel of `x` against `reference`.
pub fn mse_per_pixel(x: &[f64], reference: &[f64]) -> f64 {
    let n = x.len().min(reference.len()).max(1);
    x.iter().zip(reference).map(|(a, b)| (a - b).powi(2)).sum::<f64>() / n as f64
}

/// An axis tick: [`short`] without trailing zeros.
fn tick(x: f64) -> String {
    let s = short(x);
    if s.contains('.') && !s.contains('e') {
        let t = s.trim_end_matches('0').trim_end_matches('.');
        if t == "-0" {
            "0".into()
        } else {
            t.to_string()
        }
    } else {
        s
    }
}

fn err(e: impl std::fmt::Display) -> PlotError {
    PlotError::draw(e)
}

/// PNG bytes of stacked 1D line panels. `reference` (the scene), when given, is drawn in light
/// grey under the panels marked `over_reference`, which share its vertical scale.
pub fn line_panels(
    panels: &[Panel],
    reference: Option<&[f64]>,
    x_label: &str,
    y_label: &str,
) -> Result<Vec<u8>, PlotError> {
    crate::plot::ensure_font();
    let (w, ph) = (900u32, 210u32);
    let h = ph * panels.len().max(1) as u32;
    let mut rgb = vec![0u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let areas = root.split_evenly((panels.len().max(1), 1));
        for (k, (area, p)) in areas.iter().zip(panels).enumerate() {
            let (lo, hi) = match reference.filter(|_| p.over_reference) {
                Some(r) => {
                    let both: Vec<f64> = r.iter().chain(p.values).copied().collect();
                    range(&both)
                }
                None => range(p.values),
            };
            let pad = 0.08 * (hi - lo);
            let n = p.values.len().max(2);
            let mut chart = ChartBuilder::on(area)
                .caption(&p.title, ("sans-serif", 16))
                .margin(6)
                .x_label_area_size(if k + 1 == panels.len() { 34 } else { 22 })
                .y_label_area_size(60)
                .build_cartesian_2d(0f64..n as f64 - 1.0, lo - pad..hi + pad)
                .map_err(err)?;
            let mut mesh = chart.configure_mesh();
            mesh.disable_mesh()
                .y_desc(y_label)
                .label_style(("sans-serif", 11))
                .x_label_formatter(&|x| format!("{x:.0}"))
                .y_label_formatter(&|y| tick(*y));
            if k + 1 == panels.len() {
                mesh.x_desc(x_label);
            }
            mesh.draw().map_err(err)?;
            let pts = |v: &[f64]| v.iter().enumerate().map(|(i, &y)| (i as f64, y)).collect::<Vec<_>>();
            if let (Some(r), true) = (reference, p.over_reference) {
                chart
                    .draw_series(LineSeries::new(pts(r), RGBColor(185, 185, 185).stroke_width(2)))
                    .map_err(err)?;
            }
            let colour = crate::plot::PALETTE[p.colour % crate::plot::PALETTE.len()];
            chart
                .draw_series(LineSeries::new(pts(p.values), colour.stroke_width(2)))
                .map_err(err)?;
        }
        root.present().map_err(err)?;
    }
    encode(rgb, w, h)
}

/// PNG bytes of square greyscale images side by side (panel `p` of `m_p^2` values is drawn as
/// `m_p x m_p`, all panels at the display size of an `n x n` one, so a stretched scene and its
/// observation line up), each titled, all on the grey scale `levels` (black, white), with a
/// colour bar labelled with the scale's ends.
pub fn image_panels(n: usize, panels: &[Panel], levels: (f64, f64)) -> Result<Vec<u8>, PlotError> {
    crate::plot::ensure_font();
    let cell = (240 / n.max(1)).max(1) as i32;
    let side = n as i32 * cell;
    let (gap, top, bar_w, label_w) = (16i32, 40i32, 18i32, 80i32);
    let k = panels.len() as i32;
    let w = (k * side + (k + 1) * gap + bar_w + label_w) as u32;
    let h = (side + top + gap) as u32;
    let (lo, hi) = if levels.1 > levels.0 {
        levels
    } else {
        (levels.0 - 1.0, levels.0 + 1.0)
    };
    let grey = |v: f64| {
        let g = (255.0 * ((v - lo) / (hi - lo)).clamp(0.0, 1.0)).round() as u8;
        RGBColor(g, g, g)
    };
    let mut rgb = vec![0u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        for (p, panel) in panels.iter().enumerate() {
            let x0 = gap + p as i32 * (side + gap);
            for (line, text) in panel.title.split(": ").enumerate() {
                root.draw(&Text::new(
                    text.to_string(),
                    (x0, 4 + 16 * line as i32),
                    ("sans-serif", 13),
                ))
                .map_err(err)?;
            }
            let m = square_side(panel.values.len()).unwrap_or(n).max(1);
            let at = |k: usize| (k as f64 * side as f64 / m as f64).round() as i32;
            for (q, &v) in panel.values.iter().enumerate().take(m * m) {
                let (r, c) = (q / m, q % m);
                let (px, py) = (x0 + at(c), top + at(r));
                root.draw(&Rectangle::new(
                    [(px, py), (x0 + at(c + 1), top + at(r + 1))],
                    grey(v).filled(),
                ))
                .map_err(err)?;
            }
            root.draw(&Rectangle::new([(x0 - 1, top - 1), (x0 + side, top + side)], BLACK))
                .map_err(err)?;
        }
        // Colour bar: white (hi) at the top, black (lo) at the bottom.
        let bx = gap + k * (side + gap);
        for y in 0..side {
            let v = hi - (hi - lo) * y as f64 / (side - 1).max(1) as f64;
            root.draw(&Rectangle::new(
                [(bx, top + y), (bx + bar_w, top + y + 1)],
                grey(v).filled(),
            ))
            .map_err(err)?;
        }
        root.draw(&Rectangle::new([(bx, top), (bx + bar_w, top + side)], BLACK))
            .map_err(err)?;
        let label = short;
        for (y, v) in [(top, hi), (top + side / 2, 0.5 * (lo + hi)), (top + side - 12, lo)] {
            root.draw(&Text::new(label(v), (bx + bar_w + 4, y), ("sans-serif", 11)))
                .map_err(err)?;
        }
        root.present().map_err(err)?;
    }
    encode(rgb, w, h)
}

/// `m` with `m^2 = len`, if `len` is a square.
fn square_side(len: usize) -> Option<usize> {
    let m = (len as f64).sqrt().round() as usize;
    (m * m == len).then_some(m)
}

fn encode(rgb: Vec<u8>, w: u32, h: u32) -> Result<Vec<u8>, PlotError> {
    let img =
        image::RgbImage::from_raw(w, h, rgb).ok_or_else(|| PlotError::Draw("image buffer of the wrong size".into()))?;
    let mut out = std::io::Cursor::new(Vec::new());
    img.write_to(&mut out, image::ImageOutputFormat::Png).map_err(err)?;
    Ok(out.into_inner())
}

/// The picture of one run: scene, observation and reconstruction (with its MSE per pixel).
pub fn run_picture(n: usize, two_d: bool, t: &super::run::Traces) -> Result<Vec<u8>, PlotError> {
    let mse = mse_per_pixel(&t.reconstruction, &t.scene);
    let recon_title = format!("reconstruction: MSE {} per pixel", short(mse));
    // A 2D run of several scene planes shows every plane.
    let planes = t.planes.max(1);
    let squares = t.scene.len() % planes == 0
        && square_side(t.scene.len() / planes).is_some()
        && square_side(t.observation.len()).is_some();
    if two_d && squares {
        // Scene and reconstruction share the scene's grey scale (one colour bar); the
        // observation, on a scale of its own, is mapped linearly onto it and its title gives its
        // own range.
        let (olo, ohi) = range(&t.observation);
        let (slo, shi) = range(&t.scene);
        let rescaled: Vec<f64> = t
            .observation
            .iter()
            .map(|&v| slo + (v - olo) / (ohi - olo) * (shi - slo))
            .collect();
        let per = t.scene.len() / planes;
        let mut panels = Vec::with_capacity(2 * planes + 1);
        for l in 0..planes {
            let name = if planes == 1 {
                String::new()
            } else {
                format!(", plane {}", l + 1)
            };
            panels.push(Panel::new(format!("scene{name}"), &t.scene[l * per..(l + 1) * per]));
        }
        panels.push(Panel::new(
            format!("observation: {} to {}", short(olo), short(ohi)),
            &rescaled,
        ));
        for l in 0..planes {
            let part = &t.reconstruction[l * per..(l + 1) * per];
            let title = if planes == 1 {
                recon_title.clone()
            } else {
                format!(
                    "reconstruction, plane {}: MSE {}",
                    l + 1,
                    short(mse_per_pixel(part, &t.scene[l * per..(l + 1) * per]))
                )
            };
            panels.push(Panel::new(title, part));
        }
        image_panels(n, &panels, (slo, shi))
    } else {
        line_panels(
            &[
                Panel::new("scene", &t.scene),
                Panel {
                    colour: 1,
                    ..Panel::new("observation", &t.observation)
                },
                Panel::over(recon_title, &t.reconstruction),
            ],
            Some(&t.scene),
            "pixel",
            "intensity",
        )
    }
}

/// Write the run's picture to `path` (atomically).
pub fn write(path: &Path, n: usize, two_d: bool, t: &super::run::Traces) -> Result<(), PlotError> {
    let bytes = run_picture(n, two_d, t)?;
    crate::io::atomic_write(path, &bytes).map_err(|e| PlotError::Write(format!("cannot write {}: {e}", path.display())))
}

/// PNG bytes of a comparison: the scene, then each `(name, reconstruction)` titled with its
/// MSE per pixel against the scene; 1D as stacked panels over the scene in grey, 2D side by side
/// on the scene's grey scale.
pub fn compare(n: usize, two_d: bool, scene: &[f64], recons: &[(String, &[f64])]) -> Result<Vec<u8>, PlotError> {
    let mut panels = vec![Panel::new("scene", scene)];
    for (name, r) in recons {
        panels.push(Panel::over(
            format!("{name}: MSE {}", short(mse_per_pixel(r, scene))),
            r,
        ));
    }
    if two_d {
        image_panels(n, &panels, range(scene))
    } else {
        line_panels(&panels, Some(scene), "pixel", "intensity")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pictures_have_text_and_the_right_size() {
        let scene: Vec<f64> = (0..16).map(|i| (i as f64 * 0.7).sin()).collect();
        let recon: Vec<f64> = scene.iter().map(|x| x + 0.1).collect();
        let png = compare(4, true, &scene, &[("flat".into(), &recon)]).unwrap();
        let img = image::load_from_memory(&png).unwrap().to_rgb8();
        // Two 4 x 4 panels of 60-pixel cells, gaps, a colour bar and its labels.
        assert_eq!(img.height(), 240 + 40 + 16);
        // The title row above the first panel holds dark (text) pixels; without the font it
        // would be blank.
        let dark = (0..img.width())
            .flat_map(|x| (0..28).map(move |y| (x, y)))
            .filter(|&(x, y)| img.get_pixel(x, y).0[0] < 128)
            .count();
        assert!(dark > 20, "no title drawn ({dark} dark pixels)");
        assert!((mse_per_pixel(&recon, &scene) - 0.01).abs() < 1e-12);
        assert_eq!(short(12.711960343), "12.71");
        assert_eq!(short(0.0012345), "1.234e-3");
        assert_eq!(
            (tick(4.0), tick(-2.5), tick(-0.0001)),
            ("4".into(), "-2.5".into(), "-1.000e-4".into())
        );
        let line = compare(16, false, &scene, &[("flat".into(), &recon)]).unwrap();
        assert!(image::load_from_memory(&line).is_ok());
    }
}
