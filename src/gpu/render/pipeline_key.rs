//! What a forward-pass pipeline is keyed on ([`PipelineKey`]: variant, output, colour format, samples, the
//! object's lights and surface, interpolation space, mirroring, metal), how flat interpolation makes a face's
//! colour on this device ([`FlatPath`]), and what one draw asks for ([`DrawSettings`]), from which an object's keys
//! follow.

use ash::vk;

use crate::gpu::vk::Context;
use crate::model::Samples;
use crate::model::scene::{Object, Scene};
use crate::model::shading::{
    Build, Encode, InterpSpace, Output, SurfaceInputs, Terms, Variant, VariantOverride, Varyings,
};

/// What identifies one forward-pass pipeline.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct PipelineKey {
    /// Interpolation × reflection.
    pub variant: Variant,
    /// Shaded colour or an AOV.
    pub output: Output,
    /// The colour attachment's format.
    pub color_format: vk::Format,
    /// Who makes the 8-bit codes (STORE, with the format).
    pub encode: Encode,
    /// How the pipeline's shaders pick the variant.
    pub build: Build,
    /// How many lights the object is lit by (LIGHT_COUNT: the scene's, less those dropped from it).
    pub lights: u32,
    /// Bit k set when the object's light k is directional (LIGHT_KINDS).
    pub light_kinds: u32,
    /// Samples per pixel of the attachments.
    pub samples: Samples,
    /// The object's texture, alpha test and term maps (TEXTURED, CUTOUT, MAPS).
    pub surface: SurfaceInputs,
    /// Where varyings are interpolated linearly (INTERP_SPACE).
    pub space: InterpSpace,
    /// The object's transform mirrors (negative determinant): its triangles wind clockwise on screen when they
    /// face the camera, so the front face is clockwise (as glTF viewers do).
    pub mirrored: bool,
    /// The draw of a double-sided object's back faces: front faces culled, the normal turned (BACK_FACES).
    pub back: bool,
    /// A metal: the physical models' Fresnel term is a conductor's (CONDUCTOR).
    pub conductor: bool,
    /// A physically described material: Phong and Blinn-Phong draw it through the matched parameters (PHYSICAL).
    pub physical: bool,
    /// Flat's face colour made without a geometry stage ([`FlatPath::Pulled`]); set by the pass, which knows
    /// the path.
    pub pulled: bool,
}

/// How flat interpolation makes a face's colour, the mean of its three lit vertices.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum FlatPath {
    /// An indexed draw whose geometry stage averages the three vertices the vertex stage lit (flat.geom).
    #[default]
    Geometry,
    /// A non-indexed draw of three vertices a triangle, each of which reads and lights all three corners from
    /// the mesh's buffers (forward.vert's PULLED): for devices without geometry shaders.
    Pulled,
}

impl FlatPath {
    /// Both paths, as `bench` names them.
    pub const ALL: [Self; 2] = [Self::Geometry, Self::Pulled];

    /// The path a device takes: the geometry stage where it has one.
    pub fn for_device(ctx: &Context) -> Self {
        if ctx.geometry_shader { Self::Geometry } else { Self::Pulled }
    }

    /// The name `devices` prints.
    pub fn name(self) -> &'static str {
        match self {
            Self::Geometry => "geometry shader",
            Self::Pulled => "vertex pulling",
        }
    }
}

impl PipelineKey {
    /// The varyings the fragment stage reads and the vertex stage declares (src/model/shading/varyings.rs).
    pub fn varyings(&self) -> (Varyings, Varyings) {
        match self.build {
            Build::Uber => (Varyings::ALL, Varyings::ALL),
            Build::Floor => (Varyings::NONE, Varyings::NONE),
            Build::Spec | Build::Pulled | Build::Separate => {
                let (v, r) = (self.variant.interpolation.value(), self.variant.reflection.value());
                let mut fragment = Varyings::fragment(v, r, self.output.value(), self.surface);
                // The benchmark's separate modules exist for one set a variant; they are timed perspective-correct.
                if self.build != Build::Separate && self.space == InterpSpace::Screen && self.samples.is_multisampled()
                {
                    fragment = fragment.screen_multisampled();
                }
                (fragment, fragment.vertex(r, self.surface.coloured))
            }
        }
    }

    /// The key of the pipeline that actually draws this: the uber and floor pipelines serve every variant.
    pub(super) fn canonical(self) -> Self {
        match self.build {
            Build::Spec | Build::Pulled | Build::Separate => self,
            Build::Uber => Self { variant: Variant::default(), output: Output::Shade, ..self },
            // The floor writes no varying: one pipeline whatever the space.
            Build::Floor => {
                Self { variant: Variant::default(), output: Output::Shade, space: InterpSpace::Perspective, ..self }
            }
        }
    }
}

/// Settings of one pass over the scene.
#[derive(Debug, Clone, Copy)]
pub struct DrawSettings {
    /// The variant for objects without their own.
    pub variant: Variant,
    /// What the fragment shader writes.
    pub output: Output,
    /// Which terms of the equation are on.
    pub terms: Terms,
    /// The colour attachment's format.
    pub color_format: vk::Format,
    /// Who makes the 8-bit codes: the pass (exact) or, into an sRGB format, the driver.
    pub encode: Encode,
    /// How the pipelines are built ([`Build::Spec`] but in benchmarks).
    pub build: Build,
    /// Samples per pixel of the target.
    pub samples: Samples,
    /// Where varyings are interpolated linearly.
    pub space: InterpSpace,
}

impl DrawSettings {
    /// Shaded output of `variant` into a one-sample `color_format` target, built the designed way, interpolated
    /// perspective-correctly and exactly encoded.
    pub fn shade(variant: Variant, terms: Terms, color_format: vk::Format) -> Self {
        Self {
            variant,
            output: Output::Shade,
            terms,
            color_format,
            encode: Encode::Exact,
            build: Build::Spec,
            samples: Samples::ONE,
            space: InterpSpace::Perspective,
        }
    }

    /// The pipeline `object` of `scene` is drawn with (its front faces).
    pub fn key_for(&self, scene: &Scene, object: &Object) -> PipelineKey {
        self.key(scene, object, object.variant)
    }

    /// The pipelines of `object`'s draws: its front faces, and a double-sided object's back faces after them.
    pub fn keys_for(&self, scene: &Scene, object: &Object) -> impl Iterator<Item = PipelineKey> {
        let front = self.key_for(scene, object);
        let back = object.material.double_sided.then_some(PipelineKey { back: true, ..front });
        std::iter::once(front).chain(back)
    }

    /// The pipeline of `object` drawn with `object_variant` in `scene`.
    pub(super) fn key(&self, scene: &Scene, object: &Object, object_variant: VariantOverride) -> PipelineKey {
        let mirrored = glam::Mat3::from_mat4(object.transform).determinant() < 0.0;
        let (lights, light_kinds) = scene.light_constants(object);
        PipelineKey {
            variant: object_variant.apply(self.variant),
            output: self.output,
            color_format: self.color_format,
            encode: self.encode,
            build: self.build,
            lights,
            light_kinds,
            samples: self.samples,
            surface: SurfaceInputs {
                textured: object.texture.is_some(),
                cutout: object.material.is_cutout(),
                maps: object.maps.bits(),
                coloured: object.mesh.coloured,
            },
            space: self.space,
            mirrored,
            back: false,
            conductor: object.material.conductor.is_some(),
            physical: object.material.physical,
            pulled: false,
        }
    }
}
