//! The exact reference renderer: casts a ray through every pixel (or a stratified grid of points in it) with
//! the rasteriser's camera and shades what it hits with the f64 equations of [`oracle`]. Its geometry shares
//! nothing with the rasteriser: procedural shapes are intersected as the analytic surfaces they approximate,
//! with exact normals, tangents and UVs; meshes from files are ray-cast with their interpolated normals and UVs,
//! the best truth a mesh file holds. Textures are sampled bilinearly at the exact UV from the full-resolution
//! image in linear light; a cut-out's alpha is tested so at each candidate hit, and a ray passes through a hole
//! to what lies behind it.

use glam::{DMat3, DMat4, DVec2, DVec3, DVec4};
use rayon::prelude::*;

use super::bvh::{BoxTree, MeshBvh, TriangleHit};
use super::colour_model::{Carrier, ColourModel, Colours};
use super::shapes;
use crate::model::image::FloatImage;
use crate::model::scene::{Scene, Texture};
use crate::model::shading::oracle::{self, SurfacePoint};
use crate::model::shading::{Material, Reflection, Terms};
use crate::model::spectrum::{Sampled, colorimetry};

/// The most samples per pixel side (`--samples` takes up to this squared).
pub const MAX_SAMPLES_PER_SIDE: u32 = 32;

/// What to render.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReferenceRequest {
    /// The reflection model of objects that do not fix their own.
    pub reflection: Reflection,
    /// Which terms of the equation.
    pub terms: Terms,
    /// Image width.
    pub width: u32,
    /// Image height.
    pub height: u32,
    /// Samples per pixel side: 1 is the pixel centre (what the rasteriser computes), n is an n × n stratified grid
    /// with one jittered sample per cell (the antialiased truth).
    pub samples_per_side: u32,
    /// Whether light is carried as RGB (as the rasteriser does) or per wavelength.
    pub colour: ColourModel,
}

impl ReferenceRequest {
    /// Parses a total sample count that must be a square: 1, 4, 9, 16, … up to 32².
    pub fn samples_per_side_of(total: u32) -> Result<u32, String> {
        let side = (f64::from(total).sqrt().round()) as u32;
        if total == 0 || side * side != total || side > MAX_SAMPLES_PER_SIDE {
            return Err(format!(
                "--samples {total} must be a square number from 1 to {} (1 = pixel centres, 64 = an 8×8 grid)",
                MAX_SAMPLES_PER_SIDE * MAX_SAMPLES_PER_SIDE
            ));
        }
        Ok(side)
    }
}

/// Which object each pixel sees, from the reference's own geometry.
#[derive(Debug, Clone, PartialEq)]
pub struct ObjectMap {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Per pixel: 0 for background, else the object index + 1, as seen through the pixel centre.
    pub ids: Vec<u32>,
    /// Per pixel: whether the pixel straddles an edge: its samples saw more than one object (or background),
    /// or a neighbour's centre sees something else.
    pub silhouette: Vec<bool>,
}

impl ObjectMap {
    /// The object a pixel's centre sees.
    pub fn object(&self, pixel: usize) -> Option<usize> {
        self.ids[pixel].checked_sub(1).map(|i| i as usize)
    }

    fn new(width: u32, height: u32, ids: Vec<u32>, mixed: Vec<bool>) -> Self {
        let (w, h) = (width as i64, height as i64);
        let silhouette = (0..ids.len())
            .map(|i| {
                let (x, y) = (i as i64 % w, i as i64 / w);
                mixed[i]
                    || (-1..=1).any(|dy| {
                        (-1..=1).any(|dx| {
                            let (nx, ny) = (x + dx, y + dy);
                            nx >= 0 && ny >= 0 && nx < w && ny < h && ids[(ny * w + nx) as usize] != ids[i]
                        })
                    })
            })
            .collect();
        Self { width, height, ids, silhouette }
    }
}

/// A reference image and the object map that goes with it.
#[derive(Debug, Clone)]
pub struct Reference {
    /// Linear radiance, unclamped; alpha 1.
    pub image: FloatImage,
    /// Which object each pixel sees.
    pub objects: ObjectMap,
}

enum Surface {
    Analytic(crate::model::scene::Shape),
    Mesh(MeshBvh, std::sync::Arc<crate::model::scene::Mesh>),
}

struct Caster {
    surface: Surface,
    inverse: DMat4,
    model: DMat3,
    normal_matrix: DMat3,
    texture: Option<LinearTexture>,
    /// The ambient, emission, normal and metallic-roughness maps.
    maps: [Option<LinearTexture>; 4],
    /// The material's alpha test (opacity, cutoff), for a cut-out.
    cutout: Option<(f64, f64)>,
    /// Back faces are seen too, lit with the normal turned towards the viewer.
    double_sided: bool,
}

impl Caster {
    /// This object's nearest hit of the world ray `o + t d` for t in `near..far`; `index` is its place in the scene.
    fn hit(&self, index: usize, o: DVec3, d: DVec3, (near, far): (f64, f64)) -> Option<Hit> {
        let c = self;
        let (lo, ld) = (c.inverse.transform_point3(o), c.inverse.transform_vector3(d));
        // Each hit with whether it is a back face (seen only on a double-sided object, its normal turned).
        let hit = match &c.surface {
            Surface::Analytic(shape) => {
                let hit = if c.double_sided {
                    shapes::intersect_both_sides(*shape, lo, ld, (near, far), |h| c.covers(h.uv))
                } else {
                    shapes::intersect(*shape, lo, ld, (near, far), |h| c.covers(h.uv))
                };
                hit.map(|h| (h.t, h.normal, h.tangent.extend(h.handedness), h.uv, h.normal.dot(ld) > 0.0, DVec3::ONE))
            }
            Surface::Mesh(bvh, mesh) => {
                let uv_at = |h: &TriangleHit| {
                    let [a, b, cc] = mesh.triangle(h.triangle);
                    let w = h.weights;
                    let uv = |v: &crate::model::scene::Vertex| DVec2::new(v.uv[0].into(), v.uv[1].into());
                    uv(a) * w.x + uv(b) * w.y + uv(cc) * w.z
                };
                let seen = |g: DVec3, h: &TriangleHit| (c.double_sided || g.dot(ld) < 0.0) && c.covers(uv_at(h));
                bvh.intersect(lo, ld, near, far, seen).map(|h| {
                    let [a, b, cc] = mesh.triangle(h.triangle);
                    let w = h.weights;
                    let mix = |f: &dyn Fn(&crate::model::scene::Vertex) -> DVec3| f(a) * w.x + f(b) * w.y + f(cc) * w.z;
                    let normal = mix(&|v| DVec3::from(v.normal.map(f64::from)));
                    let tangent = mix(&|v| DVec3::new(v.tangent[0].into(), v.tangent[1].into(), v.tangent[2].into()));
                    let w = mix(&|v| DVec3::splat(v.tangent[3].into())).x;
                    let tangent = tangent.extend(if w < 0.0 { -1.0 } else { 1.0 });
                    let p = |v: &crate::model::scene::Vertex| DVec3::from(v.position.map(f64::from));
                    let back = (p(b) - p(a)).cross(p(cc) - p(a)).dot(ld) > 0.0;
                    let colour = mix(&|v| DVec3::from(v.linear_colour().map(f64::from)));
                    (h.t, normal, tangent, uv_at(&h), back, colour)
                })
            }
        };
        let (t, normal, tangent, uv, back, colour) = hit?;
        Some(Hit {
            object: index,
            t,
            position: o + t * d,
            normal: c.normal_matrix * if back { -normal } else { normal },
            tangent: c.model * tangent.truncate(),
            handedness: tangent.w,
            colour,
            uv,
        })
    }

    /// Whether the surface is there at texture coordinates `uv`: not cut out by the material's alpha test
    /// (opacity × the texture's alpha, bilinear at the exact UV, against the cutoff).
    fn covers(&self, uv: DVec2) -> bool {
        let Some((opacity, cutoff)) = self.cutout else { return true };
        let alpha = self.texture.as_ref().map_or(1.0, |t| t.sample(uv).w);
        opacity * alpha >= cutoff
    }
}

struct LinearTexture {
    width: usize,
    height: usize,
    texels: Vec<DVec4>,
}

impl LinearTexture {
    fn new(t: &Texture) -> Self {
        let texels = (0..(t.width * t.height) as usize).map(|i| DVec4::from(t.linear(i).map(f64::from))).collect();
        Self { width: t.width as usize, height: t.height as usize, texels }
    }

    /// Bilinear filtering with repeat addressing, texel centres at half-integers (Vulkan's convention): linear
    /// colour and alpha.
    fn sample(&self, uv: DVec2) -> DVec4 {
        let x = uv.x * self.width as f64 - 0.5;
        let y = uv.y * self.height as f64 - 0.5;
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = (x - x0, y - y0);
        let at = |xi: f64, yi: f64| {
            let xi = (xi as i64).rem_euclid(self.width as i64) as usize;
            let yi = (yi as i64).rem_euclid(self.height as i64) as usize;
            self.texels[yi * self.width + xi]
        };
        let top = at(x0, y0).lerp(at(x0 + 1.0, y0), fx);
        let bottom = at(x0, y0 + 1.0).lerp(at(x0 + 1.0, y0 + 1.0), fx);
        top.lerp(bottom, fy)
    }
}

/// What a ray sees on an object.
struct Hit {
    object: usize,
    t: f64,
    position: DVec3,
    normal: DVec3,
    tangent: DVec3,
    /// The bitangent's sign, w in w (n × t).
    handedness: f64,
    uv: DVec2,
    /// The interpolated vertex colour in linear light (white on analytic surfaces).
    colour: DVec3,
}

/// A scene prepared for ray casting: hierarchies built, transforms inverted, textures decoded. Build it once
/// and render it under as many models and sizes as needed.
pub struct ReferenceRenderer {
    scene: Scene,
    casters: Vec<Caster>,
    /// The casters' world-space boxes, so a ray tests only the objects it may meet (a file of many parts).
    objects: BoxTree,
    rgb: Colours<DVec3>,
    spectral: Colours<Sampled>,
}

impl ReferenceRenderer {
    /// Prepares `scene`.
    pub fn new(scene: &Scene) -> Self {
        let casters = scene
            .objects
            .iter()
            .map(|o| {
                let model = o.transform.as_dmat4();
                let surface = match o.shape {
                    Some((shape, _)) => Surface::Analytic(shape),
                    None => Surface::Mesh(MeshBvh::new(&o.mesh), o.mesh.clone()),
                };
                Caster {
                    surface,
                    inverse: model.inverse(),
                    model: DMat3::from_mat4(model),
                    normal_matrix: DMat3::from_mat4(model).inverse().transpose(),
                    texture: o.texture.as_deref().map(LinearTexture::new),
                    maps: o.maps.each().map(|m| m.map(|t| LinearTexture::new(t))),
                    cutout: o
                        .material
                        .is_cutout()
                        .then(|| (f64::from(o.material.opacity), f64::from(o.material.alpha_cutoff))),
                    double_sided: o.material.double_sided,
                }
            })
            .collect();
        let objects = BoxTree::new(&scene.objects.iter().map(world_box).collect::<Vec<_>>());
        Self { scene: scene.clone(), casters, objects, rgb: Colours::rgb(scene), spectral: Colours::spectral(scene) }
    }

    /// Takes `scene`'s camera, lights, materials and colours, keeping the prepared geometry: for a scene whose
    /// objects, transforms, meshes and textures are those this renderer was made from (the caller knows; an
    /// object count that differs prepares everything again).
    pub fn restage(&mut self, scene: &Scene) {
        if scene.objects.len() != self.casters.len() {
            *self = Self::new(scene);
            return;
        }
        self.scene = scene.clone();
        self.rgb = Colours::rgb(scene);
        self.spectral = Colours::spectral(scene);
    }

    /// Renders the scene.
    pub fn render(&self, request: &ReferenceRequest) -> Reference {
        self.render_reporting(request, &|| {})
    }

    /// About how many seconds [`Self::render`] of `request` takes here: pixels spread over the image rendered
    /// as the render does, on every thread, four times as many each round until they take `least` seconds, then
    /// scaled to every pixel (so the estimate has the machine's real parallel speed in it).
    pub fn estimate_seconds(&self, request: &ReferenceRequest, least: f64) -> f64 {
        let camera = CameraRays::new(&self.scene, request.width, request.height);
        let pixels = f64::from(request.width) * f64::from(request.height);
        let mut side = 16u32;
        loop {
            let start = std::time::Instant::now();
            (0..side * side).into_par_iter().for_each(|k| {
                let x = (f64::from(k % side) + 0.5) / f64::from(side) * f64::from(request.width);
                let y = (f64::from(k / side) + 0.5) / f64::from(side) * f64::from(request.height);
                std::hint::black_box(self.pixel(&camera, x as u32, y as u32, request));
            });
            let took = start.elapsed().as_secs_f64();
            let probes = f64::from(side * side);
            if took >= least || probes >= pixels {
                return took * pixels / probes;
            }
            side *= 2;
        }
    }

    /// [`Self::render`], calling `row_done` as each row of pixels is finished (from the worker threads).
    pub fn render_reporting(&self, request: &ReferenceRequest, row_done: &(dyn Fn() + Sync)) -> Reference {
        let (w, h) = (request.width as usize, request.height as usize);
        let camera = CameraRays::new(&self.scene, request.width, request.height);
        let mut pixels = vec![[0.0f32, 0.0, 0.0, 1.0]; w * h];
        let (mut ids, mut mixed) = (vec![0u32; w * h], vec![false; w * h]);
        // Each row written in place: the image takes its own 21 bytes a pixel and no more.
        pixels.par_chunks_mut(w).zip(ids.par_chunks_mut(w)).zip(mixed.par_chunks_mut(w)).enumerate().for_each(
            |(y, ((pixels, ids), mixed))| {
                for x in 0..w {
                    let (colour, id, edge) = self.pixel(&camera, x as u32, y as u32, request);
                    pixels[x] = [colour.x as f32, colour.y as f32, colour.z as f32, 1.0];
                    ids[x] = id;
                    mixed[x] = edge;
                }
                row_done();
            },
        );
        Reference {
            image: FloatImage { width: request.width, height: request.height, pixels },
            objects: ObjectMap::new(request.width, request.height, ids, mixed),
        }
    }

    /// Pixel (x, y): its colour, the object its centre sees (0: none, else index + 1) and whether its samples saw
    /// another.
    fn pixel(&self, camera: &CameraRays, x: u32, y: u32, request: &ReferenceRequest) -> (DVec3, u32, bool) {
        let n = request.samples_per_side.max(1);
        let centre = self.cast(camera, f64::from(x) + 0.5, f64::from(y) + 0.5);
        let id = centre.as_ref().map_or(0, |hit| hit.object as u32 + 1);
        if n == 1 {
            return (self.shade(centre, request), id, false);
        }
        let (mut sum, mut mixed) = (DVec3::ZERO, false);
        for k in 0..n * n {
            let jitter = jitter(x, y, k);
            let sx = f64::from(x) + (f64::from(k % n) + jitter.x) / f64::from(n);
            let sy = f64::from(y) + (f64::from(k / n) + jitter.y) / f64::from(n);
            let hit = self.cast(camera, sx, sy);
            mixed |= hit.as_ref().map_or(0, |h| h.object as u32 + 1) != id;
            sum += self.shade(hit, request);
        }
        (sum / f64::from(n * n), id, mixed)
    }

    /// The host memory [`Self::render`] of `request` takes: the image (16 bytes a pixel), its object map (6) and
    /// the 8-bit copy a PNG is encoded from with its encoding (8).
    pub fn memory(request: &ReferenceRequest) -> u64 {
        u64::from(request.width) * u64::from(request.height) * 30
    }

    /// Only the object map (one ray per pixel centre, nothing shaded).
    pub fn object_map(&self, width: u32, height: u32) -> ObjectMap {
        let camera = CameraRays::new(&self.scene, width, height);
        let ids: Vec<u32> = (0..height as usize)
            .into_par_iter()
            .flat_map_iter(|y| {
                let camera = &camera;
                (0..width as usize)
                    .map(move |x| self.cast(camera, x as f64 + 0.5, y as f64 + 0.5).map_or(0, |h| h.object as u32 + 1))
            })
            .collect();
        let mixed = vec![false; ids.len()];
        ObjectMap::new(width, height, ids, mixed)
    }

    fn cast(&self, camera: &CameraRays, sx: f64, sy: f64) -> Option<Hit> {
        let (o, d) = (camera.origin, camera.direction(sx, sy));
        let test = |index: usize, far: f64| self.casters[index].hit(index, o, d, (camera.near, far)).map(|h| (h.t, h));
        self.objects.nearest(o, d, (camera.near, camera.far), test).map(|(_, hit)| hit)
    }

    /// The linear sRGB the ray `hit` brings back, carried as `request.colour` says.
    fn shade(&self, hit: Option<Hit>, request: &ReferenceRequest) -> DVec3 {
        match request.colour {
            ColourModel::Rgb => self.shade_in(hit, request, &self.rgb),
            ColourModel::Spectral => colorimetry().rgb(&self.shade_in(hit, request, &self.spectral)),
        }
    }

    fn shade_in<C: Carrier>(&self, hit: Option<Hit>, request: &ReferenceRequest, colours: &Colours<C>) -> C {
        let Some(hit) = hit else { return colours.background };
        let object = &self.scene.objects[hit.object];
        let palette = &colours.palettes[hit.object];
        let reflection = object.variant.reflection.unwrap_or(request.reflection);
        let caster = &self.casters[hit.object];
        let m = &object.material;
        let [ambient_map, emission_map, normal_map, metal_rough_map] = &caster.maps;
        let normal = match normal_map {
            Some(map) => bent_normal(hit.normal, hit.tangent, hit.handedness, map.sample(hit.uv), m.normal_scale),
            None => hit.normal,
        };
        let point = SurfacePoint { position: hit.position, normal, tangent: hit.tangent };
        // A term with a map of its own is scaled by the map's texel, outside what the diffuse texture scales.
        let mapped = [
            (ambient_map, Terms::AMBIENT, palette.ambient * colours.env.ambient),
            (emission_map, Terms::EMISSION, palette.emission),
        ];
        let mut terms = request.terms;
        let mut extra = C::splat(0.0);
        for (map, term, value) in mapped {
            if let Some(map) = map {
                terms = terms.without(term);
                if request.terms.contains(term) {
                    extra += C::factor(map.sample(hit.uv).truncate()) * value;
                }
            }
        }
        let texel = caster.texture.as_ref().map_or(DVec4::ONE, |t| t.sample(hit.uv));
        // glTF's metallic-roughness map: this point's roughness and F0 (a conductor of k = 0) on its base colour,
        // and 1 − metallic of the diffuse term (forward.frag's mapped_surface); the spectral reference keeps the
        // material's Fresnel term (its n and k are spectra).
        let mapped = match (metal_rough_map, m.pbr) {
            (Some(map), Some(pbr)) => {
                let t = map.sample(hit.uv).as_vec4().to_array();
                let base = m.diffuse * texel.truncate().as_vec3();
                let (metallic, alpha, f0) = pbr.at(t, base);
                let conductor = crate::model::shading::Pbr::conductor(f0);
                let local = Material { roughness: alpha, conductor: Some(conductor), ..*m };
                let diffuse = palette.diffuse * (1.0 - f64::from(metallic));
                let fresnel = C::fresnel_of(&local).unwrap_or(palette.fresnel);
                Some((local, oracle::Palette { fresnel, diffuse, ..*palette }))
            }
            _ => None,
        };
        let (m, palette) = mapped.as_ref().map_or((m, palette), |(m, p)| (m, p));
        let lit = oracle::light_with(&colours.env, &point, m, palette, reflection, terms);
        // The vertex colour scales what the texture scales: m_amb and m_diff.
        let texture = texel.truncate() * hit.colour;
        lit.total(C::factor(texture)) + extra
    }
}

/// The world-space box of `object`: its mesh's (an analytic shape's, within ±1) corners transformed, widened by a
/// little more than their rounding so a ray grazing the surface is not culled by the box.
fn world_box(object: &crate::model::scene::Object) -> [DVec3; 2] {
    let (lo, hi) = match object.shape {
        Some(_) => (DVec3::NEG_ONE, DVec3::ONE),
        None => object.mesh.vertices.iter().fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(lo, hi), v| {
            let p = DVec3::from(v.position.map(f64::from));
            (lo.min(p), hi.max(p))
        }),
    };
    if lo.cmpgt(hi).any() {
        return [DVec3::INFINITY, DVec3::NEG_INFINITY];
    }
    let model = object.transform.as_dmat4();
    let (mut min, mut max) = (DVec3::INFINITY, DVec3::NEG_INFINITY);
    for k in 0..8 {
        let corner = DVec3::new(
            if k & 1 == 0 { lo.x } else { hi.x },
            if k & 2 == 0 { lo.y } else { hi.y },
            if k & 4 == 0 { lo.z } else { hi.z },
        );
        let p = model.transform_point3(corner);
        min = min.min(p);
        max = max.max(p);
    }
    let pad = (max - min).max_element().max(min.abs().max(max.abs()).max_element()) * 1e-9;
    [min - pad, max + pad]
}

/// The normal a tangent-space normal map's texel `texel` gives (forward.frag's `mapped_normal` in f64): m =
/// 2 texel − 1, x and y times `scale`, in the frame of the normal, the tangent orthogonalised against it and the
/// bitangent w (n × t), which runs down the image (OpenGL's maps point +y up it).
fn bent_normal(normal: DVec3, tangent: DVec3, handedness: f64, texel: DVec4, scale: f32) -> DVec3 {
    if normal.length_squared() <= oracle::MIN_LENGTH2 {
        return normal;
    }
    let n = normal.normalize();
    let t = oracle::tangent_frame(n, tangent);
    let b = n.cross(t) * if handedness < 0.0 { -1.0 } else { 1.0 };
    let m = texel.truncate() * 2.0 - DVec3::ONE;
    let scale = f64::from(scale);
    t * (m.x * scale) - b * (m.y * scale) + n * m.z
}

/// Rays through the image plane of the scene's camera, as the rasteriser's projection maps pixels: a ray's
/// parameter is its view-space depth, so near and far clip it where they clip the rasteriser.
struct CameraRays {
    origin: DVec3,
    forward: DVec3,
    right: DVec3,
    up: DVec3,
    half_height: f64,
    aspect: f64,
    width: f64,
    height: f64,
    near: f64,
    far: f64,
}

impl CameraRays {
    fn new(scene: &Scene, width: u32, height: u32) -> Self {
        let c = &scene.camera;
        let origin = c.position.as_dvec3();
        let forward = (c.target.as_dvec3() - origin).normalize();
        let right = forward.cross(c.up.as_dvec3()).normalize();
        let up = right.cross(forward);
        Self {
            origin,
            forward,
            right,
            up,
            half_height: c.tan_half_height(f64::from(width as f32 / height as f32)),
            aspect: f64::from(width as f32 / height as f32),
            width: f64::from(width),
            height: f64::from(height),
            near: f64::from(c.near),
            far: f64::from(c.far),
        }
    }

    /// The direction through image point (`sx`, `sy`) in pixels (y down), scaled to unit view depth.
    fn direction(&self, sx: f64, sy: f64) -> DVec3 {
        let ndc_x = 2.0 * sx / self.width - 1.0;
        let ndc_y = 2.0 * sy / self.height - 1.0;
        self.forward + self.right * (ndc_x * self.aspect * self.half_height) - self.up * (ndc_y * self.half_height)
    }
}

/// A fixed pseudo-random offset in [0, 1)² for sample `k` of pixel (`x`, `y`): the same image every run.
fn jitter(x: u32, y: u32, k: u32) -> DVec2 {
    let mut h = (u64::from(x) << 40) ^ (u64::from(y) << 20) ^ u64::from(k);
    let mut next = || {
        // splitmix64
        h = h.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = h;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        (z ^ (z >> 31)) as f64 / 2f64.powi(64)
    };
    DVec2::new(next(), next())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_restaged_renderer_renders_what_a_fresh_one_does() {
        let scene = Scene::default_scene();
        let mut edited = scene.clone();
        edited.objects[0].material.shininess = 8.0;
        edited.lights[0].diffuse *= 0.5;
        edited.camera.fov_y_degrees = 30.0;
        let request = ReferenceRequest {
            reflection: Reflection::Phong,
            terms: Terms::ALL,
            width: 40,
            height: 30,
            samples_per_side: 1,
            colour: ColourModel::Rgb,
        };
        let mut restaged = ReferenceRenderer::new(&scene);
        let before = restaged.render(&request).image;
        restaged.restage(&edited);
        let after = restaged.render(&request).image;
        assert_eq!(after.pixels, ReferenceRenderer::new(&edited).render(&request).image.pixels);
        assert_ne!(after.pixels, before.pixels, "the edits changed nothing");
    }
}
