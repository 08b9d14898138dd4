//! Saving an edited scene: the scene file it was loaded from with everything an edit can change written back —
//! name, S_amb, background, samples, the camera, every light, and per `[[object]]` its material, variant and
//! tessellation. Transforms and paths stay as the file has them (paths made absolute, so the saved file works
//! from any folder), so loading the result gives back the same scene, number for number.

use std::path::Path;

use glam::Vec3;
use toml::{Table, Value};

use super::{Given, LightKind, Scene};

/// An f32 as the TOML float that reads back as exactly it (its shortest decimal form, not the f64 widening).
fn float(v: f32) -> Value {
    Value::Float(format!("{v:?}").parse().unwrap_or(f64::from(v)))
}

fn triple(v: Vec3) -> Value {
    Value::Array(v.to_array().into_iter().map(float).collect())
}

/// A colour as the scene file gave it while it stands (a spectrum's name or file and scale), else its RGB.
fn colour(rgb: Vec3, given: Option<&Given>) -> Value {
    match super::Given::standing(given, rgb).and_then(|g| g.source.as_ref()) {
        Some((source, scale)) if *scale == 1.0 => Value::String(source.clone()),
        Some((source, scale)) => {
            let mut t = Table::new();
            t.insert("spectrum".into(), Value::String(source.clone()));
            t.insert("scale".into(), float(*scale));
            Value::Table(t)
        }
        None => triple(rgb),
    }
}

fn table<'a>(doc: &'a mut Table, key: &str) -> Result<&'a mut Table, String> {
    doc.entry(key)
        .or_insert_with(|| Value::Table(Table::new()))
        .as_table_mut()
        .ok_or_else(|| format!("`{key}` is not a table"))
}

/// `text` (the scene file `scene` was loaded from, in folder `dir`) with `scene`'s current values written in.
pub fn edited_scene_text(text: &str, dir: &Path, scene: &Scene) -> Result<String, String> {
    let mut doc: Table = text.parse().map_err(|e| format!("the scene file does not parse: {e}"))?;
    doc.insert("name".into(), Value::String(scene.name.clone()));
    doc.insert("ambient".into(), colour(scene.ambient, scene.spectra.ambient.as_ref()));
    doc.insert("background".into(), colour(scene.background, scene.spectra.background.as_ref()));
    if scene.msaa.is_multisampled() {
        doc.insert("msaa".into(), Value::Integer(i64::from(scene.msaa.count())));
    } else {
        doc.remove("msaa");
    }
    let c = &scene.camera;
    let camera = table(&mut doc, "camera")?;
    for (key, v) in [("position", c.position), ("target", c.target), ("up", c.up)] {
        camera.insert(key.into(), triple(v));
    }
    for (key, v) in [("fov", c.fov_y_degrees), ("near", c.near), ("far", c.far)] {
        camera.insert(key.into(), float(v));
    }
    match c.fov_axis {
        super::FovAxis::Vertical => camera.remove("fov_axis"),
        super::FovAxis::Shorter => camera.insert("fov_axis".into(), "shorter".into()),
    };
    let lights = scene
        .lights
        .iter()
        .map(|l| {
            let mut t = Table::new();
            match l.kind {
                LightKind::Point { position } => {
                    t.insert("type".into(), "point".into());
                    t.insert("position".into(), triple(position));
                }
                LightKind::Directional { direction } => {
                    t.insert("type".into(), "directional".into());
                    t.insert("direction".into(), triple(direction));
                }
                LightKind::Spot { position, direction, inner, outer } => {
                    t.insert("type".into(), "spot".into());
                    t.insert("position".into(), triple(position));
                    t.insert("direction".into(), triple(direction));
                    t.insert("inner".into(), float(inner.to_degrees()));
                    t.insert("outer".into(), float(outer.to_degrees()));
                }
            }
            let given = l.spectra.as_deref();
            t.insert("diffuse".into(), colour(l.diffuse, given.and_then(|g| g.diffuse.as_ref())));
            t.insert("specular".into(), colour(l.specular, given.and_then(|g| g.specular.as_ref())));
            Value::Table(t)
        })
        .collect();
    doc.insert("light".into(), Value::Array(lights));
    let objects =
        doc.get_mut("object").and_then(Value::as_array_mut).ok_or("the scene file has no [[object]] tables")?;
    for (entry, spec) in objects.iter_mut().enumerate() {
        let spec = spec.as_table_mut().ok_or_else(|| format!("[[object]] number {} is not a table", entry + 1))?;
        let parts: Vec<_> = scene.objects.iter().filter(|o| o.entry == entry).collect();
        let Some(first) = parts.first() else { continue };
        let v = first.variant;
        for (key, value) in [("interp", v.interpolation.map(|i| i.name())), ("reflect", v.reflection.map(|r| r.name()))]
        {
            match value {
                Some(name) => spec.insert(key.into(), name.into()),
                None => spec.remove(key),
            };
        }
        if let Some((_, t)) = first.shape {
            spec.insert("tessellation".into(), Value::Integer(i64::from(t)));
        }
        match light_numbers(scene.lights.len(), first.raster_lights) {
            Some(numbers) => spec.insert("lights".into(), Value::Array(numbers)),
            None => spec.remove("lights"),
        };
        // One material table per entry: written when every part of it has the same material (an OBJ's parts
        // with their own MTL materials keep them unless all were edited alike).
        if parts.iter().all(|p| p.material == first.material) {
            let m = &first.material;
            let given = first.spectra.as_deref();
            let part = |f: fn(&super::SurfaceSpectra) -> Option<&Given>| given.and_then(f);
            let mut t = Table::new();
            t.insert("ambient".into(), colour(m.ambient, part(|g| g.ambient.as_ref())));
            t.insert("diffuse".into(), colour(m.diffuse, part(|g| g.diffuse.as_ref())));
            t.insert("specular".into(), colour(m.specular, part(|g| g.specular.as_ref())));
            if m.emission != glam::Vec3::ZERO {
                t.insert("emission".into(), colour(m.emission, part(|g| g.emission.as_ref())));
            }
            let metal = given.and_then(|g| g.metal.as_ref()).filter(|g| Some(g.rgb) == m.conductor);
            if let Some(source) = metal.and_then(|g| g.source.clone()) {
                t.insert("metal".into(), Value::String(source));
            } else if m.conductor.is_some() {
                return Err(format!(
                    "[[object]] number {}: its metal's n and k were changed and a scene file cannot say so",
                    entry + 1
                ));
            }
            for (key, value) in
                [("shininess", m.shininess), ("roughness", m.roughness), ("ior", m.ior), ("isotropy", m.isotropy)]
            {
                t.insert(key.into(), float(value));
            }
            if m.is_cutout() || m.opacity != 1.0 {
                t.insert("opacity".into(), float(m.opacity));
                t.insert("alpha_cutoff".into(), float(m.alpha_cutoff));
            }
            if m.double_sided {
                t.insert("double_sided".into(), Value::Boolean(true));
            }
            if m.normal_scale != 1.0 {
                t.insert("normal_scale".into(), float(m.normal_scale));
            }
            t.insert("normalized".into(), Value::Boolean(m.normalized));
            if m.physical {
                t.insert("physical".into(), Value::Boolean(true));
            }
            spec.insert("material".into(), Value::Table(t));
        }
        absolute_paths(spec, dir);
    }
    let header = "# Saved by shadelab from an edited scene; `shadelab render --scene` this file reproduces it.\n";
    Ok(header.to_string() + &toml::to_string(&doc).map_err(|e| e.to_string())?)
}

/// Makes the file paths of an `[[object]]` table (`mesh`, `obj`, the textures; not the built-in `checker`) absolute,
/// relative to `dir`, the folder of the scene file they came from: a scene saved elsewhere still finds them.
pub fn absolute_paths(object: &mut toml::Table, dir: &Path) {
    for key in ["mesh", "obj", "texture", "ambient_texture", "emission_texture", "normal_texture"] {
        if let Some(Value::String(p)) = object.get(key)
            && !(key.ends_with("texture") && p == "checker")
            && Path::new(p).is_relative()
        {
            let joined = dir.join(p);
            let absolute = std::fs::canonicalize(&joined).unwrap_or(joined);
            object.insert(key.into(), Value::String(absolute.display().to_string()));
        }
    }
}
/// An object's `lights = [...]` in a scene of `count` lights: the numbers of those in `mask`, or `None` when it
/// has every light.
pub fn light_numbers(count: usize, mask: u32) -> Option<Vec<Value>> {
    let count = count.min(super::MAX_LIGHTS);
    let numbers: Vec<Value> = (0..count).filter(|k| mask & (1 << k) != 0).map(|k| Value::Integer(k as i64)).collect();
    (numbers.len() < count).then_some(numbers)
}
