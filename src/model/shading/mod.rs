//! The illumination models as data: interpolation, reflection model, term mask and AOV output, the
//! specialization constants they become, and the f64 CPU oracle that evaluates the same equations.

pub mod albedo;
#[allow(dead_code)] // its generators are build.rs's (OUT_DIR/choices.rs, choices.glsl)
mod choices;
mod material;
pub mod oracle;
mod radiance;
pub mod scanline;
mod variant;
mod varyings;

pub use material::{
    Conductor, MAX_COLOUR, MAX_CONDUCTOR_INDEX, MIN_ROUGHNESS, Material, Pbr, blinn_exponent, check_colour,
};
pub use radiance::{Channels, Fresnel, fresnel_conductor, fresnel_dielectric};
pub use variant::{
    Build, Encode, InterpSpace, Interpolation, Output, Reflection, SpecConstants, Store, Terms, UnknownName, Variant,
    VariantOverride,
};
pub use varyings::{SurfaceInputs, Varyings};
