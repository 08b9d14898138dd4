//! The pipeline cache file: saved on exit, reloaded when it matches the device, ignored (with a warning,
//! never a crash) when corrupt or foreign.

use crate::common;

use shadelab::gpu::capture::{HeadlessRenderer, RenderRequest};
use shadelab::gpu::vk::{Context, ContextOptions, pipeline_cache};
use shadelab::model::scene::Scene;
use shadelab::model::shading::Variant;

/// Renders with the cache file at `path`; returns the device's properties and how many bytes of the file the
/// context's cache started from.
fn render_with_cache(path: &std::path::Path) -> Option<(ash::vk::PhysicalDeviceProperties, usize)> {
    let mut props = None;
    common::with_gpu(|_| {
        let ctx = Context::new(&ContextOptions {
            validation: true,
            pipeline_cache: Some(path.to_path_buf()),
            ..Default::default()
        })
        .expect("a bad cache file never stops the context");
        let counts = ctx.message_counts();
        let mut r = HeadlessRenderer::new(&ctx, Scene::default_scene()).unwrap();
        r.render_float(&RenderRequest::new(Variant::default(), 32, 32)).unwrap();
        props = Some((ctx.properties, ctx.pipeline_cache_loaded()));
        drop(r);
        drop(ctx);
        assert_eq!(counts.map_or(0, |c| c.total()), 0);
    });
    props
}

#[test]
fn corrupt_foreign_and_valid_cache_files() {
    let dir = std::env::temp_dir().join(format!("shadelab-cache-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("pipelines.bin");

    std::fs::write(&path, b"definitely not a pipeline cache").unwrap();
    let Some((props, loaded)) = render_with_cache(&path) else { return };
    assert_eq!(loaded, 0, "a corrupt file is not handed to the driver");
    let saved = std::fs::read(&path).unwrap();
    assert_eq!(pipeline_cache::check_header(&saved, &props), Ok(()), "the corrupt file was replaced by a valid cache");
    // lavapipe's cache holds only the header (it caches nothing across runs); other drivers add pipelines.
    assert!(saved.len() >= 32);

    let mut foreign = saved.clone();
    foreign[16] ^= 0xff;
    assert!(pipeline_cache::check_header(&foreign, &props).unwrap_err().contains("another device"));
    std::fs::write(&path, &foreign).unwrap();
    let (_, loaded) = render_with_cache(&path).unwrap();
    assert_eq!(loaded, 0, "another device's cache is not handed to the driver");
    assert_eq!(
        pipeline_cache::check_header(&std::fs::read(&path).unwrap(), &props),
        Ok(()),
        "it is replaced by this one's"
    );

    // The valid file is reused: the next context starts from all of it.
    let valid = std::fs::read(&path).unwrap();
    let (_, loaded) = render_with_cache(&path).unwrap();
    assert_eq!(loaded, valid.len(), "a matching cache is loaded whole");

    let mut truncated = saved.clone();
    truncated.truncate(saved.len() / 2);
    std::fs::write(&path, &truncated).unwrap();
    let (_, loaded) = render_with_cache(&path).unwrap();
    assert_eq!(loaded, 0, "a truncated cache is not handed to the driver");
    assert!(pipeline_cache::check_header(&std::fs::read(&path).unwrap(), &props).is_ok());
    let _ = std::fs::remove_dir_all(&dir);
}
