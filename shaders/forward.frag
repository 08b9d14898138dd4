#version 460
// Forward pass, fragment stage: Phong interpolation solves the illumination equation per pixel with the
// renormalised interpolated normal; Gouraud and flat write the colour the earlier stages lit.
#include "variant.glsl"
#include "scene.glsl"
#include "illumination.glsl"

layout(location = 0) in vec3 v_position;
layout(location = 1) in vec3 v_normal;
layout(location = 2) in vec4 v_tangent;
layout(location = 3) in vec2 v_uv;
layout(location = 4) in vec3 v_color;
layout(location = 5) flat in vec3 v_flat_color;

layout(location = 0) out vec4 o_color;

void main() {
    float id = float(pc.object + 1u);
    if (OUTPUT == OUTPUT_POSITION) {
        o_color = vec4(v_position, id);
    } else if (OUTPUT == OUTPUT_NORMAL) {
        o_color = vec4(v_normal, id);
    } else if (OUTPUT == OUTPUT_TANGENT) {
        o_color = v_tangent;
    } else if (OUTPUT == OUTPUT_PRIMITIVE) {
        o_color = vec4(float(gl_PrimitiveID), id, 0.0, 1.0);
    } else if (OUTPUT == OUTPUT_UV) {
        o_color = vec4(v_uv, 0.0, id);
    } else if (INTERPOLATION == INTERP_PHONG) {
        Material m = objects[pc.object].material;
        o_color = vec4(illuminate(v_position, v_normal, v_tangent, m, pc.terms), 1.0);
    } else if (INTERPOLATION == INTERP_GOURAUD) {
        o_color = vec4(v_color, 1.0);
    } else {
        o_color = vec4(v_flat_color, 1.0);
    }
}
