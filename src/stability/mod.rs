//! Where each method fails: `shadelab stability` sweeps every variant over hostile inputs, measures the
//! highlight a tessellation loses and how much it crawls from frame to frame, and checks the models' energy
//! and symmetry on the CPU.

pub mod cases;
pub mod document;
pub mod energy;
mod energy_report;
pub mod highlight;
pub mod report;
pub mod space;
pub mod sweep;

/// One CSV line (RFC 4180): fields with a comma, quote or line break are quoted, quotes doubled.
pub fn csv_line(fields: &[&str]) -> String {
    let quoted: Vec<String> = fields
        .iter()
        .map(|f| if f.contains([',', '"', '\n']) { format!("\"{}\"", f.replace('"', "\"\"")) } else { f.to_string() })
        .collect();
    quoted.join(",") + "\n"
}
