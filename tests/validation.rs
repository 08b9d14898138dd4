//! The zero-validation-messages check can fail: an invalid call is counted.

use crate::common;

use ash::vk;
use shadelab::gpu::vk::{Context, ContextOptions};

#[test]
fn an_invalid_call_is_counted_as_a_validation_error() {
    let ctx = match Context::new(&ContextOptions { validation: true, ..Default::default() }) {
        Ok(ctx) => ctx,
        Err(e) if common::under_ci() => panic!("CI=true but no Vulkan device: {e}"),
        Err(e) => return eprintln!("skipping GPU test: {e}"),
    };
    let Some(counts) = ctx.message_counts() else {
        assert!(!common::under_ci(), "CI=true but the validation layer is missing");
        return eprintln!("skipping: no validation layer");
    };
    assert_eq!(counts.total(), 0);
    // Size 0 violates VUID-VkBufferCreateInfo-size-00912.
    let info = vk::BufferCreateInfo::default().size(0).usage(vk::BufferUsageFlags::UNIFORM_BUFFER);
    // SAFETY: the buffer is destroyed right away and never bound or used.
    unsafe {
        if let Ok(buffer) = ctx.device().create_buffer(&info, None) {
            ctx.device().destroy_buffer(buffer, None);
        }
    }
    assert!(counts.errors() >= 1, "the invalid vkCreateBuffer was not reported");
}
