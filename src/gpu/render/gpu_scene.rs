//! A scene uploaded to the GPU: one vertex and index buffer per mesh, the frame uniforms and object blocks of
//! each frame slot, and the descriptor sets that bind them.

use std::collections::HashMap;
use std::sync::Arc;

use ash::vk;
use gpu_allocator::MemoryLocation;

use super::SrgbTable;
use super::gpu::{FrameUniforms, GpuObject};
use super::texture;
use crate::gpu::vk::{
    Buffer, Context, DescriptorPool, DescriptorSetLayout, DeviceLimits, Error, Image, Result, Sampler,
};
use crate::model::scene::{Mesh, Scene, Texture, Vertex};

/// The textures of set 1 (scene.glsl): the diffuse texture, the ambient map, the emission map, the normal map.
pub const TEXTURE_BINDINGS: u32 = 5;

/// One mesh's buffers. Its fields are private: a draw reads `index_count` indices from `indices`, so they are
/// set together, at upload, and never apart.
pub struct GpuMesh {
    /// Vertex buffer (binding 0).
    vertices: Buffer,
    /// 32-bit index buffer.
    indices: Buffer,
    /// Number of indices.
    index_count: u32,
    /// Set 2: the two buffers as storage buffers, for flat's vertex stage without a geometry stage (null for a
    /// mesh beyond the device's storage-buffer range, which only a device with geometry shaders draws).
    mesh_set: vk::DescriptorSet,
}

impl GpuMesh {
    /// The vertex buffer (binding 0).
    pub fn vertices(&self) -> &Buffer {
        &self.vertices
    }

    /// The 32-bit index buffer, holding [`Self::index_count`] indices.
    pub fn indices(&self) -> &Buffer {
        &self.indices
    }

    /// How many indices the index buffer holds (three a triangle).
    pub fn index_count(&self) -> u32 {
        self.index_count
    }

    /// Set 2, the two buffers as storage buffers for flat's vertex stage without a geometry stage; `None` for
    /// a mesh beyond the device's storage-buffer range (only a device with geometry shaders draws it flat).
    pub fn mesh_set(&self) -> Option<vk::DescriptorSet> {
        (self.mesh_set != vk::DescriptorSet::null()).then_some(self.mesh_set)
    }
}

/// The uploaded scene. Meshes shared between objects are uploaded once. Its fields are private: the draws index
/// them by object, so the object count, the mesh of each object and the object blocks' stride agree by
/// construction ([`Self::new`]) and are read through methods that check the object.
pub struct GpuScene {
    /// Meshes, indexed by `mesh_of`.
    meshes: Vec<GpuMesh>,
    /// For each object, its mesh in `meshes`.
    mesh_of: Vec<usize>,
    /// For each object, its texture's set 1 (the white texture's when it has none).
    texture_set_of: Vec<vk::DescriptorSet>,
    frames: Vec<Buffer>,
    objects: Vec<Buffer>,
    /// The object blocks of one frame, kept between frames so that writing them allocates nothing.
    object_bytes: Vec<u8>,
    /// Bytes between consecutive objects' blocks: object `i` is bound at dynamic offset `i * object_stride`.
    object_stride: u64,
    _textures: Vec<Image>,
    _srgb_table: Buffer,
    _sampler: Sampler,
    _pool: DescriptorPool,
    /// Set 0 of the forward pass, one per frame slot.
    sets: Vec<vk::DescriptorSet>,
}

impl GpuScene {
    /// Set 0 (frame and object uniforms, the sRGB table) of frame slot `frame`, valid while `self` lives.
    pub fn scene_set(&self, frame: usize) -> vk::DescriptorSet {
        self.sets[frame]
    }

    /// Set 1 (its texture) of object `object`, valid while `self` lives.
    pub fn texture_set(&self, object: usize) -> vk::DescriptorSet {
        self.texture_set_of[object]
    }

    /// How many objects the scene uploaded had (the draws of another scene's objects are refused).
    pub fn object_count(&self) -> usize {
        self.mesh_of.len()
    }

    /// The mesh object `object` draws.
    ///
    /// # Panics
    /// When there is no such object.
    pub fn mesh(&self, object: usize) -> &GpuMesh {
        &self.meshes[self.mesh_of[object]]
    }

    /// The dynamic offset of object `object`'s block in set 0.
    ///
    /// # Panics
    /// When there is no such object.
    pub fn object_offset(&self, object: usize) -> u32 {
        assert!(object < self.object_count(), "object {object} of a scene of {}", self.object_count());
        u32::try_from(object as u64 * self.object_stride).expect("the object blocks fit one uniform buffer")
    }

    /// Uploads `scene` (validated first) with `frames_in_flight` uniform slots and writes the descriptor sets of
    /// `layouts` (scene, texture, mesh).
    pub fn new(
        ctx: &Arc<Context>,
        layouts: [&DescriptorSetLayout; 3],
        scene: &Scene,
        frames_in_flight: usize,
    ) -> Result<Self> {
        scene.validate().map_err(Error::Invalid)?;
        let (mut meshes, mesh_of) = upload_meshes(ctx, scene)?;
        let (frames, objects, object_stride) = uniform_buffers(ctx, scene, frames_in_flight)?;
        let SceneTextures { images: textures, combinations, texture_of } = upload_textures(ctx, scene)?;
        let sampler = Sampler::trilinear_repeat(ctx, "diffuse sampler")?;
        let srgb_table = SrgbTable::upload(ctx, "sRGB encoding table")?;
        let pool = descriptor_pool(ctx, frames.len(), combinations.len(), meshes.len())?;
        write_mesh_sets(ctx, &pool, layouts[2], &mut meshes)?;
        let texture_sets = combinations
            .iter()
            .map(|images| write_texture_set(ctx, &pool, layouts[1], &sampler, images.map(|i| &textures[i])))
            .collect::<Result<Vec<_>>>()?;
        let texture_set_of = texture_of.iter().map(|&i| texture_sets[i]).collect();
        let sets = frames
            .iter()
            .zip(&objects)
            .enumerate()
            .map(|(i, (frame, objects))| write_scene_set(ctx, &pool, layouts[0], [frame, objects, &srgb_table], i))
            .collect::<Result<Vec<_>>>()?;
        Ok(Self {
            meshes,
            mesh_of,
            texture_set_of,
            frames,
            objects,
            object_bytes: Vec::new(),
            object_stride,
            _textures: textures,
            _srgb_table: srgb_table,
            _sampler: sampler,
            _pool: pool,
            sets,
        })
    }

    /// Writes the frame uniforms and object blocks of slot `frame` for `scene` (the scene uploaded, or the same
    /// objects with other transforms, materials or lights) seen at `aspect` (width / height).
    ///
    /// # Safety
    /// No pending submission may read slot `frame`'s uniforms: wait for the last one recorded with that slot.
    pub unsafe fn write_frame(&mut self, frame: usize, scene: &Scene, aspect: f32) -> Result<()> {
        if scene.objects.len() != self.mesh_of.len() {
            return Err(Error::Invalid(format!(
                "the scene has {} objects but {} were uploaded — upload it again",
                scene.objects.len(),
                self.mesh_of.len()
            )));
        }
        // SAFETY: the caller waited for the slot's submissions (this function's contract).
        unsafe { self.frames[frame].write(0, bytemuck::bytes_of(&FrameUniforms::new(scene, aspect))) }?;
        let stride = self.object_stride as usize;
        self.object_bytes.resize(stride * scene.objects.len(), 0);
        for (object, slot) in scene.objects.iter().zip(self.object_bytes.chunks_exact_mut(stride)) {
            slot[..size_of::<GpuObject>()].copy_from_slice(bytemuck::bytes_of(&GpuObject::new(object, scene)));
        }
        // SAFETY: as above.
        unsafe { self.objects[frame].write(0, &self.object_bytes) }
    }
}

/// Checks a mesh against the device's limits; the message names the object and the limit.
pub fn check_mesh_fits(limits: &DeviceLimits, vertices: usize, indices: usize, name: &str) -> Result<(), String> {
    let vertex_bytes = vertices as u64 * size_of::<Vertex>() as u64;
    let index_bytes = indices as u64 * 4;
    if vertex_bytes.max(index_bytes) > limits.max_allocation {
        return Err(format!(
            "object {name:?}: its mesh needs {} MiB, more than the device's largest allocation ({} MiB) — use a \
             lower tessellation or a smaller mesh",
            vertex_bytes.max(index_bytes) >> 20,
            limits.max_allocation >> 20
        ));
    }
    if vertices > 0 && (vertices - 1) as u64 > u64::from(limits.max_index_value) {
        return Err(format!(
            "object {name:?}: {vertices} vertices exceed the device's largest index value {} — split the mesh",
            limits.max_index_value
        ));
    }
    if u32::try_from(indices).is_err() {
        return Err(format!("object {name:?}: {indices} indices do not fit one 32-bit draw — split the mesh"));
    }
    Ok(())
}

/// Each object's mesh uploaded, a mesh shared between objects once: the meshes, and for each object its mesh.
fn upload_meshes(ctx: &Arc<Context>, scene: &Scene) -> Result<(Vec<GpuMesh>, Vec<usize>)> {
    let mut meshes: Vec<GpuMesh> = Vec::new();
    let mut mesh_of = Vec::new();
    let mut seen: HashMap<*const Mesh, usize> = HashMap::new();
    for object in &scene.objects {
        let key = Arc::as_ptr(&object.mesh);
        let index = match seen.get(&key) {
            Some(&i) => i,
            None => {
                meshes.push(upload_mesh(ctx, &object.mesh, &object.name)?);
                seen.insert(key, meshes.len() - 1);
                meshes.len() - 1
            }
        };
        mesh_of.push(index);
    }
    Ok((meshes, mesh_of))
}

/// Per frame slot, the frame uniforms and the object blocks; and the stride between objects' blocks.
fn uniform_buffers(
    ctx: &Arc<Context>,
    scene: &Scene,
    frames_in_flight: usize,
) -> Result<(Vec<Buffer>, Vec<Buffer>, u64)> {
    let uniform = |size: u64, name: String| {
        Buffer::new(ctx, size, vk::BufferUsageFlags::UNIFORM_BUFFER, MemoryLocation::CpuToGpu, &name)
    };
    // One uniform buffer per frame in flight, so the CPU never writes one the GPU may still read.
    let slots = frames_in_flight.max(1);
    let frames = (0..slots)
        .map(|i| uniform(size_of::<FrameUniforms>() as u64, format!("frame uniforms {i}")))
        .collect::<Result<Vec<_>>>()?;
    // One uniform block per object at a dynamic offset: the shaders read it with scalar loads, where a
    // storage buffer indexed per draw cost lavapipe a gather per pixel (a quarter of a per-pixel frame).
    // The blocks hold products of material and light colours, so they are written with each frame's uniforms,
    // one buffer per frame slot.
    let alignment = ctx.properties.limits.min_uniform_buffer_offset_alignment.max(1);
    let stride = (size_of::<GpuObject>() as u64).div_ceil(alignment) * alignment;
    let objects = (0..slots)
        .map(|i| uniform(stride * scene.objects.len().max(1) as u64, format!("objects {i}")))
        .collect::<Result<Vec<_>>>()?;
    Ok((frames, objects, stride))
}

/// The scene's textures as uploaded and which each object's set 1 binds.
struct SceneTextures {
    /// Each texture once; index 0 is the 1x1 white stand-in for a texture an object lacks.
    images: Vec<Image>,
    /// The distinct sets of textures (one per binding of set 1) objects bind.
    combinations: Vec<[usize; TEXTURE_BINDINGS as usize]>,
    /// For each object, its combination.
    texture_of: Vec<usize>,
}

/// Uploads each object's diffuse texture and term maps, a texture shared between objects once. Each object's
/// set 1 holds its diffuse texture and maps (the white one where it has none); objects with the same ones share
/// a set. A cut-out's diffuse texture has its own mip chain (its alpha keeps the coverage at the cutoff).
fn upload_textures(ctx: &Arc<Context>, scene: &Scene) -> Result<SceneTextures> {
    let white = Texture {
        name: "white".into(),
        width: 1,
        height: 1,
        pixels: vec![255; 4],
        encoding: crate::model::scene::TexelEncoding::Srgb8,
    };
    let mut images = vec![texture::upload(ctx, &white, None)?];
    let mut seen: HashMap<(*const Texture, Option<u32>), usize> = HashMap::new();
    let mut upload = |t: Option<&Arc<Texture>>, cutoff: Option<f32>, images: &mut Vec<Image>| -> Result<usize> {
        let Some(t) = t else { return Ok(0) };
        let key = (Arc::as_ptr(t), cutoff.map(f32::to_bits));
        if let Some(&i) = seen.get(&key) {
            return Ok(i);
        }
        images.push(texture::upload(ctx, t, cutoff)?);
        seen.insert(key, images.len() - 1);
        Ok(images.len() - 1)
    };
    let mut combinations: Vec<[usize; TEXTURE_BINDINGS as usize]> = Vec::new();
    let mut texture_of = Vec::with_capacity(scene.objects.len());
    for object in &scene.objects {
        let [ambient, emission, normal, metal_rough] = object.maps.each();
        let cutoff = object.material.is_cutout().then_some(object.material.alpha_cutoff);
        let bound = [
            upload(object.texture.as_ref(), cutoff, &mut images)?,
            upload(ambient, None, &mut images)?,
            upload(emission, None, &mut images)?,
            upload(normal, None, &mut images)?,
            upload(metal_rough, None, &mut images)?,
        ];
        texture_of.push(combinations.iter().position(|c| *c == bound).unwrap_or_else(|| {
            combinations.push(bound);
            combinations.len() - 1
        }));
    }
    Ok(SceneTextures { images, combinations, texture_of })
}

/// A pool for the sets of `frames` frame slots (set 0), `combinations` texture sets (set 1) and `meshes` mesh
/// sets (set 2).
fn descriptor_pool(ctx: &Arc<Context>, frames: usize, combinations: usize, meshes: usize) -> Result<DescriptorPool> {
    let size = |ty, descriptor_count: usize| vk::DescriptorPoolSize { ty, descriptor_count: descriptor_count as u32 };
    let sizes = [
        size(vk::DescriptorType::UNIFORM_BUFFER, 2 * frames),
        size(vk::DescriptorType::UNIFORM_BUFFER_DYNAMIC, frames),
        size(vk::DescriptorType::COMBINED_IMAGE_SAMPLER, TEXTURE_BINDINGS as usize * combinations),
        size(vk::DescriptorType::STORAGE_BUFFER, 2 * meshes),
    ];
    DescriptorPool::new(ctx, (frames + combinations + meshes) as u32, &sizes, "scene descriptor pool")
}

/// Gives each mesh its set 2: flat's vertex stage without a geometry stage reads both buffers as storage
/// buffers, within the device's range; where the geometry stage exists a mesh beyond it is drawn that way
/// (and has no set), elsewhere it is an error.
fn write_mesh_sets(
    ctx: &Arc<Context>,
    pool: &DescriptorPool,
    layout: &DescriptorSetLayout,
    meshes: &mut [GpuMesh],
) -> Result<()> {
    for (i, mesh) in meshes.iter_mut().enumerate() {
        let bytes = mesh.vertices.size().max(mesh.indices.size());
        if bytes > u64::from(ctx.limits.max_storage_range) {
            if !ctx.geometry_shader {
                return Err(Error::Invalid(format!(
                    "a mesh of {} MiB is more than the device's largest storage-buffer range ({} MiB), through \
                     which flat interpolation reads it on a device without geometry shaders — use a lower \
                     tessellation or a smaller mesh",
                    bytes >> 20,
                    ctx.limits.max_storage_range >> 20
                )));
            }
            continue;
        }
        mesh.mesh_set = pool.allocate(layout, &format!("mesh set {i}"))?;
        let infos = [&mesh.vertices, &mesh.indices]
            .map(|b| [vk::DescriptorBufferInfo { buffer: b.raw(), offset: 0, range: vk::WHOLE_SIZE }]);
        let writes = [0, 1].map(|binding| {
            vk::WriteDescriptorSet::default()
                .dst_set(mesh.mesh_set)
                .dst_binding(binding)
                .descriptor_type(vk::DescriptorType::STORAGE_BUFFER)
                .buffer_info(&infos[binding as usize])
        });
        // SAFETY: the set and buffers are alive and the set is not in use yet.
        unsafe { ctx.device().update_descriptor_sets(&writes, &[]) };
    }
    Ok(())
}

/// A set 1 binding `images` (one per binding), sampled by `sampler`.
fn write_texture_set(
    ctx: &Arc<Context>,
    pool: &DescriptorPool,
    layout: &DescriptorSetLayout,
    sampler: &Sampler,
    images: [&Image; TEXTURE_BINDINGS as usize],
) -> Result<vk::DescriptorSet> {
    let set = pool.allocate(layout, "texture set")?;
    let infos = images.map(|image| {
        [vk::DescriptorImageInfo {
            sampler: sampler.raw(),
            image_view: image.view(),
            image_layout: vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
        }]
    });
    let writes: Vec<_> = infos
        .iter()
        .enumerate()
        .map(|(binding, info)| {
            vk::WriteDescriptorSet::default()
                .dst_set(set)
                .dst_binding(binding as u32)
                .descriptor_type(vk::DescriptorType::COMBINED_IMAGE_SAMPLER)
                .image_info(info)
        })
        .collect();
    // SAFETY: the set, views and sampler are alive and the set is not in use yet.
    unsafe { ctx.device().update_descriptor_sets(&writes, &[]) };
    Ok(set)
}

/// Frame slot `slot`'s set 0: its frame uniforms, its object blocks (one object's block at a dynamic offset)
/// and the sRGB table, the buffers of `[frame, objects, table]`.
fn write_scene_set(
    ctx: &Arc<Context>,
    pool: &DescriptorPool,
    layout: &DescriptorSetLayout,
    [frame, objects, table]: [&Buffer; 3],
    slot: usize,
) -> Result<vk::DescriptorSet> {
    let set = pool.allocate(layout, &format!("scene set {slot}"))?;
    let whole = |b: &Buffer| [vk::DescriptorBufferInfo { buffer: b.raw(), offset: 0, range: vk::WHOLE_SIZE }];
    let (frame_info, table_info) = (whole(frame), whole(table));
    let object_info =
        [vk::DescriptorBufferInfo { buffer: objects.raw(), offset: 0, range: size_of::<GpuObject>() as u64 }];
    let write = |binding, ty, info| {
        vk::WriteDescriptorSet::default().dst_set(set).dst_binding(binding).descriptor_type(ty).buffer_info(info)
    };
    let writes = [
        write(0, vk::DescriptorType::UNIFORM_BUFFER, &frame_info),
        write(1, vk::DescriptorType::UNIFORM_BUFFER_DYNAMIC, &object_info),
        write(2, vk::DescriptorType::UNIFORM_BUFFER, &table_info),
    ];
    // SAFETY: the set and buffers are alive and the set is not in use by any command buffer yet.
    unsafe { ctx.device().update_descriptor_sets(&writes, &[]) };
    Ok(set)
}

fn upload_mesh(ctx: &Arc<Context>, mesh: &Mesh, name: &str) -> Result<GpuMesh> {
    check_mesh_fits(&ctx.limits, mesh.vertices.len(), mesh.indices.len(), name).map_err(Error::Invalid)?;
    let index_count = mesh.indices.len() as u32;
    Ok(GpuMesh {
        vertices: Buffer::device_local(
            ctx,
            bytemuck::cast_slice(&mesh.vertices),
            vk::BufferUsageFlags::VERTEX_BUFFER | vk::BufferUsageFlags::STORAGE_BUFFER,
            &format!("{name} vertices"),
        )?,
        indices: Buffer::device_local(
            ctx,
            bytemuck::cast_slice(&mesh.indices),
            vk::BufferUsageFlags::INDEX_BUFFER | vk::BufferUsageFlags::STORAGE_BUFFER,
            &format!("{name} indices"),
        )?,
        index_count,
        mesh_set: vk::DescriptorSet::null(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn meshes_beyond_the_device_limits_are_named_errors() {
        let limits = DeviceLimits {
            max_allocation: 1 << 20,
            max_index_value: 999,
            max_storage_range: 1 << 16,
            max_image_side: 4096,
            device_heap: 1 << 30,
        };
        assert_eq!(check_mesh_fits(&limits, 1000, 3000, "ok"), Ok(()));
        let err = check_mesh_fits(&limits, 30_000, 3, "big").unwrap_err();
        assert!(err.contains("\"big\"") && err.contains("largest allocation (1 MiB)"), "{err}");
        let err = check_mesh_fits(&limits, 1001, 3, "wide").unwrap_err();
        assert!(err.contains("1001 vertices exceed the device's largest index value 999"), "{err}");
    }
}
