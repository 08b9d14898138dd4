//! Scene files, OBJ/MTL loading and the bad-input corpus: every malformed file in tests/data/bad gets its own
//! error (named in the file's `# expect:` line, with the file and line it names), survivable problems in
//! tests/data/warn warn and load, and the generated assets match their generators.

use std::path::{Path, PathBuf};

use glam::Vec3;
use shadelab::model::image::Rgba8Image;
use shadelab::model::scene::{self, SceneError, Shape, Texture, obj, obj_export};
use shadelab::model::shading::{Interpolation, Reflection};

fn data(dir: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data").join(dir)
}

fn asset(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("assets").join(path)
}

/// The values of `# key: value` header lines: in the file, or for a binary file in `<file>.expect` beside it.
fn header(path: &Path, key: &str) -> Vec<String> {
    let sidecar = PathBuf::from(format!("{}.expect", path.display()));
    let text = std::fs::read_to_string(if sidecar.exists() { &sidecar } else { path }).unwrap();
    let prefix = format!("# {key}: ");
    text.lines().filter_map(|l| l.strip_prefix(&prefix).map(str::to_string)).collect()
}

fn files(dir: &Path, extensions: &[&str]) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| extensions.iter().any(|x| e == *x)))
        .collect();
    files.sort();
    files
}

fn load(path: &Path) -> Result<Vec<String>, SceneError> {
    if path.extension().is_none_or(|e| e != "toml") {
        shadelab::model::scene::model_file::load(path, None).map(|o| o.warnings)
    } else {
        scene::load_scene(path).map(|_| Vec::new())
    }
}

#[test]
fn every_malformed_file_gets_its_own_error_with_file_and_line() {
    let cases = files(&data("bad"), &["obj", "gltf", "glb", "ply", "stl", "fbx", "toml"]);
    assert!(cases.len() >= 25, "the corpus has only {} files", cases.len());
    for path in cases {
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        let expected = header(&path, "expect");
        assert_eq!(expected.len(), 1, "{name}: needs one `# expect:` line");
        let err = match load(&path) {
            Ok(_) => panic!("{name}: loaded without error"),
            Err(e) => e,
        };
        let text = err.to_string();
        assert!(text.contains(&expected[0]), "{name}: error {text:?} lacks {:?}", expected[0]);
        let file = header(&path, "file").pop().unwrap_or(name.clone());
        assert!(err.path.ends_with(&file), "{name}: error names {} instead of {file}", err.path.display());
        let line = header(&path, "line").pop().map(|l| l.parse::<usize>().unwrap());
        if line.is_some() {
            assert_eq!(err.line, line, "{name}: {text}");
        }
        assert!(text.starts_with(&err.path.display().to_string()), "{name}: the message does not start with the file");
    }
}

#[test]
fn survivable_problems_warn_and_still_load() {
    for path in files(&data("warn"), &["obj"]) {
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        let loaded = obj::load_obj(&path, None).unwrap_or_else(|e| panic!("{name}: {e}"));
        for expected in header(&path, "warn") {
            assert!(
                loaded.warnings.iter().any(|w| w.contains(&expected)),
                "{name}: no warning {expected:?} in {:?}",
                loaded.warnings
            );
        }
        assert_eq!(loaded.parts.len(), 1);
        assert!(loaded.parts[0].texture.is_none());
        loaded.parts[0].material.validate().unwrap();
    }
}

#[test]
fn an_obj_with_two_objects_and_materials_loads_as_written() {
    let loaded = obj::load_obj(&data("obj").join("two_objects.obj"), None).unwrap();
    assert!(loaded.warnings.is_empty(), "{:?}", loaded.warnings);
    let names: Vec<_> = loaded.parts.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(names, ["panel/red", "panel/brushed", "wedge"]);
    let [quad, pentagon, wedge] = [&loaded.parts[0], &loaded.parts[1], &loaded.parts[2]];
    assert_eq!((quad.mesh.vertices.len(), quad.mesh.triangle_count()), (4, 2), "a quad is two triangles");
    assert_eq!(pentagon.mesh.triangle_count(), 3, "a pentagon is three triangles");
    assert_eq!(wedge.mesh.triangle_count(), 1);

    let red = &quad.material;
    assert_eq!(
        (red.ambient, red.diffuse, red.specular),
        (Vec3::new(0.1, 0.0, 0.0), Vec3::new(0.8, 0.1, 0.1), Vec3::splat(0.5))
    );
    assert_eq!((red.shininess, red.ior, red.isotropy), (100.0, 1.45, 1.0));
    assert!((red.roughness - (2.0f32 / 102.0).sqrt()).abs() < 1e-6, "roughness from Ns without Pr");
    // The PBR extension's keys make a material physical, read as glTF's: Pr perceptual (α = Pr²), m_amb what it
    // reflects of uniform light (its Kd's, as it is no metal), glTF's model declared.
    let brushed = &pentagon.material;
    assert!((brushed.roughness - 0.35 * 0.35).abs() < 1e-6 && brushed.isotropy == 0.25, "{brushed:?}");
    assert!(brushed.physical && brushed.declared == Some(shadelab::model::shading::Reflection::Gltf));
    assert!((brushed.ambient - Vec3::new(0.6, 0.6, 0.65)).abs().max_element() < 0.1, "{}", brushed.ambient);
    let texture = pentagon.texture.as_ref().expect("map_Kd loads");
    assert_eq!((texture.width, texture.height), (256, 256));
    assert!(quad.texture.is_none());

    assert!(!quad.had_normals && wedge.had_normals);
    for v in &wedge.mesh.vertices {
        assert_eq!(v.normal, [0.0, 0.0, 1.0], "file normals are renormalised");
    }
    for v in &quad.mesh.vertices {
        assert_eq!(v.normal, [0.0, 0.0, 1.0], "missing normals come from the faces");
        assert!((Vec3::from_slice(&v.tangent[..3]) - Vec3::X).length() < 1e-6, "tangent along +u");
    }
}

#[test]
fn scene_files_set_every_field() {
    let text = r#"
        name = "probe"
        ambient = [0.1, 0.2, 0.3]
        [camera]
        position = [1.0, 2.0, 3.0]
        target = [0.0, 0.5, 0.0]
        fov = 30.0
        [[light]]
        type = "directional"
        direction = [0.0, -2.0, 0.0]
        diffuse = [0.5, 0.5, 0.5]
        [[object]]
        shape = "torus"
        tessellation = 12
        translate = [1.0, 0.0, 0.0]
        rotate = [0.0, 90.0, 0.0]
        scale = [2.0, 1.0, 1.0]
        interp = "gouraud"
        texture = "checker"
        [object.material]
        shininess = 7.0
        normalized = true
        [[object]]
        obj = "../../assets/meshes/cube-1.obj"
        reflect = "schlick"
        normals = "flat"
    "#;
    let scene = scene::parse_scene(text, &Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/probe.toml")).unwrap();
    assert_eq!(scene.name, "probe");
    assert_eq!(scene.ambient, Vec3::new(0.1, 0.2, 0.3));
    assert_eq!((scene.camera.fov_y_degrees, scene.camera.up), (30.0, Vec3::Y));
    assert_eq!(scene.lights[0].homogeneous(), glam::Vec4::new(0.0, 1.0, 0.0, 0.0));
    let torus = &scene.objects[0];
    assert_eq!(torus.mesh.triangle_count(), Shape::Torus.mesh(Some(12)).triangle_count());
    assert_eq!(torus.variant.interpolation, Some(Interpolation::Gouraud));
    assert_eq!(torus.variant.reflection, None);
    assert_eq!(torus.material.shininess, 7.0);
    assert!(torus.material.normalized && !scene.objects[1].material.normalized);
    assert!(torus.texture.as_deref() == Some(&Texture::builtin_checker()), "the checker texture did not load");
    // Rotating +X by 90° about Y gives −Z; scale and translation follow.
    let p = torus.transform.transform_point3(Vec3::X);
    assert!((p - Vec3::new(1.0, 0.0, -2.0)).length() < 1e-5, "{p}");
    let cube = &scene.objects[1];
    assert_eq!(cube.variant.reflection, Some(Reflection::Schlick));
    assert_eq!(cube.mesh.vertices.len(), 36, "flat normals split every corner");
}

#[test]
fn the_default_scene_is_the_default_asset_file() {
    let from_file = scene::load_scene(&asset("scenes/default.toml")).unwrap();
    let embedded = scene::Scene::default_scene();
    assert_eq!(from_file.objects.len(), embedded.objects.len());
    for (a, b) in from_file.objects.iter().zip(&embedded.objects) {
        assert_eq!((&a.name, &a.mesh, a.transform, a.material), (&b.name, &b.mesh, b.transform, b.material));
    }
}

/// With SHADELAB_BLESS=1 the generators rewrite the assets instead.
#[test]
fn generated_assets_match_their_generators() {
    let bless = std::env::var("SHADELAB_BLESS").is_ok_and(|v| v == "1");
    // Generated meshes are named <shape>-<tessellation>.obj; others (textured-torus.obj) are written by hand.
    let meshes: Vec<_> = files(&asset("meshes"), &["obj"])
        .into_iter()
        .filter_map(|path| {
            let stem = path.file_stem()?.to_string_lossy().into_owned();
            let (shape, t) = stem.rsplit_once('-')?;
            Some((path.clone(), stem.clone(), shape.parse::<Shape>().ok()?, t.parse::<u32>().ok()?))
        })
        .collect();
    assert!(meshes.len() >= 10, "assets/meshes holds {} generated meshes", meshes.len());
    for (path, stem, shape, t) in meshes {
        let mesh = shape.mesh(Some(t));
        let expected = obj_export::to_obj(&mesh, shape.name(), &format!("shadelab {} tessellation {t}", shape.name()));
        if bless {
            std::fs::write(&path, &expected).unwrap();
        }
        assert_eq!(std::fs::read_to_string(&path).unwrap(), expected, "{stem}: run the test with SHADELAB_BLESS=1");
        let loaded = obj::load_obj(&path, None).unwrap();
        let part = &loaded.parts[0];
        assert_eq!(part.mesh.triangle_count(), mesh.triangle_count());
        for t in 0..mesh.triangle_count() {
            for (a, b) in part.mesh.triangle(t).iter().zip(mesh.triangle(t)) {
                assert_eq!(a.position, b.position, "{stem}: the OBJ round trip moved a vertex");
                let (na, nb) = (Vec3::from(a.normal), Vec3::from(b.normal));
                assert!((na - nb).length() < 1e-6, "{stem}: the OBJ round trip turned a normal: {na} vs {nb}");
            }
        }
    }
    let checker = Texture::builtin_checker();
    let png = asset("textures/checker.png");
    let image = Rgba8Image { width: checker.width, height: checker.height, pixels: checker.pixels.clone() };
    if bless {
        image.write_png(&png).unwrap();
    }
    assert!(Rgba8Image::read_png(&png).unwrap() == image, "assets/textures/checker.png differs from the generator");
}

#[test]
fn a_byte_order_mark_at_the_start_of_an_obj_or_scene_file_is_ignored() {
    let dir = std::env::temp_dir().join(format!("shadelab-bom-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let obj_text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n";
    std::fs::write(dir.join("bom.obj"), format!("\u{feff}{obj_text}")).unwrap();
    std::fs::write(dir.join("plain.obj"), obj_text).unwrap();
    let with = obj::load_obj(&dir.join("bom.obj"), None).expect("an OBJ with a BOM loads");
    let without = obj::load_obj(&dir.join("plain.obj"), None).unwrap();
    assert_eq!(with.parts[0].mesh, without.parts[0].mesh);
    let scene =
        "\u{feff}[camera]\nposition = [0.0, 0.0, 5.0]\ntarget = [0.0, 0.0, 0.0]\n[[object]]\nobj = \"bom.obj\"\n";
    std::fs::write(dir.join("bom.toml"), scene).unwrap();
    scene::load_scene(&dir.join("bom.toml")).expect("a scene file with a BOM loads");
    // The OBJ is read as a stream: bytes that are not UTF-8 deep in it are still refused by name, with what it
    // must be.
    let mut latin1 = obj_text.repeat(4000).into_bytes();
    latin1.extend(b"# caf\xe9\n");
    latin1.extend(obj_text.as_bytes());
    std::fs::write(dir.join("latin1.obj"), latin1).unwrap();
    let err = obj::load_obj(&dir.join("latin1.obj"), None).unwrap_err().to_string();
    assert!(err.contains("latin1.obj") && err.contains("not UTF-8"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn one_face_of_many_vertices_loads_in_linear_time() {
    // A 50,000-gon: its fan triangulation shares one vertex among 49,998 triangles, which the smooth normals
    // once visited for each of them (quadratic: minutes in a debug build). Linear, it takes well under a second.
    let dir = std::env::temp_dir().join(format!("shadelab-polygon-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let n = 50_000;
    let mut text: String = (0..n)
        .map(|i| {
            let a = std::f64::consts::TAU * f64::from(i) / f64::from(n);
            format!("v {} {} 0\n", a.cos(), a.sin())
        })
        .collect();
    text += &format!("f {}\n", (1..=n).map(|i| i.to_string()).collect::<Vec<_>>().join(" "));
    std::fs::write(dir.join("polygon.obj"), text).unwrap();
    let start = std::time::Instant::now();
    let loaded = obj::load_obj(&dir.join("polygon.obj"), None).expect("the polygon loads");
    let took = start.elapsed();
    assert_eq!(loaded.parts[0].mesh.triangle_count(), n as usize - 2);
    // (Slivers next to vertex 1 are degenerate in f32 and may face either way; nearly all face +Z.)
    let mesh = &loaded.parts[0].mesh;
    let off = mesh.vertices.iter().filter(|v| (Vec3::from(v.normal) - Vec3::Z).length() > 1e-3).count();
    assert!(off * 1000 < mesh.vertices.len(), "{off} of {} normals are not +Z", mesh.vertices.len());
    assert!(took.as_secs() < 30, "took {took:?}: the normals are quadratic in a vertex's faces again");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn an_edited_scene_saves_to_a_file_that_loads_back_the_same() {
    let dir = std::env::temp_dir().join(format!("shadelab-save-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for source in ["default", "../../assets/scenes/textured.toml", "../../assets/scenes/multi-light.toml"] {
        let source = if source == "default" {
            source.to_string()
        } else {
            Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data").join(source).display().to_string()
        };
        let (path, text) = scene::Scene::source(&source).unwrap();
        let mut scene = scene::Scene::open(&source).unwrap();
        // Edits a user makes: a material, a light, the ambient, the camera, a tessellation, a variant.
        scene.objects[0].material.shininess = 77.5;
        scene.objects[0].material.diffuse = Vec3::new(0.1, 0.2, 0.3);
        scene.objects[0].material.normalized = true;
        scene.objects[0].variant.reflection = Some(Reflection::Schlick);
        scene.objects.iter_mut().for_each(|o| {
            o.retessellate(20);
        });
        scene.ambient = Vec3::splat(0.3);
        scene.camera.position += Vec3::new(0.1, 0.2, 0.3);
        if let Some(light) = scene.lights.first_mut() {
            light.diffuse = Vec3::new(0.9, 0.8, 0.7);
        }
        scene.lights.push(scene::Light {
            kind: scene::LightKind::Directional { direction: Vec3::new(0.0, -1.0, 0.5) },
            diffuse: Vec3::splat(0.25),
            specular: Vec3::ZERO,
            spectra: None,
        });
        let dir_of = path.parent().unwrap_or(Path::new("."));
        let saved = scene::save::edited_scene_text(&text, dir_of, &scene).unwrap();
        let file = dir.join("saved.toml");
        std::fs::write(&file, &saved).unwrap();
        let back = scene::load_scene(&file).unwrap_or_else(|e| panic!("{source}: the saved scene does not load: {e}"));
        assert_eq!(back.camera, scene.camera, "{source}");
        assert_eq!((back.ambient, back.background, back.msaa), (scene.ambient, scene.background, scene.msaa));
        assert_eq!(back.lights, scene.lights, "{source}");
        assert_eq!(back.objects.len(), scene.objects.len());
        for (a, b) in back.objects.iter().zip(&scene.objects) {
            assert_eq!((a.material, a.variant, a.shape, a.transform), (b.material, b.variant, b.shape, b.transform));
            assert_eq!(a.mesh.vertices, b.mesh.vertices, "{source}: object {:?}", b.name);
            assert_eq!(a.texture.is_some(), b.texture.is_some());
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn re_tessellation_keeps_the_normals_the_scene_asked_for() {
    let text = "[camera]\nposition = [0.0, 0.0, 5.0]\ntarget = [0.0, 0.0, 0.0]\n[[object]]\nshape = \"sphere\"\ntessellation = 8\nnormals = \"flat\"\n";
    let mut scene = scene::parse_scene(text, Path::new("flat.toml")).unwrap();
    let flat = |mesh: &scene::Mesh| {
        mesh.vertices.len() == mesh.indices.len()
            && (0..mesh.triangle_count()).all(|t| {
                let [a, b, c] = mesh.triangle(t);
                a.normal == b.normal && b.normal == c.normal
            })
    };
    assert!(flat(&scene.objects[0].mesh), "the scene's sphere is not flat-shaded");
    assert_eq!(scene.objects[0].retessellate(16), Some(16));
    assert!(flat(&scene.objects[0].mesh), "re-tessellating lost the flat normals");
    assert_eq!(scene.objects[0].mesh.triangle_count(), Shape::Sphere.mesh(Some(16)).triangle_count());
}
