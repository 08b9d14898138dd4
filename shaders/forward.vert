#version 460
// Forward pass, vertex stage. Gouraud and flat light every vertex here; Phong hands position, normal and
// tangent on to be interpolated and lit per pixel.
//
// PULLED (flat interpolation on a device without geometry shaders, src/gpu/render/forward.rs): a non-indexed
// draw of three vertices a triangle. Each invocation reads its triangle's three corners from the mesh's buffers
// (set 2), lights them all and hands their mean on as a flat varying — what flat.geom does after the indexed
// draw — with its own corner's position and the rest of the set.
#include "variant.glsl"
#include "scene.glsl"
#include "illumination.glsl"
#include "varyings.glsl"

#ifndef PULLED
#define PULLED 0
#endif

// The inputs of one corner.
struct Attributes {
    vec3 position;
    vec3 normal;
    vec2 uv;
    vec4 tangent;
    vec4 colour; // sRGB codes / 255
};

#if PULLED
// The mesh as uploaded (src/model/scene/mesh.rs, Vertex: 13 words) and its three indices a triangle.
layout(set = 2, binding = 0, std430) readonly restrict buffer MeshVertices {
    uint vertex_words[];
};
layout(set = 2, binding = 1, std430) readonly restrict buffer MeshIndices {
    uint mesh_indices[];
};
const uint VERTEX_WORDS = 13u;

float word(uint at) {
    return uintBitsToFloat(vertex_words[at]);
}

Attributes fetch(uint vertex) {
    uint at = vertex * VERTEX_WORDS;
    Attributes a;
    a.position = vec3(word(at), word(at + 1u), word(at + 2u));
    a.normal = vec3(word(at + 3u), word(at + 4u), word(at + 5u));
    a.uv = vec2(word(at + 6u), word(at + 7u));
    a.tangent = vec4(word(at + 8u), word(at + 9u), word(at + 10u), word(at + 11u));
    a.colour = unpackUnorm4x8(vertex_words[at + 12u]);
    return a;
}
#else
// Attributes as the module's VARYINGS set declares them (varyings.glsl); the pipeline provides exactly the
// attributes declared here (src/gpu/render/forward.rs).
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
#else
const vec4 a_colour = vec4(1.0);
#endif
#endif

// The vertex colour in linear light: its codes decoded exactly (IEC 61966-2-1), as the reference decodes them.
vec3 vertex_colour(Attributes a) {
#if DECLARES(VARY_COLOUR | VARY_COLOUR_ATTRIBUTE)
    vec3 c = a.colour.rgb;
    return mix(c / 12.92, pow((c + 0.055) / 1.055, vec3(2.4)), greaterThan(c, vec3(0.04045)));
#else
    return vec3(1.0);
#endif
}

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
// Flat's face colour, the mean of the three corners' (PULLED; else flat.geom writes it, and the uber build,
// which declares every varying, must not declare these unwritten outputs at the locations flat.geom writes).
#if PULLED && DECLARES(VARY_FLAT)
layout(location = 6) flat out vec3 v_flat_base;
#endif
#if PULLED && DECLARES(VARY_FLAT) && DECLARES(VARY_SPLIT)
layout(location = 7) flat out vec3 v_flat_specular;
#endif
#if DECLARES(VARY_SCREEN_W)
layout(location = 8) out float v_w; // screen space under MSAA: what the fragment stage divides by
#endif
#if DECLARES(VARY_COLOUR)
layout(location = 9) out vec3 v_colour; // Phong: scales ambient + diffuse per pixel
#else
vec3 v_colour;
#endif
// The primitive-id AOV without geometry shaders: the triangle, which the fragment stage cannot read there.
#if PULLED && defined(PRIMITIVE_AOV)
layout(location = 10) flat out uint v_primitive;
#endif

// Every variant and AOV pipeline must rasterise exactly the same pixels: no contraction in gl_Position.
precise gl_Position;

// A corner's lit colour (Gouraud and flat): i_tot in base, or with a texture its two parts.
struct Lighting {
    vec3 base;
    vec3 specular;
};

// The world-space normal and tangent of a corner.
vec3 world_normal(Attributes a) {
    return mat3(current.object.normal_matrix) * a.normal * (BACK_FACES != 0u ? -1.0 : 1.0);
}

vec4 world_tangent(Attributes a) {
    return vec4(mat3(current.object.model) * a.tangent.xyz, a.tangent.w);
}

Lighting light_corner(vec3 world, Attributes a) {
    Lighting l = Lighting(vec3(0.0), vec3(0.0));
    if (OUTPUT == OUTPUT_SHADE && INTERPOLATION != INTERP_PHONG) {
        Lit lit = illuminate(world, world_normal(a), world_tangent(a), lit_terms());
        lit.base *= vertex_colour(a); // a vertex colour scales m_amb and m_diff, as a texture does
#if DECLARES(VARY_SPLIT)
        l = Lighting(lit.base, lit.specular);
#else
        l.base = lit.base + lit.specular; // no texture: the lecture's one colour per vertex
#endif
    }
    return l;
}

void main() {
#if PULLED
    uint triangle = uint(gl_VertexIndex) / 3u;
    uint own = uint(gl_VertexIndex) % 3u;
    Attributes a;
    precise vec4 world;
    vec3 base = vec3(0.0);
    vec3 specular = vec3(0.0);
    for (uint k = 0u; k < 3u; ++k) {
        Attributes corner = fetch(mesh_indices[3u * triangle + k]);
        precise vec4 corner_world = current.object.model * vec4(corner.position, 1.0);
        Lighting l = light_corner(corner_world.xyz, corner);
        base += l.base;
        specular += l.specular;
        if (k == own) {
            a = corner;
            world = corner_world;
        }
    }
#if defined(PRIMITIVE_AOV)
    v_primitive = triangle;
#endif
#if DECLARES(VARY_FLAT)
    v_flat_base = base / 3.0;
#endif
#if DECLARES(VARY_FLAT) && DECLARES(VARY_SPLIT)
    v_flat_specular = specular / 3.0;
#endif
#else
    Attributes a = Attributes(a_position, a_normal, a_uv, a_tangent, a_colour);
    vec4 world = current.object.model * vec4(a.position, 1.0);
    Lighting l = light_corner(world.xyz, a);
    v_base = l.base;
    v_specular = l.specular;
#endif
    // The module's set decides which of these are outputs (varyings.glsl); the rest are private and removed.
    v_position = world.xyz;
    v_normal = world_normal(a);
    v_tangent = world_tangent(a);
    v_uv = a.uv;
    v_colour = vertex_colour(a);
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
        if (INTERPOLATION == INTERP_GOURAUD) { // flat's colours are averaged as they are
            v_base *= w;
            v_specular *= w;
        }
    }
}
