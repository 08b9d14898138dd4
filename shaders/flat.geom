#version 460
// Flat interpolation exactly as the lecture defines it: the face's colour is the arithmetic mean of the
// colours lit at its three vertices, C = (C1 + C2 + C3) / 3 (not the provoking vertex's colour). The mean is
// taken of both parts of the colour, so a texture modulates the face's mean ambient + diffuse.
#include "varyings.glsl"

layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;

// The module's VARYINGS set is what the fragment stage reads (varyings.glsl); the vertex stage's set has LIT
// where this one has FLAT, and the rest passes through.
#if DECLARES(VARY_SURFACE)
layout(location = 0) in vec3 g_position[];
layout(location = 1) in vec3 g_normal[];
layout(location = 0) out vec3 v_position;
layout(location = 1) out vec3 v_normal;
#endif
#if DECLARES(VARY_TANGENT)
layout(location = 2) in vec4 g_tangent[];
layout(location = 2) out vec4 v_tangent;
#endif
#if DECLARES(VARY_UV)
layout(location = 3) in vec2 g_uv[];
layout(location = 3) out vec2 v_uv;
#endif
// The lit colour: i_tot, or with a texture its two parts (VARY_SPLIT).
#if DECLARES(VARY_FLAT | VARY_LIT)
layout(location = 4) in vec3 g_base[];
#endif
#if DECLARES(VARY_FLAT | VARY_LIT) && DECLARES(VARY_SPLIT)
layout(location = 5) in vec3 g_specular[];
#endif
#if DECLARES(VARY_FLAT)
layout(location = 6) flat out vec3 v_flat_base;
#endif
#if DECLARES(VARY_FLAT) && DECLARES(VARY_SPLIT)
layout(location = 7) flat out vec3 v_flat_specular;
#endif
#if DECLARES(VARY_SCREEN_W)
layout(location = 8) in float g_w[];
layout(location = 8) out float v_w;
#endif
// Only in the uber build (every varying): its fragment stage picks the interpolation at run time.
#if DECLARES(VARY_LIT)
layout(location = 4) out vec3 v_base;
#endif
#if DECLARES(VARY_LIT) && DECLARES(VARY_SPLIT)
layout(location = 5) out vec3 v_specular;
#endif

void main() {
#if DECLARES(VARY_FLAT)
    vec3 base = (g_base[0] + g_base[1] + g_base[2]) / 3.0;
#endif
#if DECLARES(VARY_FLAT) && DECLARES(VARY_SPLIT)
    vec3 specular = (g_specular[0] + g_specular[1] + g_specular[2]) / 3.0;
#endif
    for (int i = 0; i < 3; ++i) {
        gl_Position = gl_in[i].gl_Position;
        gl_PrimitiveID = gl_PrimitiveIDIn;
        // The set is what the fragment stage reads: everything declared passes through.
#if DECLARES(VARY_SURFACE)
        v_position = g_position[i];
        v_normal = g_normal[i];
#endif
#if DECLARES(VARY_TANGENT)
        v_tangent = g_tangent[i];
#endif
#if DECLARES(VARY_UV)
        v_uv = g_uv[i];
#endif
#if DECLARES(VARY_FLAT)
        v_flat_base = base;
#endif
#if DECLARES(VARY_FLAT) && DECLARES(VARY_SPLIT)
        v_flat_specular = specular;
#endif
#if DECLARES(VARY_SCREEN_W)
        v_w = g_w[i];
#endif
#if DECLARES(VARY_LIT)
        v_base = g_base[i];
#endif
#if DECLARES(VARY_LIT) && DECLARES(VARY_SPLIT)
        v_specular = g_specular[i];
#endif
        EmitVertex();
    }
    EndPrimitive();
}
