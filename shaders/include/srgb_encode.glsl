// The exact 8-bit sRGB encoding of src/image/srgb.rs on the GPU, shared by the encode pass and the forward
// pass's last step: a linear value's code is the number of thresholds at or below it (build.rs writes the
// table into srgb_thresholds.glsl as the bits of each f32, so GPU and CPU compare against the same floats).
#ifndef SRGB_ENCODE_GLSL
#define SRGB_ENCODE_GLSL

#include "srgb_thresholds.glsl"

// How a colour attachment stores what a fragment shader writes, and so what the shader writes for a code.
const uint STORE_LINEAR = 0u;     // a float target: the linear value itself, no encoding
const uint STORE_UNORM_CODE = 1u; // a UNORM target: the code / 255, which the target stores as the code
// An sRGB target, whose encoder the driver applies: the code's own linear value, half a code from either
// boundary, so that any encoder accurate to within half a code gives the code back.
const uint STORE_SRGB_CODE = 2u;

// The code of linear value c (NaN and everything below the first threshold give 0, 1 and above 255).
uint srgb_code(float c) {
    uint code = 0u;
    for (uint step = 128u; step > 0u; step >>= 1u) {
        uint next = code + step;
        if (next <= 255u && c >= uintBitsToFloat(SRGB_THRESHOLDS[next - 1u])) {
            code = next;
        }
    }
    return code;
}

// What to write for the codes in a target that stores them as `store` says (STORE_UNORM_CODE or
// STORE_SRGB_CODE).
vec3 stored_codes(uvec3 code, uint store) {
    if (store == STORE_SRGB_CODE) {
        return vec3(uintBitsToFloat(SRGB_DECODED[code.r]), uintBitsToFloat(SRGB_DECODED[code.g]),
                    uintBitsToFloat(SRGB_DECODED[code.b]));
    }
    return vec3(code) / 255.0;
}

// A linear colour as a target that stores it as `store` says holds it: colour exactly encoded, alpha stored
// linearly and rounded to the nearest byte as src/image/srgb.rs's encode_linear does.
vec4 stored(vec4 linear, uint store) {
    if (store == STORE_LINEAR) {
        return linear;
    }
    uvec3 code = uvec3(srgb_code(linear.r), srgb_code(linear.g), srgb_code(linear.b));
    float alpha = linear.a > 0.0 ? floor(min(linear.a, 1.0) * 255.0 + 0.5) / 255.0 : 0.0;
    return vec4(stored_codes(code, store), alpha);
}

#endif
