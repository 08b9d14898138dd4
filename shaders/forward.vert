#version 460
// Forward pass, vertex stage. Gouraud and flat light every vertex here; Phong hands position, normal and
// tangent on to be interpolated and lit per pixel.
#include "variant.glsl"
#include "scene.glsl"
#include "illumination.glsl"
#include "varyings.glsl"

// Attributes and varyings as the module's VARYINGS set declares them (varyings.glsl); the pipeline provides
// exactly the attributes declared here (src/gpu/render/forward.rs).
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
#if DECLARES(VARY_UV)
layout(location = 2) in vec2 a_uv;
#else
const vec2 a_uv = vec2(0.0);
#endif
#if DECLARES(VARY_TANGENT | VARY_TANGENT_ATTRIBUTE)
layout(location = 3) in vec4 a_tangent;
#else
const vec4 a_tangent = vec4(0.0);
#endif
#if DECLARES(VARY_COLOUR | VARY_COLOUR_ATTRIBUTE)
layout(location = 4) in vec4 a_colour; // sRGB codes / 255 (UNORM)
// The vertex colour in linear light: its codes decoded exactly (IEC 61966-2-1), as the reference decodes them.
vec3 vertex_colour() {
    vec3 c = a_colour.rgb;
    return mix(c / 12.92, pow((c + 0.055) / 1.055, vec3(2.4)), greaterThan(c, vec3(0.04045)));
}
#else
vec3 vertex_colour() {
    return vec3(1.0);
}
#endif

#if DECLARES(VARY_SURFACE)
layout(location = 0) out vec3 v_position;
layout(location = 1) out vec3 v_normal;
#else
vec3 v_position;
vec3 v_normal;
#endif
#if DECLARES(VARY_TANGENT)
layout(location = 2) out vec4 v_tangent;
#else
vec4 v_tangent;
#endif
#if DECLARES(VARY_UV)
layout(location = 3) out vec2 v_uv;
#else
vec2 v_uv;
#endif
// Gouraud's colour, interpolated (flat: handed to flat.geom): i_tot, or with a texture its two parts.
#if DECLARES(VARY_LIT)
layout(location = 4) out vec3 v_base; // i_tot; split: i_amb + sum i_diff, which the texture modulates
#else
vec3 v_base;
#endif
#if DECLARES(VARY_LIT) && DECLARES(VARY_SPLIT)
layout(location = 5) out vec3 v_specular; // split: sum i_spec
#else
vec3 v_specular;
#endif
#if DECLARES(VARY_SCREEN_W)
layout(location = 8) out float v_w; // screen space under MSAA: what the fragment stage divides by
#endif
#if DECLARES(VARY_COLOUR)
layout(location = 9) out vec3 v_colour; // Phong: scales ambient + diffuse per pixel
#else
vec3 v_colour;
#endif

// Every variant and AOV pipeline must rasterise exactly the same pixels: no contraction in gl_Position.
precise gl_Position;

void main() {
    Object o = current.object;
    vec4 world = o.model * vec4(a_position, 1.0);
    vec3 normal = mat3(o.normal_matrix) * a_normal * (BACK_FACES != 0u ? -1.0 : 1.0);
    vec4 tangent = vec4(mat3(o.model) * a_tangent.xyz, a_tangent.w);
    // The module's set decides which of these are outputs (varyings.glsl); the rest are private and removed.
    v_position = world.xyz;
    v_normal = normal;
    v_tangent = tangent;
    v_uv = a_uv;
    v_colour = vertex_colour();
    if (OUTPUT == OUTPUT_SHADE && INTERPOLATION != INTERP_PHONG) {
        Lit lit = illuminate(world.xyz, normal, tangent, lit_terms());
        lit.base *= vertex_colour(); // a vertex colour scales m_amb and m_diff, as a texture does
#if DECLARES(VARY_SPLIT)
        v_base = lit.base;
        v_specular = lit.specular;
#else
        v_base = lit.base + lit.specular; // no texture: the lecture's one colour per vertex
#endif
    }
    gl_Position = frame.view_proj * world;
#if DECLARES(VARY_SCREEN_W)
    v_w = gl_Position.w;
#endif
    if (INTERP_SPACE == SPACE_SCREEN) {
        float w = gl_Position.w; // undone per pixel by 1 / w (variant.glsl, forward.frag)
        v_position *= w;
        v_normal *= w;
        v_tangent *= w;
        v_uv *= w;
        v_colour *= w;
        if (INTERPOLATION == INTERP_GOURAUD) { // flat.geom averages the vertex colours as they are
            v_base *= w;
            v_specular *= w;
        }
    }
}
