//! The spectra a scene file gives, as data: each colour given as a spectrum with the RGB the rasteriser takes
//! for it, and which of a material's, a light's and the scene's colours have one (`spectra.rs` reads them for
//! the spectral reference).

use glam::{DVec3, Vec3};

use crate::model::shading::Conductor;
use crate::model::spectrum::{Sampled, colorimetry};

/// A colour given as a spectrum, and the RGB the rasteriser takes for it.
#[derive(Debug, Clone, PartialEq)]
pub struct Given {
    /// The spectrum at the observer's wavelengths.
    pub spectrum: Sampled,
    /// Its RGB, gamut-clipped (no channel below 0).
    pub rgb: Vec3,
    /// Where it came from, as a scene file names it: a name or an absolute path, and the scale (saving writes it).
    pub source: Option<(String, f32)>,
}

impl Given {
    /// A reflectance: its RGB is its colour under D65.
    pub fn reflectance(spectrum: Sampled) -> Self {
        Self::with_rgb(spectrum, colorimetry().reflectance_rgb(&spectrum))
    }

    /// A light or an emitted radiance: its RGB is its own colour.
    pub fn light(spectrum: Sampled) -> Self {
        Self::with_rgb(spectrum, colorimetry().rgb(&spectrum))
    }

    fn with_rgb(spectrum: Sampled, rgb: DVec3) -> Self {
        Self { spectrum, rgb: rgb.max(DVec3::ZERO).as_vec3(), source: None }
    }

    /// The spectrum, while `rgb` is still the colour it was reduced to.
    pub(super) fn current(given: Option<&Self>, rgb: Vec3) -> Option<Sampled> {
        Self::standing(given, rgb).map(|g| g.spectrum)
    }

    /// `given`, while `rgb` is still the colour it was reduced to.
    pub fn standing(given: Option<&Self>, rgb: Vec3) -> Option<&Self> {
        given.filter(|g| g.rgb == rgb)
    }
}

/// A metal given by spectra of n and k, and the RGB conductor the rasteriser takes for it.
#[derive(Debug, Clone, PartialEq)]
pub struct GivenMetal {
    /// n(λ).
    pub n: Sampled,
    /// k(λ).
    pub k: Sampled,
    /// n and k reduced to RGB: each channel's average of them, weighed by its sensitivity under D65.
    pub rgb: Conductor,
    /// The name or absolute path a scene file gave (saving writes it).
    pub source: Option<String>,
}

impl GivenMetal {
    /// The metal of index spectra `n` and `k`.
    pub fn new(n: Sampled, k: Sampled) -> Self {
        let reduce = |s: &Sampled| colorimetry().band_average(s).as_vec3();
        Self { n, k, rgb: Conductor { n: reduce(&n), k: reduce(&k) }, source: None }
    }
}

/// The spectra given for an object's material.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SurfaceSpectra {
    /// m_amb.
    pub ambient: Option<Given>,
    /// m_diff.
    pub diffuse: Option<Given>,
    /// m_spec.
    pub specular: Option<Given>,
    /// m_emi.
    pub emission: Option<Given>,
    /// The metal's n and k.
    pub metal: Option<GivenMetal>,
}

impl SurfaceSpectra {
    /// Whether nothing is given.
    pub fn is_empty(&self) -> bool {
        *self == Self::default()
    }
}

/// The spectra given for a light.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct LightSpectra {
    /// S_diff.
    pub diffuse: Option<Given>,
    /// S_spec.
    pub specular: Option<Given>,
}

/// The spectra given for the scene's global colours.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SceneSpectra {
    /// S_amb.
    pub ambient: Option<Given>,
    /// The background's radiance.
    pub background: Option<Given>,
}
