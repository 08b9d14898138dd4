#version 460
// Forward pass, vertex stage. Gouraud and flat light every vertex here; Phong hands position, normal and
// tangent on to be interpolated and lit per pixel.
#include "variant.glsl"
#include "scene.glsl"
#include "illumination.glsl"

layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec2 a_uv;
layout(location = 3) in vec4 a_tangent;

layout(location = 0) out vec3 v_position;
layout(location = 1) out vec3 v_normal;
layout(location = 2) out vec4 v_tangent;
layout(location = 3) out vec2 v_uv;
layout(location = 4) out vec3 v_base;     // Gouraud: i_amb + sum i_diff, interpolated
layout(location = 5) out vec3 v_specular; // Gouraud: sum i_spec, interpolated
layout(location = 6) flat out vec3 v_flat_base;
layout(location = 7) flat out vec3 v_flat_specular;

// Every variant and AOV pipeline must rasterise exactly the same pixels: no contraction in gl_Position.
precise gl_Position;

void main() {
    Object o = objects[pc.object];
    vec4 world = o.model * vec4(a_position, 1.0);
    v_position = world.xyz;
    v_normal = mat3(o.normal_matrix) * a_normal;
    v_tangent = vec4(mat3(o.model) * a_tangent.xyz, a_tangent.w);
    v_uv = a_uv;
    Lit lit = Lit(vec3(0.0), vec3(0.0));
    if (INTERPOLATION != INTERP_PHONG && OUTPUT == OUTPUT_SHADE) {
        lit = illuminate(world.xyz, v_normal, v_tangent, o.material, pc.terms);
    }
    v_base = lit.base;
    v_specular = lit.specular;
    v_flat_base = lit.base;
    v_flat_specular = lit.specular;
    gl_Position = frame.view_proj * world;
}
