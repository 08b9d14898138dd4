#version 460
// The benchmark's floor: the forward pass's geometry with a constant colour, i.e. what rasterisation costs
// without shading. What is not shading is kept: into an 8-bit target the colour is stored as the forward pass
// stores its colours (STORE), its exact code, and of a value that changes from pixel to pixel across the range of
// codes, a different one in each channel, so that the encoding is neither folded away nor shared between the
// channels and is paid as a shaded pixel pays it.
// The encoding table: set 0, binding 2 (src/gpu/render/srgb_table.rs).
#define SRGB_TABLE_SET 0
#define SRGB_TABLE_BINDING 2
#include "variant.glsl"
#include "srgb_encode.glsl"

layout(location = 0) out vec4 o_color;

void main() {
    float ramp = fract(dot(gl_FragCoord.xy, vec2(0.618034, 0.381966)));
    vec3 colour = STORE == STORE_LINEAR ? vec3(0.5) : fract(ramp + vec3(0.0, 0.333333, 0.666667));
    o_color = stored(vec4(colour, 1.0), STORE);
}
