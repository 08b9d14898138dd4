//! The one table of the forward pass's numbered choices — interpolation, reflection model, output — with their
//! names and meanings. Everything else takes its numbers from here: build.rs generates the Rust enums
//! (`Interpolation`, `Reflection`, `Output`, in variant.rs) and the GLSL constants (`choices.glsl`, included by
//! `shaders/include/variant.glsl`) from it, and `varyings.rs` reads it. A value is its row's position.
//!
//! A new reflection model is a row here, its code in `shaders/include/illumination.glsl` and its f64 twin in
//! `oracle.rs`.
//!
//! build.rs compiles this file too (`#[path]`), so it names no crate item.

/// One choice: how Rust, GLSL and users name it, and what it is.
pub struct Choice {
    /// The Rust enum variant.
    pub rust: &'static str,
    /// The GLSL constant.
    pub glsl: &'static str,
    /// The name the CLI, scene files and reports use.
    pub name: &'static str,
    /// What it is (the variant's documentation).
    pub doc: &'static str,
}

/// One kind of choice: a Rust enum and a family of GLSL constants.
pub struct Choices {
    /// The Rust enum.
    pub rust: &'static str,
    /// What an unknown name's message calls it.
    pub what: &'static str,
    /// The enum's documentation.
    pub doc: &'static str,
    /// The choices, in value order.
    pub values: &'static [Choice],
}

const fn choice(rust: &'static str, glsl: &'static str, name: &'static str, doc: &'static str) -> Choice {
    Choice { rust, glsl, name, doc }
}

/// Where the illumination equation is evaluated and how its result spreads over a triangle.
pub const INTERPOLATION: Choices = Choices {
    rust: "Interpolation",
    what: "interpolation",
    doc: "Where the illumination equation is evaluated and how its result spreads over a triangle.",
    values: &[
        choice(
            "Flat",
            "INTERP_FLAT",
            "flat",
            "Lit at the three vertices; the face gets their mean, C = (C1 + C2 + C3) / 3.",
        ),
        choice(
            "Gouraud",
            "INTERP_GOURAUD",
            "gouraud",
            "Lit at the vertices; colours interpolated across the triangle.",
        ),
        choice("Phong", "INTERP_PHONG", "phong", "Normals and positions interpolated; the equation solved per pixel."),
    ],
};

/// The reflection model: which specular term joins the Lambert diffuse term.
pub const REFLECTION: Choices = Choices {
    rust: "Reflection",
    what: "reflection model",
    doc: "The reflection model: which specular term joins the Lambert diffuse term.",
    values: &[
        choice("Lambert", "REFLECT_LAMBERT", "lambert", "Ambient + Lambert diffuse, no specular."),
        choice("Phong", "REFLECT_PHONG", "phong", "Phong specular (v . r)^m_shi, r = 2 (n . l) n - l."),
        choice("BlinnPhong", "REFLECT_BLINN_PHONG", "blinn-phong", "Blinn specular (n . h)^m_shi."),
        choice(
            "CookTorrance",
            "REFLECT_COOK_TORRANCE",
            "cook-torrance",
            "Cook-Torrance: Beckmann D, the V-cavity G, unpolarised dielectric Fresnel.",
        ),
        choice(
            "Schlick",
            "REFLECT_SCHLICK",
            "schlick",
            "Schlick 1994: rational zenith and azimuth (anisotropic), Smith-like G, Fresnel approximation.",
        ),
        choice(
            "Gltf",
            "REFLECT_GLTF",
            "gltf",
            "glTF 2.0's metallic-roughness BRDF (its Appendix B): GGX D, height-correlated Smith V, Schlick's Fresnel \
             of F0, the diffuse weighted by 1 - F.",
        ),
    ],
};

/// What the fragment shader writes: the shaded colour or a float AOV.
pub const OUTPUT: Choices = Choices {
    rust: "Output",
    what: "output",
    doc: "What the fragment shader writes: the shaded colour or a float AOV.",
    values: &[
        choice("Shade", "OUTPUT_SHADE", "shade", "The illumination equation's colour."),
        choice(
            "Position",
            "OUTPUT_POSITION",
            "position",
            "World position; alpha is the object index + 1 (0 = background).",
        ),
        choice(
            "Normal",
            "OUTPUT_NORMAL",
            "normal",
            "Interpolated normal before renormalisation; alpha is the object index + 1.",
        ),
        choice("Tangent", "OUTPUT_TANGENT", "tangent", "Interpolated tangent (xyz) and handedness (w)."),
        choice(
            "Primitive",
            "OUTPUT_PRIMITIVE",
            "primitive",
            "x = primitive index within the object's mesh, y = object index + 1.",
        ),
        choice("Uv", "OUTPUT_UV", "uv", "Texture coordinates; alpha is the object index + 1."),
        choice(
            "Texture",
            "OUTPUT_TEXTURE",
            "texture",
            "The diffuse texture's linear colour as sampled at the pixel; alpha is the object index + 1.",
        ),
    ],
};

/// The value of the choice whose GLSL constant is `glsl` (a compile-time error when there is none).
pub const fn value(choices: &Choices, glsl: &str) -> u32 {
    let mut i = 0;
    while i < choices.values.len() {
        if same(choices.values[i].glsl, glsl) {
            return i as u32;
        }
        i += 1;
    }
    panic!("no such choice")
}

const fn same(a: &str, b: &str) -> bool {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}

/// The Rust enums of the table: `named_enum!` invocations (variant.rs defines the macro).
pub fn rust_enums() -> String {
    let mut out = String::from("// Generated by build.rs from src/model/shading/choices.rs.\n");
    for c in [&INTERPOLATION, &REFLECTION, &OUTPUT] {
        out += &format!("named_enum!(\n    #[doc = {:?}]\n    {}, {:?}, {{\n", c.doc, c.rust, c.what);
        for (i, v) in c.values.iter().enumerate() {
            out += &format!("        #[doc = {:?}]\n        {} = {i}, {:?};\n", v.doc, v.rust, v.name);
        }
        out += "    }\n);\n";
    }
    out
}

/// The GLSL constants of the table.
pub fn glsl_constants() -> String {
    let mut out = String::from(
        "// Generated by build.rs from src/model/shading/choices.rs: the forward pass's numbered choices.\n\
         #ifndef CHOICES_GLSL\n#define CHOICES_GLSL\n",
    );
    for c in [&INTERPOLATION, &REFLECTION, &OUTPUT] {
        out += &format!("\n// {}\n", c.doc);
        for (i, v) in c.values.iter().enumerate() {
            out += &format!("const uint {} = {i}u; // {}: {}\n", v.glsl, v.name, v.doc);
        }
        out += &format!("const uint {}_COUNT = {}u;\n", c.rust.to_uppercase(), c.values.len());
    }
    out + "\n#endif\n"
}
