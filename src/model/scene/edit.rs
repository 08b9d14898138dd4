//! Edits by name: `object.ball.material.shininess 128`, `light.0.position 1 4 2`, `camera.fov 30` — what the
//! demo's script `set` command (and a panel) changes. An edit that names nothing, or gives a value the scene
//! would reject, is an error that says so, and leaves the scene as it was.

use glam::Vec3;

use super::{Light, LightKind, MAX_LIGHTS, Scene};
use crate::model::shading::{Interpolation, Reflection};

/// What an edit touched, for the caller to refresh.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Touched {
    /// Materials, lights or colours: the uniforms.
    Uniforms,
    /// The camera.
    Camera,
    /// A mesh (tessellation).
    Mesh,
}

fn numbers<const N: usize>(path: &str, values: &[&str]) -> Result<[f32; N], String> {
    let parsed: Result<Vec<f32>, _> = values.iter().map(|v| v.parse::<f32>()).collect();
    match parsed {
        Ok(v) if v.len() == N && v.iter().all(|x| x.is_finite()) => Ok(v.try_into().expect("length checked")),
        _ => Err(format!("`{path}` takes {N} finite number(s), got {values:?}")),
    }
}

fn vec3(path: &str, values: &[&str]) -> Result<Vec3, String> {
    numbers::<3>(path, values).map(Vec3::from)
}

fn scalar(path: &str, values: &[&str]) -> Result<f32, String> {
    numbers::<1>(path, values).map(|[v]| v)
}

/// Applies `path = values` to `scene`; on error the scene is unchanged.
pub fn apply(scene: &mut Scene, path: &str, values: &[&str]) -> Result<Touched, String> {
    let mut edited = scene.clone();
    let touched = apply_to(&mut edited, path, values)?;
    edited.validate().map_err(|e| format!("`{path}`: {e}"))?;
    *scene = edited;
    Ok(touched)
}

/// `NAME` and the fields after it in `object.NAME.FIELD…`, read from the end, so that a name may hold dots.
fn object_parts(rest: &str) -> Option<(&str, Vec<&str>)> {
    for field in ["interp", "reflect", "tessellation"] {
        if let Some(name) = rest.strip_suffix(field).and_then(|r| r.strip_suffix('.')) {
            return Some((name, vec![field]));
        }
    }
    let at = rest.rfind(".material.")?;
    Some((&rest[..at], vec!["material", &rest[at + ".material.".len()..]]))
}

/// A spot light at `position` aimed at the origin, full within 15° of its axis and dark beyond 25°.
fn spot_at(position: Vec3) -> LightKind {
    let direction = -position.normalize_or(Vec3::Y);
    LightKind::Spot { position, direction, inner: 15f32.to_radians(), outer: 25f32.to_radians() }
}

fn apply_to(scene: &mut Scene, path: &str, values: &[&str]) -> Result<Touched, String> {
    let parts: Vec<&str> = match path.strip_prefix("object.").and_then(object_parts) {
        Some((name, fields)) => [vec!["object", name], fields].concat(),
        None => path.split('.').collect(),
    };
    let unknown = || {
        format!(
            "unknown setting `{path}`; valid: ambient, background, camera.{{position,target,up,fov,near,far}}, \
             light.N.{{kind,position,direction,inner,outer,diffuse,specular}}, lights.add point|directional|spot X Y Z, \
             lights.remove N, \
             object.NAME.{{interp,reflect,tessellation}}, \
             object.NAME.material.{{ambient,diffuse,specular,emission,shininess,roughness,ior,isotropy,opacity,alpha_cutoff,double_sided,normal_scale,normalized,physical}}"
        )
    };
    match parts.as_slice() {
        ["ambient"] => scene.ambient = vec3(path, values)?,
        ["background"] => scene.background = vec3(path, values)?,
        ["camera", field] => {
            let c = &mut scene.camera;
            match *field {
                "position" => c.position = vec3(path, values)?,
                "target" => c.target = vec3(path, values)?,
                "up" => c.up = vec3(path, values)?,
                "fov" => c.fov_y_degrees = scalar(path, values)?,
                "near" => c.near = scalar(path, values)?,
                "far" => c.far = scalar(path, values)?,
                _ => return Err(unknown()),
            }
            return Ok(Touched::Camera);
        }
        ["lights", "add"] => {
            if scene.lights.len() >= MAX_LIGHTS {
                return Err(format!("`{path}`: the scene has {MAX_LIGHTS} lights, the most there can be"));
            }
            let (kind, rest) = values.split_first().ok_or(format!("`{path}` takes point|directional|spot X Y Z"))?;
            let v = vec3(path, rest)?;
            let kind = match *kind {
                "point" => LightKind::Point { position: v },
                "directional" => LightKind::Directional { direction: v },
                // A spot light at X Y Z aimed at the origin.
                "spot" => spot_at(v),
                other => {
                    return Err(format!("`{path}`: unknown light type {other:?}; valid: point, directional, spot"));
                }
            };
            scene.lights.push(Light::rgb(kind, Vec3::ONE, Vec3::ONE));
        }
        ["lights", "remove"] => {
            let count = scene.lights.len();
            let i = values.first().and_then(|v| v.parse::<usize>().ok()).filter(|&i| i < count);
            let i = i.ok_or_else(|| format!("`{path}` takes a light's index, 0 to {}", count.saturating_sub(1)))?;
            scene.lights.remove(i);
        }
        ["light", index, field] => {
            let count = scene.lights.len();
            let light = index
                .parse::<usize>()
                .ok()
                .and_then(|i| scene.lights.get_mut(i))
                .ok_or_else(|| format!("`{path}`: the scene has lights 0 to {}", count.saturating_sub(1)))?;
            match (*field, &mut light.kind) {
                ("position", LightKind::Point { position } | LightKind::Spot { position, .. }) => {
                    *position = vec3(path, values)?;
                }
                ("direction", LightKind::Directional { direction } | LightKind::Spot { direction, .. }) => {
                    *direction = vec3(path, values)?;
                }
                ("position" | "direction", _) => {
                    return Err(format!(
                        "`{path}`: a point light has a position, a directional light a direction, a spot light both"
                    ));
                }
                ("inner" | "outer", LightKind::Spot { inner, outer, .. }) => {
                    let angle = scalar(path, values)?.to_radians();
                    *(if *field == "inner" { inner } else { outer }) = angle;
                }
                ("inner" | "outer", _) => {
                    return Err(format!("`{path}`: only a spot light has cone angles (inner, outer, in degrees)"));
                }
                ("kind", kind) => {
                    // Switching keeps the light where it shines from: a point at P becomes a direction towards
                    // the origin from P (and a spot at P aimed at it), a direction D a point 5 units back along it.
                    let position = match *kind {
                        LightKind::Point { position } | LightKind::Spot { position, .. } => position,
                        LightKind::Directional { direction } => -direction.normalize_or(Vec3::NEG_Y) * 5.0,
                    };
                    *kind = match (values, *kind) {
                        (["point"], k @ LightKind::Point { .. })
                        | (["directional"], k @ LightKind::Directional { .. })
                        | (["spot"], k @ LightKind::Spot { .. }) => k,
                        (["point"], _) => LightKind::Point { position },
                        (["directional"], _) => LightKind::Directional { direction: -position.normalize_or(Vec3::Y) },
                        (["spot"], _) => spot_at(position),
                        _ => return Err(format!("`{path}` takes point, directional or spot")),
                    }
                }
                ("diffuse", _) => light.diffuse = vec3(path, values)?,
                ("specular", _) => light.specular = vec3(path, values)?,
                _ => return Err(unknown()),
            }
        }
        ["object", name, rest @ ..] => {
            let names: Vec<String> = scene.objects.iter().map(|o| o.name.clone()).collect();
            // A name first (objects may be called `7`), then an index.
            let index = match scene.objects.iter().position(|o| o.name == *name) {
                Some(i) => Some(i),
                None => name.parse::<usize>().ok().filter(|&i| i < scene.objects.len()),
            };
            let object = index
                .map(|i| &mut scene.objects[i])
                .ok_or_else(|| format!("`{path}`: no object {name:?}; the scene has {names:?} (or give an index)"))?;
            let m = &mut object.material;
            match rest {
                ["interp"] => {
                    let i = values.first().ok_or("`interp` needs a name")?.parse::<Interpolation>();
                    object.variant.interpolation = Some(i.map_err(|e| e.to_string())?);
                }
                ["reflect"] => {
                    let r = values.first().ok_or("`reflect` needs a name")?.parse::<Reflection>();
                    object.variant.reflection = Some(r.map_err(|e| e.to_string())?);
                }
                ["tessellation"] => {
                    let t = values
                        .first()
                        .and_then(|v| v.parse::<u32>().ok())
                        .ok_or("`tessellation` takes a whole number")?;
                    let (shape, _) = object.shape.ok_or(format!("`{path}`: object {name:?} is a mesh from a file"))?;
                    if !(1..=super::MAX_TESSELLATION).contains(&t) {
                        return Err(format!("`{path}` = {t} must be 1 to {}", super::MAX_TESSELLATION));
                    }
                    shape.check_budget(t)?;
                    object.retessellate(t);
                    return Ok(Touched::Mesh);
                }
                ["material", "ambient"] => m.ambient = vec3(path, values)?,
                ["material", "diffuse"] => m.diffuse = vec3(path, values)?,
                ["material", "specular"] => m.specular = vec3(path, values)?,
                ["material", "emission"] => m.emission = vec3(path, values)?,
                ["material", "shininess"] => m.shininess = scalar(path, values)?,
                ["material", "roughness"] => m.roughness = scalar(path, values)?,
                ["material", "ior"] => m.ior = scalar(path, values)?,
                ["material", "isotropy"] => m.isotropy = scalar(path, values)?,
                ["material", "opacity"] => m.opacity = scalar(path, values)?,
                ["material", "alpha_cutoff"] => m.alpha_cutoff = scalar(path, values)?,
                ["material", "normal_scale"] => m.normal_scale = scalar(path, values)?,
                ["material", flag @ ("normalized" | "double_sided" | "physical")] => {
                    let value = match values {
                        ["true"] => true,
                        ["false"] => false,
                        _ => return Err(format!("`{path}` takes true or false")),
                    };
                    *match *flag {
                        "normalized" => &mut m.normalized,
                        "physical" => &mut m.physical,
                        _ => &mut m.double_sided,
                    } = value;
                }
                _ => return Err(unknown()),
            }
        }
        _ => return Err(unknown()),
    }
    Ok(Touched::Uniforms)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn objects_are_addressed_by_any_name_dots_and_digits_included_then_by_index() {
        let mut scene = Scene::default_scene();
        scene.objects[0].name = "a.b".into();
        scene.objects[1].name = "0".into();
        apply(&mut scene, "object.a.b.material.shininess", &["7"]).unwrap();
        assert_eq!(scene.objects[0].material.shininess, 7.0);
        // `0` is the second object's name, which wins over the first object's index.
        apply(&mut scene, "object.0.reflect", &["schlick"]).unwrap();
        assert_eq!(
            (scene.objects[0].variant.reflection, scene.objects[1].variant.reflection),
            (None, Some(Reflection::Schlick))
        );
        apply(&mut scene, "object.1.interp", &["flat"]).unwrap();
        assert_eq!(scene.objects[1].variant.interpolation, Some(Interpolation::Flat));
        assert!(apply(&mut scene, "object.a.c.interp", &["flat"]).unwrap_err().contains("no object \"a.c\""));
    }

    #[test]
    fn settings_by_name_change_what_they_name_and_bad_ones_change_nothing() {
        let mut scene = Scene::default_scene();
        assert_eq!(apply(&mut scene, "object.sphere.material.shininess", &["128"]), Ok(Touched::Uniforms));
        assert_eq!(scene.objects[0].material.shininess, 128.0);
        apply(&mut scene, "light.0.position", &["1", "4", "2"]).unwrap();
        assert_eq!(scene.lights[0].kind, LightKind::Point { position: Vec3::new(1.0, 4.0, 2.0) });
        apply(&mut scene, "object.1.reflect", &["schlick"]).unwrap();
        assert_eq!(scene.objects[1].variant.reflection, Some(Reflection::Schlick));
        assert_eq!(apply(&mut scene, "object.floor.tessellation", &["3"]), Ok(Touched::Mesh));
        assert_eq!(scene.objects[1].shape.map(|s| s.1), Some(3));
        assert_eq!(apply(&mut scene, "camera.fov", &["30"]), Ok(Touched::Camera));
        apply(&mut scene, "object.sphere.material.normalized", &["true"]).unwrap();
        assert!(scene.objects[0].material.normalized);
        let before = format!("{scene:?}");
        for (path, values, says) in [
            ("object.sphere.material.roughness", &["2"][..], "roughness = 2 must be in [0, 1]"),
            ("object.teapot.material.ior", &["1.5"], "no object \"teapot\""),
            ("light.7.diffuse", &["1", "1", "1"], "lights 0 to 1"),
            ("light.1.position", &["0", "1", "0"], "a directional light a direction"),
            ("ambient", &["1", "1"], "takes 3 finite number(s)"),
            ("camera.zoom", &["2"], "unknown setting `camera.zoom`"),
            ("object.floor.tessellation", &["4096"], "more than the 1024 MiB"),
            ("object.sphere.tessellation", &["99999999"], "must be 1 to 4096"),
            ("object.sphere.tessellation", &["0"], "must be 1 to 4096"),
            ("camera.near", &["-1"], "near"),
        ] {
            let e = apply(&mut scene, path, values).unwrap_err();
            assert!(e.contains(says), "{path}: {e}");
        }
        assert_eq!(format!("{scene:?}"), before, "a refused edit changed the scene");
        apply(&mut scene, "light.0.kind", &["directional"]).unwrap();
        let LightKind::Directional { direction } = scene.lights[0].kind else { panic!("still a point light") };
        assert!((direction + Vec3::new(1.0, 4.0, 2.0).normalize()).length() < 1e-6, "{direction}");
        apply(&mut scene, "light.0.kind", &["point"]).unwrap();
        assert!(matches!(scene.lights[0].kind, LightKind::Point { .. }));
        apply(&mut scene, "light.0.kind", &["spot"]).unwrap();
        let LightKind::Spot { position, direction, .. } = scene.lights[0].kind else { panic!("not a spot light") };
        assert!(direction.dot(position) < 0.0, "aimed back at the origin");
        apply(&mut scene, "light.0.outer", &["40"]).unwrap();
        let LightKind::Spot { outer, .. } = scene.lights[0].kind else { panic!("not a spot light") };
        assert!((outer.to_degrees() - 40.0).abs() < 1e-4);
        apply(&mut scene, "light.0.kind", &["point"]).unwrap();
        assert!(apply(&mut scene, "light.0.inner", &["5"]).unwrap_err().contains("only a spot light"));
        assert!(apply(&mut scene, "light.0.kind", &["lamp"]).unwrap_err().contains("point, directional or spot"));
        apply(&mut scene, "lights.add", &["directional", "0", "-1", "0"]).unwrap();
        assert_eq!(scene.lights.len(), 3);
        apply(&mut scene, "lights.remove", &["0"]).unwrap();
        assert_eq!(scene.lights.len(), 2);
        assert!(matches!(scene.lights[0].kind, LightKind::Directional { .. }));
        assert!(apply(&mut scene, "lights.remove", &["5"]).unwrap_err().contains("0 to 1"));
        assert!(apply(&mut scene, "lights.add", &["lamp", "0", "1", "0"]).unwrap_err().contains("unknown light type"));
        for _ in 2..MAX_LIGHTS {
            apply(&mut scene, "lights.add", &["point", "0", "3", "0"]).unwrap();
        }
        assert!(apply(&mut scene, "lights.add", &["point", "0", "3", "0"]).unwrap_err().contains("the most"));
    }
}
