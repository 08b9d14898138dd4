//! What the equation carries per colour: one number (a scalar factor), three (RGB, as the rasteriser) or one per
//! wavelength (the spectral reference's [`Sampled`]). The oracle is written once over [`Channels`], so the RGB and
//! the spectral equation are the same code; and the Fresnel term, a number for a dielectric, is a colour for a
//! metal, whose complex index of refraction varies with wavelength.

use std::ops::{Add, AddAssign, Mul};

use glam::DVec3;

use crate::model::spectrum::Sampled;

/// Numbers per colour the illumination equation adds and multiplies channel by channel.
pub trait Channels: Copy + Add<Output = Self> + AddAssign + Mul<Output = Self> + Mul<f64, Output = Self> {
    /// `value` in every channel.
    fn splat(value: f64) -> Self;
    /// `f` of each pair of channels.
    fn zip_map(self, other: Self, f: impl Fn(f64, f64) -> f64) -> Self;
}

impl Channels for f64 {
    fn splat(value: f64) -> Self {
        value
    }
    fn zip_map(self, other: Self, f: impl Fn(f64, f64) -> f64) -> Self {
        f(self, other)
    }
}

impl Channels for DVec3 {
    fn splat(value: f64) -> Self {
        DVec3::splat(value)
    }
    fn zip_map(self, other: Self, f: impl Fn(f64, f64) -> f64) -> Self {
        DVec3::new(f(self.x, other.x), f(self.y, other.y), f(self.z, other.z))
    }
}

impl Channels for Sampled {
    fn splat(value: f64) -> Self {
        Sampled::splat(value)
    }
    fn zip_map(self, other: Self, f: impl Fn(f64, f64) -> f64) -> Self {
        Sampled::zip_map(self, other, f)
    }
}

/// The Fresnel reflectance of a surface: a dielectric's, of one real index of refraction, or a conductor's, of a
/// complex index n + i k in each channel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Fresnel<C> {
    /// A dielectric of relative index of refraction ≥ 1.
    Dielectric(f64),
    /// A conductor (a metal) of index n + i k, n > 0, k ≥ 0.
    Conductor {
        /// The real part n.
        n: C,
        /// The extinction coefficient k.
        k: C,
    },
}

impl<C: Channels> Fresnel<C> {
    /// The exact unpolarised reflectance at `c` = cos θ (Cook-Torrance's F).
    pub fn exact(&self, c: f64) -> C {
        match *self {
            Fresnel::Dielectric(eta) => C::splat(fresnel_dielectric(c, eta)),
            Fresnel::Conductor { n, k } => n.zip_map(k, |n, k| fresnel_conductor(c, n, k)),
        }
    }

    /// The reflectance at normal incidence, F0: a dielectric's ((η − 1)/(η + 1))², a conductor's
    /// ((n − 1)² + k²)/((n + 1)² + k²) per channel.
    pub fn normal(&self) -> C {
        match *self {
            Fresnel::Dielectric(eta) => C::splat(((eta - 1.0) / (eta + 1.0)).powi(2)),
            Fresnel::Conductor { n, k } => {
                n.zip_map(k, |n, k| ((n - 1.0).powi(2) + k * k) / ((n + 1.0).powi(2) + k * k))
            }
        }
    }

    /// Schlick's approximation f0 + (1 − f0)(1 − c)⁵, f0 the exact reflectance at normal incidence.
    pub fn schlick(&self, c: f64) -> C {
        let weight = (1.0 - c).max(0.0).powi(5);
        let f0 = self.normal();
        f0 + (C::splat(1.0) + f0 * -1.0) * weight
    }
}

/// Unpolarised Fresnel reflectance of a dielectric with relative index `eta` at `c` = cos θ (Cook & Torrance 1982).
pub fn fresnel_dielectric(c: f64, eta: f64) -> f64 {
    let g2 = eta * eta + c * c - 1.0;
    if g2 <= 0.0 {
        return 1.0;
    }
    let g = g2.sqrt();
    let a = (g - c) / (g + c);
    let b = (c * (g + c) - 1.0) / (c * (g - c) + 1.0);
    0.5 * a * a * (1.0 + b * b)
}

/// Unpolarised Fresnel reflectance of a conductor of complex index `n` + i`k` seen from air at `c` = cos θ ∈ (0, 1]:
/// the mean of R_s = (a² + b² − 2a c + c²) / (a² + b² + 2a c + c²) and
/// R_p = R_s (a² + b² − 2a s t + s² t²) / (a² + b² + 2a s t + s² t²), s = sin θ, t = tan θ, where
/// a² + b² = √((n² − k² − s²)² + 4n²k²) and a² = (a² + b² + n² − k² − s²) / 2 (Born & Wolf, Principles of Optics,
/// §14.2; docs/models.md). k = 0 is [`fresnel_dielectric`]; c = 1 gives ((n − 1)² + k²) / ((n + 1)² + k²).
pub fn fresnel_conductor(c: f64, n: f64, k: f64) -> f64 {
    let c = c.clamp(0.0, 1.0);
    let c2 = c * c;
    let s2 = 1.0 - c2;
    let t0 = n * n - k * k - s2;
    let a2b2 = (t0 * t0 + 4.0 * n * n * k * k).sqrt();
    let a = (0.5 * (a2b2 + t0)).max(0.0).sqrt();
    let rs = (a2b2 - 2.0 * a * c + c2) / (a2b2 + 2.0 * a * c + c2);
    // s t = s² / c and s² t² = s⁴ / c², multiplied through by c² so grazing incidence divides by nothing.
    let (st_c2, s2t2_c2) = (s2 * c, s2 * s2);
    let rp = rs * (a2b2 * c2 - 2.0 * a * st_c2 + s2t2_c2) / (a2b2 * c2 + 2.0 * a * st_c2 + s2t2_c2);
    0.5 * (rs + rp)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_conductor_without_extinction_is_a_dielectric_and_its_ends_are_known() {
        for eta in [1.0001, 1.33, 1.5, 2.4, 4.0] {
            for c in [1e-4, 0.1, 0.5, 0.9, 1.0] {
                let (d, m) = (fresnel_dielectric(c, eta), fresnel_conductor(c, eta, 0.0));
                assert!((d - m).abs() < 1e-12, "eta {eta} cos {c}: {d} {m}");
            }
        }
        // Copper at 600 nm (n 0.27, k 3.4): normal incidence as the closed form, grazing total.
        let (n, k) = (0.27, 3.4);
        let r0 = ((n - 1.0) * (n - 1.0) + k * k) / ((n + 1.0) * (n + 1.0) + k * k);
        assert!((fresnel_conductor(1.0, n, k) - r0).abs() < 1e-12);
        assert!((fresnel_conductor(0.0, n, k) - 1.0).abs() < 1e-12);
        // A metal's reflectance dips below its normal value before rising to 1 (the principal angle).
        let dip = (1..100).map(|i| fresnel_conductor(f64::from(i) / 100.0, n, k)).fold(f64::INFINITY, f64::min);
        assert!(dip < r0);
        // Schlick's approximation meets the exact term at both ends.
        let f = Fresnel::Conductor { n, k };
        assert!((f.schlick(1.0) - r0).abs() < 1e-12 && (f.schlick(0.0) - 1.0).abs() < 1e-12);
    }
}
