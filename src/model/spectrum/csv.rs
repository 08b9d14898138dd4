//! A spectrum from a text file of wavelength,value pairs, one a line (or several spectra sharing wavelengths, a
//! column each: a metal's n and k): wavelengths in nanometres, ascending; fields separated by a comma, a
//! semicolon, a tab or spaces. Empty lines and lines starting with `#` are skipped,
//! and so is a first line that is not numbers (a header such as `nm,reflectance`). Every fault is an error naming
//! its line and what to do.

use std::path::Path;

use super::{Spectrum, SpectrumError};

/// The spectrum `text` holds.
pub fn parse(text: &str) -> Result<Spectrum, SpectrumError> {
    let [spectrum] = parse_columns(text, ["value"])?;
    Ok(spectrum)
}

/// The spectra of `text`'s columns after the wavelength, named `names` in errors.
pub fn parse_columns<const N: usize>(text: &str, names: [&str; N]) -> Result<[Spectrum; N], SpectrumError> {
    let mut columns: [Vec<(f64, f64)>; N] = std::array::from_fn(|_| Vec::new());
    let mut lines = Vec::new();
    let mut header_allowed = true;
    for (i, raw) in text.lines().enumerate() {
        let line = i + 1;
        let content = raw.trim().trim_start_matches('\u{feff}');
        if content.is_empty() || content.starts_with('#') {
            continue;
        }
        let fields: Vec<&str> = content.split([',', ';', '\t', ' ']).map(str::trim).filter(|f| !f.is_empty()).collect();
        let numbers: Vec<Option<f64>> = fields.iter().map(|f| f.parse::<f64>().ok()).collect();
        if std::mem::take(&mut header_allowed) && numbers.iter().all(Option::is_none) {
            continue;
        }
        let Some(numbers) = numbers.iter().copied().collect::<Option<Vec<f64>>>().filter(|n| n.len() == N + 1) else {
            let expected = match N {
                1 => "two numbers, wavelength (nm) and value".to_string(),
                _ => format!("{} numbers, wavelength (nm) and {}", N + 1, names.join(", ")),
            };
            return Err(SpectrumError::at(Some(line), format!("expected {expected}, found {content:?}")));
        };
        for (column, value) in columns.iter_mut().zip(&numbers[1..]) {
            column.push((numbers[0], *value));
        }
        lines.push(Some(line));
    }
    let mut spectra = Vec::with_capacity(N);
    for (column, name) in columns.into_iter().zip(names) {
        spectra.push(Spectrum::from_lines(column, &lines).map_err(|e| match N {
            1 => e,
            _ => SpectrumError::at(e.line, format!("{name}: {}", e.message)),
        })?);
    }
    Ok(spectra.try_into().expect("one spectrum a column"))
}

/// The spectrum in the file at `path` (at most 16 MiB); an error names the file and, where there is one, the line.
pub fn load(path: &Path) -> Result<Spectrum, String> {
    let [spectrum] = load_columns(path, ["value"])?;
    Ok(spectrum)
}

/// [`parse_columns`] of the file at `path`, as [`load`] reads it.
pub fn load_columns<const N: usize>(path: &Path, names: [&str; N]) -> Result<[Spectrum; N], String> {
    let bytes = crate::util::read_limited(path, crate::util::limits::SPECTRUM, "spectrum file")
        .map_err(|e| format!("{}: cannot read: {e}", path.display()))?;
    let text = std::str::from_utf8(&bytes).map_err(|e| format!("{}: not UTF-8 text ({e})", path.display()))?;
    parse_columns(text, names).map_err(|e| match e.line {
        Some(line) => format!("{}:{line}: {}", path.display(), e.message),
        None => format!("{}: {}", path.display(), e.message),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_file_with_a_header_comments_and_any_separator_reads() {
        let text = "\u{feff}nm,reflectance\n# measured\n380, 0.1\n\n480;0.2\n580\t0.3\n680 0.4\n780 , 0.5\n";
        let s = parse(text).unwrap();
        assert_eq!(s.samples(), &[(380.0, 0.1), (480.0, 0.2), (580.0, 0.3), (680.0, 0.4), (780.0, 0.5)]);
    }

    #[test]
    fn each_fault_names_its_line() {
        let line_of = |text: &str| {
            let e = parse(text).unwrap_err();
            (e.line, e.message)
        };
        let (line, message) = line_of("380,1\n480,1\n470,1\n780,1\n");
        assert_eq!(line, Some(3));
        assert!(message.contains("comes after 480 nm (line 2)"), "{message}");
        let (line, message) = line_of("380,1\n# a comment\n380,2\n780,1\n");
        assert_eq!(line, Some(3));
        assert!(message.contains("again (line 1)"), "{message}");
        assert_eq!(line_of("380,1\n480,-2\n780,1\n").0, Some(2));
        assert_eq!(line_of("380,1\n-480,2\n780,1\n").0, Some(2));
        assert_eq!(line_of("380,1\n480,NaN\n780,1\n").0, Some(2));
        assert_eq!(line_of("380,1\n480,inf\n780,1\n").0, Some(2));
        let (line, message) = line_of("380,1\n480,1,2\n780,1\n");
        assert_eq!(line, Some(2));
        assert!(message.contains("expected two numbers"), "{message}");
        assert_eq!(line_of("nm,value\n380,1\nred,0.5\n").0, Some(3), "only the first line may be a header");
        assert_eq!(line_of("380,1\n").0, Some(1), "one sample");
        assert_eq!(
            line_of("400,1\n700,1\n"),
            (None, "the samples cover 400-700 nm, not the visible band 380-780 nm: add samples out to its ends".into())
        );
        assert_eq!(line_of("# nothing\n").0, None);
    }

    #[test]
    fn columns_share_the_wavelengths_and_name_themselves_in_errors() {
        let [n, k] = parse_columns("nm n k\n380 0.2 3\n780 0.3 4\n", ["n", "k"]).unwrap();
        assert_eq!((n.at(580.0), k.at(580.0)), (0.25, 3.5));
        let e = parse_columns("380 0.2 3\n780 0.3\n", ["n", "k"]).unwrap_err();
        assert_eq!(e.line, Some(2));
        assert!(e.message.contains("expected 3 numbers, wavelength (nm) and n, k"), "{}", e.message);
        let e = parse_columns("380 0.2 3\n780 0.3 -4\n", ["n", "k"]).unwrap_err();
        assert!(e.line == Some(2) && e.message.starts_with("k: value -4"), "{e}");
    }

    #[test]
    fn a_file_that_is_missing_or_not_text_is_an_error_naming_it() {
        let dir = std::env::temp_dir().join(format!("shadelab-spectrum-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let missing = dir.join("missing.csv");
        assert!(load(&missing).unwrap_err().contains("missing.csv: cannot read"));
        let binary = dir.join("binary.csv");
        std::fs::write(&binary, [0xff, 0xfe, 0x00, 0x80]).unwrap();
        assert!(load(&binary).unwrap_err().contains("not UTF-8"));
        let bad = dir.join("bad.csv");
        std::fs::write(&bad, "380,1\n380,1\n").unwrap();
        let e = load(&bad).unwrap_err();
        assert!(e.contains("bad.csv:2: wavelength 380 nm again"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
