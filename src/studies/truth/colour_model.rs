//! How the exact reference carries colour: the [`ColourModel`], what each carrier takes from an RGB texel, and a
//! scene's colours (lights, materials, background) prepared in each.

use glam::DVec3;

use crate::model::scene::Scene;
use crate::model::shading::Channels;
use crate::model::shading::oracle::{Environment, Palette};
use crate::model::spectrum::{Sampled, colorimetry};

/// How the reference carries light: three RGB numbers, as the rasteriser does, or a spectrum — 81 samples, every
/// 5 nm over 380-780 nm, the observer table's own wavelengths, so that no colour-matching function is resampled
/// and a smooth spectrum's sums are the CIE's — reduced to linear sRGB through the CIE 1931 observer at the end.
/// Spectra a scene gives are used as given; RGB colours are upsampled (model::spectrum's upsampling module:
/// exact under D65, so a scene of RGB colours under white light renders as the RGB reference does).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum ColourModel {
    /// Linear RGB.
    #[default]
    Rgb,
    /// Spectral radiance, 5 nm bins over 380-780 nm.
    Spectral,
}

impl ColourModel {
    /// Both, RGB first.
    pub const ALL: [ColourModel; 2] = [ColourModel::Rgb, ColourModel::Spectral];

    /// The name the command line and reports use.
    pub fn name(self) -> &'static str {
        match self {
            ColourModel::Rgb => "rgb",
            ColourModel::Spectral => "spectral",
        }
    }
}

impl std::str::FromStr for ColourModel {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Self::ALL
            .into_iter()
            .find(|c| c.name().eq_ignore_ascii_case(s))
            .ok_or_else(|| format!("unknown colour model {s:?}: give rgb or spectral"))
    }
}

impl std::fmt::Display for ColourModel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// What the reference's colour carriers take from the RGB of a texel or a vertex colour (a factor on light).
pub(super) trait Carrier: Channels {
    fn factor(rgb: DVec3) -> Self;
    /// The Fresnel term of `m`'s RGB conductor or ior in this carrier, where it has one of its own (RGB; the
    /// spectral carrier's metals are measured spectra, not RGB).
    fn fresnel_of(m: &crate::model::shading::Material) -> Option<crate::model::shading::Fresnel<Self>>;
}

impl Carrier for DVec3 {
    fn factor(rgb: DVec3) -> Self {
        rgb
    }
    fn fresnel_of(m: &crate::model::shading::Material) -> Option<crate::model::shading::Fresnel<Self>> {
        Some(m.fresnel())
    }
}

impl Carrier for Sampled {
    fn factor(rgb: DVec3) -> Self {
        colorimetry().reflectance(rgb)
    }
    fn fresnel_of(_: &crate::model::shading::Material) -> Option<crate::model::shading::Fresnel<Self>> {
        None
    }
}

/// A scene's colours in one carrier: the lights, each object's material, the background.
pub(super) struct Colours<C> {
    pub(super) env: Environment<C>,
    pub(super) palettes: Vec<Palette<C>>,
    pub(super) background: C,
}

impl Colours<DVec3> {
    pub(super) fn rgb(scene: &Scene) -> Self {
        Self {
            env: Environment::of(scene),
            palettes: scene.objects.iter().map(|o| Palette::of(&o.material)).collect(),
            background: scene.background.as_dvec3(),
        }
    }
}

impl Colours<Sampled> {
    pub(super) fn spectral(scene: &Scene) -> Self {
        Self {
            env: scene.spectral_environment(),
            palettes: scene.objects.iter().map(|o| o.spectral_palette()).collect(),
            background: scene.spectral_background(),
        }
    }
}
