// The illumination equation i_tot = i_amb + sum_k (i_diff^k + i_spec^k) with the six reflection models.
// Formulas and sources: docs/models.md. src/model/shading/oracle.rs is the same code in f64; keep them in step,
// including every guard below (each is listed with its reason in docs/models.md).
#ifndef ILLUMINATION_GLSL
#define ILLUMINATION_GLSL

const float PI = 3.14159265358979;
const float MIN_ROUGHNESS = 0.01;
const float MIN_ISOTROPY = 0.01;
const float MIN_COSINE = 1e-4;
const float MIN_LENGTH2 = 1e-12;

// x^e for x >= 0 with 0^0 = 1 (its limit); GLSL leaves pow(0, e <= 0) undefined.
float safe_pow(float x, float e) {
    if (x <= 0.0) {
        return e <= 0.0 ? 1.0 : 0.0;
    }
    return pow(x, e);
}

// Unpolarised Fresnel reflectance of a dielectric (Cook & Torrance 1982, eq. in the appendix).
float fresnel_dielectric(float c, float eta) {
    float g2 = eta * eta + c * c - 1.0;
    if (g2 <= 0.0) {
        return 1.0; // total internal reflection
    }
    float g = sqrt(g2);
    float a = (g - c) / (g + c);
    float b = (c * (g + c) - 1.0) / (c * (g - c) + 1.0);
    return 0.5 * a * a * (1.0 + b * b);
}

// Unpolarised Fresnel reflectance of a conductor of complex index n + i k seen from air at c = cos(theta), per
// channel (Born & Wolf, Principles of Optics, section 14.2; radiance.rs's fresnel_conductor in f64).
vec3 fresnel_conductor(float c, vec3 n, vec3 k) {
    float c2 = c * c;
    float s2 = 1.0 - c2;
    vec3 t0 = n * n - k * k - s2;
    vec3 a2b2 = sqrt(t0 * t0 + 4.0 * n * n * k * k);
    vec3 a = sqrt(max(0.5 * (a2b2 + t0), 0.0));
    vec3 rs = (a2b2 - 2.0 * a * c + c2) / (a2b2 + 2.0 * a * c + c2);
    // R_p's s t and s^2 t^2 multiplied through by c^2, so grazing incidence divides by nothing.
    vec3 rp = rs * (a2b2 * c2 - 2.0 * a * s2 * c + s2 * s2) / (a2b2 * c2 + 2.0 * a * s2 * c + s2 * s2);
    return 0.5 * (rs + rp);
}

// The reflectance parameters of the shaded point: the material's (material_surface), or per texel where a
// metallic-roughness map gives them (forward.frag's mapped_surface).
struct Surface {
    vec4 params;      // as Material.params: x the lobe exponent, y roughness, z index of refraction, w isotropy p
    vec2 lobe_scale;  // Phong's and Blinn-Phong's lobe scales (Material.ambient.w and diffuse.w)
    vec3 conductor_n; // a metal's n (read where CONDUCTOR is 1; k is the object's)
};

Surface material_surface() {
    Material m = current.object.material;
    return Surface(m.params, vec2(m.ambient.w, m.diffuse.w), current.object.conductor_n.rgb);
}

// The physical models' Fresnel term at normal incidence, F0: a metal's ((n - 1)^2 + k^2) / ((n + 1)^2 + k^2) per
// channel, a dielectric's ((eta - 1) / (eta + 1))^2 (radiance.rs's Fresnel::normal).
vec3 normal_reflectance(float eta, Surface s) {
    if (CONDUCTOR != 0u) {
        vec3 cn = s.conductor_n;
        vec3 ck = current.object.conductor_k.rgb;
        return ((cn - 1.0) * (cn - 1.0) + ck * ck) / ((cn + 1.0) * (cn + 1.0) + ck * ck);
    }
    float e = (eta - 1.0) / (eta + 1.0);
    return vec3(e * e);
}

// Schlick's approximation of the Fresnel term, F0 + (1 - F0)(1 - cos)^5, F0 the material's (normal_reflectance).
vec3 fresnel_schlick(float c, float eta, Surface s) {
    vec3 f0 = normal_reflectance(eta, s);
    return f0 + (1.0 - f0) * pow(max(1.0 - c, 0.0), 5.0);
}

// The share of one light's diffuse term the model keeps: glTF's 1 - F(v.h), the light its specular lobe did not
// reflect (the spec's mix of diffuse and specular); 1 for every other model (the lecture's i_diff). v and l unit.
vec3 diffuse_weight(vec3 v, vec3 l, float eta, Surface s) {
    if (REFLECTION != REFLECT_GLTF) {
        return vec3(1.0);
    }
    vec3 hv = l + v;
    float h2 = dot(hv, hv);
    // l = -v: no half vector, the weight at normal incidence
    float vh = h2 > MIN_LENGTH2 ? clamp(dot(v, hv * inversesqrt(h2)), MIN_COSINE, 1.0) : 1.0;
    return 1.0 - fresnel_schlick(vh, eta, s);
}

// Tangent orthogonalised against n (Gram-Schmidt); any perpendicular when the tangent is missing or parallel.
vec3 tangent_frame(vec3 n, vec3 t) {
    vec3 o = t - n * dot(n, t);
    float o2 = dot(o, o);
    if (o2 > MIN_LENGTH2) {
        return o * inversesqrt(o2);
    }
    vec3 a = abs(n.x) < 0.9 ? vec3(1.0, 0.0, 0.0) : vec3(0.0, 1.0, 0.0);
    return normalize(a - n * dot(n, a));
}

// The specular factor of one light: i_spec = m_spec * S_spec * specular_factor(...), a colour for a metal (its
// Fresnel term's), grey otherwise.
// n, v, l are unit vectors with n.l > 0; physical models return pi * f_spec * (n.l) so that they share the
// lecture's scale, in which a white Lambertian surface gives i_diff = S_diff (n.l).
vec3 specular_factor(vec3 n, vec3 v, vec3 l, float nl, vec3 t, Surface s) {
    vec4 params = s.params;
    float shininess = max(params.x, 0.0);
    // Energy normalisation of the two lecture lobes, arithmetic rather than a branch on the uniform flag (which
    // lavapipe re-inlines at every bind): times 1 exactly when unnormalised.
    Material material = current.object.material;
    // A physical material's matched lobe: its height F0 / (4 m^2), the 1 / (4 m^2) being the lobe scale.
    vec3 matched = PHYSICAL != 0u ? normal_reflectance(max(params.z, 1.0), s) : vec3(1.0);
    if (REFLECTION == REFLECT_PHONG) {
        vec3 r = 2.0 * nl * n - l;
        float e = PHYSICAL != 0u ? 0.25 * shininess : shininess;
        return matched * (safe_pow(max(dot(v, r), 0.0), e) * s.lobe_scale.x * mix(1.0, nl, material.specular.w));
    }
    vec3 hv = l + v;
    float h2 = dot(hv, hv);
    if (h2 <= MIN_LENGTH2) {
        return vec3(0.0); // l = -v: the half vector is undefined (viewer looks into the light from behind)
    }
    vec3 h = hv * inversesqrt(h2);
    float nh = dot(n, h);
    if (REFLECTION == REFLECT_BLINN_PHONG) {
        return matched * (safe_pow(max(nh, 0.0), shininess) * s.lobe_scale.y * mix(1.0, nl, material.specular.w));
    }
    float nv = dot(n, v);
    if (nv <= 0.0) {
        return vec3(0.0); // viewer below the shading horizon (interpolated normals at silhouettes)
    }
    nv = min(max(nv, MIN_COSINE), 1.0);
    nh = clamp(nh, MIN_COSINE, 1.0);
    float vh = clamp(dot(v, h), MIN_COSINE, 1.0);
    float roughness = clamp(params.y, MIN_ROUGHNESS, 1.0);
    float eta = max(params.z, 1.0);
    if (REFLECTION == REFLECT_COOK_TORRANCE) {
        float m2 = roughness * roughness;
        float nh2 = nh * nh;
        float d = exp((nh2 - 1.0) / (nh2 * m2)) / (PI * m2 * nh2 * nh2);
        float g = min(1.0, min(2.0 * nh * nv / vh, 2.0 * nh * nl / vh));
        vec3 f = CONDUCTOR != 0u ? fresnel_conductor(vh, s.conductor_n, current.object.conductor_k.rgb)
                                 : vec3(fresnel_dielectric(vh, eta));
        // pi * D F G / (4 (n.l)(n.v)) * (n.l)
        return f * (PI * d * g / (4.0 * nv));
    }
    if (REFLECTION == REFLECT_GLTF) {
        // glTF 2.0, Appendix B: GGX D of alpha = the roughness (glTF's perceptual roughness squared), the
        // height-correlated Smith V = G / (4 (n.l)(n.v)), Schlick's F. pi * F D V * (n.l).
        float a2 = roughness * roughness;
        float dd = nh * nh * (a2 - 1.0) + 1.0;
        float d = a2 / (PI * dd * dd);
        float vis = 0.5 / (nl * sqrt(nv * nv * (1.0 - a2) + a2) + nv * sqrt(nl * nl * (1.0 - a2) + a2));
        return fresnel_schlick(vh, eta, s) * (PI * d * vis * nl);
    }
    // Schlick 1994: rational zenith Z(t), azimuth A(w), Smith-like G, Fresnel approximation.
    float r = roughness * roughness;
    float p = clamp(params.w, MIN_ISOTROPY, 1.0);
    vec3 f = fresnel_schlick(vh, eta, s);
    float zd = 1.0 + r * nh * nh - nh * nh;
    float z = r / (zd * zd);
    vec3 hp = h - n * nh;
    float hp2 = dot(hp, hp);
    float a = 1.0; // h along n: the azimuth is undefined and A's isotropic value is used
    if (hp2 > MIN_LENGTH2) {
        float w = dot(hp, t) * inversesqrt(hp2);
        float w2 = w * w;
        a = sqrt(p / (p * p - p * p * w2 + w2));
    }
    float gv = nv / (r - r * nv + nv);
    float gl = nl / (r - r * nl + nl);
    float d = gv * gl * z * a / (4.0 * PI * nv * nl) + (1.0 - gv * gl) / PI;
    return PI * f * d * nl;
}

// The illumination equation at one surface point, split into the part a diffuse texture modulates
// (i_amb + sum i_diff, linear in m_amb and m_diff) and the specular part it does not:
// i_tot = texture * base + specular. `normal` and `tangent` need not be unit length.
struct Lit {
    vec3 base;
    vec3 specular;
};

// The material and its products with the lights are the drawn object's (`current`), its reflectance parameters
// `surface`'s.
Lit illuminate_surface(vec3 position, vec3 normal, vec4 tangent, uint terms, Surface surface) {
    vec4 params = surface.params;
    vec3 to_eye = frame.eye.xyz - position;
    float v2 = dot(to_eye, to_eye);
    float n2 = dot(normal, normal);
    vec3 n = n2 > MIN_LENGTH2 ? normal * inversesqrt(n2) : vec3(0.0, 0.0, 1.0);
    vec3 v = v2 > MIN_LENGTH2 ? to_eye * inversesqrt(v2) : n;
    if (n2 <= MIN_LENGTH2) {
        n = v; // zero-length normal: shade as if the surface faced the viewer
    }
    Lit lit = Lit(vec3(0.0), vec3(0.0));
    if ((terms & TERM_AMBIENT) != 0u) {
        lit.base += current.object.ambient.rgb; // m_amb S_amb
    }
    if ((terms & TERM_EMISSION) != 0u) {
        lit.specular += current.object.emission.rgb; // m_emi: emitted, so no texture modulates it
    }
    vec3 t = REFLECTION == REFLECT_SCHLICK ? tangent_frame(n, tangent.xyz) : vec3(0.0);
    // A constant trip count: the loop unrolls when the pipeline is built. (A count read from the uniform block
    // made lavapipe re-inline and recompile the vertex-lit pipelines at every bind; docs/models.md.)
    uint count = min(LIGHT_COUNT, MAX_LIGHTS);
    for (uint k = 0u; k < count; ++k) {
        LightProducts products = current.object.lights[k];
        vec4 light_position = products.position;
        // Directional (xyz towards the light, a unit vector) or point (xyz its position), fixed per pipeline.
        bool directional = (LIGHT_KINDS & (1u << k)) != 0u;
        vec3 lv = directional ? light_position.xyz : light_position.xyz - position;
        float l2 = dot(lv, lv);
        // A point light on the surface has no direction. (A directional light's never vanishes: scenes reject a
        // zero direction. Testing it anyway would branch on uniforms alone, which makes lavapipe re-inline and
        // recompile a small vertex shader at every bind: docs/models.md.)
        if (!directional && l2 <= MIN_LENGTH2) {
            continue;
        }
        vec3 l = lv * inversesqrt(l2);
        float nl = dot(n, l);
        if (nl <= 0.0) {
            continue; // light behind the surface: neither diffuse nor specular
        }
        // A spot light reaches t^2 of its light, t rising from 0 at its outer cone to 1 at its inner one (glTF's
        // KHR_lights_punctual falloff); fixed per pipeline, like the kind.
        float reach = 1.0;
        if ((LIGHT_KINDS & (1u << (k + 16u))) != 0u) {
            float s = clamp((dot(products.spot.xyz, -l) - products.spot.w) * products.diffuse.w, 0.0, 1.0);
            reach = s * s;
            if (reach <= 0.0) {
                continue; // outside the cone
            }
        }
        if ((terms & TERM_DIFFUSE) != 0u) {
            // m_diff S_diff (n.l)
            lit.base += products.diffuse.rgb * diffuse_weight(v, l, max(params.z, 1.0), surface) * (nl * reach);
        }
        if (REFLECTION != REFLECT_LAMBERT && (terms & TERM_SPECULAR) != 0u) {
            lit.specular += products.specular.rgb * specular_factor(n, v, l, nl, t, surface) * reach;
        }
    }
    return lit;
}

// The illumination equation with the material's own parameters.
Lit illuminate(vec3 position, vec3 normal, vec4 tangent, uint terms) {
    return illuminate_surface(position, normal, tangent, terms, material_surface());
}

#endif
