//! Buffers allocated through gpu-allocator, freed in Drop.

use std::sync::Arc;

use ash::vk;
use gpu_allocator::MemoryLocation;
use gpu_allocator::vulkan::Allocation;

use super::context::Context;
use super::error::{Error, Result, VkResultExt};

/// A buffer and its memory.
pub struct Buffer {
    ctx: Arc<Context>,
    /// The raw handle.
    raw: vk::Buffer,
    allocation: Option<Allocation>,
    size: vk::DeviceSize,
}

impl Buffer {
    /// The raw handle.
    pub fn raw(&self) -> vk::Buffer {
        self.raw
    }

    /// Size in bytes.
    pub fn size(&self) -> vk::DeviceSize {
        self.size
    }
}

impl Buffer {
    /// Creates a buffer of `size` bytes in `location` memory.
    pub fn new(
        ctx: &Arc<Context>,
        size: vk::DeviceSize,
        usage: vk::BufferUsageFlags,
        location: MemoryLocation,
        name: &str,
    ) -> Result<Self> {
        let size = size.max(4);
        let info = vk::BufferCreateInfo::default().size(size).usage(usage).sharing_mode(vk::SharingMode::EXCLUSIVE);
        // SAFETY: the device is valid; the buffer is destroyed in Drop.
        let raw = unsafe { ctx.device.create_buffer(&info, None) }.ctx("vkCreateBuffer")?;
        // SAFETY: raw was just created on this device.
        let requirements = unsafe { ctx.device.get_buffer_memory_requirements(raw) };
        let allocation = match ctx.allocate(requirements, location, true, name) {
            Ok(a) => a,
            Err(e) => {
                // SAFETY: the buffer was never bound or used.
                unsafe { ctx.device.destroy_buffer(raw, None) };
                return Err(e);
            }
        };
        let buffer = Self { ctx: ctx.clone(), raw, allocation: Some(allocation), size };
        let a = buffer.allocation.as_ref().expect("set above");
        // SAFETY: the allocation satisfies the buffer's requirements and is not bound elsewhere.
        unsafe { ctx.device.bind_buffer_memory(raw, a.memory(), a.offset()) }.ctx("vkBindBufferMemory")?;
        ctx.name(raw, name);
        Ok(buffer)
    }

    /// A host-visible buffer filled with `data`.
    pub fn with_data(ctx: &Arc<Context>, data: &[u8], usage: vk::BufferUsageFlags, name: &str) -> Result<Self> {
        let mut buffer = Self::new(ctx, data.len() as u64, usage, MemoryLocation::CpuToGpu, name)?;
        // SAFETY: the buffer was just made: no submission reads it.
        unsafe { buffer.write(0, data) }?;
        Ok(buffer)
    }

    /// A device-local buffer filled with `data`: written in place where the device's memory is the host's
    /// ([`Context::unified_memory`]; a model's buffers are then never held twice), else through a staging copy.
    pub fn device_local(ctx: &Arc<Context>, data: &[u8], usage: vk::BufferUsageFlags, name: &str) -> Result<Self> {
        if ctx.unified_memory() {
            return Self::with_data(ctx, data, usage, name);
        }
        let staging = Self::with_data(ctx, data, vk::BufferUsageFlags::TRANSFER_SRC, &format!("{name} (staging)"))?;
        let buffer = Self::new(
            ctx,
            data.len() as u64,
            usage | vk::BufferUsageFlags::TRANSFER_DST,
            MemoryLocation::GpuOnly,
            name,
        )?;
        let region = vk::BufferCopy::default().size(data.len() as u64);
        ctx.one_shot(|cmd| {
            // SAFETY: both buffers are alive until the one-shot submission has completed.
            unsafe { ctx.device.cmd_copy_buffer(cmd, staging.raw, buffer.raw, &[region]) };
        })?;
        Ok(buffer)
    }

    /// Copies `data` into host-visible memory at `offset`.
    ///
    /// # Safety
    /// No pending submission may read the buffer: the GPU would see the bytes half written.
    pub unsafe fn write(&mut self, offset: usize, data: &[u8]) -> Result<()> {
        let mapped = self.mapped_mut()?;
        let end = offset.checked_add(data.len()).filter(|&e| e <= mapped.len());
        let Some(end) = end else {
            return Err(Error::Invalid(format!(
                "write of {} bytes at {offset} overflows a {}-byte buffer",
                data.len(),
                mapped.len()
            )));
        };
        mapped[offset..end].copy_from_slice(data);
        Ok(())
    }

    /// The host-visible contents.
    ///
    /// # Safety
    /// No submission that writes the buffer may be pending: the caller waited for it (`Commands::wait`), or the
    /// bytes could change under the returned slice.
    pub unsafe fn mapped(&self) -> Result<&[u8]> {
        self.allocation
            .as_ref()
            .and_then(Allocation::mapped_slice)
            .ok_or_else(|| Error::Invalid("buffer memory is not host visible".into()))
    }

    fn mapped_mut(&mut self) -> Result<&mut [u8]> {
        self.allocation
            .as_mut()
            .and_then(Allocation::mapped_slice_mut)
            .ok_or_else(|| Error::Invalid("buffer memory is not host visible".into()))
    }
}

impl Drop for Buffer {
    fn drop(&mut self) {
        let (raw, allocation) = (self.raw, self.allocation.take());
        self.ctx.release(move |ctx| {
            // SAFETY: released once no submission that could use the buffer is still open (lifetimes.rs).
            unsafe { ctx.device.destroy_buffer(raw, None) };
            ctx.free(allocation);
        });
    }
}
