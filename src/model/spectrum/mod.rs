//! Spectra: a quantity that varies with wavelength (a reflectance, a light's spectral power), as samples at
//! wavelengths in nanometres, linear between them. A spectrum the project uses covers the visible band
//! ([`VISIBLE`]) that the colour-matching functions weigh ([`cie`]: the CIE 1931 observer, XYZ to linear sRGB).
//! [`csv`] reads one from a file of wavelength,value pairs, each fault an error naming its line; [`illuminants`]
//! holds the named lights.

pub mod cie;
pub mod colorchecker;
pub mod csv;
pub mod illuminants;
pub mod metals;
mod sampled;
mod upsampling;

pub use sampled::{Sampled, WAVELENGTHS};
pub use upsampling::{Colorimetry, colorimetry};

use std::fmt;

/// The visible band, nanometres: a spectrum must cover it (the CIE 1931 observer's weights outside are below
/// 0.0001 of their peak).
pub const VISIBLE: (f64, f64) = (380.0, 780.0);

/// What is wrong with a spectrum's samples: the 1-based line of a file where it comes from one, and what to do.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SpectrumError {
    /// The line at fault, where there is one.
    pub line: Option<usize>,
    /// What is wrong and how to fix it.
    pub message: String,
}

impl SpectrumError {
    fn at(line: Option<usize>, message: impl Into<String>) -> Self {
        Self { line, message: message.into() }
    }
}

impl fmt::Display for SpectrumError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(line) => write!(f, "line {line}: {}", self.message),
            None => f.write_str(&self.message),
        }
    }
}

impl std::error::Error for SpectrumError {}

/// Samples (wavelength nm, value), strictly increasing in wavelength, at least two, values finite and not
/// negative, covering [`VISIBLE`]; and spectral lines, each all its power at one wavelength (a sodium lamp's).
#[derive(Debug, Clone, PartialEq)]
pub struct Spectrum {
    samples: Vec<(f64, f64)>,
    lines: Vec<(f64, f64)>,
}

impl Spectrum {
    /// The spectrum of `samples` (each with the line it came from, for errors), checked as [`Spectrum`] says.
    pub fn new(samples: Vec<(f64, f64)>) -> Result<Self, SpectrumError> {
        let lines: Vec<Option<usize>> = vec![None; samples.len()];
        Self::from_lines(samples, &lines)
    }

    /// [`Self::new`], errors naming `lines[i]` for sample i.
    fn from_lines(samples: Vec<(f64, f64)>, lines: &[Option<usize>]) -> Result<Self, SpectrumError> {
        let line = |i: usize| lines.get(i).copied().flatten();
        for (i, &(nm, value)) in samples.iter().enumerate() {
            if !nm.is_finite() || !value.is_finite() {
                return Err(SpectrumError::at(line(i), format!("{nm} nm, {value}: not a finite number")));
            }
            if nm <= 0.0 {
                return Err(SpectrumError::at(line(i), format!("wavelength {nm} nm is not positive")));
            }
            if value < 0.0 {
                return Err(SpectrumError::at(
                    line(i),
                    format!("value {value} at {nm} nm is negative: reflectances and spectral powers are 0 or more"),
                ));
            }
            if i > 0 {
                let (before, _) = samples[i - 1];
                let was = line(i - 1).map_or(String::new(), |l| format!(" (line {l})"));
                if nm == before {
                    return Err(SpectrumError::at(line(i), format!("wavelength {nm} nm again{was}: one value each")));
                }
                if nm < before {
                    return Err(SpectrumError::at(
                        line(i),
                        format!("wavelength {nm} nm comes after {before} nm{was}: sort the samples by wavelength"),
                    ));
                }
            }
        }
        match samples.len() {
            0 => return Err(SpectrumError::at(None, "no samples: a spectrum needs wavelength,value pairs")),
            1 => return Err(SpectrumError::at(line(0), "only one sample: a spectrum needs at least two")),
            _ => {}
        }
        let (first, last) = (samples[0].0, samples[samples.len() - 1].0);
        if first > VISIBLE.0 || last < VISIBLE.1 {
            let units = if last < 10.0 { " (wavelengths are in nanometres, not micrometres)" } else { "" };
            return Err(SpectrumError::at(
                None,
                format!(
                    "the samples cover {first}-{last} nm, not the visible band {}-{} nm{units}: add samples out to \
                     its ends",
                    VISIBLE.0, VISIBLE.1
                ),
            ));
        }
        Ok(Self { samples, lines: Vec::new() })
    }

    /// The same value at every wavelength.
    pub fn constant(value: f64) -> Self {
        Self { samples: vec![(VISIBLE.0, value), (VISIBLE.1, value)], lines: Vec::new() }
    }

    /// This spectrum with spectral lines added: (wavelength nm, power), each within [`VISIBLE`] (a line outside is
    /// invisible), power finite and not negative: the power a line carries, where a sample's value is power per
    /// nanometre.
    pub fn with_lines(mut self, lines: &[(f64, f64)]) -> Result<Self, SpectrumError> {
        for &(nm, power) in lines {
            if !(VISIBLE.0..=VISIBLE.1).contains(&nm) || !power.is_finite() || power < 0.0 {
                let (lo, hi) = VISIBLE;
                return Err(SpectrumError::at(
                    None,
                    format!("a line of {power} at {nm} nm: lines lie in {lo}-{hi} nm, power 0 or more"),
                ));
            }
        }
        self.lines.extend_from_slice(lines);
        Ok(self)
    }

    /// The spectral lines (wavelength nm, power).
    pub fn lines(&self) -> &[(f64, f64)] {
        &self.lines
    }

    /// The samples (wavelength nm, value).
    pub fn samples(&self) -> &[(f64, f64)] {
        &self.samples
    }

    /// The value at `nm` of the continuous part: linear between samples, the end samples' values beyond them.
    pub fn at(&self, nm: f64) -> f64 {
        let s = &self.samples;
        let i = s.partition_point(|&(w, _)| w <= nm);
        match i {
            0 => s[0].1,
            i if i == s.len() => s[s.len() - 1].1,
            i => {
                let ((w0, v0), (w1, v1)) = (s[i - 1], s[i]);
                v0 + (v1 - v0) * (nm - w0) / (w1 - w0)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_spectrum_is_linear_between_its_samples_and_flat_beyond() {
        let s = Spectrum::new(vec![(380.0, 0.0), (580.0, 1.0), (780.0, 0.5)]).unwrap();
        assert_eq!(s.at(480.0), 0.5);
        assert_eq!(s.at(580.0), 1.0);
        assert_eq!(s.at(680.0), 0.75);
        assert_eq!((s.at(300.0), s.at(900.0)), (0.0, 0.5));
        assert_eq!(Spectrum::constant(0.3).at(555.0), 0.3);
    }

    #[test]
    fn samples_that_cannot_be_a_spectrum_are_refused_with_the_reason() {
        let refused = |samples: Vec<(f64, f64)>| Spectrum::new(samples).unwrap_err().message;
        assert!(refused(vec![]).contains("no samples"));
        assert!(refused(vec![(550.0, 1.0)]).contains("at least two"));
        assert!(refused(vec![(380.0, 1.0), (380.0, 1.0), (780.0, 1.0)]).contains("again"));
        assert!(refused(vec![(380.0, 1.0), (780.0, 1.0), (500.0, 1.0)]).contains("sort the samples"));
        assert!(refused(vec![(-1.0, 1.0), (780.0, 1.0)]).contains("not positive"));
        assert!(refused(vec![(380.0, -0.1), (780.0, 1.0)]).contains("negative"));
        assert!(refused(vec![(380.0, f64::NAN), (780.0, 1.0)]).contains("not a finite number"));
        assert!(refused(vec![(380.0, f64::INFINITY), (780.0, 1.0)]).contains("not a finite number"));
        assert!(refused(vec![(400.0, 1.0), (700.0, 1.0)]).contains("not the visible band 380-780 nm"));
        assert!(refused(vec![(0.38, 1.0), (0.78, 1.0)]).contains("nanometres, not micrometres"));
    }
}
