#version 460
// The encode pass: the forward pass's linear float image to 8-bit sRGB, exactly rounded, so that what a window
// shows is code for code what a PNG of the same float image holds, on any driver (src/model/image/srgb.rs, whose
// threshold table build.rs writes into srgb_thresholds.glsl). A driver's sRGB attachment encodes with its own
// approximation, which errs by a code near the codes' boundaries; at a code's own linear value it is half a code
// from either boundary, so writing that value into an sRGB target, or the code into a UNORM one, stores the code.
// The encoding table: set 0, binding 1 (src/gpu/render/srgb_table.rs).
#define SRGB_TABLE_SET 0
#define SRGB_TABLE_BINDING 1
#include "srgb_encode.glsl"

layout(set = 0, binding = 0) uniform sampler2D linear_image;

// How the target stores what is written: 0, UNORM (the code / 255); 1, an sRGB format whose encoder the driver
// applies (the code's linear value).
layout(constant_id = 0) const uint TARGET_SRGB = 0u;

// 1: ordered dithering (8 x 8 Bayer) instead of exact rounding, as `shadelab render --dither` does on the CPU
// (src/model/image/srgb.rs; the transfer function here is f32, so a code may differ where the CPU's f64 lands on a step).
layout(constant_id = 1) const uint DITHER = 0u;

layout(location = 0) out vec4 o_color;

// The Bayer matrix's offset at pixel p, (entry + 0.5) / 64: M(2n) = [[4M, 4M + 2], [4M + 3, 4M + 1]].
float bayer8(uvec2 p) {
    uint entry = 0u;
    for (uint level = 0u; level < 3u; ++level) {
        uvec2 b = (p >> level) & 1u;
        uint quadrant = b.y == 0u ? (b.x == 0u ? 0u : 2u) : (b.x == 0u ? 3u : 1u);
        entry += quadrant << (2u * (2u - level));
    }
    return (float(entry) + 0.5) / 64.0;
}

uint dithered(float c, float offset) {
    if (!(c > 0.0)) {
        return 0u;
    }
    c = min(c, 1.0);
    float s = c <= 0.0031308 ? 12.92 * c : 1.055 * pow(c, 1.0 / 2.4) - 0.055;
    return uint(min(floor(255.0 * s + offset), 255.0));
}

void main() {
    vec3 linear = texelFetch(linear_image, ivec2(gl_FragCoord.xy), 0).rgb;
    uvec3 code;
    if (DITHER != 0u) {
        float offset = bayer8(uvec2(gl_FragCoord.xy));
        code = uvec3(dithered(linear.r, offset), dithered(linear.g, offset), dithered(linear.b, offset));
    } else {
        code = uvec3(srgb_code(linear.r), srgb_code(linear.g), srgb_code(linear.b));
    }
    o_color = vec4(stored_codes(code, TARGET_SRGB != 0u ? STORE_SRGB_CODE : STORE_UNORM_CODE), 1.0);
}
