// Specialization constants shared by every stage of the forward pass. Their ids and meanings mirror
// `shadelab::shading::SpecConstants` (src/model/shading/variant.rs); a test checks the Rust side's layout.
#ifndef VARIANT_GLSL
#define VARIANT_GLSL

const uint INTERP_FLAT = 0u;
const uint INTERP_GOURAUD = 1u;
const uint INTERP_PHONG = 2u;

const uint REFLECT_LAMBERT = 0u;
const uint REFLECT_PHONG = 1u;
const uint REFLECT_BLINN_PHONG = 2u;
const uint REFLECT_COOK_TORRANCE = 3u;
const uint REFLECT_SCHLICK = 4u;

// What the fragment shader writes: the shaded colour, or one of the float AOVs tests and the CPU reference read.
const uint OUTPUT_SHADE = 0u;
const uint OUTPUT_POSITION = 1u;  // xyz world position, w object index + 1 (0 = background)
const uint OUTPUT_NORMAL = 2u;    // xyz interpolated normal before renormalisation
const uint OUTPUT_TANGENT = 3u;   // xyzw interpolated tangent and handedness
const uint OUTPUT_PRIMITIVE = 4u; // x primitive index, y object index + 1
const uint OUTPUT_UV = 5u;        // xy texture coordinates
const uint OUTPUT_TEXTURE = 6u;   // rgb the diffuse texture's linear colour at this pixel

#if defined(UBER)
// The benchmark's uber shader: one pipeline for every variant, the choice read from the push constant at run
// time (the shader branches; `pc` is declared in scene.glsl, before any use of these names).
#define INTERPOLATION (pc.variant & 0xFFu)
#define REFLECTION ((pc.variant >> 8u) & 0xFFu)
const uint OUTPUT = OUTPUT_SHADE;
#elif defined(SEPARATE_INTERPOLATION)
// The benchmark's separate modules: the choice compiled in by #define, no specialization constants.
const uint INTERPOLATION = SEPARATE_INTERPOLATION;
const uint REFLECTION = SEPARATE_REFLECTION;
const uint OUTPUT = OUTPUT_SHADE;
#else
// The design: specialization constants pick the variant when the pipeline is built.
layout(constant_id = 0) const uint INTERPOLATION = INTERP_PHONG;
layout(constant_id = 1) const uint REFLECTION = REFLECT_BLINN_PHONG;
layout(constant_id = 2) const uint OUTPUT = OUTPUT_SHADE;
#endif

// The number of lights the scene has (0 to MAX_LIGHTS): a specialization constant in every build way, so no
// loop bound is read from memory at draw time.
layout(constant_id = 3) const uint LIGHT_COUNT = 1u;

// 1 when the object has a diffuse texture: untextured objects' pipelines carry no sample and no UV varying.
layout(constant_id = 4) const uint TEXTURED = 0u;

// Bit k set when light k is directional (its position's xyz points towards it), clear for a point light.
layout(constant_id = 5) const uint DIRECTIONAL_LIGHTS = 0u;

// Where varyings are interpolated linearly. Screen space is the lecture's scanline interpolation; GLSL's
// `noperspective` is a declaration a constant cannot choose, so the same arithmetic is done by hand: the vertex
// stage multiplies each varying by its clip w and the fragment stage by gl_FragCoord.w = 1 / w, which the
// rasteriser interpolates linearly on the screen. Perspective-correct interpolation of a_i w_i divided by the
// interpolated 1 / w is then the screen-linear sum of the a_i (docs/models.md).
const uint SPACE_PERSPECTIVE = 0u;
const uint SPACE_SCREEN = 1u;
layout(constant_id = 6) const uint INTERP_SPACE = SPACE_PERSPECTIVE;

// How the colour attachment stores what the pass writes (srgb_encode.glsl): STORE_LINEAR for a float target, or
// the exact 8-bit sRGB code of each colour as the last step, for an 8-bit target at one sample (an average of
// codes is no code, so multisampled targets stay linear and are encoded after the resolve).
layout(constant_id = 7) const uint STORE = 0u;

// 1 when the object's material has an alpha test (a cut-out: leaves, fences): a fragment whose coverage, the
// material's opacity times the diffuse texture's alpha, is below the cutoff is discarded. Opaque objects'
// pipelines carry no discard, so their early depth test stays on.
layout(constant_id = 8) const uint CUTOUT = 0u;

// The object's maps (`scene::TermMaps`): those of the terms constant over it each scale their term per texel
// in the fragment stage, and the interpolated lighting leaves that term out (lit_terms, scene.glsl); a normal
// map bends the normal where the equation is solved per pixel.
const uint MAP_AMBIENT = 1u;  // scales i_amb instead of the diffuse texture
const uint MAP_EMISSION = 2u; // scales m_emi
const uint MAP_NORMAL = 4u;   // bends the normal per pixel (Phong interpolation: the others light vertices)
layout(constant_id = 9) const uint MAPS = 0u;

// 1 for the second draw of a double-sided object: it culls the front faces and turns the normal around, so the
// back faces are lit as the side the viewer sees.
layout(constant_id = 10) const uint BACK_FACES = 0u;

// 1 when the object is a metal: the physical models' Fresnel term is a conductor's, of the complex index
// n + i k in the object block's conductor_n and conductor_k (per RGB channel), instead of the dielectric's of
// the material's index of refraction.
layout(constant_id = 11) const uint CONDUCTOR = 0u;

// 1 when the object's material is described physically (roughness and Fresnel, as glTF's): Phong and Blinn-Phong
// draw it through the matched parameters, their exponent from the roughness (in the material's params.x:
// Blinn-Phong's, Phong a quarter of it) and their height F0 / (4 m^2) (the lobe scales in ambient.w and diffuse.w
// are the 1 / (4 m^2); F0, the Fresnel term at normal incidence, is formed here).
layout(constant_id = 12) const uint PHYSICAL = 0u;

#endif
