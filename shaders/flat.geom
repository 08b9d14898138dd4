#version 460
// Flat interpolation exactly as the lecture defines it: the face's colour is the arithmetic mean of the
// colours lit at its three vertices, C = (C1 + C2 + C3) / 3 (not the provoking vertex's colour). The mean is
// taken of both parts of the colour, so a texture modulates the face's mean ambient + diffuse.
#include "variant.glsl"

layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;

layout(location = 0) in vec3 g_position[];
layout(location = 1) in vec3 g_normal[];
layout(location = 2) in vec4 g_tangent[];
layout(location = 3) in vec2 g_uv[];
layout(location = 4) in vec3 g_base[];
layout(location = 5) in vec3 g_specular[];

layout(location = 0) out vec3 v_position;
layout(location = 1) out vec3 v_normal;
layout(location = 2) out vec4 v_tangent;
layout(location = 3) out vec2 v_uv;
layout(location = 4) out vec3 v_base;
layout(location = 5) out vec3 v_specular;
layout(location = 6) flat out vec3 v_flat_base;
layout(location = 7) flat out vec3 v_flat_specular;

void main() {
    vec3 base = (g_base[0] + g_base[1] + g_base[2]) / 3.0;
    vec3 specular = (g_specular[0] + g_specular[1] + g_specular[2]) / 3.0;
    for (int i = 0; i < 3; ++i) {
        gl_Position = gl_in[i].gl_Position;
        gl_PrimitiveID = gl_PrimitiveIDIn;
#if defined(UBER)
        // The uber fragment shader picks the interpolation at run time: it may read every varying.
        v_position = g_position[i];
        v_normal = g_normal[i];
        v_tangent = g_tangent[i];
        v_uv = g_uv[i];
        v_base = g_base[i];
        v_specular = g_specular[i];
#else
        // Only what the fragment stage of a flat pipeline reads.
        if (OUTPUT == OUTPUT_POSITION) {
            v_position = g_position[i];
        }
        if (OUTPUT == OUTPUT_NORMAL) {
            v_normal = g_normal[i];
        }
        if (OUTPUT == OUTPUT_TANGENT) {
            v_tangent = g_tangent[i];
        }
        if (OUTPUT == OUTPUT_UV || OUTPUT == OUTPUT_TEXTURE || (OUTPUT == OUTPUT_SHADE && TEXTURED != 0u)) {
            v_uv = g_uv[i];
        }
#endif
        v_flat_base = base;
        v_flat_specular = specular;
        EmitVertex();
    }
    EndPrimitive();
}
