//! Which varyings (and vertex attributes) the forward pass's stages declare for a pipeline.
//!
//! lavapipe (Mesa 22.3) sets up plane equations, for every triangle, for every input a fragment module declares,
//! whether or not the specialised shader still reads it: specialization removes the reads, not the declarations.
//! On the peer's sphere at 512 segments the eight inputs declared for all variants made Phong interpolation 21 %
//! slower than the two it reads (docs/models.md). So build.rs compiles each stage once per set of varyings a
//! variant can read (the `VARYINGS` define of `shaders/include/varyings.glsl`) and a pipeline takes the modules of
//! its set; the specialization constants still pick the variant's code inside them.
//!
//! build.rs compiles this file too (`#[path]`, beside `choices.rs`), so it names no crate item but the table: it
//! works on the values of INTERPOLATION, REFLECTION and OUTPUT, the rows of `choices.rs`.

/// A set of varyings: the bits of the GLSL `VARYINGS` define.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Varyings(pub u32);

use super::choices::{INTERPOLATION, OUTPUT, REFLECTION, value};

const INTERP_FLAT: u32 = value(&INTERPOLATION, "INTERP_FLAT");
const INTERP_GOURAUD: u32 = value(&INTERPOLATION, "INTERP_GOURAUD");
const INTERP_PHONG: u32 = value(&INTERPOLATION, "INTERP_PHONG");
const REFLECT_SCHLICK: u32 = value(&REFLECTION, "REFLECT_SCHLICK");
const OUTPUT_SHADE: u32 = value(&OUTPUT, "OUTPUT_SHADE");
const OUTPUT_POSITION: u32 = value(&OUTPUT, "OUTPUT_POSITION");
const OUTPUT_NORMAL: u32 = value(&OUTPUT, "OUTPUT_NORMAL");
const OUTPUT_TANGENT: u32 = value(&OUTPUT, "OUTPUT_TANGENT");
const OUTPUT_PRIMITIVE: u32 = value(&OUTPUT, "OUTPUT_PRIMITIVE");
const OUTPUT_UV: u32 = value(&OUTPUT, "OUTPUT_UV");
const OUTPUT_TEXTURE: u32 = value(&OUTPUT, "OUTPUT_TEXTURE");
const MAP_NORMAL: u32 = 4;
const MAP_METAL_ROUGH: u32 = 8;

/// What an object's surface adds to the inputs of its pipeline: a diffuse texture (TEXTURED), an alpha test
/// (CUTOUT) and maps of the terms constant over it (MAPS' bits).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct SurfaceInputs {
    /// A diffuse texture.
    pub textured: bool,
    /// An alpha test.
    pub cutout: bool,
    /// The MAPS bits: 1 an ambient map, 2 an emission map, 4 a normal map.
    pub maps: u32,
    /// Vertex colours (VERTEX_COLOURS).
    pub coloured: bool,
}

impl SurfaceInputs {
    /// An untextured, opaque surface.
    pub const PLAIN: Self = Self { textured: false, cutout: false, maps: 0, coloured: false };
    /// Every kind of surface a pipeline can draw, for what build.rs compiles.
    pub const KINDS: [Self; 64] = {
        let mut kinds = [Self::PLAIN; 64];
        let mut i = 0;
        while i < 64 {
            let maps = ((i as u32 >> 2) & 1)
                | (((i as u32 >> 3) & 1) * MAP_NORMAL)
                | (((i as u32 >> 5) & 1) * MAP_METAL_ROUGH);
            kinds[i] = Self { textured: i & 1 != 0, cutout: i & 2 != 0, maps, coloured: i & 16 != 0 };
            i += 1;
        }
        kinds
    };
}

/// The sets of [`Varyings::every_set`], per stage.
#[derive(Debug, Default)]
pub struct EverySet {
    /// Fragment stages.
    pub fragment: Vec<Varyings>,
    /// Vertex stages.
    pub vertex: Vec<Varyings>,
    /// Flat's geometry stage, by the fragment set it feeds.
    pub geometry: Vec<Varyings>,
    /// Flat's vertex stage without a geometry stage ([`Varyings::pulled`]).
    pub pulled: Vec<Varyings>,
}

/// How many values INTERPOLATION, REFLECTION and OUTPUT take.
pub const VALUE_COUNTS: [u32; 3] =
    [INTERPOLATION.values.len() as u32, REFLECTION.values.len() as u32, OUTPUT.values.len() as u32];

impl Varyings {
    /// Nothing: the primitive-id AOV and the floor.
    pub const NONE: Self = Self(0);
    /// World position and normal: what Phong interpolation lights with; the position and normal AOVs.
    pub const SURFACE: Self = Self(1);
    /// The tangent and its handedness: Schlick's anisotropy per pixel; the tangent AOV.
    pub const TANGENT: Self = Self(2);
    /// Texture coordinates: a textured object; the UV and texture AOVs.
    pub const UV: Self = Self(4);
    /// Gouraud's lit colour i_tot, interpolated.
    pub const LIT: Self = Self(8);
    /// Flat's lit colour, one per face (the geometry stage's mean of the vertices' `LIT`).
    pub const FLAT: Self = Self(16);
    /// Vertex stage only: the tangent attribute, read to light the vertices with Schlick's model.
    pub const TANGENT_ATTRIBUTE: Self = Self(32);
    /// `LIT` and `FLAT` in two parts, i_amb + Σ i_diff and Σ i_spec, so that a texture modulates the first.
    /// Untextured, the one colour is the lecture's: C = α C3 + (1 − α) C2 …, with C the vertex's i_tot.
    pub const SPLIT: Self = Self(64);
    /// Screen space under MSAA: the clip w, read at the centroid, by which the fragment stage divides the inputs
    /// it reads at the centroid (gl_FragCoord.w is the pixel centre's).
    pub const SCREEN_W: Self = Self(128);
    /// The vertex colour, interpolated for Phong interpolation to scale ambient + diffuse per pixel.
    pub const COLOUR: Self = Self(256);
    /// Vertex stage only: the colour attribute, read to light coloured vertices (Gouraud, flat).
    pub const COLOUR_ATTRIBUTE: Self = Self(512);
    /// The inputs the fragment stage reads at the centroid of the covered samples, so that MSAA never
    /// extrapolates them past the triangle's values (forward.frag): Gouraud's colours.
    pub const CENTROID: Self = Self::LIT;
    /// Everything but [`Self::SCREEN_W`]: the uber shader, which picks the variant at run time.
    pub const ALL: Self = Self(127);

    /// Whether every bit of `other` is in the set.
    pub const fn contains(self, other: Self) -> bool {
        self.0 & other.0 == other.0
    }

    /// The union of two sets.
    pub const fn with(self, other: Self) -> Self {
        Self(self.0 | other.0)
    }

    /// What the fragment stage reads for the GLSL values of INTERPOLATION, REFLECTION and OUTPUT on `surface`: a
    /// textured cut-out reads its texture coordinates for the alpha test whatever it writes (but the primitive-id
    /// AOV, which declares no input and cuts nothing out), and term maps are sampled where the shade is written.
    pub const fn fragment(interpolation: u32, reflection: u32, output: u32, surface: SurfaceInputs) -> Self {
        // A metallic-roughness map scales the diffuse part per texel, as a texture does: the lit parts split.
        let split = surface.textured || surface.maps & MAP_METAL_ROUGH != 0;
        let set = Self::written(interpolation, reflection, output, split);
        let cut = surface.textured && surface.cutout && output != OUTPUT_PRIMITIVE;
        let mapped = surface.maps != 0 && output == OUTPUT_SHADE;
        let set = if cut || mapped { set.with(Self::UV) } else { set };
        // A normal map bends the normal in its tangent frame where the equation is solved per pixel.
        let per_pixel = output == OUTPUT_SHADE && interpolation == INTERP_PHONG;
        let set = if surface.maps & MAP_NORMAL != 0 && per_pixel { set.with(Self::TANGENT) } else { set };
        // Vertex colours scale ambient + diffuse where the equation is solved: per pixel, interpolated.
        if surface.coloured && per_pixel { set.with(Self::COLOUR) } else { set }
    }

    /// What the fragment stage reads to compute what it writes.
    const fn written(interpolation: u32, reflection: u32, output: u32, textured: bool) -> Self {
        match output {
            OUTPUT_SHADE => {
                let lit = match interpolation {
                    INTERP_PHONG if reflection == REFLECT_SCHLICK => Self::SURFACE.with(Self::TANGENT),
                    INTERP_PHONG => Self::SURFACE,
                    INTERP_GOURAUD => Self::LIT,
                    INTERP_FLAT => Self::FLAT,
                    _ => Self::NONE,
                };
                match (textured, interpolation) {
                    (false, _) => lit,
                    (true, INTERP_PHONG) => lit.with(Self::UV),
                    (true, _) => lit.with(Self::UV).with(Self::SPLIT),
                }
            }
            OUTPUT_POSITION | OUTPUT_NORMAL => Self::SURFACE,
            OUTPUT_TANGENT => Self::TANGENT,
            OUTPUT_UV | OUTPUT_TEXTURE => Self::UV,
            _ => Self::NONE,
        }
    }

    /// What the vertex stage declares when the fragment stage reads `self` (a set from [`Self::fragment`]):
    /// flat's face colours come from the geometry stage, which averages the vertices' `LIT` colours; vertices
    /// lit with Schlick's model read the tangent attribute, `coloured` vertices lit here their colour.
    pub const fn vertex(self, reflection: u32, coloured: bool) -> Self {
        let mut set = if self.contains(Self::FLAT) { Self(self.0 & !Self::FLAT.0).with(Self::LIT) } else { self };
        if set.contains(Self::LIT) && reflection == REFLECT_SCHLICK {
            set = set.with(Self::TANGENT_ATTRIBUTE);
        }
        if set.contains(Self::LIT) && coloured {
            set = set.with(Self::COLOUR_ATTRIBUTE);
        }
        set
    }

    /// The set of flat's vertex stage on a device without geometry shaders, when the fragment stage reads `self`
    /// (a set with [`Self::FLAT`]): it reads the mesh itself and writes the face colour the fragment stage reads,
    /// so it declares `self` and the attributes its lighting needs, as [`Self::vertex`] says.
    pub const fn pulled(self, reflection: u32, coloured: bool) -> Self {
        let attributes = Self::TANGENT_ATTRIBUTE.0 | Self::COLOUR_ATTRIBUTE.0;
        Self(self.0 | (self.vertex(reflection, coloured).0 & attributes))
    }

    /// The set a pipeline in screen space with MSAA takes instead of `self`: with [`Self::SCREEN_W`] where it
    /// reads an input at the centroid (Gouraud's colours; nothing of flat's or Phong interpolation's).
    pub const fn screen_multisampled(self) -> Self {
        if self.0 & Self::CENTROID.0 != 0 { self.with(Self::SCREEN_W) } else { self }
    }

    /// Every set a pipeline's fragment, vertex and geometry stage can take (the geometry stage, flat's only, is
    /// keyed by its fragment set), sorted, without repeats: what build.rs compiles.
    pub fn every_set() -> EverySet {
        let mut all = EverySet::default();
        for interpolation in 0..VALUE_COUNTS[0] {
            for reflection in 0..VALUE_COUNTS[1] {
                for output in 0..VALUE_COUNTS[2] {
                    for surface in SurfaceInputs::KINDS {
                        let set = Self::fragment(interpolation, reflection, output, surface);
                        for set in [set, set.screen_multisampled()] {
                            all.fragment.push(set);
                            all.vertex.push(set.vertex(reflection, surface.coloured));
                            // Only flat's face colour has a geometry stage (or, without one, a pulled vertex stage).
                            if interpolation == INTERP_FLAT && set.contains(Self::FLAT) {
                                all.geometry.push(set);
                                all.pulled.push(set.pulled(reflection, surface.coloured));
                            }
                        }
                    }
                }
            }
        }
        for sets in [&mut all.fragment, &mut all.vertex, &mut all.geometry, &mut all.pulled] {
            sets.sort();
            sets.dedup();
        }
        all
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::shading::{Interpolation, Output, Reflection};

    #[test]
    fn values_mirror_the_enums() {
        assert_eq!(
            VALUE_COUNTS,
            [Interpolation::ALL.len(), Reflection::ALL.len(), Output::ALL.len()].map(|n| n as u32)
        );
        assert_eq!(
            [INTERP_FLAT, INTERP_GOURAUD, INTERP_PHONG],
            [Interpolation::Flat, Interpolation::Gouraud, Interpolation::Phong].map(|i| i.value())
        );
        assert_eq!(REFLECT_SCHLICK, Reflection::Schlick.value());
        let outputs = [OUTPUT_SHADE, OUTPUT_POSITION, OUTPUT_NORMAL, OUTPUT_TANGENT, OUTPUT_UV, OUTPUT_TEXTURE];
        let named = [Output::Shade, Output::Position, Output::Normal, Output::Tangent, Output::Uv, Output::Texture];
        assert_eq!(outputs, named.map(|o| o.value()));
    }

    #[test]
    fn bits_mirror_the_glsl_defines() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/shaders/include/varyings.glsl");
        let text = std::fs::read_to_string(path).unwrap();
        let define = |name: &str| -> u32 {
            let line = text.lines().find(|l| l.starts_with(&format!("#define {name} "))).unwrap();
            line.split_whitespace().nth(2).unwrap().parse().unwrap()
        };
        assert_eq!(define("VARY_SURFACE"), Varyings::SURFACE.0);
        assert_eq!(define("VARY_TANGENT"), Varyings::TANGENT.0);
        assert_eq!(define("VARY_UV"), Varyings::UV.0);
        assert_eq!(define("VARY_LIT"), Varyings::LIT.0);
        assert_eq!(define("VARY_FLAT"), Varyings::FLAT.0);
        assert_eq!(define("VARY_TANGENT_ATTRIBUTE"), Varyings::TANGENT_ATTRIBUTE.0);
        assert_eq!(define("VARY_SPLIT"), Varyings::SPLIT.0);
        assert_eq!(define("VARY_SCREEN_W"), Varyings::SCREEN_W.0);
        assert_eq!(define("VARY_COLOUR"), Varyings::COLOUR.0);
        assert_eq!(define("VARY_COLOUR_ATTRIBUTE"), Varyings::COLOUR_ATTRIBUTE.0);
        assert_eq!(define("VARYINGS"), Varyings::ALL.0, "a module without VARYINGS declares everything");
    }

    fn fragment(i: Interpolation, r: Reflection, o: Output, textured: bool) -> Varyings {
        Varyings::fragment(i.value(), r.value(), o.value(), SurfaceInputs { textured, ..SurfaceInputs::PLAIN })
    }

    #[test]
    fn each_variant_reads_only_what_it_lights_with() {
        use Interpolation::*;
        let shade = |i, r, t| fragment(i, r, Output::Shade, t);
        assert_eq!(shade(Phong, Reflection::BlinnPhong, false), Varyings::SURFACE);
        assert_eq!(shade(Phong, Reflection::Schlick, false), Varyings::SURFACE.with(Varyings::TANGENT));
        assert_eq!(shade(Phong, Reflection::Lambert, true), Varyings::SURFACE.with(Varyings::UV));
        assert_eq!(shade(Gouraud, Reflection::Schlick, false), Varyings::LIT);
        let split_uv = Varyings::UV.with(Varyings::SPLIT);
        assert_eq!(shade(Flat, Reflection::Phong, true), Varyings::FLAT.with(split_uv));
        assert_eq!(shade(Gouraud, Reflection::Phong, true), Varyings::LIT.with(split_uv));
        // The vertex stage of a flat pipeline hands Gouraud's colours to the geometry stage; Schlick's model
        // lit per vertex needs the tangent attribute but no tangent varying.
        assert_eq!(
            shade(Flat, Reflection::Phong, true).vertex(Reflection::Phong.value(), false),
            Varyings::LIT.with(split_uv)
        );
        let schlick = shade(Gouraud, Reflection::Schlick, false).vertex(Reflection::Schlick.value(), false);
        assert_eq!(schlick, Varyings::LIT.with(Varyings::TANGENT_ATTRIBUTE));
        assert_eq!(fragment(Flat, Reflection::Lambert, Output::Tangent, false), Varyings::TANGENT);
        assert_eq!(fragment(Gouraud, Reflection::Lambert, Output::Texture, false), Varyings::UV);
        assert_eq!(fragment(Phong, Reflection::Lambert, Output::Primitive, true), Varyings::NONE);
        // A textured cut-out reads its texture coordinates for the alpha test, whatever it writes.
        let cutout = |o: Output, textured| {
            Varyings::fragment(
                Phong.value(),
                0,
                o.value(),
                SurfaceInputs { textured, cutout: true, ..SurfaceInputs::PLAIN },
            )
        };
        assert_eq!(cutout(Output::Position, true), Varyings::SURFACE.with(Varyings::UV));
        assert_eq!(cutout(Output::Tangent, true), Varyings::TANGENT.with(Varyings::UV));
        assert_eq!(cutout(Output::Position, false), Varyings::SURFACE, "untextured: opacity alone");
        assert_eq!(cutout(Output::Primitive, true), Varyings::NONE);
        // Term maps are sampled where the shade is written: an untextured Gouraud object reads UVs, not two parts.
        let mapped = |o: Output| {
            Varyings::fragment(Gouraud.value(), 0, o.value(), SurfaceInputs { maps: 2, ..SurfaceInputs::PLAIN })
        };
        assert_eq!(mapped(Output::Shade), Varyings::LIT.with(Varyings::UV));
        assert_eq!(mapped(Output::Normal), Varyings::SURFACE);
        let bent =
            |i: Interpolation| Varyings::fragment(i.value(), 0, 0, SurfaceInputs { maps: 4, ..SurfaceInputs::PLAIN });
        assert_eq!(bent(Phong), Varyings::SURFACE.with(Varyings::UV).with(Varyings::TANGENT), "a normal map's frame");
        assert_eq!(bent(Gouraud), Varyings::LIT.with(Varyings::UV), "vertices are lit with their own normals");
        // Vertex colours: interpolated for Phong, read by the vertex stage that lights Gouraud's and flat's.
        let coloured = SurfaceInputs { coloured: true, ..SurfaceInputs::PLAIN };
        let phong = Varyings::fragment(Phong.value(), 0, 0, coloured);
        assert_eq!(phong, Varyings::SURFACE.with(Varyings::COLOUR));
        let flat = Varyings::fragment(Flat.value(), 0, 0, coloured);
        assert_eq!(flat.vertex(0, true), Varyings::LIT.with(Varyings::COLOUR_ATTRIBUTE));
        // Screen space under MSAA adds the centroid's w where an input is read at the centroid.
        let screen = |i, r, t| shade(i, r, t).screen_multisampled();
        assert_eq!(screen(Gouraud, Reflection::Phong, true), Varyings::LIT.with(split_uv).with(Varyings::SCREEN_W));
        assert_eq!(screen(Phong, Reflection::Phong, false), Varyings::SURFACE, "nothing at the centroid");
        assert_eq!(screen(Flat, Reflection::Phong, true), Varyings::FLAT.with(split_uv), "nothing at the centroid");
    }

    #[test]
    fn the_sets_compiled_are_few() {
        let sets = Varyings::every_set();
        // 18 fragment and 18 vertex sets (a cut-out's AOVs and untextured term maps add UVs, vertex colours their
        // varying), the vertex stages that light coloured vertices, and the screen-space MSAA copies of Gouraud's.
        // Flat's geometry stage only for its face colour (3 sets); the pulled vertex stage per such set with or
        // without the tangent and the colour attributes.
        assert!(sets.fragment.len() <= 21 && sets.vertex.len() <= 36 && sets.geometry.len() <= 3, "{sets:?}");
        assert!(sets.pulled.len() <= 4 * sets.geometry.len(), "{sets:?}");
    }
}
