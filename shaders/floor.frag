#version 460
// The benchmark's floor: the forward pass's geometry with a constant colour, i.e. what rasterisation costs
// without shading. Stored as the forward pass stores its colours (STORE): into an 8-bit target, its exact code.
#include "variant.glsl"
#include "srgb_encode.glsl"

layout(location = 0) out vec4 o_color;

void main() {
    o_color = stored(vec4(0.5, 0.5, 0.5, 1.0), STORE);
}
