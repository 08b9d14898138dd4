#version 460
// Forward pass, fragment stage: Phong interpolation solves the illumination equation per pixel with the
// renormalised interpolated normal; Gouraud and flat take the parts the earlier stages lit. In every case the
// diffuse texture modulates ambient + diffuse and the specular part is added on top:
// i_tot = m_emi + texture * (i_amb + sum i_diff) + sum i_spec, where an ambient map scales i_amb instead of the
// texture and an emission map scales m_emi.
#include "variant.glsl"
#include "scene.glsl"
#include "illumination.glsl"
#include "varyings.glsl"
// The encoding table: set 0, binding 2 (src/gpu/render/srgb_table.rs).
#define SRGB_TABLE_SET 0
#define SRGB_TABLE_BINDING 2
#include "srgb_encode.glsl"

// Only the inputs of the module's VARYINGS set are declared (varyings.glsl). Under MSAA a pixel on an edge is
// shaded once for the samples its triangle covers, and an input read at the pixel centre, outside the triangle,
// is extrapolated past the vertices' values: Gouraud's colours went negative at silhouettes. So Gouraud's colours
// are read at the centroid of the covered samples, inside the triangle (with one sample the centroid is the
// centre: nothing changes). Positions, normals and tangents stay at the centre: lit per pixel, any of them gives
// a valid colour, and read off-centre on the edges inside a mesh they would shade those pixels at other points
// than the pixels around them (visibly, in a glossy highlight). Texture coordinates stay there too,
// where their derivatives choose the mip level correctly; a texture's values cannot leave their range.
// The primitive-id AOV without geometry shaders, where a fragment shader cannot read gl_PrimitiveID (its SPIR-V
// needs the Geometry capability): the pulled vertex stage hands its triangle on (forward.vert).
#ifndef PULLED_PRIMITIVE
#define PULLED_PRIMITIVE 0
#endif
#if defined(PRIMITIVE_AOV) && PULLED_PRIMITIVE
layout(location = 10) flat in uint i_primitive;
#endif
#if DECLARES(VARY_SURFACE)
layout(location = 0) in vec3 i_position;
layout(location = 1) in vec3 i_normal;
#else
const vec3 i_position = vec3(0.0);
const vec3 i_normal = vec3(0.0);
#endif
#if DECLARES(VARY_TANGENT)
layout(location = 2) in vec4 i_tangent;
#else
const vec4 i_tangent = vec4(0.0);
#endif
#if DECLARES(VARY_UV)
layout(location = 3) in vec2 i_uv;
#else
const vec2 i_uv = vec2(0.0);
#endif
// Gouraud's and flat's colour is i_tot in v_base (specular zero) unless split for a texture to modulate.
#if DECLARES(VARY_LIT)
layout(location = 4) centroid in vec3 i_base;
#else
const vec3 i_base = vec3(0.0);
#endif
#if DECLARES(VARY_LIT) && DECLARES(VARY_SPLIT)
layout(location = 5) centroid in vec3 i_specular;
#else
const vec3 i_specular = vec3(0.0);
#endif
#if DECLARES(VARY_FLAT)
layout(location = 6) flat in vec3 v_flat_base;
#else
const vec3 v_flat_base = vec3(0.0);
#endif
#if DECLARES(VARY_FLAT) && DECLARES(VARY_SPLIT)
layout(location = 7) flat in vec3 v_flat_specular;
#else
const vec3 v_flat_specular = vec3(0.0);
#endif
// Screen space under MSAA: the centroid's clip w, perspective-correctly interpolated (exactly the w there), to
// undo the vertex stage's factor w in the centroid inputs; gl_FragCoord.w is the centre's.
#if DECLARES(VARY_SCREEN_W)
layout(location = 8) centroid in float i_w;
#endif
#if DECLARES(VARY_COLOUR)
layout(location = 9) in vec3 i_colour;
#endif

layout(location = 0) out vec4 o_color;

// The normal a tangent-space normal map gives at `uv`: its texel m = 2 code - 1, x and y scaled by the
// material's normal scale, in the frame of the interpolated normal n, the tangent t orthogonalised against it
// and the bitangent b = w (n x t), which runs down the image (v grows downwards): OpenGL's maps point +y up it.
vec3 mapped_normal(vec3 normal, vec4 tangent, vec2 uv) {
    float n2 = dot(normal, normal);
    if (n2 <= MIN_LENGTH2) {
        return normal;
    }
    vec3 n = normal * inversesqrt(n2);
    vec3 t = tangent_frame(n, tangent.xyz);
    vec3 b = cross(n, t) * (tangent.w < 0.0 ? -1.0 : 1.0);
    vec3 m = texture(normal_map, uv).xyz * 2.0 - 1.0;
    float scale = current.object.surface.z;
    return t * (m.x * scale) - b * (m.y * scale) + n * m.z;
}

// glTF's metallic-roughness map at `uv` (metallic in B, perceptual roughness in G, times the factors in
// current.object.pbr) on the base colour `base`: the point's reflectance parameters — roughness a = r^2, the
// matched lobes' exponent 2 / a^2 - 2 and scale 1 / (4 a^2), F0 = mix(F0 of the ior, base, metallic) as a
// conductor of k = 0 (such materials are drawn with CONDUCTOR = 1) — and its metallic, whose 1 - metallic of the
// diffuse term it keeps (material.rs's Pbr, in f32).
Surface mapped_surface(vec2 uv, vec3 base, out float metallic) {
    vec4 texel = texture(metal_rough_map, uv);
    vec4 pbr = current.object.pbr;
    metallic = clamp(texel.b * pbr.x, 0.0, 1.0);
    float r = clamp(texel.g * pbr.y, 0.0, 1.0);
    float a = max(r * r, MIN_ROUGHNESS);
    Surface s = material_surface();
    s.params.x = clamp(2.0 / (a * a) - 2.0, 0.0, 1.0e4);
    s.params.y = a;
    s.lobe_scale = vec2(1.0 / (4.0 * a * a));
    vec3 root = min(sqrt(clamp(mix(vec3(pbr.z), base, metallic), 0.0, 1.0)), vec3(0.98));
    s.conductor_n = (1.0 + root) / (1.0 - root);
    return s;
}

// Screen-space interpolation: the vertex stage multiplied every varying by its clip w (variant.glsl).
float unw() {
    return INTERP_SPACE == SPACE_SCREEN ? gl_FragCoord.w : 1.0;
}

// What the pass computes, before the attachment's encoding (STORE, variant.glsl), with the diffuse texture's
// sample `tex` at this pixel.
vec4 color(vec4 tex) {
    float unw = unw();
#if DECLARES(VARY_SCREEN_W)
    float unw_centroid = 1.0 / i_w;
#else
    float unw_centroid = unw;
#endif
    vec3 v_position = i_position * unw;
    vec3 v_normal = i_normal * unw;
    vec4 v_tangent = i_tangent * unw;
    vec2 v_uv = i_uv * unw;
    vec3 v_base = i_base * unw_centroid;
    vec3 v_specular = i_specular * unw_centroid;
    float id = float(pc.object + 1u);
    if (OUTPUT == OUTPUT_POSITION) {
        return vec4(v_position, id);
    } else if (OUTPUT == OUTPUT_NORMAL) {
        return vec4(v_normal, id);
    } else if (OUTPUT == OUTPUT_TANGENT) {
        return v_tangent;
    } else if (OUTPUT == OUTPUT_PRIMITIVE) {
#if defined(PRIMITIVE_AOV) && PULLED_PRIMITIVE
        return vec4(float(i_primitive), id, 0.0, 1.0);
#elif defined(PRIMITIVE_AOV)
        // Only in its own module (build.rs): a fragment shader that reads gl_PrimitiveID anywhere, even in a
        // branch specialisation removes, sends every draw through lavapipe's slow primitive-id path.
        return vec4(float(gl_PrimitiveID), id, 0.0, 1.0);
#else
        return vec4(0.0);
#endif
    } else if (OUTPUT == OUTPUT_UV) {
        return vec4(v_uv, 0.0, id);
    } else if (OUTPUT == OUTPUT_TEXTURE) {
        return vec4(tex.rgb, id);
    } else {
        Lit lit;
        // A metallic-roughness map: per texel under Phong interpolation, the diffuse share everywhere.
        bool metal_rough = (MAPS & MAP_METAL_ROUGH) != 0u;
        float metallic = 0.0;
        if (INTERPOLATION == INTERP_PHONG) {
            vec3 n = (MAPS & MAP_NORMAL) != 0u ? mapped_normal(v_normal, v_tangent, v_uv) : v_normal;
            if (metal_rough) {
                Surface s = mapped_surface(v_uv, current.object.material.diffuse.rgb * tex.rgb, metallic);
                lit = illuminate_surface(v_position, n, v_tangent, lit_terms(), s);
            } else {
                lit = illuminate(v_position, n, v_tangent, lit_terms());
            }
#if DECLARES(VARY_COLOUR)
            lit.base *= i_colour * unw; // the interpolated vertex colour scales m_amb and m_diff
#endif
        } else if (INTERPOLATION == INTERP_GOURAUD) {
            lit = Lit(v_base, v_specular);
        } else {
            lit = Lit(v_flat_base, v_flat_specular);
        }
        if (metal_rough) {
            // Lit at the vertices, the lobe keeps the factors; the diffuse part (the ambient is mapped) keeps
            // 1 - metallic of the texel, as a texture scales it.
            if (INTERPOLATION != INTERP_PHONG) {
                metallic = clamp(texture(metal_rough_map, v_uv).b * current.object.pbr.x, 0.0, 1.0);
            }
            lit.base *= 1.0 - metallic;
        }
        // The terms with maps of their own (lit_terms left them out), each scaled by its map's texel.
        vec3 mapped = vec3(0.0);
        if ((MAPS & MAP_AMBIENT) != 0u) {
            vec3 a = texture(ambient_map, v_uv).rgb;
            mapped += (pc.terms & TERM_AMBIENT) != 0u ? a * current.object.ambient.rgb : vec3(0.0);
        }
        if ((MAPS & MAP_EMISSION) != 0u) {
            vec3 e = texture(emission_map, v_uv).rgb;
            mapped += (pc.terms & TERM_EMISSION) != 0u ? e * current.object.emission.rgb : vec3(0.0);
        }
        return vec4(tex.rgb * lit.base + lit.specular + mapped, 1.0);
    }
}

void main() {
    // Sampled before any discard, in uniform control flow, so its derivatives are defined on every pixel.
    vec4 tex = TEXTURED != 0u ? texture(diffuse_texture, i_uv * unw()) : vec4(1.0);
    if (CUTOUT != 0u && current.object.surface.x * tex.a < current.object.surface.y) {
        discard; // cut out: nothing written, not even depth (every output, the AOVs included)
    }
    o_color = stored(color(tex), STORE);
}
