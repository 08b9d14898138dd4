//! The lecture's figures as scenes and render settings: each figure is a row of panels, each panel one render.

use std::path::Path;
use std::sync::Arc;

use glam::{Mat4, Vec2, Vec3, Vec4};

use crate::model::scene::geometry::face_normal;
use crate::model::scene::{Mesh, Object, Scene, Vertex, parse_scene};
use crate::model::shading::Material;
use crate::model::shading::{InterpSpace, Interpolation, Reflection, Terms, Variant};
use crate::studies::stability::highlight::two_triangle_floor;

/// One render of a figure.
#[derive(Debug, Clone)]
pub struct Panel {
    /// What the panel shows (the caption under it).
    pub label: String,
    /// The scene.
    pub scene: Scene,
    /// Interpolation × reflection.
    pub variant: Variant,
    /// Terms of the equation.
    pub terms: Terms,
    /// Interpolation space.
    pub space: InterpSpace,
    /// `None`: the rasteriser's render; a colour model: the exact reference's image, light carried so.
    pub truth: Option<crate::studies::truth::ColourModel>,
}

/// One figure of the lecture.
#[derive(Debug, Clone)]
pub struct Figure {
    /// File stem (`ambient` → `ambient.png`).
    pub name: &'static str,
    /// The lecture's title for it.
    pub title: &'static str,
    /// What to look at.
    pub caption: &'static str,
    /// The panels, left to right.
    pub panels: Vec<Panel>,
}

/// The red glossy sphere (`assets/scenes/glossy-sphere.toml`, m_shi = 32).
fn sphere() -> Scene {
    let text = include_str!("../../../assets/scenes/glossy-sphere.toml");
    parse_scene(text, Path::new("assets/scenes/glossy-sphere.toml")).expect("the asset is valid")
}

fn with_sphere(change: impl FnOnce(&mut Scene)) -> Scene {
    let mut scene = sphere();
    change(&mut scene);
    scene
}

fn panel(label: impl Into<String>, scene: Scene, interpolation: Interpolation, reflection: Reflection) -> Panel {
    Panel {
        label: label.into(),
        scene,
        variant: Variant::new(interpolation, reflection),
        terms: Terms::ALL,
        space: InterpSpace::Perspective,
        truth: None,
    }
}

fn phong(label: impl Into<String>, scene: Scene, reflection: Reflection) -> Panel {
    panel(label, scene, Interpolation::Phong, reflection)
}

fn material(scene: &mut Scene, change: impl Fn(&mut Material)) {
    scene.objects.iter_mut().for_each(|o| change(&mut o.material));
}

/// The sphere per pixel with one material parameter set to each of `values`.
fn series(values: &[f32], label: &str, reflection: Reflection, set: fn(&mut Material, f32)) -> Vec<Panel> {
    let with = |v: f32| with_sphere(|s| material(s, |m| set(m, v)));
    values.iter().map(|&v| phong(format!("{label} = {v}"), with(v), reflection)).collect()
}

/// Thin square needles from each face's centroid along the lecture's N = (P2 − P1) × (P3 − P1), normalised to
/// `length`.
fn normal_needles(mesh: &Mesh, transform: Mat4, length: f32) -> Mesh {
    let mut needles = Mesh::default();
    for t in 0..mesh.triangle_count() {
        let [a, b, c] = mesh.triangle(t).map(|v| transform.transform_point3(Vec3::from(v.position)));
        let n = face_normal(a, b, c);
        if n == Vec3::ZERO {
            continue;
        }
        let centre = (a + b + c) / 3.0;
        let (u, w) = n.any_orthonormal_pair();
        let r = 0.012;
        let corners = [u + w, w - u, -u - w, u - w].map(|d| d * r);
        // Four sides of a square prism from the face to the tip, each a quad with its own outward normal.
        for k in 0..4 {
            let (p, q) = (corners[k], corners[(k + 1) % 4]);
            let side = (p + q).normalize();
            let base = needles.vertices.len() as u32;
            for point in [centre + p, centre + q, centre + q + n * length, centre + p + n * length] {
                needles.vertices.push(Vertex::new(point, side, Vec2::ZERO, Vec4::new(n.x, n.y, n.z, 1.0)));
            }
            needles.indices.extend([base, base + 1, base + 2, base, base + 2, base + 3]);
        }
    }
    needles
}

/// The face normals of a coarse sphere, drawn as needles.
fn face_normals_scene() -> Scene {
    let mut scene = sphere().retessellated(Some(10));
    let sphere_object = scene.objects[0].clone();
    let mesh = crate::model::scene::geometry::apply_normals(
        &sphere_object.mesh,
        crate::model::scene::geometry::NormalMode::Flat,
    );
    let needles = normal_needles(&mesh, sphere_object.transform, 0.35);
    scene.objects[0].mesh = Arc::new(mesh);
    scene.objects[0].shape = None;
    let yellow = Material {
        ambient: Vec3::new(1.0, 0.85, 0.1),
        diffuse: Vec3::new(1.0, 0.85, 0.1),
        specular: Vec3::ZERO,
        ..Material::default()
    };
    scene.objects.push(Object {
        name: "face normals".into(),
        mesh: Arc::new(needles),
        transform: Mat4::IDENTITY,
        material: yellow,
        variant: Variant::new(Interpolation::Phong, Reflection::Lambert).into(),
        texture: None,
        maps: Default::default(),
        shape: None,
        normals: None,
        entry: 1,
        raster_lights: crate::model::scene::ALL_LIGHTS,
        spectra: None,
    });
    scene.camera.position = Vec3::new(0.0, 0.6, 4.4);
    scene
}

/// A turned copy of `scene` (about +Y, degrees).
fn turned(mut scene: Scene, degrees: f32) -> Scene {
    let turn = Mat4::from_axis_angle(Vec3::Y, degrees.to_radians());
    scene.objects.iter_mut().for_each(|o| o.transform = turn * o.transform);
    scene
}

/// Every figure, in the lecture's order.
pub fn figures() -> Vec<Figure> {
    [equation_figures(), shading_figures(), beyond_the_lecture()].concat()
}

/// The equation and its reflection models: the face normal it needs, its terms, the observer, m_shi, Phong
/// against Blinn, Cook-Torrance, glTF's BRDF, Schlick's model.
fn equation_figures() -> Vec<Figure> {
    let terms = |label: &str, t: Terms| Panel { terms: t, ..phong(label, sphere(), Reflection::Phong) };
    let (a, d, s) = (Terms::AMBIENT, Terms::DIFFUSE, Terms::SPECULAR);
    vec![
        Figure {
            name: "face-normal",
            title: "Face normal N = (P2 − P1) × (P3 − P1)",
            caption: "The face normal of every triangle of a coarse sphere, computed as the lecture writes it and drawn \
                      from the face's centroid; the sphere is shaded with these normals (flat normals, Phong \
                      interpolation).",
            panels: vec![panel("face normals", face_normals_scene(), Interpolation::Phong, Reflection::Phong)],
        },
        Figure {
            name: "terms",
            title: "Ambient; ambient + specular; ambient + diffuse; ambient + diffuse + specular",
            caption: "The illumination equation i_tot = i_amb + Σ (i_diff + i_spec) term by term (Phong model, per \
                      pixel).",
            panels: vec![
                terms("ambient", a),
                terms("ambient + specular", a.with(s)),
                terms("ambient + diffuse", a.with(d)),
                terms("ambient + diffuse + specular", Terms::ALL),
            ],
        },
        Figure {
            name: "observer",
            title: "The location of the observer is important",
            caption: "The same sphere and light seen from two places: the diffuse term stays where it is, the \
                      highlight (v · r)^m_shi moves with the viewer.",
            panels: vec![
                phong("viewer in front", sphere(), Reflection::Phong),
                phong(
                    "viewer to the left",
                    with_sphere(|s| s.camera.position = Vec3::new(-2.6, 0.4, 2.5)),
                    Reflection::Phong,
                ),
            ],
        },
        Figure {
            name: "shininess",
            title: "Shininess m_shi",
            caption: "Phong's (v · r)^m_shi for m_shi = 1, 4, 16, 64 and 256: the exponent narrows the highlight \
                      (unnormalised, so the peak stays 1 and the lobe's energy falls).",
            panels: series(&[1.0, 4.0, 16.0, 64.0, 256.0], "m_shi", Reflection::Phong, |m, v| m.shininess = v),
        },
        Figure {
            name: "phong-blinn",
            title: "Phong and Blinn highlights",
            caption: "(v · r)^m against (n · h)^m at the same m_shi = 32: Blinn's lobe is wider (the half-angle \
                      moves half as fast); with 4 m_shi it nearly matches Phong's.",
            panels: vec![
                phong("Phong, m_shi = 32", sphere(), Reflection::Phong),
                phong("Blinn, m_shi = 32", sphere(), Reflection::BlinnPhong),
                phong(
                    "Blinn, m_shi = 128",
                    with_sphere(|s| material(s, |x| x.shininess = 128.0)),
                    Reflection::BlinnPhong,
                ),
            ],
        },
        Figure {
            name: "cook-torrance",
            title: "Cook-Torrance",
            caption: "Beckmann roughness m = 0.1, 0.25 and 0.5 (ior 1.5): a rougher surface spreads and dims the \
                      highlight; Fresnel brightens it towards the silhouette.",
            panels: series(&[0.1, 0.25, 0.5], "m", Reflection::CookTorrance, |m, v| m.roughness = v),
        },
        Figure {
            name: "gltf",
            title: "glTF's metallic-roughness BRDF",
            caption: "GGX with α = m = 0.1, 0.25 and 0.5 (glTF's perceptual roughness √m; F0 0.04): beside \
                      Cook-Torrance's Beckmann lobes of the same m above, GGX's peak is as high and its tail longer, \
                      a glow around the highlight; the diffuse term loses what Fresnel reflects.",
            panels: series(&[0.1, 0.25, 0.5], "m", Reflection::Gltf, |m, v| m.roughness = v),
        },
        Figure {
            name: "schlick",
            title: "Schlick's model: isotropic and anisotropic",
            caption: "Isotropy p = 1, 0.3 and 0.08 (roughness 0.25): the highlight stretches along the tangent \
                      (around the sphere), and at small p the azimuth term A(w) gives it a cusp at its peak.",
            panels: series(&[1.0, 0.3, 0.08], "p", Reflection::Schlick, |m, v| m.isotropy = v),
        },
    ]
}

/// The shading methods: flat against Gouraud, what Gouraud loses and how its highlight crawls, colour against
/// normal interpolation, every model per pixel.
fn shading_figures() -> Vec<Figure> {
    vec![
        Figure {
            name: "flat-gouraud",
            title: "Flat and Gouraud shading for the same number of triangles",
            caption: "A sphere of 16 segments: flat (each face the mean of its three vertex colours) and Gouraud \
                      (vertex colours interpolated).",
            panels: vec![
                panel("flat", sphere().retessellated(Some(16)), Interpolation::Flat, Reflection::Phong),
                panel("Gouraud", sphere().retessellated(Some(16)), Interpolation::Gouraud, Reflection::Phong),
            ],
        },
        Figure {
            name: "gouraud-lost",
            title: "Gouraud artefacts: the lost highlight",
            caption: "A floor of two triangles under a light close above it: the highlight falls between the \
                      vertices, so Gouraud (lit at the vertices) never sees it; Phong interpolation does.",
            panels: vec![
                panel("Gouraud", two_triangle_floor(), Interpolation::Gouraud, Reflection::BlinnPhong),
                panel("Phong interpolation", two_triangle_floor(), Interpolation::Phong, Reflection::BlinnPhong),
            ],
        },
        Figure {
            name: "gouraud-crawl",
            title: "Gouraud artefacts: the crawling highlight",
            caption: "A 16-segment sphere (Blinn-Phong) turned by 0°, 5.6° and 11.25° (half the segment angle): \
                      Gouraud's highlight pulses and jumps from vertex to vertex; Phong interpolation's stays put as \
                      the sphere turns (last two panels).",
            panels: [0.0f32, 5.625, 11.25]
                .iter()
                .map(|&deg| (deg, Interpolation::Gouraud))
                .chain([(0.0, Interpolation::Phong), (11.25, Interpolation::Phong)])
                .map(|(deg, i)| {
                    let name = if i == Interpolation::Gouraud { "Gouraud" } else { "Phong" };
                    panel(
                        format!("{name}, {deg}°"),
                        turned(sphere().retessellated(Some(16)), deg),
                        i,
                        Reflection::BlinnPhong,
                    )
                })
                .collect(),
        },
        Figure {
            name: "colour-normal",
            title: "Colour interpolation and normal interpolation",
            caption: "A sphere of 24 segments: interpolating the lit colours (Gouraud) against interpolating the \
                      normals and solving the equation per pixel (Phong).",
            panels: vec![
                panel(
                    "colour interpolation",
                    sphere().retessellated(Some(24)),
                    Interpolation::Gouraud,
                    Reflection::Phong,
                ),
                panel(
                    "normal interpolation",
                    sphere().retessellated(Some(24)),
                    Interpolation::Phong,
                    Reflection::Phong,
                ),
            ],
        },
        Figure {
            name: "per-pixel",
            title: "Per-pixel shading",
            caption: "The illumination equation solved for each pixel with the interpolated, renormalised normal: \
                      Phong, Blinn-Phong, Cook-Torrance, Schlick and glTF's BRDF on the same sphere.",
            panels: vec![
                phong("Phong", sphere(), Reflection::Phong),
                phong("Blinn-Phong", sphere(), Reflection::BlinnPhong),
                phong("Cook-Torrance", sphere(), Reflection::CookTorrance),
                phong("Schlick", sphere(), Reflection::Schlick),
                phong("glTF", sphere(), Reflection::Gltf),
            ],
        },
    ]
}

/// Where the lecture's equations meet what it leaves aside: light per wavelength (a copper vase) and
/// interpolation on the screen against on the surface.
fn beyond_the_lecture() -> Vec<Figure> {
    let mut figures = Vec::new();
    let grazing = crate::studies::stability::space::grazing_scene();
    let space = |label: &str, interpolation, space| Panel {
        space,
        ..panel(label, grazing.clone(), interpolation, Reflection::BlinnPhong)
    };
    let vase = crate::studies::stability::colour::copper_vase();
    figures.push(Figure {
        name: "copper-vase",
        title: "A copper vase, in RGB and in wavelengths",
        caption: "Cook and Torrance's copper vase: Cook-Torrance with the Fresnel term of copper's measured complex \
                  index of refraction, under a white and a warm light. Left, as a real-time renderer computes it: n \
                  and k reduced to three channels, the lights' colours multiplied as RGB. Right, the exact reference \
                  carrying 81 wavelengths, n and k at each. The highlights' hue and the body's saturation differ \
                  (`shadelab stability`'s \"When is RGB enough\" measures by how much).",
        panels: vec![
            phong("RGB (the rasteriser)", vase.clone(), Reflection::CookTorrance),
            Panel {
                truth: Some(crate::studies::truth::ColourModel::Spectral),
                ..phong("spectral (the exact reference)", vase, Reflection::CookTorrance)
            },
        ],
    });
    figures.push(Figure {
        name: "interpolation-space",
        title: "Screen-space and perspective-correct interpolation",
        caption: "A checkered plane of two triangles at a grazing angle. The lecture's scanline formulas interpolate \
                  linearly on the screen (`--interp-space screen`): texture coordinates and colours bend towards the \
                  near vertices. Perspective-correct interpolation (the GPU's, the default) is linear on the surface.",
        panels: vec![
            space("Gouraud, perspective-correct", Interpolation::Gouraud, InterpSpace::Perspective),
            space("Gouraud, screen space", Interpolation::Gouraud, InterpSpace::Screen),
            space("Phong, screen space", Interpolation::Phong, InterpSpace::Screen),
        ],
    });
    figures
}
