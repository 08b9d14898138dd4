// The exact 8-bit sRGB encoding of src/image/srgb.rs on the GPU, shared by the encode pass and the forward
// pass's last step: a linear value's code is the number of thresholds at or below it. The table is a uniform
// block the Rust side fills with the very f32s the CPU compares with (src/render/srgb_table.rs); the includer
// says where it is bound with SRGB_TABLE_SET and SRGB_TABLE_BINDING.
#ifndef SRGB_ENCODE_GLSL
#define SRGB_ENCODE_GLSL

layout(set = SRGB_TABLE_SET, binding = SRGB_TABLE_BINDING, std140) uniform SrgbTable {
    vec4 thresholds[64]; // code k + 1 starts at thresholds[k / 4][k % 4]
    vec4 decoded[64];    // code k's linear value
} srgb_table;

float srgb_threshold(uint k) {
    return srgb_table.thresholds[k >> 2u][k & 3u];
}

float srgb_decoded(uint code) {
    return srgb_table.decoded[code >> 2u][code & 3u];
}

// How a colour attachment stores what a fragment shader writes, and so what the shader writes for a code.
const uint STORE_LINEAR = 0u;     // a float target: the linear value itself, no encoding
const uint STORE_UNORM_CODE = 1u; // a UNORM target: the code / 255, which the target stores as the code
// An sRGB target, whose encoder the driver applies: the code's own linear value, half a code from either
// boundary, so that any encoder accurate to within half a code gives the code back.
const uint STORE_SRGB_CODE = 2u;

// The code of linear value c (NaN and everything below the first threshold give 0, 1 and above 255). The f32
// transfer function places c within a few millionths of a code of its exact place y = 255 sRGB(c), so of the
// boundaries m + 1/2 between codes only the one nearest that estimate, m = floor(estimate), can lie between the
// two; the threshold table decides that one: one look-up per channel.
uint srgb_code(float c) {
    if (!(c > 0.0)) {
        return 0u;
    }
    if (c >= 1.0) {
        return 255u;
    }
    float s = c <= 0.0031308 ? 12.92 * c : 1.055 * pow(c, 1.0 / 2.4) - 0.055;
    uint m = min(uint(255.0 * s), 254u);
    return c >= srgb_threshold(m) ? m + 1u : m;
}

// What to write for the codes in a target that stores them as `store` says (STORE_UNORM_CODE or
// STORE_SRGB_CODE).
vec3 stored_codes(uvec3 code, uint store) {
    if (store == STORE_SRGB_CODE) {
        return vec3(srgb_decoded(code.r), srgb_decoded(code.g), srgb_decoded(code.b));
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
