//! Colours a scene file gives as spectra. The rasteriser renders RGB, so each such colour is reduced to the RGB a
//! real-time renderer would use — a reflectance (or a metal's n and k) under D65, the white that sRGB colours are
//! authored under; a light or emitted radiance by its own colour — and the spectrum is kept beside it for the
//! spectral reference. A kept spectrum stands for its colour only while the colour is still the RGB it was reduced
//! to: once an edit (the lab's, a script's) changes the RGB, the reference upsamples the new RGB instead. The
//! spectra given are data in `given.rs`; here the reference reads them.

use glam::Vec3;

use crate::model::shading::Fresnel;
use crate::model::shading::oracle::{Environment, OracleLight, Palette};
use crate::model::spectrum::{Sampled, colorimetry};

use super::{Given, Light, Object, Scene, SurfaceSpectra};

/// An RGB light's spectrum, or its given one.
fn light_spectrum(given: Option<&Given>, rgb: Vec3) -> Sampled {
    Given::current(given, rgb).unwrap_or_else(|| colorimetry().light(rgb.as_dvec3()))
}

/// An RGB reflectance's spectrum, or its given one.
fn reflectance_spectrum(given: Option<&Given>, rgb: Vec3) -> Sampled {
    Given::current(given, rgb).unwrap_or_else(|| colorimetry().reflectance(rgb.as_dvec3()))
}

impl Scene {
    /// What the spectral reference lights the scene with: given spectra, RGB lights as D65 times their
    /// upsampled colour.
    pub fn spectral_environment(&self) -> Environment<Sampled> {
        let rgb = Environment::of(self);
        let lights = self.lights.iter().zip(&rgb.lights).map(|(l, o)| l.spectral(o.position)).collect();
        Environment { eye: rgb.eye, ambient: light_spectrum(self.spectra.ambient.as_ref(), self.ambient), lights }
    }

    /// The background's spectral radiance.
    pub fn spectral_background(&self) -> Sampled {
        light_spectrum(self.spectra.background.as_ref(), self.background)
    }
}

impl Light {
    fn spectral(&self, position: glam::DVec4) -> OracleLight<Sampled> {
        let given = self.spectra.as_deref();
        OracleLight {
            position,
            cone: self.cone(),
            diffuse: light_spectrum(given.and_then(|s| s.diffuse.as_ref()), self.diffuse),
            specular: light_spectrum(given.and_then(|s| s.specular.as_ref()), self.specular),
        }
    }
}

impl Object {
    /// The object's material in spectra: given ones, RGB reflectances upsampled, m_emi as a light is; a metal
    /// of given n and k takes them, one of RGB n and k takes them upsampled as reflectances.
    pub fn spectral_palette(&self) -> Palette<Sampled> {
        let m = &self.material;
        let given = self.spectra.as_deref();
        let part = |f: fn(&SurfaceSpectra) -> Option<&Given>| given.and_then(f);
        let c = colorimetry();
        let fresnel = match m.conductor {
            Some(rgb) => match given.and_then(|s| s.metal.as_ref()).filter(|g| g.rgb == rgb) {
                Some(g) => Fresnel::Conductor { n: g.n, k: g.k },
                None => Fresnel::Conductor {
                    n: c.reflectance(rgb.n.as_dvec3()).map(|n| n.max(1e-3)),
                    k: c.reflectance(rgb.k.as_dvec3()).map(|k| k.max(0.0)),
                },
            },
            None => Fresnel::Dielectric(f64::from(m.ior).max(1.0)),
        };
        Palette {
            ambient: reflectance_spectrum(part(|s| s.ambient.as_ref()), m.ambient),
            diffuse: reflectance_spectrum(part(|s| s.diffuse.as_ref()), m.diffuse),
            specular: reflectance_spectrum(part(|s| s.specular.as_ref()), m.specular),
            emission: light_spectrum(part(|s| s.emission.as_ref()), m.emission),
            fresnel,
        }
    }
}
