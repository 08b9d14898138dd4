//! What studies write for people to read: charts as SVG and PNG ([`plot`], [`lines`]), reports as Markdown and
//! HTML ([`document`]) and CSV lines.

pub mod bars;
pub mod document;
pub mod lines;
pub mod plot;

/// One CSV line (RFC 4180): fields with a comma, quote or line break are quoted, quotes doubled.
pub fn csv_line(fields: &[&str]) -> String {
    let quoted: Vec<String> = fields
        .iter()
        .map(|f| if f.contains([',', '"', '\n']) { format!("\"{}\"", f.replace('"', "\"\"")) } else { f.to_string() })
        .collect();
    quoted.join(",") + "\n"
}
