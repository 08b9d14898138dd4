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

/// One mesh's buffers.
pub struct GpuMesh {
    /// Vertex buffer (binding 0).
    pub vertices: Buffer,
    /// 32-bit index buffer.
    pub indices: Buffer,
    /// Number of indices.
    pub index_count: u32,
    /// Set 2: the two buffers as storage buffers, for flat's vertex stage without a geometry stage (null for a
    /// mesh beyond the device's storage-buffer range, which only a device with geometry shaders draws).
    pub mesh_set: vk::DescriptorSet,
}

/// The uploaded scene. Meshes shared between objects are uploaded once.
pub struct GpuScene {
    /// Meshes, indexed by `mesh_of`.
    pub meshes: Vec<GpuMesh>,
    /// For each object, its mesh in `meshes`.
    pub mesh_of: Vec<usize>,
    /// For each object, its texture's set 1 (the white texture's when it has none).
    texture_set_of: Vec<vk::DescriptorSet>,
    frames: Vec<Buffer>,
    objects: Vec<Buffer>,
    /// The object blocks of one frame, kept between frames so that writing them allocates nothing.
    object_bytes: Vec<u8>,
    /// Bytes between consecutive objects' blocks: object `i` is bound at dynamic offset `i * object_stride`.
    pub object_stride: u64,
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

    /// Uploads `scene` (validated first) with `frames_in_flight` uniform slots and writes the descriptor sets of
    /// `layouts` (scene, texture, mesh).
    pub fn new(
        ctx: &Arc<Context>,
        layouts: [&DescriptorSetLayout; 3],
        scene: &Scene,
        frames_in_flight: usize,
    ) -> Result<Self> {
        scene.validate().map_err(Error::Invalid)?;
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
        // One uniform buffer per frame in flight, so the CPU never writes one the GPU may still read.
        let frames = (0..frames_in_flight.max(1))
            .map(|i| {
                Buffer::new(
                    ctx,
                    size_of::<FrameUniforms>() as u64,
                    vk::BufferUsageFlags::UNIFORM_BUFFER,
                    MemoryLocation::CpuToGpu,
                    &format!("frame uniforms {i}"),
                )
            })
            .collect::<Result<Vec<_>>>()?;
        // One uniform block per object at a dynamic offset: the shaders read it with scalar loads, where a
        // storage buffer indexed per draw cost lavapipe a gather per pixel (a quarter of a per-pixel frame).
        // The blocks hold products of material and light colours, so they are written with each frame's uniforms,
        // one buffer per frame slot.
        let alignment = ctx.properties.limits.min_uniform_buffer_offset_alignment.max(1);
        let object_stride = (size_of::<GpuObject>() as u64).div_ceil(alignment) * alignment;
        let objects = (0..frames.len())
            .map(|i| {
                Buffer::new(
                    ctx,
                    object_stride * scene.objects.len().max(1) as u64,
                    vk::BufferUsageFlags::UNIFORM_BUFFER,
                    MemoryLocation::CpuToGpu,
                    &format!("objects {i}"),
                )
            })
            .collect::<Result<Vec<_>>>()?;
        // Textures shared between objects are uploaded once; index 0 is the 1x1 white stand-in.
        let mut textures = vec![texture::upload(
            ctx,
            &Texture {
                name: "white".into(),
                width: 1,
                height: 1,
                pixels: vec![255; 4],
                encoding: crate::model::scene::TexelEncoding::Srgb8,
            },
            None,
        )?];
        // Each object's set 1 holds its diffuse texture and term maps (the white one where it has none); objects
        // with the same three share a set. A cut-out's diffuse texture has its own mip chain (its alpha keeps the
        // coverage at the cutoff).
        let mut seen_textures: HashMap<(*const Texture, Option<u32>), usize> = HashMap::new();
        let mut upload = |t: Option<&Arc<Texture>>, cutoff: Option<f32>, textures: &mut Vec<Image>| -> Result<usize> {
            let Some(t) = t else { return Ok(0) };
            let key = (Arc::as_ptr(t), cutoff.map(f32::to_bits));
            if let Some(&i) = seen_textures.get(&key) {
                return Ok(i);
            }
            textures.push(texture::upload(ctx, t, cutoff)?);
            seen_textures.insert(key, textures.len() - 1);
            Ok(textures.len() - 1)
        };
        let mut combinations: Vec<[usize; TEXTURE_BINDINGS as usize]> = Vec::new();
        let mut texture_of = Vec::with_capacity(scene.objects.len());
        for object in &scene.objects {
            let [ambient, emission, normal, metal_rough] = object.maps.each();
            let cutoff = object.material.is_cutout().then_some(object.material.alpha_cutoff);
            let images = [
                upload(object.texture.as_ref(), cutoff, &mut textures)?,
                upload(ambient, None, &mut textures)?,
                upload(emission, None, &mut textures)?,
                upload(normal, None, &mut textures)?,
                upload(metal_rough, None, &mut textures)?,
            ];
            texture_of.push(combinations.iter().position(|c| *c == images).unwrap_or_else(|| {
                combinations.push(images);
                combinations.len() - 1
            }));
        }
        let sampler = Sampler::trilinear_repeat(ctx, "diffuse sampler")?;
        let srgb_table = SrgbTable::upload(ctx, "sRGB encoding table")?;
        let sizes = [
            vk::DescriptorPoolSize {
                ty: vk::DescriptorType::UNIFORM_BUFFER,
                descriptor_count: 2 * frames.len() as u32,
            },
            vk::DescriptorPoolSize {
                ty: vk::DescriptorType::UNIFORM_BUFFER_DYNAMIC,
                descriptor_count: frames.len() as u32,
            },
            vk::DescriptorPoolSize {
                ty: vk::DescriptorType::COMBINED_IMAGE_SAMPLER,
                descriptor_count: TEXTURE_BINDINGS * combinations.len() as u32,
            },
            vk::DescriptorPoolSize {
                ty: vk::DescriptorType::STORAGE_BUFFER,
                descriptor_count: 2 * meshes.len() as u32,
            },
        ];
        let set_count = frames.len() + combinations.len() + meshes.len();
        let pool = DescriptorPool::new(ctx, set_count as u32, &sizes, "scene descriptor pool")?;
        for (i, mesh) in meshes.iter_mut().enumerate() {
            // Flat's vertex stage without a geometry stage reads both buffers as storage buffers, within the
            // device's range; where the geometry stage exists a mesh beyond it is drawn that way.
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
            mesh.mesh_set = pool.allocate(layouts[2], &format!("mesh set {i}"))?;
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
        let mut texture_sets = Vec::with_capacity(combinations.len());
        for images in &combinations {
            let texture_set = pool.allocate(layouts[1], "texture set")?;
            let infos = images.map(|i| {
                [vk::DescriptorImageInfo {
                    sampler: sampler.raw(),
                    image_view: textures[i].view(),
                    image_layout: vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
                }]
            });
            let writes: Vec<_> = infos
                .iter()
                .enumerate()
                .map(|(binding, info)| {
                    vk::WriteDescriptorSet::default()
                        .dst_set(texture_set)
                        .dst_binding(binding as u32)
                        .descriptor_type(vk::DescriptorType::COMBINED_IMAGE_SAMPLER)
                        .image_info(info)
                })
                .collect();
            // SAFETY: the set, views and sampler are alive and the set is not in use yet.
            unsafe { ctx.device().update_descriptor_sets(&writes, &[]) };
            texture_sets.push(texture_set);
        }
        let texture_set_of = texture_of.iter().map(|&i| texture_sets[i]).collect();
        let mut sets = Vec::with_capacity(frames.len());
        for (i, (frame, objects)) in frames.iter().zip(&objects).enumerate() {
            let set = pool.allocate(layouts[0], &format!("scene set {i}"))?;
            let frame_info = [vk::DescriptorBufferInfo { buffer: frame.raw(), offset: 0, range: vk::WHOLE_SIZE }];
            let object_info =
                [vk::DescriptorBufferInfo { buffer: objects.raw(), offset: 0, range: size_of::<GpuObject>() as u64 }];
            let table_info = [vk::DescriptorBufferInfo { buffer: srgb_table.raw(), offset: 0, range: vk::WHOLE_SIZE }];
            let writes = [
                vk::WriteDescriptorSet::default()
                    .dst_set(set)
                    .dst_binding(0)
                    .descriptor_type(vk::DescriptorType::UNIFORM_BUFFER)
                    .buffer_info(&frame_info),
                vk::WriteDescriptorSet::default()
                    .dst_set(set)
                    .dst_binding(1)
                    .descriptor_type(vk::DescriptorType::UNIFORM_BUFFER_DYNAMIC)
                    .buffer_info(&object_info),
                vk::WriteDescriptorSet::default()
                    .dst_set(set)
                    .dst_binding(2)
                    .descriptor_type(vk::DescriptorType::UNIFORM_BUFFER)
                    .buffer_info(&table_info),
            ];
            // SAFETY: the set and buffers are alive and the set is not in use by any command buffer yet.
            unsafe { ctx.device().update_descriptor_sets(&writes, &[]) };
            sets.push(set);
        }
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
