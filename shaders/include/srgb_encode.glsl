// The exact 8-bit sRGB encoding of src/model/image/srgb.rs on the GPU, shared by the encode pass and the forward
// pass's last step: a linear value's code is the number of thresholds at or below it. The table is a uniform
// block the Rust side fills with the very f32s the CPU compares with (src/gpu/render/srgb_table.rs); the includer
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

// Where 255 sRGB(c) lies, to within 0.013 of a code (c in (0, 1)): above the linear segment a polynomial in
// c^(1/4) fitted at Chebyshev nodes (in code units, highest power first; src/model/image/srgb.rs's tests read these
// numbers from this file), cheaper than pow on every device and far inside the half code the look-up allows.
const float SRGB_FIT[5] = float[](19.505586624145508, -82.47508239746094, 283.5828552246094, 50.98817443847656,
                                  -16.595733642578125);

float srgb_estimate(float c) {
    if (c <= 0.0031308) {
        return 255.0 * 12.92 * c;
    }
    float u = sqrt(sqrt(c));
    return (((SRGB_FIT[0] * u + SRGB_FIT[1]) * u + SRGB_FIT[2]) * u + SRGB_FIT[3]) * u + SRGB_FIT[4];
}

// How near a boundary between codes the estimate must be for the table to decide: more than twice the fit's error.
const float SRGB_MARGIN = 0.03;

// The code of linear value c (NaN and everything below the first threshold give 0, 1 and above 255): the
// estimate rounded, unless it lies within SRGB_MARGIN of the boundary m + 1/2 nearest it (m = floor(estimate)),
// the only boundary that can lie between it and c's exact place y = 255 sRGB(c). Then the threshold table decides:
// a look-up for one channel value in about 17, where the estimate alone could be a code off.
uint srgb_code(float c) {
    if (!(c > 0.0)) {
        return 0u;
    }
    if (c >= 1.0) {
        return 255u;
    }
    float estimate = srgb_estimate(c);
    uint code = uint(estimate + 0.5);
    if (abs(fract(estimate) - 0.5) < SRGB_MARGIN) {
        uint m = min(uint(estimate), 254u);
        code = c >= srgb_threshold(m) ? m + 1u : m;
    }
    return min(code, 255u);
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
// linearly and rounded to the nearest byte as src/model/image/srgb.rs's encode_linear does.
vec4 stored(vec4 linear, uint store) {
    if (store == STORE_LINEAR) {
        return linear;
    }
    uvec3 code = uvec3(srgb_code(linear.r), srgb_code(linear.g), srgb_code(linear.b));
    float alpha = linear.a > 0.0 ? floor(min(linear.a, 1.0) * 255.0 + 0.5) / 255.0 : 0.0;
    return vec4(stored_codes(code, store), alpha);
}

#endif
