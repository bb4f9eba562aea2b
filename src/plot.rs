//! SVG line charts (plotters' SVG backend, which needs no font files), written atomically.

use plotters::prelude::*;

/// One named series of `(x, y)` points.
pub struct Series {
    /// Legend label.
    pub name: String,
    /// Points.
    pub points: Vec<(f64, f64)>,
}

/// Render a line chart to SVG text; a y range wider than a factor 100 is drawn on a
/// logarithmic scale. Later series are drawn on top.
pub fn log_line_chart(title: &str, x_label: &str, y_label: &str, series: &[Series]) -> Result<String, String> {
    let pts = series
        .iter()
        .flat_map(|s| s.points.iter())
        .filter(|p| p.1 > 0.0 && p.1.is_finite());
    let (mut x0, mut x1, mut y0, mut y1) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
    for &(x, y) in pts {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    if !x0.is_finite() || !y0.is_finite() {
        return Err("no positive finite points to plot".into());
    }
    // Narrow ranges (p in [0, 1], MI in bits) get decimal labels on a linear axis; wide
    // ranges are drawn as log10(y) with labels 1eK, so every chart has readable labels.
    let narrow_x = x1 - x0 < 10.0;
    let log_y = y1 / y0 >= 100.0;
    let ty = |y: f64| if log_y { y.log10() } else { y };
    let (ylo, yhi) = if log_y {
        (y0.log10() - 0.1, y1.log10() + 0.1)
    } else {
        (y0 - 0.05 * (y1 - y0), y1 + 0.05 * (y1 - y0))
    };
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (800, 500)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 20))
            .margin(15)
            .x_label_area_size(40)
            .y_label_area_size(70)
            .build_cartesian_2d(x0..x1, ylo..yhi)
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .x_desc(x_label)
            .y_desc(y_label)
            .y_label_formatter(&|y| if log_y { format!("1e{y:.0}") } else { format!("{y:.2}") })
            .x_label_formatter(&|x| if narrow_x { format!("{x:.2}") } else { format!("{x:.0}") })
            .draw()
            .map_err(|e| e.to_string())?;
        let colors = [BLUE, RED, GREEN, BLACK, MAGENTA, CYAN];
        for (i, s) in series.iter().enumerate() {
            let c = colors[i % colors.len()];
            let p: Vec<(f64, f64)> = s
                .points
                .iter()
                .copied()
                .filter(|p| p.1 > 0.0 && p.1.is_finite())
                .map(|(x, y)| (x, ty(y)))
                .collect();
            chart
                .draw_series(LineSeries::new(p.clone(), c.stroke_width(2)))
                .map_err(|e| e.to_string())?
                .label(s.name.clone())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c));
            chart
                .draw_series(p.iter().map(|&q| Circle::new(q, 3, c.filled())))
                .map_err(|e| e.to_string())?;
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(|e| e.to_string())?;
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(svg)
}
