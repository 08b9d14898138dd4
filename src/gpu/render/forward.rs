//! The forward pass: colour + depth with dynamic rendering, one pipeline per [`PipelineKey`] (pipeline_key.rs)
//! built lazily from the specialization constants, drawing every object of a [`GpuScene`]. For the benchmark the
//! same source can also be built as one uber pipeline, as separate modules per variant, or as the constant-colour
//! floor ([`Build`]).

use std::collections::HashMap;
use std::sync::Arc;
use std::time::{Duration, Instant};

use ash::vk;

use super::gpu::PushConstants;
use super::gpu_scene::{GpuScene, TEXTURE_BINDINGS};
use super::pipeline_key::{DrawSettings, FlatPath, PipelineKey};
use super::scope::Scope;
use crate::gpu::vk::{
    Blend, Context, DescriptorSetLayout, GraphicsPipelineDesc, Pipeline, PipelineLayout, Result, ShaderModule, Stage,
    spirv,
};
use crate::model::scene::{Scene, Vertex};
use crate::model::shading::{
    Build, Interpolation, Output, Reflection, SpecConstants, Store, Terms, Variant, VariantOverride, Varyings,
};

/// The depth format of every forward-pass target.
pub const DEPTH_FORMAT: vk::Format = vk::Format::D32_SFLOAT;

/// Shaders, layouts and the lazily filled pipeline table of the forward pass.
pub struct ForwardPass {
    ctx: Arc<Context>,
    pipelines: HashMap<PipelineKey, Pipeline>,
    creation_time: Duration,
    layout: PipelineLayout,
    set_layout: DescriptorSetLayout,
    texture_layout: DescriptorSetLayout,
    mesh_layout: DescriptorSetLayout,
    modules: HashMap<String, ShaderModule>,
    flat_path: FlatPath,
    /// The stages the layouts and push constants name: the geometry stage only where the device has it.
    stages: vk::ShaderStageFlags,
}

impl ForwardPass {
    /// Loads the shaders and creates the layouts; no pipeline is built yet.
    pub fn new(ctx: &Arc<Context>) -> Result<Self> {
        let mut all = vk::ShaderStageFlags::VERTEX | vk::ShaderStageFlags::FRAGMENT;
        if ctx.geometry_shader {
            all |= vk::ShaderStageFlags::GEOMETRY;
        }
        let bindings = [
            vk::DescriptorSetLayoutBinding::default()
                .binding(0)
                .descriptor_type(vk::DescriptorType::UNIFORM_BUFFER)
                .descriptor_count(1)
                .stage_flags(all),
            vk::DescriptorSetLayoutBinding::default()
                .binding(1)
                .descriptor_type(vk::DescriptorType::UNIFORM_BUFFER_DYNAMIC)
                .descriptor_count(1)
                .stage_flags(all),
            // The exact sRGB encoding's table (SrgbTable), for the last step into 8-bit targets.
            vk::DescriptorSetLayoutBinding::default()
                .binding(2)
                .descriptor_type(vk::DescriptorType::UNIFORM_BUFFER)
                .descriptor_count(1)
                .stage_flags(vk::ShaderStageFlags::FRAGMENT),
        ];
        let set_layout = DescriptorSetLayout::new(ctx, &bindings, "forward set layout")?;
        // Set 1: the diffuse texture and the term maps (TEXTURE_BINDINGS).
        let texture_binding = std::array::from_fn::<_, { TEXTURE_BINDINGS as usize }, _>(|i| {
            vk::DescriptorSetLayoutBinding::default()
                .binding(i as u32)
                .descriptor_type(vk::DescriptorType::COMBINED_IMAGE_SAMPLER)
                .descriptor_count(1)
                .stage_flags(vk::ShaderStageFlags::FRAGMENT)
        });
        let texture_layout = DescriptorSetLayout::new(ctx, &texture_binding, "texture set layout")?;
        // Set 2: the mesh's vertices and indices, which flat's vertex stage reads without a geometry stage.
        let mesh_binding = [0, 1].map(|binding| {
            vk::DescriptorSetLayoutBinding::default()
                .binding(binding)
                .descriptor_type(vk::DescriptorType::STORAGE_BUFFER)
                .descriptor_count(1)
                .stage_flags(vk::ShaderStageFlags::VERTEX)
        });
        let mesh_layout = DescriptorSetLayout::new(ctx, &mesh_binding, "mesh set layout")?;
        let push = [vk::PushConstantRange { stage_flags: all, offset: 0, size: size_of::<PushConstants>() as u32 }];
        let layout =
            PipelineLayout::new(ctx, &[&set_layout, &texture_layout, &mesh_layout], &push, "forward pipeline layout")?;
        Ok(Self {
            ctx: ctx.clone(),
            pipelines: HashMap::new(),
            creation_time: Duration::ZERO,
            modules: HashMap::new(),
            layout,
            set_layout,
            texture_layout,
            mesh_layout,
            flat_path: FlatPath::for_device(ctx),
            stages: all,
        })
    }

    /// The descriptor-set layouts a [`GpuScene`] must be created with: scene (set 0), texture (set 1) and mesh
    /// (set 2).
    pub fn set_layouts(&self) -> [&DescriptorSetLayout; 3] {
        [&self.set_layout, &self.texture_layout, &self.mesh_layout]
    }

    /// The path flat interpolation takes ([`FlatPath::for_device`] unless set).
    pub fn flat_path(&self) -> FlatPath {
        self.flat_path
    }

    /// Makes flat interpolation take `path` (to test and time both where both exist); the geometry stage is
    /// refused on a device without geometry shaders.
    pub fn set_flat_path(&mut self, path: FlatPath) -> Result<()> {
        if path == FlatPath::Geometry && !self.ctx.geometry_shader {
            return Err(crate::gpu::vk::Error::Unsupported {
                device: self.ctx.info.name.clone(),
                missing: "geometry shaders (flat interpolation takes its vertex-pulling path here)".into(),
            });
        }
        self.flat_path = path;
        Ok(())
    }

    /// `key` as this pass draws it: the pipeline that serves it, and whether flat's colour is pulled.
    fn resolve(&self, key: PipelineKey) -> PipelineKey {
        let key = key.canonical();
        let by_path = match key.build {
            Build::Pulled => true,
            Build::Spec => self.flat_path == FlatPath::Pulled,
            Build::Uber | Build::Separate | Build::Floor => return key,
        };
        // Without geometry shaders no fragment stage reads gl_PrimitiveID: the primitive-id AOV is pulled too.
        let primitive = key.output == Output::Primitive && !self.ctx.geometry_shader;
        let pulled = (by_path && key.varyings().0.contains(Varyings::FLAT)) || primitive;
        PipelineKey { build: Build::Spec, pulled, ..key }
    }

    /// Total time spent creating pipelines so far.
    pub fn creation_time(&self) -> Duration {
        self.creation_time
    }

    /// Number of pipelines built so far.
    pub fn pipeline_count(&self) -> usize {
        self.pipelines.len()
    }

    /// The shader module `name` with SPIR-V `bytes`, created on first use.
    /// Makes the module `name` from `bytes` unless it exists; returns its key in `modules`.
    fn module(&mut self, name: String, bytes: &'static [u8]) -> Result<String> {
        if !self.modules.contains_key(&name) {
            let module = ShaderModule::new(&self.ctx, bytes, "forward-pass shader")?;
            self.ctx.name(module.raw(), &name);
            self.modules.insert(name.clone(), module);
        }
        Ok(name)
    }

    /// The module of `stage` compiled for the varyings `set`.
    fn module_of_set(&mut self, stage: &str, table: &'static [(u32, &'static [u8])], set: Varyings) -> Result<String> {
        let Some((_, bytes)) = table.iter().find(|(bits, _)| *bits == set.0) else {
            return Err(crate::gpu::vk::Error::Invalid(format!(
                "no {stage} module for varyings {set:?}: build.rs compiles the sets of src/model/shading/varyings.rs"
            )));
        };
        self.module(format!("{stage} varyings {}", set.0), bytes)
    }

    /// Builds the pipeline for `key` unless it exists. Pipelines are built on first use, so a scene pays only
    /// for the variants it draws (docs/benchmarks.md measures building them all up front).
    pub fn ensure(&mut self, key: PipelineKey) -> Result<vk::Pipeline> {
        let key = self.resolve(key);
        if let Some(p) = self.pipelines.get(&key) {
            return Ok(p.raw());
        }
        let start = Instant::now();
        let flat = key.variant.interpolation == Interpolation::Flat;
        let (fragment_set, vertex_set) = key.varyings();
        let index = (key.variant.interpolation.value() as usize) * Reflection::ALL.len()
            + key.variant.reflection.value() as usize;
        let textured = key.surface.textured as usize;
        let vert = match key.build {
            Build::Uber => self.module("forward.vert uber".into(), spirv::FORWARD_VERT_UBER)?,
            Build::Separate => self.module(
                format!("forward.vert {} varyings {}", key.variant, vertex_set.0),
                spirv::FORWARD_VERT_SEPARATE[index][textured],
            )?,
            Build::Spec | Build::Pulled if key.pulled && key.output == Output::Primitive => {
                self.module("forward.vert primitive pulled".into(), spirv::FORWARD_VERT_PRIMITIVE_PULLED)?
            }
            Build::Spec | Build::Pulled if key.pulled => {
                let set = fragment_set.pulled(key.variant.reflection.value(), key.surface.coloured);
                self.module_of_set("forward.vert pulled", spirv::FORWARD_VERT_PULLED_SETS, set)?
            }
            Build::Spec | Build::Pulled | Build::Floor => {
                self.module_of_set("forward.vert", spirv::FORWARD_VERT_SETS, vertex_set)?
            }
        };
        let frag = match key.build {
            Build::Spec | Build::Pulled if key.output == Output::Primitive && key.pulled => {
                self.module("forward.frag primitive pulled".into(), spirv::FORWARD_FRAG_PRIMITIVE_PULLED)?
            }
            Build::Spec | Build::Pulled if key.output == Output::Primitive => {
                self.module("forward.frag primitive".into(), spirv::FORWARD_FRAG_PRIMITIVE)?
            }
            Build::Spec | Build::Pulled => {
                self.module_of_set("forward.frag", spirv::FORWARD_FRAG_SETS, fragment_set)?
            }
            Build::Uber => self.module("forward.frag uber".into(), spirv::FORWARD_FRAG_UBER)?,
            Build::Separate => self.module(
                format!("forward.frag {} varyings {}", key.variant, fragment_set.0),
                spirv::FORWARD_FRAG_SEPARATE[index][textured],
            )?,
            Build::Floor => self.module("floor.frag".into(), spirv::FLOOR_FRAG)?,
        };
        // The uber pipeline always has the geometry stage (its interpolation is chosen at run time); it passes
        // every varying on, as the default build of flat.geom does.
        // Only flat's face colour needs the geometry stage (its AOVs would pass through it unchanged).
        let averages = flat && key.build != Build::Floor && !key.pulled && fragment_set.contains(Varyings::FLAT);
        if (key.build == Build::Uber || averages) && !self.ctx.geometry_shader {
            return Err(crate::gpu::vk::Error::Unsupported {
                device: self.ctx.info.name.clone(),
                missing: format!("geometry shaders, which the {} build's flat interpolation needs", key.build),
            });
        }
        let geom = if key.build == Build::Uber {
            Some(self.module("flat.geom".into(), spirv::FLAT_GEOM)?)
        } else if averages {
            Some(self.module_of_set("flat.geom", spirv::FLAT_GEOM_SETS, fragment_set)?)
        } else {
            None
        };
        let stage = |stage, name: &String| Stage { stage, module: &self.modules[name] };
        let mut stages = vec![stage(vk::ShaderStageFlags::VERTEX, &vert)];
        if let Some(geom) = &geom {
            stages.push(stage(vk::ShaderStageFlags::GEOMETRY, geom));
        }
        stages.push(stage(vk::ShaderStageFlags::FRAGMENT, &frag));
        // The floor runs the vertex stage as Phong interpolation does: transform only, no lighting.
        let spec_variant = if key.build == Build::Floor {
            Variant::new(Interpolation::Phong, key.variant.reflection)
        } else {
            key.variant
        };
        // Every build way takes LIGHT_COUNT, TEXTURED and LIGHT_KINDS; the uber and separate modules declare
        // no other constant, and map entries for constants a module does not declare have no effect.
        // The floor's vertex stage writes no varying (as the primitive-id AOV's does): position only.
        let spec_output = if key.build == Build::Floor { Output::Primitive } else { key.output };
        let lights = (key.lights, key.light_kinds);
        let store = Store::for_target(key.color_format, key.encode);
        let spec = SpecConstants::new(
            spec_variant,
            spec_output,
            key.space,
            lights,
            (key.surface, key.back, key.conductor, key.physical),
            store,
        );
        let entries = SpecConstants::map_entries();
        // Exactly the attributes the vertex module declares (forward.vert: a_uv at 2, a_tangent at 3, a_colour at 4).
        let attributes: Vec<_> = Vertex::attributes()
            .into_iter()
            .filter(|a| match a.location {
                _ if key.pulled => false, // read from the mesh's buffers
                2 => vertex_set.contains(Varyings::UV),
                3 => vertex_set.contains(Varyings::TANGENT) || vertex_set.contains(Varyings::TANGENT_ATTRIBUTE),
                4 => vertex_set.contains(Varyings::COLOUR) || vertex_set.contains(Varyings::COLOUR_ATTRIBUTE),
                _ => true,
            })
            .collect();
        let bindings = if key.pulled { Vec::new() } else { Vertex::bindings().to_vec() };
        let desc = GraphicsPipelineDesc {
            stages: &stages,
            spec_data: bytemuck::bytes_of(&spec),
            spec_entries: &entries,
            vertex_bindings: &bindings,
            vertex_attributes: &attributes,
            color_format: key.color_format,
            depth_format: DEPTH_FORMAT,
            cull: if key.back { vk::CullModeFlags::FRONT } else { vk::CullModeFlags::BACK },
            front_face: if key.mirrored { vk::FrontFace::CLOCKWISE } else { vk::FrontFace::COUNTER_CLOCKWISE },
            samples: key.samples.vk(),
            blend: Blend::Replace,
        };
        let name = format!(
            "forward {} {} {} {:?} {} lights (directional {:#b}) {}x{}{} maps {:#b}{}{}{}",
            key.build,
            key.variant,
            key.output,
            key.color_format,
            key.lights,
            key.light_kinds,
            key.samples,
            if key.surface.textured { " textured" } else { "" },
            if key.surface.cutout { " cut-out" } else { "" },
            key.surface.maps,
            if key.back { " back faces" } else { "" },
            if key.conductor { " metal" } else { "" },
            if key.physical { " physical" } else { "" },
        ) + if key.pulled { " pulled" } else { "" };
        let pipeline = Pipeline::graphics(&self.ctx, &self.layout, &desc, &name)?;
        self.creation_time += start.elapsed();
        let raw = pipeline.raw();
        self.pipelines.insert(key, pipeline);
        Ok(raw)
    }

    /// Builds the shaded pipelines of every variant for `scene`, drawn as `like` draws but for its variant
    /// (target format, encode, samples, space: the interactive demo does this up front, so switching models
    /// only binds a pipeline).
    pub fn prepare_all(&mut self, scene: &Scene, like: &DrawSettings) -> Result<()> {
        for variant in Variant::all() {
            let settings = DrawSettings { variant, output: Output::Shade, terms: Terms::ALL, ..*like };
            for object in &scene.objects {
                let front = settings.key(scene, object, VariantOverride::default());
                self.ensure(front)?;
                if object.material.double_sided {
                    self.ensure(PipelineKey { back: true, ..front })?;
                }
            }
        }
        Ok(())
    }

    /// Builds every pipeline the scene needs under `settings`.
    pub fn prepare(&mut self, scene: &Scene, settings: &DrawSettings) -> Result<()> {
        for object in &scene.objects {
            for key in settings.keys_for(scene, object) {
                self.ensure(key)?;
            }
        }
        Ok(())
    }

    /// Records the draws of every object into `viewport` inside an active dynamic-rendering scope, reading the
    /// frame uniforms of slot `frame`.
    /// [`ForwardPass::prepare`] must have run for these settings.
    pub fn record(
        &self,
        scope: &Scope<'_, '_>,
        scene: &Scene,
        gpu: &GpuScene,
        frame: usize,
        settings: &DrawSettings,
        viewport: vk::Rect2D,
    ) {
        self.record_clipped(scope, scene, gpu, frame, settings, viewport, viewport);
    }

    /// [`ForwardPass::record`] into `viewport` (whose offset may be negative: a target smaller than the view)
    /// with only `scissor` drawn.
    ///
    /// # Panics
    /// When `gpu` was uploaded from a scene with another number of objects than `scene`.
    #[allow(clippy::too_many_arguments)]
    pub fn record_clipped(
        &self,
        scope: &Scope<'_, '_>,
        scene: &Scene,
        gpu: &GpuScene,
        frame: usize,
        settings: &DrawSettings,
        viewport: vk::Rect2D,
        scissor: vk::Rect2D,
    ) {
        assert_eq!(
            scene.objects.len(),
            gpu.object_count(),
            "the scene drawn and the scene uploaded differ in their objects: upload it again"
        );
        let cmd = scope.raw();
        let device = self.ctx.device();
        let vp = vk::Viewport {
            x: viewport.offset.x as f32,
            y: viewport.offset.y as f32,
            width: viewport.extent.width as f32,
            height: viewport.extent.height as f32,
            min_depth: 0.0,
            max_depth: 1.0,
        };
        // SAFETY: cmd is recording inside a rendering scope whose formats match the pipelines; every bound
        // object lives in `gpu` or `self`, which the caller keeps alive until the submission completes.
        unsafe {
            device.cmd_set_viewport(cmd, 0, &[vp]);
            device.cmd_set_scissor(cmd, 0, &[scissor]);
            let (mut bound, mut bound_texture) = (None, None);
            for (index, object) in scene.objects.iter().enumerate() {
                let offset = [gpu.object_offset(index)];
                device.cmd_bind_descriptor_sets(
                    cmd,
                    vk::PipelineBindPoint::GRAPHICS,
                    self.layout.raw(),
                    0,
                    &[gpu.scene_set(frame)],
                    &offset,
                );
                let texture = gpu.texture_set(index);
                if bound_texture != Some(texture) {
                    device.cmd_bind_descriptor_sets(
                        cmd,
                        vk::PipelineBindPoint::GRAPHICS,
                        self.layout.raw(),
                        1,
                        &[texture],
                        &[],
                    );
                    bound_texture = Some(texture);
                }
                let mesh = gpu.mesh(index);
                device.cmd_bind_vertex_buffers(cmd, 0, &[mesh.vertices().raw()], &[0]);
                device.cmd_bind_index_buffer(cmd, mesh.indices().raw(), 0, vk::IndexType::UINT32);
                for asked in settings.keys_for(scene, object) {
                    // The pipeline drawing it (one uber pipeline serves every variant: the push constant picks).
                    let key = self.resolve(asked);
                    let mesh_set = mesh.mesh_set();
                    if key.pulled && mesh_set.is_none() {
                        // Only where the path was chosen by hand on a device with geometry shaders (GpuScene).
                        log::error!("{}: its mesh is too large to draw flat without a geometry stage", object.name);
                        continue;
                    }
                    let pipeline = self.pipelines[&key].raw();
                    if bound != Some(pipeline) {
                        device.cmd_bind_pipeline(cmd, vk::PipelineBindPoint::GRAPHICS, pipeline);
                        bound = Some(pipeline);
                    }
                    let variant = asked.variant.interpolation.value() | asked.variant.reflection.value() << 8;
                    let push = PushConstants { object: index as u32, terms: settings.terms.bits(), variant };
                    device.cmd_push_constants(cmd, self.layout.raw(), self.stages, 0, bytemuck::bytes_of(&push));
                    match mesh_set.filter(|_| key.pulled) {
                        Some(set) => {
                            // Three vertices a triangle, each reading its corners through set 2 (forward.vert).
                            let layout = self.layout.raw();
                            device.cmd_bind_descriptor_sets(
                                cmd,
                                vk::PipelineBindPoint::GRAPHICS,
                                layout,
                                2,
                                &[set],
                                &[],
                            );
                            device.cmd_draw(cmd, mesh.index_count(), 1, 0, 0);
                        }
                        None => device.cmd_draw_indexed(cmd, mesh.index_count(), 1, 0, 0, 0),
                    }
                }
            }
        }
    }
}
