//! Shared helpers of the GPU tests: a validated context on lavapipe (a failure under CI=true when there is
//! none), the zero-validation-messages check, and colour comparison in the display (sRGB 8-bit) domain.
#![allow(dead_code)]

pub mod window;

use std::sync::Arc;

use glam::DVec3;
use shadelab::gpu::capture::{HeadlessRenderer, RenderRequest};
use shadelab::gpu::vk::{Context, ContextOptions};
use shadelab::model::image::{FloatImage, Rgba8Image, linear_to_srgb};
use shadelab::model::scene::Scene;
use shadelab::model::shading::oracle::SurfacePoint;
use shadelab::model::shading::{Output, Terms, Variant};

/// An empty folder for test `name`, under the system's temporary folder, named with the process id and a count
/// (so runs side by side, and tests of one run that pick one name, never share it). The test removes it when it
/// is done.
pub fn temp_dir(name: &str) -> std::path::PathBuf {
    static NEXT: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let n = NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let dir = std::env::temp_dir().join(format!("shadelab-{name}-{}-{n}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Tolerance of GPU-vs-oracle comparisons: 2/255 per channel after sRGB encoding.
pub const TOLERANCE: f64 = 2.0 / 255.0;

/// Whether this is a CI run (`CI` set to anything but empty, 0 or false): a missing device fails there.
pub fn under_ci() -> bool {
    std::env::var("CI").is_ok_and(|v| !v.is_empty() && v != "0" && v != "false")
}

/// Runs `test` with a validated context, then drops everything and asserts the layer reported nothing.
/// Without a device: a failure under CI=true, a skip (with a message) elsewhere.
pub fn with_gpu(test: impl FnOnce(&Arc<Context>)) {
    with_gpu_as(None, test);
}

/// The masks the variant, oracle and window tests also run under (`SHADELAB_DEVICE_MASK`'s names): the paths of
/// a device without geometry shaders on Vulkan 1.2 whose driver has no measures of its own (one write a
/// timestamp), which this machine's device does not take by itself.
pub const OTHER_DEVICES: [&str; 1] = ["geometry-shader,vulkan-1.3,driver"];

/// [`with_gpu`] on the device as it is, then as each of [`OTHER_DEVICES`].
pub fn with_each_device(test: impl Fn(&Arc<Context>)) {
    with_gpu(&test);
    for mask in OTHER_DEVICES {
        let mask = shadelab::gpu::vk::DeviceMask::parse(mask).expect("a valid mask");
        with_gpu_as(Some(mask), |ctx| {
            assert!(
                !ctx.geometry_shader && ctx.api_version < ash::vk::API_VERSION_1_3 && !ctx.features.lavapipe(),
                "{mask}"
            );
            test(ctx)
        });
    }
}

/// [`with_gpu`] with the device made to lack what `mask` names (`None`: as `SHADELAB_DEVICE_MASK` says).
pub fn with_gpu_as(mask: Option<shadelab::gpu::vk::DeviceMask>, test: impl FnOnce(&Arc<Context>)) {
    let _ = env_logger::builder().is_test(true).try_init();
    let ctx = match Context::new(&ContextOptions { validation: true, mask, ..Default::default() }) {
        Ok(ctx) => ctx,
        Err(e) if under_ci() => panic!("CI=true but no usable Vulkan device: {e}"),
        Err(e) => {
            eprintln!("skipping GPU test: {e}");
            return;
        }
    };
    if under_ci() {
        assert!(ctx.validation(), "CI=true but VK_LAYER_KHRONOS_validation is not installed");
    }
    let counts = ctx.message_counts();
    test(&ctx);
    drop(ctx);
    if let Some(counts) = counts {
        assert_eq!(
            counts.total(),
            0,
            "validation layer reported {} errors and {} warnings",
            counts.errors(),
            counts.warnings()
        );
    }
}

/// Renders one float image of `scene`.
pub fn render(
    renderer: &mut HeadlessRenderer,
    variant: Variant,
    output: Output,
    terms: Terms,
    size: (u32, u32),
) -> FloatImage {
    let request = RenderRequest { output, terms, ..RenderRequest::new(variant, size.0, size.1) };
    renderer.render_float(&request).expect("render")
}

/// A linear value as the display shows it: sRGB-encoded, clamped to [0, 1].
pub fn display(c: f64) -> f64 {
    f64::from(linear_to_srgb(c as f32))
}

/// Tolerance of the unclamped comparison: per channel, |GPU − oracle| ≤ this × max(1, |oracle|) in linear light
/// (f32 against f64: the flat and Gouraud tests measure under 5e-6).
pub const LINEAR_TOLERANCE: f64 = 1e-4;

/// The largest per-channel difference in linear light, unclamped, relative above 1: what a display comparison
/// cannot see in highlights brighter than white.
pub fn linear_error(gpu: [f32; 4], oracle: DVec3) -> f64 {
    (0..3).map(|i| (f64::from(gpu[i]) - oracle[i]).abs() / oracle[i].abs().max(1.0)).fold(0.0, f64::max)
}

/// The largest per-channel difference of two linear colours in the display domain.
pub fn display_error(gpu: [f32; 4], oracle: glam::DVec3) -> f64 {
    (0..3).map(|i| (display(f64::from(gpu[i])) - display(oracle[i])).abs()).fold(0.0, f64::max)
}

/// The exact reference of `scene` at `size` under Blinn-Phong with `terms`, one sample a pixel.
pub fn blinn_phong_reference(
    reference: &shadelab::studies::truth::ReferenceRenderer,
    terms: Terms,
    size: (u32, u32),
) -> shadelab::studies::truth::Reference {
    reference.render(&shadelab::studies::truth::ReferenceRequest {
        reflection: shadelab::model::shading::Reflection::BlinnPhong,
        terms,
        width: size.0,
        height: size.1,
        samples_per_side: 1,
        colour: shadelab::studies::truth::ColourModel::Rgb,
    })
}

/// The largest [`display_error`] of `image` against the reference's image over the pixels `at`.
pub fn worst_display_error(image: &FloatImage, truth: &shadelab::studies::truth::Reference, at: &[usize]) -> f64 {
    at.iter()
        .map(|&i| {
            let [r, g, b, _] = truth.image.pixels[i].map(f64::from);
            display_error(image.pixels[i], DVec3::new(r, g, b))
        })
        .fold(0.0, f64::max)
}

/// The object index a pixel of a position / normal / primitive AOV belongs to (`None` for background).
pub fn object_at(aov_alpha_or_y: f32) -> Option<usize> {
    let id = aov_alpha_or_y.round() as i64;
    (id > 0).then(|| (id - 1) as usize)
}

/// The default scene at test size.
pub fn default_renderer(ctx: &Arc<Context>) -> HeadlessRenderer {
    HeadlessRenderer::new(ctx, Scene::default_scene()).expect("default scene uploads")
}

/// The xyz of an AOV pixel in f64.
pub fn dvec3(p: [f32; 4]) -> DVec3 {
    DVec3::new(p[0].into(), p[1].into(), p[2].into())
}

/// Barycentric coordinates of `p` in triangle (a, b, c), by the ratio of sub-triangle areas.
pub fn barycentric(p: DVec3, a: DVec3, b: DVec3, c: DVec3) -> DVec3 {
    let n = (b - a).cross(c - a);
    let area = n.length_squared();
    let u = (c - b).cross(p - b).dot(n) / area;
    let v = (a - c).cross(p - c).dot(n) / area;
    DVec3::new(u, v, 1.0 - u - v)
}

/// The float AOVs of one view: each pixel's surface point under Phong interpolation, its triangle, UVs and
/// sampled texture.
pub struct Aovs {
    /// World position; alpha = object index + 1.
    pub position: FloatImage,
    /// Interpolated normal.
    pub normal: FloatImage,
    /// Interpolated tangent.
    pub tangent: FloatImage,
    /// Primitive index in x.
    pub primitive: FloatImage,
    /// Texture coordinates.
    pub uv: FloatImage,
    /// The sampled diffuse texture.
    pub texture: FloatImage,
}

impl Aovs {
    /// Renders every AOV at `size`.
    pub fn render(r: &mut HeadlessRenderer, size: (u32, u32)) -> Self {
        let mut get = |output| render(r, Variant::default(), output, Terms::ALL, size);
        Self {
            position: get(Output::Position),
            normal: get(Output::Normal),
            tangent: get(Output::Tangent),
            primitive: get(Output::Primitive),
            uv: get(Output::Uv),
            texture: get(Output::Texture),
        }
    }

    /// (pixel index, object index) of every pixel an object covers.
    pub fn covered(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        self.position.pixels.iter().enumerate().filter_map(|(i, p)| object_at(p[3]).map(|o| (i, o)))
    }

    /// The surface point a pixel shows.
    pub fn point(&self, i: usize) -> SurfacePoint {
        SurfacePoint {
            position: dvec3(self.position.pixels[i]),
            normal: dvec3(self.normal.pixels[i]),
            tangent: dvec3(self.tangent.pixels[i]),
        }
    }

    /// The triangle index a pixel shows.
    pub fn triangle(&self, i: usize) -> usize {
        self.primitive.pixels[i][0] as usize
    }
}

/// Renders `request` as float and as 8-bit and asserts the 8-bit image is the float image's exact encoding,
/// code for code (the pass's last step encodes at one sample; multisampled, the resolved floats are encoded);
/// returns the 8-bit image.
pub fn assert_exact_8bit(r: &mut HeadlessRenderer, request: &RenderRequest, what: &str) -> Rgba8Image {
    let float = r.render_float(request).expect("float render");
    let codes = r.render_srgb8(request).expect("8-bit render");
    let exact = float.to_srgb8();
    if let Some(i) = (0..exact.pixels.len()).find(|&i| exact.pixels[i] != codes.pixels[i]) {
        let p = float.pixels[i / 4];
        panic!(
            "{what}: pixel {} channel {}: code {} for {p:?}, exactly {}",
            i / 4,
            i % 4,
            codes.pixels[i],
            exact.pixels[i]
        );
    }
    codes
}

/// Runs the shadelab binary in `dir` with `args`.
pub fn shadelab(dir: &std::path::Path, args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_shadelab"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("the binary runs")
}

/// [`shadelab`] with its address space capped at 2 GiB, so that a regression that reads an endless file or
/// takes memory it was refused fails fast instead of filling the machine's. (Only for commands that fail before
/// Vulkan starts: a driver may reserve more address space than that on a machine with many cores.)
pub fn capped(dir: &std::path::Path, args: &[&str]) -> std::process::Output {
    std::process::Command::new("sh")
        .arg("-c")
        .arg("ulimit -v 2097152; exec \"$0\" \"$@\"")
        .arg(env!("CARGO_BIN_EXE_shadelab"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("the binary runs")
}
