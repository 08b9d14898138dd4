#version 460
// Flat interpolation exactly as the lecture defines it: the face's colour is the arithmetic mean of the
// colours lit at its three vertices, C = (C1 + C2 + C3) / 3 (not the provoking vertex's colour).
layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;

layout(location = 0) in vec3 g_position[];
layout(location = 1) in vec3 g_normal[];
layout(location = 2) in vec4 g_tangent[];
layout(location = 3) in vec2 g_uv[];
layout(location = 4) in vec3 g_color[];

layout(location = 0) out vec3 v_position;
layout(location = 1) out vec3 v_normal;
layout(location = 2) out vec4 v_tangent;
layout(location = 3) out vec2 v_uv;
layout(location = 4) out vec3 v_color;
layout(location = 5) flat out vec3 v_flat_color;

void main() {
    vec3 mean = (g_color[0] + g_color[1] + g_color[2]) / 3.0;
    for (int i = 0; i < 3; ++i) {
        gl_Position = gl_in[i].gl_Position;
        gl_PrimitiveID = gl_PrimitiveIDIn;
        v_position = g_position[i];
        v_normal = g_normal[i];
        v_tangent = g_tangent[i];
        v_uv = g_uv[i];
        v_color = g_color[i];
        v_flat_color = mean;
        EmitVertex();
    }
    EndPrimitive();
}
