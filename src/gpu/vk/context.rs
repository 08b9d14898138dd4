//! The device context every GPU object shares: device, queue, allocator, debug names, pipeline cache and a pool
//! for one-shot command buffers. Drop waits idle, saves the cache, drops the allocator, then the device.

use std::collections::HashMap;
use std::mem::ManuallyDrop;
use std::path::PathBuf;
use std::sync::{Arc, Mutex, MutexGuard};

use ash::vk;
use ash::vk::Handle;
use gpu_allocator::vulkan::Allocator;

use super::debug::{self, MessageCounts};
use super::device::{DeviceLimits, OpenedDevice, device_limits, device_objects, open_device};
use super::error::{Error, Result, VkResultExt};
use super::instance::{DeviceInfo, Instance, kind_name};
use super::lifetimes::{Lifetimes, Serial};
use super::mask::DeviceMask;
use super::pipeline_cache;
use super::selection::{DeviceSelector, check_features, graphics_queue_family, select};
use super::surface::{Surface, WindowHandles};

/// How to create a [`Context`].
#[derive(Debug, Clone, Default)]
pub struct ContextOptions {
    /// Enable VK_LAYER_KHRONOS_validation and count its messages.
    pub validation: bool,
    /// Which device to open.
    pub device: DeviceSelector,
    /// Where the pipeline cache is loaded from and saved to; `None` keeps it in memory.
    pub pipeline_cache: Option<PathBuf>,
    /// A window to present to: adds its surface extensions, VK_KHR_swapchain, and requires a queue that presents.
    pub window: Option<WindowHandles>,
    /// What the device is made to lack; `None` reads `SHADELAB_DEVICE_MASK`.
    pub mask: Option<DeviceMask>,
}

impl ContextOptions {
    /// A context without a window or a pipeline-cache file (benchmarks and sweeps, where the cache would only
    /// blur timings).
    pub fn headless(validation: bool, device: DeviceSelector) -> Self {
        Self { validation, device, pipeline_cache: None, window: None, mask: None }
    }
}

/// The shared device context. Hold it in an `Arc`; every GPU object keeps one.
pub struct Context {
    /// The device this context drives.
    pub info: DeviceInfo,
    /// Its core properties (limits, timestamp period, pipeline-cache UUID).
    pub properties: vk::PhysicalDeviceProperties,
    /// The limits scenes are checked against.
    pub limits: DeviceLimits,
    /// Whether pipeline-statistics queries are enabled (an optional feature).
    pub pipeline_statistics: bool,
    /// Whether geometry shaders are enabled (an optional feature: without it flat interpolation reads the mesh in
    /// its vertex stage instead).
    pub geometry_shader: bool,
    /// What `SHADELAB_DEVICE_MASK` makes the device lack.
    pub mask: DeviceMask,
    /// The optional features, limits and driver shadelab adapts to, as masked: what every check reads.
    pub features: super::instance::DeviceFeatures,
    /// The Vulkan version the device is used at (1.2: dynamic rendering and synchronization2 are extensions).
    pub api_version: u32,
    pub(crate) commands13: super::core13::Commands13,
    pub(crate) physical: vk::PhysicalDevice,
    pub(crate) device: ash::Device,
    queue: Mutex<vk::Queue>,
    pub(crate) queue_family: u32,
    /// Shared with a UI renderer that allocates through it; every holder is dropped before the context.
    allocator: ManuallyDrop<Arc<Mutex<Allocator>>>,
    debug: Option<ash::ext::debug_utils::Device>,
    pub(crate) pipeline_cache: vk::PipelineCache,
    cache_path: Option<PathBuf>,
    /// Bytes of a saved cache the pipeline cache started from (0: none, or one refused as corrupt or foreign).
    cache_loaded: usize,
    one_shot_pool: Mutex<vk::CommandPool>,
    /// The open submissions and the destructions of resources dropped while they are open.
    lifetimes: Mutex<Lifetimes<Context>>,
    /// The names given to the images alive, for messages.
    image_names: Mutex<HashMap<vk::Image, String>>,
    surface: Option<Surface>,
    /// Dropped by hand, last, so that a context whose device is leaked leaks its instance too.
    instance: ManuallyDrop<Instance>,
}

impl Context {
    /// Opens the selected device with a graphics queue, the allocator and the pipeline cache.
    pub fn new(options: &ContextOptions) -> Result<Arc<Self>> {
        let surface_extensions = match options.window {
            Some(w) => Surface::required_extensions(w.display())?,
            None => &[],
        };
        let mask = match options.mask {
            Some(mask) => mask,
            None => DeviceMask::from_env().map_err(|e| Error::Invalid(e.to_string()))?,
        };
        let api = if mask.vulkan_1_3 { vk::API_VERSION_1_2 } else { vk::API_VERSION_1_3 };
        let instance = Instance::new(options.validation, surface_extensions, api)?;
        let surface = options.window.map(|w| Surface::new(&instance, w)).transpose()?;
        let devices = instance.physical_devices()?;
        if devices.is_empty() {
            return Err(Error::NoDevice);
        }
        let (physical, info) = select(&devices, &options.device)?;
        // SAFETY: physical comes from this instance.
        let properties = unsafe { instance.raw.get_physical_device_properties(physical) };
        let limits = device_limits(&instance, physical, &properties);
        // The version the device is used at: its own, but no more than the instance's.
        let api = properties.api_version.min(instance.api_version);
        if api < vk::API_VERSION_1_2 {
            return Err(Error::Unsupported { device: info.name.clone(), missing: "Vulkan 1.2 or newer".into() });
        }
        // SAFETY: physical comes from this instance.
        let extensions = unsafe { instance.raw.enumerate_device_extension_properties(physical) }
            .ctx("vkEnumerateDeviceExtensionProperties")?;
        let queue_family = graphics_queue_family(&instance, physical, surface.as_ref())?.ok_or_else(|| {
            let missing =
                if surface.is_some() { "a graphics queue that presents to the window" } else { "a graphics queue" };
            Error::Unsupported { device: info.name.clone(), missing: missing.into() }
        })?;
        check_features(&instance, physical, &info, api, &extensions)?;

        let opened = open_device(&instance, physical, &info, api, &mask, surface.is_some(), queue_family, &extensions)?;
        let OpenedDevice { device, queue, offered, pipeline_statistics, geometry_shader } = opened;
        let debug = instance.debug_utils().then(|| ash::ext::debug_utils::Device::new(&instance.raw, &device));
        let commands13 = super::core13::Commands13::new(&instance.raw, &device, api);

        let (allocator, pipeline_cache, cache_loaded, pool) =
            device_objects(&instance, &device, physical, queue_family, options.pipeline_cache.as_deref(), &properties)?;
        let ctx = Self {
            info,
            properties,
            limits,
            pipeline_statistics,
            geometry_shader,
            mask,
            features: offered,
            api_version: api,
            commands13,
            physical,
            device,
            queue: Mutex::new(queue),
            queue_family,
            allocator: ManuallyDrop::new(Arc::new(Mutex::new(allocator))),
            debug,
            pipeline_cache,
            cache_path: options.pipeline_cache.clone(),
            cache_loaded,
            one_shot_pool: Mutex::new(pool),
            lifetimes: Mutex::default(),
            image_names: Mutex::default(),
            surface,
            instance: ManuallyDrop::new(instance),
        };
        ctx.name(ctx.pipeline_cache, "pipeline cache");
        ctx.name(pool, "one-shot command pool");
        ctx.name(queue, "graphics queue");
        log::info!("using {} ({}, {})", ctx.info.name, kind_name(ctx.info.kind), ctx.info.driver);
        Ok(Arc::new(ctx))
    }

    /// The physical device behind this context.
    pub fn physical_device(&self) -> vk::PhysicalDevice {
        self.physical
    }

    /// The sample counts an optimally tiled 2D image of `format` with `usage` may have on this device.
    pub fn sample_counts(&self, format: vk::Format, usage: vk::ImageUsageFlags) -> vk::SampleCountFlags {
        if self.mask.msaa {
            return vk::SampleCountFlags::TYPE_1;
        }
        // SAFETY: the physical device belongs to this instance.
        let properties = unsafe {
            self.instance.raw.get_physical_device_image_format_properties(
                self.physical,
                format,
                vk::ImageType::TYPE_2D,
                vk::ImageTiling::OPTIMAL,
                usage,
                vk::ImageCreateFlags::empty(),
            )
        };
        properties.map_or(vk::SampleCountFlags::TYPE_1, |p| p.sample_counts)
    }

    /// The instance the device was made from.
    pub fn instance(&self) -> &Instance {
        &self.instance
    }

    /// The window surface, when the context was made for a window.
    pub fn surface(&self) -> Option<&Surface> {
        self.surface.as_ref()
    }

    /// The graphics queue family index.
    pub fn queue_family(&self) -> u32 {
        self.queue_family
    }

    /// The raw `ash` device.
    pub fn device(&self) -> &ash::Device {
        &self.device
    }

    /// Waits until the device has finished all its work; a failure (a lost device) is logged, as nothing waits
    /// for that work any more.
    pub fn wait_idle(&self) {
        // SAFETY: the device is valid; waiting has no other effect.
        if let Err(e) = unsafe { self.device.device_wait_idle() } {
            log::warn!("vkDeviceWaitIdle failed: {e}");
        }
    }

    /// Names a handle for validation messages and debuggers.
    pub fn name<H: vk::Handle + Copy>(&self, handle: H, name: &str) {
        if H::TYPE == vk::ObjectType::IMAGE {
            let image = vk::Image::from_raw(handle.as_raw());
            self.image_names.lock().unwrap_or_else(|p| p.into_inner()).insert(image, name.to_owned());
        }
        debug::set_name(self.debug.as_ref(), handle, name);
    }

    /// The name `image` was given ([`Self::name`]), quoted, or its handle.
    pub fn image_name(&self, image: vk::Image) -> String {
        let names = self.image_names.lock().unwrap_or_else(|p| p.into_inner());
        names.get(&image).map_or_else(|| format!("image {image:?}"), |name| format!("\"{name}\""))
    }

    /// `image` is destroyed: its name goes.
    pub(crate) fn forget_image_name(&self, image: vk::Image) {
        self.image_names.lock().unwrap_or_else(|p| p.into_inner()).remove(&image);
    }

    /// The allocator; every allocation goes through it.
    pub(crate) fn allocator(&self) -> MutexGuard<'_, Allocator> {
        self.allocator.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
    }

    /// The allocator itself, for a library that allocates through it (the demo's UI renderer). Whoever holds it
    /// must drop it before this context: the context destroys the device after its allocator.
    pub fn shared_allocator(&self) -> Arc<Mutex<Allocator>> {
        Arc::clone(&self.allocator)
    }

    /// Runs `f` with the queue and the one-shot command pool locked, for a library that submits its own uploads
    /// (the UI renderer's texture copies, which wait for themselves).
    pub fn with_queue_and_pool<R>(&self, f: impl FnOnce(vk::Queue, vk::CommandPool) -> R) -> R {
        let pool = self.one_shot_pool.lock().unwrap_or_else(|p| p.into_inner());
        let queue = self.queue.lock().unwrap_or_else(|p| p.into_inner());
        f(*queue, *pool)
    }

    /// Allocates memory for a resource with `requirements`; the caller binds it and later passes it to `free`.
    pub(crate) fn allocate(
        &self,
        requirements: vk::MemoryRequirements,
        location: gpu_allocator::MemoryLocation,
        linear: bool,
        name: &str,
    ) -> Result<gpu_allocator::vulkan::Allocation> {
        let desc = gpu_allocator::vulkan::AllocationCreateDesc {
            name,
            requirements,
            location,
            linear,
            allocation_scheme: gpu_allocator::vulkan::AllocationScheme::GpuAllocatorManaged,
        };
        Ok(self.allocator().allocate(&desc)?)
    }

    /// Whether the device's memory is the host's (an integrated GPU, a CPU device such as lavapipe), as its
    /// reported type says: there a host-visible buffer is as near the device as any, and a staging copy would
    /// only hold the data twice.
    pub fn unified_memory(&self) -> bool {
        matches!(self.properties.device_type, vk::PhysicalDeviceType::INTEGRATED_GPU | vk::PhysicalDeviceType::CPU)
    }

    /// `vkCmdBeginRendering` (core 1.3, or VK_KHR_dynamic_rendering on a 1.2 device).
    ///
    /// # Safety
    /// As the command's: `cmd` is recording outside a rendering scope and everything `info` names outlives the
    /// submission.
    pub unsafe fn cmd_begin_rendering(&self, cmd: vk::CommandBuffer, info: &vk::RenderingInfo<'_>) {
        // SAFETY: the caller's contract.
        unsafe { self.commands13.begin_rendering(&self.device, cmd, info) }
    }

    /// `vkCmdEndRendering` (core 1.3, or VK_KHR_dynamic_rendering).
    ///
    /// # Safety
    /// `cmd` is recording inside a rendering scope.
    pub unsafe fn cmd_end_rendering(&self, cmd: vk::CommandBuffer) {
        // SAFETY: the caller's contract.
        unsafe { self.commands13.end_rendering(&self.device, cmd) }
    }

    /// `vkCmdPipelineBarrier2` (core 1.3, or VK_KHR_synchronization2).
    ///
    /// # Safety
    /// `cmd` is recording and every resource the barriers name outlives the submission.
    pub unsafe fn cmd_pipeline_barrier2(&self, cmd: vk::CommandBuffer, info: &vk::DependencyInfo<'_>) {
        // SAFETY: the caller's contract.
        unsafe { self.commands13.pipeline_barrier2(&self.device, cmd, info) }
    }

    /// `vkCmdWriteTimestamp2` (core 1.3, or VK_KHR_synchronization2).
    ///
    /// # Safety
    /// `cmd` is recording and query `query` of `pool` was reset and is not yet written.
    pub unsafe fn cmd_write_timestamp2(
        &self,
        cmd: vk::CommandBuffer,
        stage: vk::PipelineStageFlags2,
        pool: vk::QueryPool,
        query: u32,
    ) {
        // SAFETY: the caller's contract.
        unsafe { self.commands13.write_timestamp2(&self.device, cmd, stage, pool, query) }
    }

    /// Returns an allocation to the allocator (an `Allocation` does not free itself).
    pub(crate) fn free(&self, allocation: Option<gpu_allocator::vulkan::Allocation>) {
        if let Some(a) = allocation
            && let Err(e) = self.allocator().free(a)
        {
            log::warn!("freeing GPU memory failed: {e}");
        }
    }

    fn lifetimes(&self) -> MutexGuard<'_, Lifetimes<Context>> {
        self.lifetimes.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
    }

    /// A submission begins recording: resources dropped from now until [`Self::close_submission`] are destroyed
    /// only after it (see [`super::lifetimes`]).
    pub(crate) fn open_submission(&self) -> Serial {
        self.lifetimes().open()
    }

    /// Submission `serial` is done (its fence waited, or it was never submitted): destroys what waited only for
    /// it.
    pub(crate) fn close_submission(&self, serial: Serial) {
        let ready = self.lifetimes().close(serial);
        ready.into_iter().for_each(|destroy| destroy(self));
    }

    /// Destroys a dropped resource with `destroy`: at once when no submission is open, else once every
    /// submission open now is done — the one way every resource type here destroys its handles.
    pub(crate) fn release(&self, destroy: impl FnOnce(&Context) + Send + 'static) {
        let now = self.lifetimes().release(Box::new(destroy));
        if let Some(destroy) = now {
            destroy(self);
        }
    }

    /// How many dropped resources wait for open submissions before they are destroyed.
    pub fn deferred_destructions(&self) -> usize {
        self.lifetimes().waiting()
    }

    /// Validation message counters (`None` when the layer is not active).
    pub fn message_counts(&self) -> Option<Arc<MessageCounts>> {
        self.instance.message_counts()
    }

    /// Whether the validation layer is active.
    pub fn validation(&self) -> bool {
        self.instance.validation
    }

    /// Records commands into a fresh command buffer, submits it and waits for its fence.
    pub fn one_shot(&self, record: impl FnOnce(vk::CommandBuffer)) -> Result<()> {
        let pool = self.one_shot_pool.lock().unwrap_or_else(|p| p.into_inner());
        let alloc = vk::CommandBufferAllocateInfo::default().command_pool(*pool).command_buffer_count(1);
        // SAFETY: the pool is locked, so no other thread records from it.
        let cmd = unsafe { self.device.allocate_command_buffers(&alloc) }.ctx("vkAllocateCommandBuffers")?[0];
        self.name(cmd, "one-shot command buffer");
        let serial = self.open_submission();
        let result = self.submit_wait(cmd, record);
        self.close_submission(serial);
        // SAFETY: the submission has completed (or never started) when submit_wait returns.
        unsafe { self.device.free_command_buffers(*pool, &[cmd]) };
        result
    }

    fn submit_wait(&self, cmd: vk::CommandBuffer, record: impl FnOnce(vk::CommandBuffer)) -> Result<()> {
        let begin = vk::CommandBufferBeginInfo::default().flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT);
        // SAFETY: cmd was just allocated and is not in use.
        unsafe { self.device.begin_command_buffer(cmd, &begin) }.ctx("vkBeginCommandBuffer")?;
        record(cmd);
        // SAFETY: recording started above.
        unsafe { self.device.end_command_buffer(cmd) }.ctx("vkEndCommandBuffer")?;
        // A raw fence of its own (sync::Fence is built on the context, so the context does not use it).
        // SAFETY: the device is valid; the fence is destroyed below, after the wait or a failed submit.
        let fence = unsafe { self.device.create_fence(&vk::FenceCreateInfo::default(), None) }.ctx("vkCreateFence")?;
        self.name(fence, "one-shot fence");
        let result = self.submit(cmd, &[], None, fence).and_then(|()| {
            // SAFETY: the fence belongs to this device and was just submitted.
            unsafe { self.device.wait_for_fences(&[fence], true, u64::MAX) }.ctx("vkWaitForFences")
        });
        // SAFETY: the submission completed (waited above) or never started (the submit failed); on a failed wait
        // the device is lost, and destroying the fence of a lost device is allowed.
        unsafe { self.device.destroy_fence(fence, None) };
        result
    }

    /// Submits one recorded command buffer to the graphics queue — the one submit of the renderer, reached only
    /// through [`super::Recorded`], which keeps the buffer's and the fence's states: waiting on each
    /// `(semaphore, stage)` of `wait`, signalling `signal` (if any) and `fence` when it completes.
    pub(crate) fn submit(
        &self,
        cmd: vk::CommandBuffer,
        wait: &[(vk::Semaphore, vk::PipelineStageFlags)],
        signal: Option<vk::Semaphore>,
        fence: vk::Fence,
    ) -> Result<()> {
        let cmds = [cmd];
        let (waits, stages): (Vec<_>, Vec<_>) = wait.iter().copied().unzip();
        let signals: Vec<_> = signal.into_iter().collect();
        let submit = vk::SubmitInfo::default()
            .command_buffers(&cmds)
            .wait_semaphores(&waits)
            .wait_dst_stage_mask(&stages)
            .signal_semaphores(&signals);
        let queue = self.queue.lock().unwrap_or_else(|p| p.into_inner());
        // SAFETY: the queue is externally synchronised by its mutex; cmd is fully recorded.
        unsafe { self.device.queue_submit(*queue, &[submit], fence) }.ctx("vkQueueSubmit")
    }

    /// Presents through the graphics queue (which this context owns and locks).
    pub(crate) fn present(
        &self,
        loader: &ash::khr::swapchain::Device,
        info: &vk::PresentInfoKHR,
    ) -> Result<bool, vk::Result> {
        let queue = self.queue.lock().unwrap_or_else(|p| p.into_inner());
        // SAFETY: the queue is externally synchronised by its mutex; the info's arrays outlive the call.
        unsafe { loader.queue_present(*queue, info) }
    }

    /// How many bytes of a saved cache file this context's pipeline cache started from: the file's size when it
    /// matched this device, 0 without one or when it was refused (corrupt, truncated, from another device).
    pub fn pipeline_cache_loaded(&self) -> usize {
        self.cache_loaded
    }

    /// Writes the pipeline cache to its file (if it has one); failures are warnings.
    pub fn save_pipeline_cache(&self) {
        if let Some(path) = &self.cache_path {
            pipeline_cache::save(&self.device, self.pipeline_cache, path);
        }
    }
}

impl Drop for Context {
    fn drop(&mut self) {
        // SAFETY: every object made from this device holds an Arc to this context, so all are gone; waiting idle
        // makes sure no submission still runs before the allocator and device are destroyed.
        unsafe {
            let _ = self.device.device_wait_idle();
            // Idle: what waited for submissions can go (each holds no Arc to this context, so none is lost).
            let waiting = self.lifetimes().drain();
            waiting.into_iter().for_each(|destroy| destroy(self));
            self.save_pipeline_cache();
            self.device.destroy_pipeline_cache(self.pipeline_cache, None);
            self.device.destroy_command_pool(*self.one_shot_pool.get_mut().unwrap_or_else(|p| p.into_inner()), None);
            if Arc::strong_count(&self.allocator) > 1 {
                // Someone still holds the allocator (`shared_allocator`) and may free through it: destroying the
                // device would make that use-after-free. Leaking the device, its surface and its instance (never
                // destroyed under a live device) is the sound choice.
                log::error!("a holder of the shared allocator outlived the Vulkan context: the device is leaked");
                std::mem::forget(self.surface.take());
                return;
            }
            ManuallyDrop::drop(&mut self.allocator);
            self.device.destroy_device(None);
        }
        self.surface = None;
        // SAFETY: the device made from it is destroyed above and the instance is not used again.
        unsafe { ManuallyDrop::drop(&mut self.instance) };
    }
}
