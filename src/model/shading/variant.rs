//! Variants described as data, enumerated the same way by the renderer, the benchmarks and the tests.
//! The numeric values of interpolation, reflection and output are the rows of `choices.rs`, the GLSL constants
//! that build.rs generates from it.

use std::fmt;
use std::mem::{offset_of, size_of};
use std::str::FromStr;

use ash::vk;

/// An unknown name, with the valid ones for the message.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown {what} {given:?}; valid: {valid}")]
pub struct UnknownName {
    what: &'static str,
    given: String,
    valid: String,
}

/// Declares a C-like enum whose variants have stable names and GLSL values.
macro_rules! named_enum {
    ($(#[$meta:meta])* $name:ident, $what:literal, { $($(#[$vmeta:meta])* $variant:ident = $value:literal, $text:literal;)+ }) => {
        $(#[$meta])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
        #[repr(u32)]
        pub enum $name { $($(#[$vmeta])* $variant = $value,)+ }

        impl $name {
            /// Every value, in GLSL order.
            pub const ALL: &'static [Self] = &[$(Self::$variant,)+];

            /// The name the CLI and scene files use.
            pub const fn name(self) -> &'static str {
                match self { $(Self::$variant => $text,)+ }
            }

            /// The value of the GLSL constant.
            pub const fn value(self) -> u32 {
                self as u32
            }
        }

        impl fmt::Display for $name {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str(self.name())
            }
        }

        impl<'de> serde::Deserialize<'de> for $name {
            fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                let text = String::deserialize(d)?;
                text.parse().map_err(serde::de::Error::custom)
            }
        }

        impl serde::Serialize for $name {
            fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                s.serialize_str(self.name())
            }
        }

        impl FromStr for $name {
            type Err = UnknownName;
            fn from_str(s: &str) -> Result<Self, UnknownName> {
                Self::ALL.iter().copied().find(|v| v.name() == s).ok_or_else(|| UnknownName {
                    what: $what,
                    given: s.to_string(),
                    valid: Self::ALL.iter().map(|v| v.name()).collect::<Vec<_>>().join(", "),
                })
            }
        }
    };
}

// Interpolation, Reflection and Output, from the one table of their numbers and names (choices.rs).
include!(concat!(env!("OUT_DIR"), "/choices.rs"));

named_enum!(
    /// Where Gouraud's colours and Phong's normals are interpolated linearly: across the projected triangle in
    /// 3-D (perspective-correct, what the GPU does by default) or across the screen, as the lecture's scanline
    /// formulas C_A = α C3 + (1 − α) C2, C_B = β C3 + (1 − β) C1, C = φ C_A + (1 − φ) C_B write it.
    InterpSpace, "interpolation space", {
        /// Perspective-correct: linear on the triangle in the world.
        Perspective = 0, "perspective";
        /// Linear in screen space (`noperspective`): the lecture's scanline interpolation.
        Screen = 1, "screen";
    }
);

named_enum!(
    /// How a pipeline's shaders pick the variant (the benchmark compares them; renders use `spec`).
    Build, "build", {
        /// Specialization constants: one pipeline per variant, branches removed when it is built (the design).
        Spec = 0, "spec";
        /// One uber pipeline for all variants; the shader branches on a push constant at run time.
        Uber = 1, "uber";
        /// A shader module per variant with the choice compiled in by #define (no specialization constants).
        Separate = 2, "separate";
        /// The same geometry with a constant-colour fragment shader: the cost of rasterisation alone.
        Floor = 3, "floor";
        /// `spec` with flat's face colour made in the vertex stage, which reads the triangle's three corners
        /// itself (the path of devices without geometry shaders); the same pipelines as `spec` for the other
        /// interpolations.
        Pulled = 4, "pulled";
    }
);

/// One interpolation × reflection combination: what a pipeline renders.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Variant {
    /// How values spread over a triangle.
    pub interpolation: Interpolation,
    /// Which reflection model.
    pub reflection: Reflection,
}

impl Variant {
    /// A variant from its parts.
    pub const fn new(interpolation: Interpolation, reflection: Reflection) -> Self {
        Self { interpolation, reflection }
    }

    /// Every interpolation × reflection pair, interpolation-major.
    pub fn all() -> impl Iterator<Item = Self> {
        Interpolation::ALL.iter().flat_map(|&i| Reflection::ALL.iter().map(move |&r| Self::new(i, r)))
    }
}

impl Default for Variant {
    fn default() -> Self {
        Self::new(Interpolation::Phong, Reflection::BlinnPhong)
    }
}

impl fmt::Display for Variant {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.interpolation, self.reflection)
    }
}

impl FromStr for Variant {
    type Err = String;
    /// `interpolation/reflection`, e.g. `gouraud/blinn-phong`.
    fn from_str(s: &str) -> Result<Self, String> {
        let (i, r) = s
            .split_once('/')
            .ok_or_else(|| format!("variant {s:?} must be INTERPOLATION/REFLECTION, e.g. gouraud/phong"))?;
        Ok(Self::new(
            i.parse().map_err(|e: UnknownName| e.to_string())?,
            r.parse().map_err(|e: UnknownName| e.to_string())?,
        ))
    }
}

/// What one object fixes of the variant a render asks for; unset parts follow the render.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash)]
pub struct VariantOverride {
    /// Interpolation this object always uses.
    pub interpolation: Option<Interpolation>,
    /// Reflection model this object always uses.
    pub reflection: Option<Reflection>,
}

impl VariantOverride {
    /// The variant an object with this override is drawn with when the render asks for `base`.
    pub fn apply(self, base: Variant) -> Variant {
        Variant::new(self.interpolation.unwrap_or(base.interpolation), self.reflection.unwrap_or(base.reflection))
    }
}

impl From<Variant> for VariantOverride {
    fn from(v: Variant) -> Self {
        Self { interpolation: Some(v.interpolation), reflection: Some(v.reflection) }
    }
}

/// The ambient / diffuse / specular term mask. It is a push constant, not a specialization constant: toggling
/// terms is a teaching switch that must not multiply the variants' pipelines by 16, and a branch on a push constant is
/// uniform across the draw.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Terms(u32);

impl Terms {
    /// i_amb.
    pub const AMBIENT: Self = Self(1);
    /// Σ i_diff.
    pub const DIFFUSE: Self = Self(2);
    /// Σ i_spec.
    pub const SPECULAR: Self = Self(4);
    /// m_emi, the light the surface emits.
    pub const EMISSION: Self = Self(8);
    /// Every term: the full equation i_tot = m_emi + i_amb + Σ (i_diff + i_spec).
    pub const ALL: Self = Self(15);
    const NAMED: [(&'static str, Self); 4] = [
        ("ambient", Self::AMBIENT),
        ("diffuse", Self::DIFFUSE),
        ("specular", Self::SPECULAR),
        ("emission", Self::EMISSION),
    ];

    /// The mask of the shader's `TERM_*` bits (others are ignored).
    pub const fn from_bits(bits: u32) -> Self {
        Self(bits & Self::ALL.0)
    }

    /// The mask as the shader's `TERM_*` bits.
    pub const fn bits(self) -> u32 {
        self.0
    }

    /// Whether every term of `other` is on.
    pub const fn contains(self, other: Self) -> bool {
        self.0 & other.0 == other.0
    }

    /// This mask without the terms of `other`.
    pub const fn without(self, other: Self) -> Self {
        Self(self.0 & !other.0)
    }

    /// The union of two masks.
    pub const fn with(self, other: Self) -> Self {
        Self(self.0 | other.0)
    }
}

impl Default for Terms {
    fn default() -> Self {
        Self::ALL
    }
}

impl fmt::Display for Terms {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let names: Vec<_> = Self::NAMED.iter().filter(|(_, t)| self.contains(*t)).map(|(n, _)| *n).collect();
        if names.is_empty() {
            return f.write_str("none");
        }
        f.write_str(&names.join(","))
    }
}

impl FromStr for Terms {
    type Err = UnknownName;
    /// Comma-separated term names, `all` or `none`.
    fn from_str(s: &str) -> Result<Self, UnknownName> {
        match s {
            "all" => return Ok(Self::ALL),
            "none" => return Ok(Self(0)),
            _ => {}
        }
        let mut terms = Self(0);
        for part in s.split(',').map(str::trim) {
            let found = Self::NAMED.iter().find(|(n, _)| *n == part).map(|(_, t)| *t);
            terms = terms.with(found.ok_or_else(|| UnknownName {
                what: "term",
                given: part.to_string(),
                valid: "ambient, diffuse, specular, emission (comma-separated), all or none".into(),
            })?);
        }
        Ok(terms)
    }
}

/// The forward pass's specialization constants, one field per `constant_id` (GLSL `uint`, 4 bytes each).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct SpecConstants {
    /// `constant_id = 0`: INTERPOLATION.
    pub interpolation: u32,
    /// `constant_id = 1`: REFLECTION.
    pub reflection: u32,
    /// `constant_id = 2`: OUTPUT.
    pub output: u32,
    /// `constant_id = 3`: LIGHT_COUNT, the number of lights the scene has (the loop over lights unrolls).
    pub lights: u32,
    /// `constant_id = 4`: TEXTURED, 1 when the object has a diffuse texture.
    pub textured: u32,
    /// `constant_id = 5`: LIGHT_KINDS, bit k set when light k is directional (else a point light).
    pub light_kinds: u32,
    /// `constant_id = 6`: INTERP_SPACE, 0 perspective-correct, 1 screen-space interpolation.
    pub space: u32,
    /// `constant_id = 7`: STORE, how the colour attachment stores what the pass writes ([`Store`]).
    pub store: u32,
    /// `constant_id = 8`: CUTOUT, 1 when the object's material has an alpha test.
    pub cutout: u32,
    /// `constant_id = 9`: MAPS, the object's term maps (1 ambient, 2 emission).
    pub maps: u32,
    /// `constant_id = 10`: BACK_FACES, 1 for the draw of a double-sided object's back faces.
    pub back_faces: u32,
    /// `constant_id = 11`: CONDUCTOR, 1 when the object is a metal (its Fresnel term a conductor's).
    pub conductor: u32,
    /// `constant_id = 12`: PHYSICAL, 1 when the object's material is described physically
    /// ([`super::Material::physical`]): Phong and Blinn-Phong draw it through the matched parameters.
    pub physical: u32,
}

/// Who turns the pass's linear colour into 8-bit sRGB codes (`--encode`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, clap::ValueEnum, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Encode {
    /// shadelab: each colour's exactly rounded code (`crate::model::image::encode_srgb`), the same on every
    /// driver and code for code what a PNG of the float image holds — the pass's last step, or the encode pass.
    #[default]
    Exact,
    /// The driver: the pass writes linear colour into an sRGB attachment, whose encoder rounds it as the driver
    /// does (as real-time renderers do): a code may differ from the exact one where a value lies near a boundary.
    Driver,
}

impl Encode {
    /// Both, as `bench --encode` names them.
    pub const ALL: [Self; 2] = [Self::Exact, Self::Driver];

    /// The name `--encode` takes.
    pub const fn name(self) -> &'static str {
        match self {
            Self::Exact => "exact",
            Self::Driver => "driver",
        }
    }
}

impl fmt::Display for Encode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// How a colour attachment stores what the forward pass writes, and so what its last step writes
/// (shaders/include/srgb_encode.glsl): a float target the linear value, an 8-bit one under [`Encode::Exact`] the
/// exactly rounded sRGB code of each colour (`crate::model::image::encode_srgb` on the GPU); an sRGB one under
/// [`Encode::Driver`] the linear value, which the driver's encoder rounds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Store {
    /// A float target, or an sRGB one the driver encodes: the linear value.
    Linear,
    /// A UNORM target: the code / 255, which it stores as the code.
    UnormCode,
    /// An sRGB target: the code's own linear value, which the driver's encoder turns back into the code.
    SrgbCode,
}

impl Store {
    /// How a colour attachment of `format` stores the pass's output when `encode` makes the codes: the driver
    /// encodes only into an sRGB format (a UNORM one still takes exact codes, a float one linear values).
    pub fn for_target(format: vk::Format, encode: Encode) -> Self {
        match (encode, Self::for_format(format)) {
            (Encode::Driver, Self::SrgbCode) => Self::Linear,
            (_, store) => store,
        }
    }

    /// How a colour attachment of `format` stores the pass's output under the exact encode. 8-bit targets hold
    /// codes, so they take one sample: an average of codes is no code (multisampled targets are float, encoded
    /// after the resolve).
    pub fn for_format(format: vk::Format) -> Self {
        match format {
            vk::Format::R8G8B8A8_UNORM | vk::Format::B8G8R8A8_UNORM | vk::Format::A8B8G8R8_UNORM_PACK32 => {
                Self::UnormCode
            }
            vk::Format::R8G8B8A8_SRGB | vk::Format::B8G8R8A8_SRGB | vk::Format::A8B8G8R8_SRGB_PACK32 => Self::SrgbCode,
            _ => Self::Linear,
        }
    }

    /// What clearing to the linear colour `linear` writes into a target that stores as this says: as the pass's
    /// last step does, each colour's exact code (alpha rounded linearly).
    pub fn clear(self, linear: [f32; 4]) -> [f32; 4] {
        use crate::model::image::{encode_linear, encode_srgb, srgb_to_linear};
        let alpha = f32::from(encode_linear(linear[3])) / 255.0;
        let code = |c: f32| match self {
            Self::Linear => c,
            Self::UnormCode => f32::from(encode_srgb(c)) / 255.0,
            Self::SrgbCode => srgb_to_linear(encode_srgb(c)),
        };
        match self {
            Self::Linear => linear,
            _ => [code(linear[0]), code(linear[1]), code(linear[2]), alpha],
        }
    }

    /// The value of `STORE` (srgb_encode.glsl's STORE_*).
    pub const fn value(self) -> u32 {
        match self {
            Self::Linear => 0,
            Self::UnormCode => 1,
            Self::SrgbCode => 2,
        }
    }
}

impl SpecConstants {
    /// The constants that select `variant` writing `output` interpolated in `space` for a scene with `lights`
    /// lights of which those in the bit mask `light_kinds` are directional, for an object of `surface`
    /// (its front faces, or with `back_faces` a double-sided object's back ones; a metal with `conductor`; a
    /// physically described material with `physical`), into a target that stores what is written as `store` says.
    pub const fn new(
        variant: Variant,
        output: Output,
        space: InterpSpace,
        (lights, light_kinds): (u32, u32),
        (surface, back_faces, conductor, physical): (super::SurfaceInputs, bool, bool, bool),
        store: Store,
    ) -> Self {
        Self {
            interpolation: variant.interpolation.value(),
            reflection: variant.reflection.value(),
            output: output.value(),
            lights,
            textured: surface.textured as u32,
            light_kinds,
            space: space.value(),
            store: store.value(),
            cutout: surface.cutout as u32,
            maps: surface.maps,
            back_faces: back_faces as u32,
            conductor: conductor as u32,
            physical: physical as u32,
        }
    }

    /// Map entries built from the struct layout, so ids, offsets and sizes cannot drift from the fields.
    pub fn map_entries() -> [vk::SpecializationMapEntry; 13] {
        let entry = |id, offset, size| vk::SpecializationMapEntry { constant_id: id, offset: offset as u32, size };
        [
            entry(0, offset_of!(Self, interpolation), size_of::<u32>()),
            entry(1, offset_of!(Self, reflection), size_of::<u32>()),
            entry(2, offset_of!(Self, output), size_of::<u32>()),
            entry(3, offset_of!(Self, lights), size_of::<u32>()),
            entry(4, offset_of!(Self, textured), size_of::<u32>()),
            entry(5, offset_of!(Self, light_kinds), size_of::<u32>()),
            entry(6, offset_of!(Self, space), size_of::<u32>()),
            entry(7, offset_of!(Self, store), size_of::<u32>()),
            entry(8, offset_of!(Self, cutout), size_of::<u32>()),
            entry(9, offset_of!(Self, maps), size_of::<u32>()),
            entry(10, offset_of!(Self, back_faces), size_of::<u32>()),
            entry(11, offset_of!(Self, conductor), size_of::<u32>()),
            entry(12, offset_of!(Self, physical), size_of::<u32>()),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn map_entries_cover_the_struct_without_overlap() {
        let entries = SpecConstants::map_entries();
        let mut covered = vec![false; size_of::<SpecConstants>()];
        for (i, e) in entries.iter().enumerate() {
            assert_eq!(e.constant_id, i as u32);
            for byte in &mut covered[e.offset as usize..e.offset as usize + e.size] {
                assert!(!*byte, "constant {i} overlaps another");
                *byte = true;
            }
        }
        assert!(covered.iter().all(|&c| c), "every byte of SpecConstants is a constant");
        let c = SpecConstants::new(
            Variant::new(Interpolation::Gouraud, Reflection::Schlick),
            Output::Normal,
            InterpSpace::Screen,
            (7, 0b101),
            (super::super::SurfaceInputs { textured: true, cutout: true, maps: 3, coloured: false }, true, true, true),
            Store::SrgbCode,
        );
        let bytes = bytemuck::bytes_of(&c);
        let read =
            |e: &vk::SpecializationMapEntry| u32::from_ne_bytes(bytes[e.offset as usize..][..4].try_into().unwrap());
        assert_eq!(read(&entries[0]), 1);
        assert_eq!(read(&entries[1]), 4);
        assert_eq!(read(&entries[2]), 2);
        assert_eq!(read(&entries[3]), 7);
        assert_eq!(read(&entries[4]), 1);
        assert_eq!(read(&entries[5]), 0b101);
        assert_eq!(read(&entries[6]), 1);
        assert_eq!(read(&entries[7]), 2);
        assert_eq!(read(&entries[8]), 1);
        assert_eq!(read(&entries[9]), 3);
        assert_eq!(read(&entries[10]), 1);
        assert_eq!(read(&entries[11]), 1);
        assert_eq!(read(&entries[12]), 1);
    }

    #[test]
    fn every_pair_is_a_distinct_variant() {
        let all: Vec<_> = Variant::all().collect();
        assert_eq!(all.len(), 3 * 6);
        let mut unique = all.clone();
        unique.sort();
        unique.dedup();
        assert_eq!(unique.len(), all.len());
    }

    #[test]
    fn names_round_trip_and_unknown_names_list_the_valid_ones() {
        for r in Reflection::ALL {
            assert_eq!(r.name().parse::<Reflection>(), Ok(*r));
        }
        let err = "gooraud".parse::<Interpolation>().unwrap_err().to_string();
        assert!(err.contains("flat, gouraud, phong"), "{err}");
        assert_eq!("ambient,specular".parse::<Terms>().unwrap().bits(), 5);
        assert_eq!("all".parse::<Terms>().unwrap(), Terms::ALL);
        assert!("ambient,glow".parse::<Terms>().unwrap_err().to_string().contains("\"glow\""));
        assert_eq!(Terms::ALL.to_string(), "ambient,diffuse,specular,emission");
    }
}
