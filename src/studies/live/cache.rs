//! Error models on disk: one JSON file per model, named by a key that hashes everything the fit's numbers depend
//! on — the object's material, declared model, shape (or its mesh's data), textures, its orientation and scale,
//! the scene's lights (point lights where they stand from the object) and ambient, the sampling, the fit's ladder, the device and its driver, and shadelab's revision of the
//! shaders. A change to any of them names another file, so a stale model is never read; the lab's corrections are
//! written back into the file they correct.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use glam::Vec3;

use super::fit::FitOptions;
use super::{ErrorModel, SCHEMA};
use crate::gpu::vk::{Context, DeviceInfo};
use crate::model::scene::{LightKind, Scene};

/// FNV-1a, 64 bits: stable across builds and platforms (the standard library's hasher is not promised to be).
struct Fnv(u64);

impl Fnv {
    fn new() -> Self {
        Self(0xcbf2_9ce4_8422_2325)
    }

    fn bytes(&mut self, data: &[u8]) {
        for &b in data {
            self.0 = (self.0 ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3);
        }
    }
}

/// What an error model of `scene`'s `[[object]]` table `entry`, fitted on `device`, depends on, hashed: the name
/// of its file.
pub fn key(device: &DeviceInfo, scene: &Scene, entry: usize, options: &FitOptions) -> String {
    let mut text = String::new();
    let _ = write!(
        text,
        "{SCHEMA}|{}|{}|{}|{:?}|{:?}|{:?}|{}|{}|{}|{:?}|{:?}",
        env!("SHADELAB_TRUTH_DIGEST"),
        device.name,
        device.driver,
        options.sizes,
        options.directions,
        options.reflection,
        options.samples,
        options.frames,
        options.ppd,
        scene.ambient,
        scene.background
    );
    // Where the table stands is no part of its model (the fit frames it alone): placements are hashed relative to
    // its first object's, point lights too — so placements of one mesh and material share a model under
    // directional lights, and under point lights where each stands where it stands from the other.
    let table = || scene.objects.iter().filter(|o| o.entry == entry);
    let origin = table().next().map_or(Vec3::ZERO, |o| o.transform.w_axis.truncate());
    for light in &scene.lights {
        let mut light = light.clone();
        if let LightKind::Point { position } = &mut light.kind {
            *position -= origin;
        }
        let _ = write!(text, "|{light:?}");
    }
    let mut hash = Fnv::new();
    for o in table() {
        let mut placement = o.transform;
        placement.w_axis -= origin.extend(0.0);
        let _ = write!(
            text,
            "|{:?}|{:?}|{:?}|{:?}|{:?}",
            o.material,
            // The model it is measured against, whether declared or the fallback (the demo declares the fallback
            // where the scene gives none; `error-model` leaves it to the options): one key for both.
            o.variant.reflection.unwrap_or(options.reflection),
            placement,
            o.shape.map(|s| s.0),
            o.normals
        );
        if o.shape.is_none() {
            hash.bytes(bytemuck::cast_slice(&o.mesh.vertices));
            hash.bytes(bytemuck::cast_slice(&o.mesh.indices));
        }
        for texture in std::iter::once(o.texture.as_ref()).chain(o.maps.each()).flatten() {
            let _ = write!(text, "|{}x{}", texture.width, texture.height);
            hash.bytes(&texture.pixels);
        }
    }
    hash.bytes(text.as_bytes());
    format!("{:016x}", hash.0)
}

/// Where error models are kept: `$XDG_CACHE_HOME/shadelab/error-models` or `~/.cache/shadelab/error-models`.
pub fn default_folder() -> Option<PathBuf> {
    crate::util::cache_dir().map(|d| d.join("error-models"))
}

/// The file of the model with `key` in `folder`.
pub fn path(folder: &Path, key: &str) -> PathBuf {
    folder.join(format!("{key}.json"))
}

/// The stored model with `key` of `scene`'s `[[object]]` table `entry`, if there is one of this schema that
/// [`cache_entry`](super::cache_entry) reads and finds sound; one that is not is said in a notice (and fitted
/// again by the caller).
pub fn load(folder: &Path, key: &str, scene: &Scene, entry: usize) -> Option<ErrorModel> {
    let file = path(folder, key);
    let refused = |why: String| {
        crate::util::notice(format!(
            "the cached error model {} is not used: {why}; it is fitted again",
            file.display()
        ));
    };
    let text = match super::cache_entry::read(&file) {
        Ok(text) => text?,
        Err(why) => {
            refused(why);
            return None;
        }
    };
    match serde_json::from_str::<ErrorModel>(&text) {
        Ok(model) if model.schema == SCHEMA && model.key == key => {
            match super::cache_entry::validate(&model, scene, entry) {
                Ok(()) => Some(model),
                Err(why) => {
                    refused(why);
                    None
                }
            }
        }
        // Another schema or key: a model of an earlier shadelab (fitted again without a word).
        Ok(_) => None,
        Err(e) => {
            refused(format!("it does not parse ({e})"));
            None
        }
    }
}

/// Stores `model` under its key (atomically: a reader sees the old file or the new one).
pub fn save(folder: &Path, model: &ErrorModel) -> anyhow::Result<()> {
    let file = path(folder, &model.key);
    let text = serde_json::to_string_pretty(model)?;
    crate::util::write_atomic(&file, text.as_bytes())
        .map_err(|e| anyhow::anyhow!("cannot write the error model {}: {e}", file.display()))
}

/// The model of `[[object]]` table `entry`: from `folder` when stored, else fitted on `ctx` and stored there.
pub fn load_or_fit(
    ctx: &Arc<Context>,
    folder: Option<&Path>,
    scene: &Scene,
    entry: usize,
    options: &FitOptions,
    progress: &dyn Fn(usize, usize) -> bool,
) -> anyhow::Result<(ErrorModel, bool)> {
    let key = key(&ctx.info, scene, entry, options);
    if let Some(model) = folder.and_then(|f| load(f, &key, scene, entry)) {
        return Ok((model, true));
    }
    let mut model = super::fit::fit(ctx, scene, entry, options, progress)?;
    model.key = key;
    if let Some(folder) = folder
        && let Err(e) = save(folder, &model)
    {
        log::warn!("{e:#}: the model is used but fitted again next time");
    }
    Ok((model, false))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::shading::Reflection;

    fn device() -> DeviceInfo {
        DeviceInfo {
            index: 0,
            name: "a device".into(),
            kind: ash::vk::PhysicalDeviceType::CPU,
            api_version: 0,
            driver: "a driver".into(),
            features: crate::gpu::vk::DeviceFeatures {
                geometry_shader: true,
                pipeline_statistics: true,
                sample_counts: ash::vk::SampleCountFlags::TYPE_1,
                timestamp_bits: 64,
                timestamp_period: 1.0,
                driver_id: ash::vk::DriverId::MESA_LLVMPIPE,
                portability_stride_alignment: None,
            },
        }
    }

    #[test]
    fn a_model_is_keyed_by_the_model_it_is_measured_against_however_that_was_given() {
        let device = device();
        let options = FitOptions::quick(Reflection::BlinnPhong, crate::model::Samples::default());
        let scene = Scene::default_scene();
        // `error-model` leaves an undeclared model to the options; the demo declares the fallback.
        let mut declared = scene.clone();
        declared.objects.iter_mut().for_each(|o| o.variant.reflection = Some(Reflection::BlinnPhong));
        assert_eq!(key(&device, &scene, 0, &options), key(&device, &declared, 0, &options));
        declared.objects[0].variant.reflection = Some(Reflection::Phong);
        assert_ne!(key(&device, &scene, 0, &options), key(&device, &declared, 0, &options), "another truth");
        let far = FitOptions { ppd: 134.0, ..options.clone() };
        assert_ne!(key(&device, &scene, 0, &options), key(&device, &scene, 0, &far), "another viewing condition");
    }

    #[test]
    fn placements_of_one_mesh_and_material_share_a_model_where_they_are_lit_alike() {
        let device = device();
        let options = FitOptions::quick(Reflection::BlinnPhong, crate::model::Samples::default());
        let mut scene = Scene::default_scene();
        scene.lights.retain(|l| matches!(l.kind, LightKind::Directional { .. }));
        assert!(!scene.lights.is_empty(), "the default scene has a directional light");
        let mut other = scene.objects[0].clone();
        other.entry = 2;
        other.transform = glam::Mat4::from_translation(Vec3::new(4.0, 0.0, -3.0)) * other.transform;
        scene.objects.push(other.clone());
        assert_eq!(key(&device, &scene, 0, &options), key(&device, &scene, 2, &options), "moved: the same model");
        let mut turned = scene.clone();
        turned.objects[2].transform *= glam::Mat4::from_rotation_x(0.5);
        assert_ne!(key(&device, &turned, 0, &options), key(&device, &turned, 2, &options), "turned: another");
        let mut lit = scene.clone();
        lit.lights.push(crate::model::scene::Light::rgb(
            LightKind::Point { position: Vec3::new(0.0, 3.0, 0.0) },
            Vec3::ONE,
            Vec3::ONE,
        ));
        assert_ne!(key(&device, &lit, 0, &options), key(&device, &lit, 2, &options), "lit from elsewhere: another");
    }
}
