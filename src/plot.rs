//! Charts: SVG line and bar charts and heat maps, and the font every picture uses.
//!
//! Text is laid out (and, in PNG pictures, drawn) with DejaVu Sans, compiled into the binary from
//! `src/fonts/` (licence in `src/fonts/LICENSE`), so pictures look the same on every machine.

use plotters::element::DashedPathElement;
use plotters::prelude::*;

/// DejaVu Sans (Bitstream Vera licence, `src/fonts/LICENSE`).
static DEJAVU_SANS: &[u8] = include_bytes!("fonts/DejaVuSans.ttf");

/// Register the font as `sans-serif` (once); every drawing function calls this first.
pub fn ensure_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        // The bytes are a valid TrueType font (the tests draw text with it); if registration failed, text
        // drawing would report the error where it happens.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, DEJAVU_SANS);
    });
}

/// One named series of `(x, y)` points, with its style.
#[derive(Debug, Clone, Default)]
pub struct Series {
    /// Legend label.
    pub name: String,
    /// Points.
    pub points: Vec<(f64, f64)>,
    /// Palette index; series with the same index share a colour (a simulation and its formula).
    /// `None`: the series' own position.
    pub colour: Option<usize>,
    /// Drawn dashed (a formula or limit, against a solid simulation).
    pub dashed: bool,
    /// Half-widths of error bars, one per point (in y units).
    pub error: Option<Vec<f64>>,
}

impl Series {
    /// A solid series in the colour of its position.
    pub fn new(name: impl Into<String>, points: Vec<(f64, f64)>) -> Series {
        Series {
            name: name.into(),
            points,
            ..Series::default()
        }
    }
}

/// Ten colours that stay distinct in print and for the common colour-vision deficiencies
/// (the Tableau 10 palette).
pub const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

/// What the plotting layer refuses or fails at.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlotError {
    /// Nothing drawable in the data.
    #[error("{0}")]
    Data(String),
    /// The drawing backend or the image encoder failed.
    #[error("drawing failed: {0}")]
    Draw(String),
    /// The picture could not be written.
    #[error("{0}")]
    Write(String),
}

impl PlotError {
    /// A backend error, as a [`PlotError::Draw`].
    pub fn draw(e: impl std::fmt::Display) -> PlotError {
        PlotError::Draw(e.to_string())
    }
}

/// Render a line chart to SVG text; a y range wider than a factor 100 is drawn on a
/// logarithmic scale. Later series are drawn on top. The legend sits in its own column right of
/// the plot, so it never covers a curve; error bars are drawn where a series has them.
pub fn log_line_chart(title: &str, x_label: &str, y_label: &str, series: &[Series]) -> Result<String, PlotError> {
    ensure_font();
    let bars = |s: &Series, i: usize| s.error.as_ref().and_then(|e| e.get(i)).copied().unwrap_or(0.0);
    let (mut x0, mut x1, mut y0, mut y1) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
    for s in series {
        for (i, &(x, y)) in s.points.iter().enumerate() {
            if !(y > 0.0 && y.is_finite() && x.is_finite()) {
                continue;
            }
            let e = bars(s, i);
            x0 = x0.min(x);
            x1 = x1.max(x);
            y0 = y0.min(if y - e > 0.0 { y - e } else { y });
            y1 = y1.max(y + e);
        }
    }
    if !x0.is_finite() || !y0.is_finite() {
        return Err(PlotError::Data("no positive finite points to plot".into()));
    }
    if x1 == x0 {
        x1 = x0 + 1.0;
    }
    // Narrow ranges (p in [0, 1], MI in bits) get decimal labels on a linear axis; wide
    // ranges are drawn as log10(y) with labels 1eK, so every chart has readable labels.
    let narrow_x = x1 - x0 < 10.0;
    let log_y = y1 / y0 >= 100.0;
    let ty = |y: f64| if log_y { y.log10() } else { y };
    let (ylo, yhi) = if log_y {
        (y0.log10() - 0.1, y1.log10() + 0.1)
    } else if y1 > y0 {
        (y0 - 0.05 * (y1 - y0), y1 + 0.05 * (y1 - y0))
    } else {
        (y0 * 0.9, y1 * 1.1)
    };
    let legend_width = 16 + 7 * series.iter().map(|s| s.name.len()).max().unwrap_or(0).min(48) as u32 + 40;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (760 + legend_width, 500)).into_drawing_area();
        root.fill(&WHITE).map_err(PlotError::draw)?;
        let (plot_area, legend_area) = root.split_horizontally(760);
        let mut chart = ChartBuilder::on(&plot_area)
            .caption(title, ("sans-serif", 20))
            .margin(15)
            .x_label_area_size(40)
            .y_label_area_size(70)
            .build_cartesian_2d(x0..x1, ylo..yhi)
            .map_err(PlotError::draw)?;
        chart
            .configure_mesh()
            .x_desc(x_label)
            .y_desc(y_label)
            .y_label_formatter(&|y| if log_y { format!("1e{y:.0}") } else { format!("{y:.2}") })
            .x_label_formatter(&|x| if narrow_x { format!("{x:.2}") } else { format!("{x:.0}") })
            .draw()
            .map_err(PlotError::draw)?;
        for (i, s) in series.iter().enumerate() {
            let c = PALETTE[s.colour.unwrap_or(i) % PALETTE.len()];
            let kept: Vec<(usize, (f64, f64))> = s
                .points
                .iter()
                .copied()
                .enumerate()
                .filter(|(_, p)| p.1 > 0.0 && p.1.is_finite())
                .collect();
            let p: Vec<(f64, f64)> = kept.iter().map(|&(_, (x, y))| (x, ty(y))).collect();
            if s.dashed {
                chart
                    .draw_series(DashedLineSeries::new(p.clone(), 8, 5, c.stroke_width(2)))
                    .map_err(PlotError::draw)?;
            } else {
                chart
                    .draw_series(LineSeries::new(p.clone(), c.stroke_width(2)))
                    .map_err(PlotError::draw)?;
                chart
                    .draw_series(p.iter().map(|&q| Circle::new(q, 3, c.filled())))
                    .map_err(PlotError::draw)?;
            }
            if s.error.is_some() {
                let cap = (x1 - x0) * 0.006;
                for &(k, (x, y)) in &kept {
                    let e = bars(s, k);
                    if e <= 0.0 {
                        continue;
                    }
                    let (lo, hi) = (ty((y - e).max(y * 1e-3)), ty(y + e));
                    for seg in [
                        vec![(x, lo), (x, hi)],
                        vec![(x - cap, lo), (x + cap, lo)],
                        vec![(x - cap, hi), (x + cap, hi)],
                    ] {
                        chart
                            .draw_series(std::iter::once(PathElement::new(seg, c.stroke_width(1))))
                            .map_err(PlotError::draw)?;
                    }
                }
            }
        }
        // The legend, in its own column.
        draw_legend(&legend_area, series)?;
        root.present().map_err(PlotError::draw)?;
    }
    Ok(svg)
}

/// The legend column of a line chart: one sample line (dashed where the series is) and the
/// series' name per row.
fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    series: &[Series],
) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    for (i, s) in series.iter().enumerate() {
        let c = PALETTE[s.colour.unwrap_or(i) % PALETTE.len()];
        let y = 60 + 22 * i as i32;
        let line: Vec<(i32, i32)> = vec![(8, y), (36, y)];
        if s.dashed {
            area.draw(&DashedPathElement::new(line, 6, 4, c.stroke_width(2)))
                .map_err(PlotError::draw)?;
        } else {
            area.draw(&PathElement::new(line, c.stroke_width(2)))
                .map_err(PlotError::draw)?;
        }
        area.draw(&Text::new(s.name.clone(), (44, y - 7), ("sans-serif", 13)))
            .map_err(PlotError::draw)?;
    }
    Ok(())
}

/// Render a geometry sketch to SVG text: line series on linear axes of any sign over the
/// square `[lo, hi]^2` (equal scales, so angles look as they are), legend beside it; dashed
/// series as in [`log_line_chart`], no point markers.
pub fn geometry_chart(title: &str, (lo, hi): (f64, f64), series: &[Series]) -> Result<String, PlotError> {
    ensure_font();
    if !(lo < hi && lo.is_finite() && hi.is_finite()) {
        return Err(PlotError::Data("a geometry chart needs a finite range lo < hi".into()));
    }
    let legend_width = 16 + 7 * series.iter().map(|s| s.name.len()).max().unwrap_or(0).min(60) as u32 + 40;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (600 + legend_width, 600)).into_drawing_area();
        root.fill(&WHITE).map_err(PlotError::draw)?;
        let (plot_area, legend_area) = root.split_horizontally(600);
        let mut chart = ChartBuilder::on(&plot_area)
            .caption(title, ("sans-serif", 16))
            .margin(15)
            .x_label_area_size(40)
            .y_label_area_size(50)
            .build_cartesian_2d(lo..hi, lo..hi)
            .map_err(PlotError::draw)?;
        chart
            .configure_mesh()
            .x_desc("x (along the wall's plane)")
            .y_desc("y")
            .x_label_formatter(&|x| format!("{x:.2}"))
            .y_label_formatter(&|y| format!("{y:.2}"))
            .draw()
            .map_err(PlotError::draw)?;
        for (i, s) in series.iter().enumerate() {
            let c = PALETTE[s.colour.unwrap_or(i) % PALETTE.len()];
            let p: Vec<(f64, f64)> = s
                .points
                .iter()
                .copied()
                .filter(|q| q.0.is_finite() && q.1.is_finite())
                .collect();
            if s.dashed {
                chart
                    .draw_series(DashedLineSeries::new(p, 8, 5, c.stroke_width(2)))
                    .map_err(PlotError::draw)?;
            } else {
                chart
                    .draw_series(LineSeries::new(p, c.stroke_width(2)))
                    .map_err(PlotError::draw)?;
            }
        }
        draw_legend(&legend_area, series)?;
        root.present().map_err(PlotError::draw)?;
    }
    Ok(svg)
}

/// Render a horizontal bar chart to SVG text: one bar per `(label, value)`, top to bottom in
/// the order given, each labelled with its name and value; bar `highlight` (if any) is drawn in a
/// strong colour with a heavy outline. Values must be finite and `>= 0`.
pub fn bar_chart(
    title: &str,
    x_label: &str,
    bars: &[(String, f64)],
    highlight: Option<usize>,
) -> Result<String, PlotError> {
    if bars.is_empty() || bars.iter().any(|b| !(b.1.is_finite() && b.1 >= 0.0)) {
        return Err(PlotError::Data(
            "a bar chart needs at least one bar, each finite and >= 0".into(),
        ));
    }
    ensure_font();
    let xmax = bars.iter().map(|b| b.1).fold(0.0, f64::max).max(1e-300) * 1.02;
    let k = bars.len() as f64;
    let mut svg = String::new();
    {
        let height = (80 + 34 * bars.len()) as u32;
        let root = SVGBackend::with_string(&mut svg, (900, height)).into_drawing_area();
        root.fill(&WHITE).map_err(PlotError::draw)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 20))
            .margin(15)
            .x_label_area_size(40)
            .y_label_area_size(10)
            .build_cartesian_2d(0.0..xmax, 0.0..k)
            .map_err(PlotError::draw)?;
        chart
            .configure_mesh()
            .disable_y_mesh()
            .disable_y_axis()
            .x_desc(x_label)
            .draw()
            .map_err(PlotError::draw)?;
        for (i, (name, v)) in bars.iter().enumerate() {
            let y = k - i as f64;
            let style = if highlight == Some(i) {
                RGBColor(230, 120, 20).mix(0.8).filled()
            } else {
                BLUE.mix(0.35).filled()
            };
            chart
                .draw_series(std::iter::once(Rectangle::new(
                    [(0.0, y - 0.85), (*v, y - 0.15)],
                    style,
                )))
                .map_err(PlotError::draw)?;
            if highlight == Some(i) {
                chart
                    .draw_series(std::iter::once(Rectangle::new(
                        [(0.0, y - 0.85), (*v, y - 0.15)],
                        BLACK.stroke_width(2),
                    )))
                    .map_err(PlotError::draw)?;
            }
            chart
                .draw_series(std::iter::once(Text::new(
                    format!("{name}: {v:.4}"),
                    (xmax * 0.01, y - 0.35),
                    ("sans-serif", 14),
                )))
                .map_err(PlotError::draw)?;
        }
        root.present().map_err(PlotError::draw)?;
    }
    Ok(svg)
}

/// Render a heat map of discrete values to SVG text: cell `(i, j)` of `grid` (row `i` along
/// `ys`, column `j` along `xs`) is coloured by its value, one colour per distinct value, with
/// a legend. `xs` and `ys` are cell centres, evenly spaced (pass `log10` values for a log axis).
pub fn heat_map(
    title: &str,
    x_label: &str,
    y_label: &str,
    xs: &[f64],
    ys: &[f64],
    grid: &[Vec<usize>],
) -> Result<String, PlotError> {
    ensure_font();
    if xs.len() < 2 || ys.len() < 2 || grid.len() != ys.len() || grid.iter().any(|r| r.len() != xs.len()) {
        return Err(PlotError::Data(
            "a heat map needs at least 2 x 2 cells and a grid of ys.len() rows of xs.len() values".into(),
        ));
    }
    let mut levels: Vec<usize> = grid.iter().flatten().copied().collect();
    levels.sort_unstable();
    levels.dedup();
    let (dx, dy) = (xs[1] - xs[0], ys[1] - ys[0]);
    let colour = |v: usize| {
        let i = levels.iter().position(|&l| l == v).unwrap_or(0);
        HSLColor(0.7 * (1.0 - i as f64 / (levels.len() - 1).max(1) as f64), 0.8, 0.5)
    };
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (900, 600)).into_drawing_area();
        root.fill(&WHITE).map_err(PlotError::draw)?;
        let (left, right) = root.split_horizontally(740);
        let mut chart = ChartBuilder::on(&left)
            .caption(title, ("sans-serif", 18))
            .margin(15)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(
                xs[0] - dx / 2.0..xs[xs.len() - 1] + dx / 2.0,
                ys[0] - dy / 2.0..ys[ys.len() - 1] + dy / 2.0,
            )
            .map_err(PlotError::draw)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(x_label)
            .y_desc(y_label)
            .draw()
            .map_err(PlotError::draw)?;
        for (i, row) in grid.iter().enumerate() {
            chart
                .draw_series(row.iter().enumerate().map(|(j, &v)| {
                    Rectangle::new(
                        [
                            (xs[j] - dx / 2.0, ys[i] - dy / 2.0),
                            (xs[j] + dx / 2.0, ys[i] + dy / 2.0),
                        ],
                        colour(v).filled(),
                    )
                }))
                .map_err(PlotError::draw)?;
        }
        for (k, &l) in levels.iter().enumerate() {
            let y = 60 + 24 * k as i32;
            right
                .draw(&Rectangle::new([(10, y), (30, y + 18)], colour(l).filled()))
                .map_err(PlotError::draw)?;
            right
                .draw(&Text::new(format!("{l}"), (36, y + 2), ("sans-serif", 14)))
                .map_err(PlotError::draw)?;
        }
        root.present().map_err(PlotError::draw)?;
    }
    Ok(svg)
}

#[cfg(test)]
mod tests {
    use super::*;

    // Each chart lays out its text with the embedded font: without it the SVG backend fails
    // with "FontUnavailable", so each function is called on its own here.
    #[test]
    fn every_chart_draws_its_labels() {
        let bars = bar_chart("bars", "MI", &[("a".into(), 1.0), ("b".into(), 2.5)], Some(1)).unwrap();
        assert!(bars.contains("<svg") && bars.contains("<text"), "{bars}");
        let line = log_line_chart("t", "x", "y", &[Series::new("s", vec![(1.0, 1.0), (10.0, 0.1)])]).unwrap();
        assert!(line.contains("<text"));
        let heat = heat_map("h", "x", "y", &[0.0, 1.0], &[0.0, 1.0], &[vec![1, 2], vec![2, 1]]).unwrap();
        assert!(heat.contains("<text"));
        assert!(bar_chart("empty", "x", &[], None).is_err());
        assert!(bar_chart("nan", "x", &[("a".into(), f64::NAN)], None).is_err());
    }
}
