// Resources of the forward pass: the per-frame uniform block, the per-object uniform block and the push
// constants. Layouts mirror `shadelab::render::gpu` (std140); tests check the Rust sizes.
#ifndef SCENE_GLSL
#define SCENE_GLSL

const uint MAX_LIGHTS = 16u;

const uint TERM_AMBIENT = 1u;
const uint TERM_DIFFUSE = 2u;
const uint TERM_SPECULAR = 4u;
const uint TERM_EMISSION = 8u;

struct Light {
    vec4 position; // w = 1: point light at xyz; w = 0: directional, xyz points towards the light
    vec4 diffuse;  // rgb S_diff
    vec4 specular; // rgb S_spec
};

struct Material {
    vec4 ambient;  // rgb m_amb, w Phong's lobe scale (1, (n + 2) / 2 when normalised, 1 / (4 m^2) when PHYSICAL)
    vec4 diffuse;  // rgb m_diff, w Blinn-Phong's lobe scale (likewise)
    vec4 specular; // rgb m_spec, w 1 when the Phong and Blinn-Phong lobes are normalised (times n.l), else 0
    vec4 params;   // x m_shi (PHYSICAL: matched to the roughness), y roughness, z index of refraction, w isotropy p
};

// One light as the drawn object sees it: where it is, and the material's colours times the light's (products of
// uniforms, formed once on the CPU in f32, as the shader would, rather than per pixel). An object's lights are the
// scene's less those dropped from it (Object::raster_lights), in order.
struct LightProducts {
    vec4 position; // w = 1: point (or spot) light at xyz; w = 0: directional, xyz points towards the light
    vec4 diffuse;  // rgb m_diff S_diff, w a spot light's 1 / (cos(inner) - cos(outer))
    vec4 specular; // rgb m_spec S_spec
    vec4 spot;     // a spot light's unit axis (xyz, where it shines) and cos(outer) (w)
};

struct Object {
    mat4 model;
    mat4 normal_matrix; // inverse transpose of the model matrix's upper 3x3, in a mat4 for alignment
    Material material;
    vec4 ambient;       // rgb m_amb S_amb
    vec4 emission;      // rgb m_emi
    vec4 surface;       // x opacity, y alpha cutoff (read where CUTOUT is 1), z the normal map's scale
    vec4 conductor_n;   // rgb a metal's n (read where CONDUCTOR is 1)
    vec4 conductor_k;   // rgb a metal's k
    vec4 pbr;           // a metallic-roughness map's factors: x metallic, y perceptual roughness, z the F0 of its ior
    LightProducts lights[MAX_LIGHTS];
};

layout(set = 0, binding = 0, std140) uniform Frame {
    mat4 view_proj;
    vec4 eye;       // xyz camera position
    vec4 ambient;   // rgb S_amb
    uvec4 counts;   // x number of lights in use (the shaders take it as LIGHT_COUNT; kept for layout and tools)
    Light lights[MAX_LIGHTS];
} frame;

// The drawn object's block, bound at a dynamic offset per draw (a uniform block: scalar loads on lavapipe).
layout(set = 0, binding = 1, std140) uniform ObjectBlock {
    Object object;
} current;

// Set 1: the object's diffuse texture, ambient map, emission map, normal map and metallic-roughness map (a 1x1
// white one for each it lacks), mipmapped.
layout(set = 1, binding = 0) uniform sampler2D diffuse_texture;
layout(set = 1, binding = 1) uniform sampler2D ambient_map;
layout(set = 1, binding = 2) uniform sampler2D emission_map;
layout(set = 1, binding = 3) uniform sampler2D normal_map;
layout(set = 1, binding = 4) uniform sampler2D metal_rough_map;

layout(push_constant) uniform Push {
    uint object; // the object's index (written by the AOVs, whose w holds index + 1)
    uint terms;  // TERM_* mask: a push constant so toggling terms never needs another pipeline
    uint variant; // the uber shader's interpolation (bits 0-7) and reflection (bits 8-15); unused otherwise
} pc;

// The terms the lighting carries through the interpolation: a term with a map of its own (MAPS, variant.glsl) is
// added per pixel by the fragment stage instead.
uint lit_terms() {
    uint mapped = ((MAPS & MAP_AMBIENT) != 0u ? TERM_AMBIENT : 0u) | ((MAPS & MAP_EMISSION) != 0u ? TERM_EMISSION : 0u);
    return pc.terms & ~mapped;
}

#endif
