#version 460
// The benchmark's floor: the forward pass's geometry with a constant colour, i.e. what rasterisation costs
// without shading. What is not shading is kept: into an 8-bit target the colour is stored as the forward pass
// stores its colours (STORE), its exact code, and of a value that changes from pixel to pixel across the range of
// codes, so that the encoding is not folded away and is paid as a shaded pixel pays it.
// The encoding table: set 0, binding 2 (src/render/srgb_table.rs).
#define SRGB_TABLE_SET 0
#define SRGB_TABLE_BINDING 2
#include "variant.glsl"
#include "srgb_encode.glsl"

layout(location = 0) out vec4 o_color;

void main() {
    float grey = STORE == STORE_LINEAR ? 0.5 : fract(dot(gl_FragCoord.xy, vec2(0.618034, 0.381966)));
    o_color = stored(vec4(grey, grey, grey, 1.0), STORE);
}
