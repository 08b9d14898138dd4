//! Values in scene files: three numbers `[x, y, z]` exactly, and colours — `[r, g, b]` (linear RGB), or a
//! spectrum by name (`"D65"`, `"sodium"`, `"dark skin"`, `"ColorChecker 13"`) or a file of wavelength,value rows
//! (`"lamp.csv"`), either alone or as `{ spectrum = "...", scale = 0.8 }` — and a material's `metal` (`"copper"`,
//! or a file of wavelength, n, k rows). A light's spectrum (a light's colours, S_amb, m_emi, the background) is scaled to the luminance of RGB
//! white, then by `scale`; a reflectance's is taken as it is, times `scale`.

use std::path::Path;

use glam::Vec3;
use serde::Deserialize;

use super::{Given, GivenMetal};
use crate::model::shading::MAX_COLOUR;
use crate::model::spectrum::{Sampled, Spectrum, colorchecker, colorimetry, csv, illuminants, metals};

/// Three numbers `[x, y, z]`, exactly: serde's arrays would take `[0, 2, 5, 1]` and drop the 1.
#[derive(Clone, Copy)]
pub struct Xyz(pub [f32; 3]);

impl<'de> Deserialize<'de> for Xyz {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Numbers;
        impl<'de> serde::de::Visitor<'de> for Numbers {
            type Value = Xyz;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("an array of 3 numbers [x, y, z]")
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> Result<Xyz, A::Error> {
                let mut v = Vec::new();
                while let Some(x) = seq.next_element::<f32>()? {
                    v.push(x);
                }
                <[f32; 3]>::try_from(v.as_slice())
                    .map(Xyz)
                    .map_err(|_| serde::de::Error::custom(format!("expected 3 numbers [x, y, z], found {}", v.len())))
            }
        }
        d.deserialize_seq(Numbers)
    }
}

impl From<Xyz> for Vec3 {
    fn from(v: Xyz) -> Self {
        Vec3::from(v.0)
    }
}

/// A colour as a scene file gives it.
#[derive(Debug, Clone)]
pub enum ColourSpec {
    /// `[r, g, b]`.
    Rgb(Vec3),
    /// A spectrum's name or file, times `scale`.
    Spectrum {
        /// The name or the file (relative to the scene file).
        source: String,
        /// What the spectrum is multiplied by.
        scale: f32,
    },
}

/// What a colour is of: light reflected (a reflectance) or light itself.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    /// m_amb, m_diff, m_spec: a ratio of light, in [0, 1] for a real surface.
    Reflectance,
    /// S_amb, S_diff, S_spec, m_emi, the background: a spectral power.
    Light,
}

impl<'de> Deserialize<'de> for ColourSpec {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Colour;
        impl<'de> serde::de::Visitor<'de> for Colour {
            type Value = ColourSpec;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(
                    "a colour: [r, g, b], a spectrum's name or file (\"D65\", \"dark skin\", \"lamp.csv\"), or \
                     { spectrum = \"...\", scale = 1.0 }",
                )
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(self, seq: A) -> Result<ColourSpec, A::Error> {
                // Exactly three numbers, as every `[x, y, z]` of a scene file.
                let xyz = Xyz::deserialize(serde::de::value::SeqAccessDeserializer::new(seq))?;
                Ok(ColourSpec::Rgb(xyz.into()))
            }
            fn visit_str<E: serde::de::Error>(self, name: &str) -> Result<ColourSpec, E> {
                Ok(ColourSpec::Spectrum { source: name.to_string(), scale: 1.0 })
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(self, mut map: A) -> Result<ColourSpec, A::Error> {
                let (mut source, mut scale) = (None, 1.0);
                while let Some(key) = map.next_key::<String>()? {
                    match key.as_str() {
                        "spectrum" => source = Some(map.next_value::<String>()?),
                        "scale" => scale = map.next_value::<f32>()?,
                        other => {
                            return Err(serde::de::Error::custom(format!(
                                "unknown key `{other}` in a colour: it takes `spectrum` and `scale`"
                            )));
                        }
                    }
                }
                let source = source.ok_or_else(|| {
                    serde::de::Error::custom("a colour table needs `spectrum = \"...\"` (a name or a file)")
                })?;
                Ok(ColourSpec::Spectrum { source, scale })
            }
        }
        d.deserialize_any(Colour)
    }
}

/// Whether `source` names a file rather than a built-in spectrum.
fn is_file(source: &str) -> bool {
    source.contains(['/', '\\'])
        || source
            .rsplit_once('.')
            .is_some_and(|(_, ext)| ext.len() <= 4 && !ext.is_empty() && ext.chars().all(|c| c.is_ascii_alphabetic()))
}

/// The RGB the rasteriser takes for `spec` (the scene file's `key`) and the spectrum given for it, if one was.
pub fn resolve(spec: &ColourSpec, role: Role, dir: &Path, key: &str) -> Result<(Vec3, Option<Given>), String> {
    let (source, scale) = match spec {
        ColourSpec::Rgb(c) => return Ok((*c, None)),
        ColourSpec::Spectrum { source, scale } => (source, *scale),
    };
    if !scale.is_finite() || !(0.0..=MAX_COLOUR).contains(&scale) {
        return Err(format!("{key}: scale = {scale} must be finite, 0 or more and at most {MAX_COLOUR:e}"));
    }
    let (spectrum, origin) = if is_file(source) {
        let path = crate::util::tidy_path(&dir.join(source));
        (csv::load(&path).map_err(|e| format!("{key}: {e}"))?, absolute(&path))
    } else {
        (named(source, role).map_err(|e| format!("{key}: {e}"))?, source.clone())
    };
    let sampled = Sampled::of(&spectrum);
    let mut given = match role {
        Role::Reflectance => Given::reflectance(sampled * f64::from(scale)),
        Role::Light => {
            let normalised = colorimetry().normalised_light(&sampled).map_err(|e| format!("{key} ({source}): {e}"))?;
            Given::light(normalised * f64::from(scale))
        }
    };
    if given.spectrum.max_element() > f64::from(MAX_COLOUR) {
        let fix = match role {
            Role::Reflectance => "give a smaller `scale`",
            Role::Light => {
                "a light is scaled to RGB white's luminance, so one that is nearly invisible (its power where the \
                 eye hardly sees) grows huge: give it power in the visible band, or a smaller `scale`"
            }
        };
        return Err(format!("{key} ({source}): values above {MAX_COLOUR:e} — {fix}"));
    }
    given.source = Some((origin, scale));
    Ok((given.rgb, Some(given)))
}

/// `path` made absolute (a saved scene finds it from any folder), as text.
fn absolute(path: &Path) -> String {
    std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf()).to_string_lossy().into_owned()
}

/// The built-in spectrum `name` of `role`; a name of the other role, or none, is an error saying which names fit.
fn named(name: &str, role: Role) -> Result<Spectrum, String> {
    let patches = "a ColorChecker patch (\"dark skin\" … \"black 2\", or \"ColorChecker 1\" to \"ColorChecker 24\")";
    let lights = illuminants::NAMES.join(", ");
    let file = "or a file of wavelength,value rows (\"name.csv\")";
    match role {
        Role::Reflectance => colorchecker::named(name).ok_or_else(|| {
            if illuminants::named(name).is_ok() {
                format!("{name:?} is a light's spectrum; a reflectance is {patches}, {file}")
            } else {
                format!("no reflectance is named {name:?}: give {patches}, {file}")
            }
        }),
        Role::Light => illuminants::named(name).map_err(|_| {
            if colorchecker::named(name).is_some() {
                format!("{name:?} is a reflectance; a light's spectrum is one of {lights}, {file}")
            } else {
                format!("no light spectrum is named {name:?}: give one of {lights}, {file}")
            }
        }),
    }
}

/// The metal `source` names (one of [`metals::NAMES`] or a file of wavelength, n, k rows), the scene's `key`.
pub fn metal(source: &str, dir: &Path, key: &str) -> Result<GivenMetal, String> {
    let (metal, origin) = if is_file(source) {
        let path = crate::util::tidy_path(&dir.join(source));
        (metals::load(&path), absolute(&path))
    } else {
        (metals::named(source), source.to_string())
    };
    let metal = metal.map_err(|e| format!("{key}: {e}"))?;
    let (n, k) = (Sampled::of(&metal.n), Sampled::of(&metal.k));
    let limit = f64::from(crate::model::shading::MAX_CONDUCTOR_INDEX);
    if n.max_element() > limit || k.max_element() > limit {
        return Err(format!("{key} ({source}): n and k must be at most {limit} in 380-780 nm"));
    }
    Ok(GivenMetal { source: Some(origin), ..GivenMetal::new(n, k) })
}
