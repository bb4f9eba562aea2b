//! `umbra mask check`: exact report of a 0/1 mask.

use super::outln;
use super::{fail, print_json};
use std::path::PathBuf;
use umbra::mask::{check_mask, parse_seq, report::CheckOptions, Mask, MaskError};

#[derive(clap::Subcommand)]
pub enum MaskCommand {
    /// Exact flatness, determinant, Hadamard bound and decoding sidelobes.
    Check {
        /// A 1D mask given inline, e.g. 1110100.
        #[arg(long, conflicts_with = "file")]
        seq: Option<String>,
        /// A text/CSV file (one row per line) or a NumPy .npy file.
        file: Option<PathBuf>,
        /// Print JSON.
        #[arg(long)]
        json: bool,
        /// Print the full decimal determinant however long it is.
        #[arg(long)]
        full_det: bool,
    },
}

/// A histogram of values in words: every value with its count when there are few, otherwise
/// the range (the JSON output keeps them all).
fn spread<K: std::fmt::Display + Copy, V: std::fmt::Display>(h: &std::collections::BTreeMap<K, V>) -> String {
    if h.len() <= 8 {
        let items: Vec<String> = h.iter().map(|(k, v)| format!("{k} (x{v})")).collect();
        format!(": {}", items.join(", "))
    } else {
        match (h.keys().next(), h.keys().next_back()) {
            (Some(a), Some(b)) => format!(" from {a} to {b}"),
            _ => String::new(),
        }
    }
}

/// Read a mask from an inline sequence or a file (.npy by its magic bytes, otherwise text).
pub fn read_mask(seq: Option<String>, file: Option<PathBuf>) -> Result<Mask, MaskError> {
    match (seq, file) {
        (Some(s), _) => parse_seq(&s),
        (None, Some(path)) => umbra::mask::read_mask_file(&path),
        (None, None) => Err(MaskError::Io("give a mask with --seq 1110100 or a file path".into())),
    }
}

/// Write a 1D 0/1 mask atomically: `.npy` (uint8, shape `(n,)`) by extension, otherwise one
/// line of `0`/`1` characters.
pub fn write_mask_file(path: &std::path::Path, seq: &[u8]) -> Result<(), String> {
    let bytes = if path.extension().is_some_and(|e| e == "npy") {
        umbra::mask::npy::to_npy(&Mask::new(1, seq.len(), seq.to_vec()).map_err(|e| e.to_string())?)
    } else {
        let mut s: String = seq.iter().map(|&b| if b == 1 { '1' } else { '0' }).collect();
        s.push('\n');
        s.into_bytes()
    };
    umbra::io::atomic_write(path, &bytes).map_err(|e| {
        // The work is not lost: the mask goes to standard output as a line of 0/1.
        super::out(&format!(
            "{}\n",
            seq.iter().map(|&b| if b == 1 { '1' } else { '0' }).collect::<String>()
        ));
        format!("cannot write {} (the mask is printed above): {e}", path.display())
    })
}

pub fn run(cmd: MaskCommand) -> i32 {
    let MaskCommand::Check {
        seq,
        file,
        json,
        full_det,
    } = cmd;
    let mask = match read_mask(seq, file) {
        Ok(m) => m,
        Err(e) => return fail(e),
    };
    let r = check_mask(&mask, CheckOptions { full_det });
    if json {
        return print_json(&r);
    }
    outln!("shape          {} x {}", r.shape.0, r.shape.1);
    outln!(
        "weight         {} (transmissivity {} = {:.6})",
        r.weight,
        r.transmissivity,
        r.transmissivity_decimal
    );
    if let Some(f) = &r.flatness {
        if let Some(d) = f.degenerate {
            outln!("degenerate     {d}");
        }
        match f.difference_set {
            None if f.degenerate.is_some() => outln!("flat           not applicable (degenerate mask)"),
            Some((v, k, l)) => outln!(
                "flat           yes: ({v}, {k}, {l}) difference set; |a_hat_j|^2 = {} for j != 0, |a_hat_0|^2 = {}",
                k - l,
                k * k
            ),
            None => {
                outln!(
                    "flat           no: off-peak autocorrelation takes {} values{}",
                    f.sidelobe_values.len(),
                    spread(&f.sidelobe_values)
                );
                outln!("               offending shifts (u, R(u)): {:?}", f.offending_shifts);
            }
        }
    }
    if let Some(s) = &r.spectrum_2d {
        if s.four_level {
            outln!(
                "2D spectrum    four-level: |C00|^2 = {}, |C0j|^2 = {:?}, |Ci0|^2 = {:?}, |Cij|^2 = {:?}; fully flat: {}",
                s.dc_dc,
                s.dc_ac.unwrap_or(0),
                s.ac_dc.unwrap_or(0),
                s.ac_ac.unwrap_or(0),
                s.fully_flat
            );
        } else {
            outln!("2D spectrum    not flat (autocorrelation is not of the four-level form)");
        }
    }
    if let Some(d) = &r.determinant {
        let shown = d.value.clone().unwrap_or_else(|| {
            format!(
                "{}{}... ({} digits)",
                if d.sign < 0 { "-" } else { "" },
                d.leading_digits,
                d.digits
            )
        });
        outln!("det circ(a)    {shown}  [{}]", d.method.name());
    }
    if let Some(note) = &r.determinant_note {
        outln!("det circ(a)    {note}");
    }
    if let Some(h) = &r.hadamard {
        outln!("Hadamard (3.8) {} (|det| / bound = {:.6})", h.comparison, h.ratio);
    }
    for d in &r.decoding {
        if d.perfect {
            outln!(
                "decoding {:<5} perfect: peak {}, every sidelobe {}",
                d.decoder,
                d.peak,
                d.sidelobes.keys().next().copied().unwrap_or(0)
            );
        } else {
            outln!(
                "decoding {:<5} NOT perfect: peak {}, sidelobes take {} values{}; offending ((u, v), value): {:?}",
                d.decoder,
                d.peak,
                d.sidelobes.len(),
                spread(&d.sidelobes),
                d.offending
            );
        }
    }
    0
}
