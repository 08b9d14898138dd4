//! A spectrum as the spectral reference carries it: its values at the observer table's wavelengths (380, 385, …,
//! 780 nm), so that products of spectra are products of samples and a colour is one weighted sum away.

use std::ops::{Add, AddAssign, Mul};

use super::Spectrum;
use super::cie::{CMF, STEP_NM};

/// How many wavelengths a [`Sampled`] spectrum holds: the rows of [`CMF`].
pub const WAVELENGTHS: usize = CMF.len();

/// Values at 380, 385, …, 780 nm (the rows of [`CMF`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sampled(pub [f64; WAVELENGTHS]);

impl Sampled {
    /// The same value at every wavelength.
    pub const fn splat(value: f64) -> Self {
        Self([value; WAVELENGTHS])
    }

    /// `spectrum` at the table's wavelengths. A spectral line of power P at λ, between wavelengths i and i + 1 at
    /// fraction f of the step, adds P (1 − f) / Δλ to sample i and P f / Δλ to sample i + 1: the tristimulus sums
    /// then weigh it by the observer interpolated linearly at λ, its exact integral against that observer.
    pub fn of(spectrum: &Spectrum) -> Self {
        let mut s = Self(std::array::from_fn(|i| spectrum.at(wavelength(i))));
        for &(nm, power) in spectrum.lines() {
            let x = ((nm - wavelength(0)) / STEP_NM).clamp(0.0, (WAVELENGTHS - 1) as f64);
            let i = (x.floor() as usize).min(WAVELENGTHS - 2);
            let f = x - i as f64;
            s.0[i] += power * (1.0 - f) / STEP_NM;
            s.0[i + 1] += power * f / STEP_NM;
        }
        s
    }

    /// `f` of each value.
    pub fn map(self, f: impl Fn(f64) -> f64) -> Self {
        Self(self.0.map(f))
    }

    /// `f` of each pair of values at one wavelength.
    pub fn zip_map(self, other: Self, f: impl Fn(f64, f64) -> f64) -> Self {
        Self(std::array::from_fn(|i| f(self.0[i], other.0[i])))
    }

    /// The tristimulus sums Σ s(λ) x̄(λ) Δλ, likewise ȳ and z̄.
    pub fn xyz(&self) -> [f64; 3] {
        let mut sum = [0.0; 3];
        for (s, cmf) in self.0.iter().zip(CMF) {
            for (total, c) in sum.iter_mut().zip(cmf) {
                *total += s * c * STEP_NM;
            }
        }
        sum
    }

    /// The largest value.
    pub fn max_element(&self) -> f64 {
        self.0.iter().copied().fold(f64::NEG_INFINITY, f64::max)
    }

    /// The smallest value.
    pub fn min_element(&self) -> f64 {
        self.0.iter().copied().fold(f64::INFINITY, f64::min)
    }
}

/// The wavelength of sample `i`, nanometres.
pub fn wavelength(i: usize) -> f64 {
    super::VISIBLE.0 + STEP_NM * i as f64
}

impl Add for Sampled {
    type Output = Self;
    fn add(self, other: Self) -> Self {
        self.zip_map(other, |a, b| a + b)
    }
}

impl AddAssign for Sampled {
    fn add_assign(&mut self, other: Self) {
        self.0.iter_mut().zip(other.0).for_each(|(a, b)| *a += b);
    }
}

impl Mul for Sampled {
    type Output = Self;
    fn mul(self, other: Self) -> Self {
        self.zip_map(other, |a, b| a * b)
    }
}

impl Mul<f64> for Sampled {
    type Output = Self;
    fn mul(self, k: f64) -> Self {
        self.map(|a| a * k)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_line_weighs_as_the_observer_at_its_wavelength() {
        // 1 W at 589 nm: the observer interpolated there, 0.2 of 585 nm's row and 0.8 of 590 nm's.
        let line = Sampled::of(&Spectrum::constant(0.0).with_lines(&[(589.0, 1.0)]).unwrap());
        let (a, b) = (CMF[41], CMF[42]);
        for (c, (a, b)) in line.xyz().iter().zip(a.iter().zip(b)) {
            assert!((c - (0.2 * a + 0.8 * b)).abs() < 1e-12, "{c}");
        }
        // At the band's ends and on a sample, a line falls on one sample.
        let ends =
            Sampled::of(&Spectrum::constant(0.0).with_lines(&[(380.0, 1.0), (780.0, 2.0), (555.0, 1.0)]).unwrap());
        assert_eq!((ends.0[0], ends.0[80], ends.0[35]), (1.0 / STEP_NM, 2.0 / STEP_NM, 1.0 / STEP_NM));
        assert!(Spectrum::constant(0.0).with_lines(&[(300.0, 1.0)]).is_err());
        assert!(Spectrum::constant(0.0).with_lines(&[(500.0, -1.0)]).is_err());
    }
}
