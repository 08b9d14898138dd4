#version 460
// The benchmark's floor: the forward pass's geometry with a constant colour, i.e. what rasterisation costs
// without shading. Stored as the forward pass stores its colours (STORE): into an 8-bit target, its exact code.
#include "variant.glsl"
// The encoding table: set 0, binding 2 (src/render/srgb_table.rs).
#define SRGB_TABLE_SET 0
#define SRGB_TABLE_BINDING 2
#include "srgb_encode.glsl"

layout(location = 0) out vec4 o_color;

void main() {
    o_color = stored(vec4(0.5, 0.5, 0.5, 1.0), STORE);
}
