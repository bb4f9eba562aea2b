//! What `umbra accuracy` writes: every approximating function against its 320-bit reference and
//! every method's error against run time (`docs/accuracy.md`), with the chart of the latter.

use super::ApiError;

/// Every file [`accuracy`] returns, in order.
pub const ACCURACY_FILES: [&str; 2] = ["accuracy.md", "accuracy.svg"];

/// Measure every table; `progress(done, what)` is called as each of the
/// `FUNCTION_TABLES + METHOD_TABLES` tables starts. The files are ([`ACCURACY_FILES`]) the
/// Markdown page and the chart of achieved error against run time (a zero error is drawn at
/// `1e-17`, below double precision).
pub fn accuracy(progress: &dyn Fn(usize, &str)) -> Result<Vec<(String, Vec<u8>)>, ApiError> {
    use crate::accuracy::functions::{tables_with, FUNCTION_TABLES};
    use crate::plot::{log_line_chart, Series, PALETTE};
    let functions = tables_with(false, &mut |k, name| progress(k, name));
    let tables =
        crate::accuracy::measure_with(&mut |k, _| progress(FUNCTION_TABLES + k, "cost of accuracy per method"))?;
    let series: Vec<Series> = tables
        .iter()
        .enumerate()
        .map(|(i, t)| Series {
            colour: Some(i),
            dashed: i >= PALETTE.len(),
            error: None,
            name: t.method.clone(),
            points: t
                .points
                .iter()
                .map(|p| (p.seconds.log10(), p.error.max(1e-17)))
                .collect(),
        })
        .collect();
    let svg = log_line_chart(
        "Achieved error against run time",
        "log10 seconds",
        "relative error",
        &series,
    )?;
    Ok(vec![
        (
            ACCURACY_FILES[0].to_string(),
            crate::accuracy::markdown(&functions, &tables).into_bytes(),
        ),
        (ACCURACY_FILES[1].to_string(), svg.into_bytes()),
    ])
}
