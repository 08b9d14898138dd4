//! A glTF material as shadelab draws it (gltf_file.rs reads the rest of the file): metallic-roughness mapped to
//! the lecture's parameters and declared as glTF's own model, its textures — base colour, emissive, normal,
//! metallic-roughness, occlusion (baked into the ambient map) — each image read once, and the texture coordinates
//! their KHR_texture_transform gives.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use glam::{Vec2, Vec3, Vec4};

use super::gltf_uri::read_uri;
use super::texture::{TermMaps, Texels, Texture, TextureError};
use crate::model::shading::Material;

/// Each image's texture as it was read (`None` where it could not be), as colour or as data.
pub(super) type Textures = std::collections::HashMap<(usize, Texels), Option<Arc<Texture>>>;

/// A glTF material as shadelab draws it: the lecture's material, its textures and maps, and the UV map its
/// textures share (KHR_texture_transform), baked into the part's texture coordinates.
pub(super) struct Surface {
    pub(super) material: Material,
    pub(super) texture: Option<Arc<Texture>>,
    pub(super) maps: TermMaps,
    pub(super) uv: Option<glam::Affine2>,
}

/// The lecture's material for glTF's metallic-roughness one, its base colour texture and its emissive texture as
/// the emission map (each image read once; one that cannot be read is a warning, the part going without it).
pub(super) fn material(
    path: &Path,
    dir: &Path,
    buffers: &[Vec<u8>],
    m: &::gltf::Material,
    textures: &mut Textures,
    warnings: &mut Vec<String>,
) -> Result<Surface, String> {
    let pbr = m.pbr_metallic_roughness();
    let [r, g, b, _] = pbr.base_color_factor();
    let base = Vec3::new(r, g, b);
    let metallic = pbr.metallic_factor().clamp(0.0, 1.0);
    let roughness = pbr.roughness_factor().clamp(0.0, 1.0);
    // glTF's reflectance at normal incidence is F0 = mix(F0 of the ior, base, metallic) (a dielectric's 4 % at
    // glTF's default ior 1.5, KHR_materials_ior's otherwise; a metal's its base colour), and a metal has no
    // diffuse light. Where metallic > 0, F0 per channel is that of a conductor of index n = (1 + √F0) / (1 − √F0)
    // and k = 0, whose Fresnel term rises to 1 at grazing angles as glTF's Schlick term does. glTF's roughness is
    // perceptual: α = roughness², taken as Beckmann's m. The material is physical: Phong and Blinn-Phong draw it
    // matched to that roughness and F0 (m_shi, set here to the matched Blinn-Phong exponent, is shown but not
    // read).
    let ior = m.ior().filter(|i| i.is_finite()).unwrap_or(1.5).clamp(1.0, 10.0);
    let dielectric = ((ior - 1.0) / (ior + 1.0)).powi(2);
    let m_beckmann = (roughness * roughness).max(0.01);
    let f0 = Vec3::splat(dielectric).lerp(base, metallic);
    let conductor = (metallic > 0.0).then(|| {
        let root = f0.clamp(Vec3::ZERO, Vec3::ONE).powf(0.5).min(Vec3::splat(0.98));
        crate::model::shading::Conductor { n: (Vec3::ONE + root) / (Vec3::ONE - root), k: Vec3::ZERO }
    });
    // m_amb is what the surface reflects of uniform light, its diffuse term's and its lobe's (a metal's colour).
    let ambient = crate::model::shading::albedo::uniform_albedo(base * (1.0 - metallic), f0, m_beckmann);
    // KHR_materials_emissive_strength scales the emissive factor past glTF's 1.
    let strength = m.emissive_strength().filter(|s| s.is_finite() && *s >= 0.0).unwrap_or(1.0);
    let emission = Vec3::from(m.emissive_factor()) * strength;
    let material = Material {
        ambient,
        diffuse: base * (1.0 - metallic),
        specular: Vec3::ONE,
        shininess: crate::model::shading::blinn_exponent(f64::from(m_beckmann)) as f32,
        roughness: m_beckmann,
        ior,
        conductor,
        physical: true,
        declared: Some(crate::model::shading::Reflection::Gltf),
        emission: emission.clamp(Vec3::ZERO, Vec3::splat(crate::model::shading::MAX_COLOUR)),
        ..Material::default()
    };
    // MASK is the alpha test (coverage = the factor's alpha × the texture's); BLEND, which shadelab does not
    // draw, is cut out at glTF's default cutoff rather than drawn opaque; OPAQUE ignores alpha.
    let [.., alpha] = pbr.base_color_factor();
    let mut material = Material { double_sided: m.double_sided(), ..material };
    let name = m.name().unwrap_or("(unnamed)");
    match m.alpha_mode() {
        ::gltf::material::AlphaMode::Opaque => {}
        ::gltf::material::AlphaMode::Mask => {
            material.opacity = alpha.clamp(0.0, 1.0);
            material.alpha_cutoff = m.alpha_cutoff().unwrap_or(0.5).clamp(0.0, 1.0);
        }
        ::gltf::material::AlphaMode::Blend => {
            material.opacity = alpha.clamp(0.0, 1.0);
            material.alpha_cutoff = 0.5;
            warnings.push(format!(
                "{}: material {name:?}: alpha mode BLEND is drawn as a cut-out at alpha 0.5 (shadelab does not blend)",
                path.display()
            ));
        }
    }
    let base_info = pbr.base_color_texture();
    let mr_info = pbr.metallic_roughness_texture();
    if mr_info.is_some() {
        material.pbr = Some(crate::model::shading::Pbr { metallic, roughness, dielectric_f0: dielectric });
    }
    let emissive_info = m.emissive_texture();
    let normal_texture = m.normal_texture();
    // Texture coordinates: one set (TEXCOORD_0) and one map of it per part, the base colour texture's.
    let references: [(&str, Option<TexCoords>); 5] = [
        ("base colour", base_info.as_ref().map(|i| (i.tex_coord(), i.texture_transform()))),
        ("emissive", emissive_info.as_ref().map(|i| (i.tex_coord(), i.texture_transform()))),
        ("normal", normal_texture.as_ref().map(|n| (n.tex_coord(), None))),
        ("metallic-roughness", mr_info.as_ref().map(|i| (i.tex_coord(), i.texture_transform()))),
        ("occlusion", m.occlusion_texture().as_ref().map(|o| (o.tex_coord(), None))),
    ];
    let uv = texture_coordinates(&references, |w| warnings.push(format!("{}: material {name:?}: {w}", path.display())));
    let mut read = |texture: Option<::gltf::Texture>, texels, what: &str| match texture {
        Some(t) => image(path, dir, buffers, (&t.source(), texels), textures, warnings, what),
        None => Ok(None),
    };
    let colour = read(base_info.map(|i| i.texture()), Texels::Colour, "base colour texture; using the colour factor")?;
    // The emissive texture scales the emissive factor (glTF's emission = factor × texture).
    let emission = read(emissive_info.map(|i| i.texture()), Texels::Colour, "emissive texture; emitting the factor")?;
    if let Some(n) = &normal_texture {
        material.normal_scale = n.scale().clamp(-10.0, 10.0);
    }
    let normal = read(normal_texture.map(|n| n.texture()), Texels::Data, "normal texture; drawn without it")?;
    let metal_rough =
        read(mr_info.map(|i| i.texture()), Texels::Data, "metallic-roughness texture; using the factors")?;
    let occlusion_texture = m.occlusion_texture();
    let strength = occlusion_texture.as_ref().map_or(1.0, |o| o.strength().clamp(0.0, 1.0));
    let occlusion = read(occlusion_texture.map(|o| o.texture()), Texels::Data, "occlusion texture; drawn without it")?;
    let ambient = match (&metal_rough, &occlusion) {
        (None, None) => None,
        (metal_rough, occlusion) => {
            let textures = [colour.as_deref(), metal_rough.as_deref(), occlusion.as_deref()];
            let baked = ambient_map(&material, base, textures, strength);
            if metal_rough.is_some() {
                // Metallic and roughness per texel: m_diff is the base colour (the map keeps 1 − metallic of it per
                // texel), m_amb the baked map's, and the lobe a conductor's of k = 0 (its F0 per texel).
                let pbr = material.pbr.expect("set above for a metallic-roughness map");
                material.diffuse = base;
                material.ambient = Vec3::ONE;
                material.conductor =
                    Some(crate::model::shading::Pbr::conductor(Vec3::splat(pbr.dielectric_f0).lerp(base, metallic)));
            } else {
                material.ambient = Vec3::ONE;
            }
            Some(Arc::new(baked))
        }
    };
    Ok(Surface { material, texture: colour, maps: TermMaps { ambient, emission, normal, metal_rough }, uv })
}

/// The ambient map of a glTF material with a metallic-roughness or occlusion texture: per texel, what the
/// surface reflects of uniform light (model/shading/albedo.rs's `uniform_albedo` of its base colour — the factor
/// `base_factor` times the texture — metallic and roughness there; the material's m_amb without a
/// metallic-roughness texture) times the occlusion, 1 + strength × (R − 1). At the largest of the textures' sizes (at most 2048 a side), each read at its nearest texel; the
/// base colour's texture is in it, as an ambient map replaces the diffuse texture's scaling of i_amb.
fn ambient_map(
    material: &Material,
    base_factor: Vec3,
    [colour, metal_rough, occlusion]: [Option<&Texture>; 3],
    strength: f32,
) -> Texture {
    let given = [colour, metal_rough, occlusion];
    let width = given.iter().flatten().map(|t| t.width).max().unwrap_or(1).min(2048);
    let height = given.iter().flatten().map(|t| t.height).max().unwrap_or(1).min(2048);
    let at = |t: &Texture, x: u32, y: u32| {
        let tx = (u64::from(x) * u64::from(t.width) / u64::from(width)) as usize;
        let ty = (u64::from(y) * u64::from(t.height) / u64::from(height)) as usize;
        t.linear(ty * t.width as usize + tx)
    };
    let mut pixels = Vec::with_capacity(width as usize * height as usize * 8);
    for y in 0..height {
        for x in 0..width {
            let base = colour.map_or(Vec3::ONE, |t| Vec4::from(at(t, x, y)).truncate());
            let albedo = match (metal_rough, material.pbr) {
                (Some(t), Some(pbr)) => {
                    let base = base_factor * base;
                    let (metallic, alpha, f0) = pbr.at(at(t, x, y), base);
                    crate::model::shading::albedo::uniform_albedo(base * (1.0 - metallic), f0, alpha)
                }
                _ => material.ambient * base,
            };
            let occluded = occlusion.map_or(1.0, |t| 1.0 + strength * (at(t, x, y)[0] - 1.0));
            let c = (albedo * occluded).clamp(Vec3::ZERO, Vec3::ONE);
            for v in [c.x, c.y, c.z, 1.0] {
                pixels.extend(half::f16::from_f32(v).to_le_bytes());
            }
        }
    }
    Texture {
        name: format!("{} (ambient)", colour.or(metal_rough).or(occlusion).map_or("glTF", |t| t.name.as_str())),
        width,
        height,
        pixels,
        encoding: super::texture::TexelEncoding::LinearHalf,
    }
}

/// A texture reference's set of texture coordinates and its KHR_texture_transform.
type TexCoords<'a> = (u32, Option<::gltf::texture::TextureTransform<'a>>);

/// The map of texture coordinates a material's textures are drawn with: the first textured reference's
/// KHR_texture_transform (offset, rotation, scale: T R S, the extension's order) as an affine map of TEXCOORD_0.
/// A reference that reads another set, or whose transform differs, is drawn with that one, said through `warn`.
fn texture_coordinates(
    references: &[(&str, Option<TexCoords>)],
    mut warn: impl FnMut(String),
) -> Option<glam::Affine2> {
    let affine = |t: &::gltf::texture::TextureTransform| {
        let (scale, offset) = (Vec2::from(t.scale()), Vec2::from(t.offset()));
        let fine = scale.is_finite() && offset.is_finite() && t.rotation().is_finite();
        fine.then(|| glam::Affine2::from_scale_angle_translation(scale, t.rotation(), offset))
    };
    let mut chosen: Option<(&str, Option<glam::Affine2>)> = None;
    for (what, reference) in references {
        let Some((set, transform)) = reference else { continue };
        let set = transform.as_ref().and_then(|t| t.tex_coord()).unwrap_or(*set);
        if set != 0 {
            warn(format!("its {what} texture reads TEXCOORD_{set}; shadelab reads TEXCOORD_0 and draws it with that"));
        }
        let map = transform.as_ref().and_then(affine);
        match chosen {
            None => chosen = Some((what, map)),
            Some((first, kept)) if kept != map => warn(format!(
                "its {what} texture's KHR_texture_transform differs from its {first} texture's; shadelab maps one set                  of texture coordinates per part and draws it with the {first} texture's"
            )),
            Some(_) => {}
        }
    }
    chosen.and_then(|(_, map)| map)
}

/// The texture of one glTF image (read once however many materials use it); one that cannot be read is a warning
/// ending `what`, the material going without it.
fn image(
    path: &Path,
    dir: &Path,
    buffers: &[Vec<u8>],
    (image, texels): (&::gltf::Image, Texels),
    textures: &mut Textures,
    warnings: &mut Vec<String>,
    what: &str,
) -> Result<Option<Arc<Texture>>, String> {
    if let Some(t) = textures.get(&(image.index(), texels)) {
        return Ok(t.clone());
    }
    // Named as the user can find it: the file read, else the image in the glTF file.
    let name = match image.source() {
        ::gltf::image::Source::Uri { uri, .. } if !uri.starts_with("data:") => {
            super::gltf_uri::uri_file(dir, uri).unwrap_or_else(|_| PathBuf::from(uri))
        }
        ::gltf::image::Source::Uri { .. } => {
            PathBuf::from(format!("{} (image {}, a data: URI)", path.display(), image.index()))
        }
        ::gltf::image::Source::View { .. } => {
            PathBuf::from(format!("{} (image {}, in its buffer)", path.display(), image.index()))
        }
    };
    let bytes = match image.source() {
        ::gltf::image::Source::View { view, .. } => {
            let buffer = &buffers[view.buffer().index()];
            buffer
                .get(view.offset()..view.offset().saturating_add(view.length()))
                .map(<[u8]>::to_vec)
                .ok_or_else(|| format!("image {} lies past its buffer's end", image.index()))
        }
        ::gltf::image::Source::Uri { uri, .. } => read_uri(dir, uri),
    };
    let loaded = match bytes.map_err(TextureError::Unreadable).and_then(|b| Texture::decode_as(&b, &name, texels)) {
        Ok(t) => Some(Arc::new(t)),
        Err(TextureError::TooLarge(e)) => return Err(e),
        Err(TextureError::Unreadable(e)) => {
            let (file, tail) = what.split_once("; ").unwrap_or((what, ""));
            warnings.push(format!("{}: {file}: {e}; {tail}", path.display()));
            None
        }
    };
    textures.insert((image.index(), texels), loaded.clone());
    Ok(loaded)
}
