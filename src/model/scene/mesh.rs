//! Indexed triangle meshes and their vertex format.

use ash::vk;
use glam::{Vec2, Vec3, Vec4};
use std::mem::offset_of;

/// One vertex as the forward pass reads it (binding 0, locations 0–3).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct Vertex {
    /// Object-space position.
    pub position: [f32; 3],
    /// Object-space normal (renormalised in the shader; zero-length is tolerated).
    pub normal: [f32; 3],
    /// Texture coordinates.
    pub uv: [f32; 2],
    /// Object-space tangent (xyz) and bitangent sign (w), for the anisotropic model.
    pub tangent: [f32; 4],
    /// The vertex's colour as 8-bit sRGB codes (alpha unused), scaling m_amb and m_diff as a diffuse texture
    /// does: a PLY's or glTF's vertex colours; white where the file has none.
    pub colour: [u8; 4],
}

impl Vertex {
    /// A vertex from glam values.
    pub fn new(position: Vec3, normal: Vec3, uv: Vec2, tangent: Vec4) -> Self {
        Self {
            position: position.into(),
            normal: normal.into(),
            uv: uv.into(),
            tangent: tangent.into(),
            colour: Self::WHITE,
        }
    }

    /// The colour of a vertex without one.
    pub const WHITE: [u8; 4] = [255; 4];

    /// The vertex's colour in linear light (sRGB-decoded, as the vertex stage decodes it).
    pub fn linear_colour(&self) -> [f32; 3] {
        let [r, g, b, _] = self.colour;
        [r, g, b].map(crate::model::image::srgb_to_linear)
    }

    /// The vertex buffer binding.
    pub fn bindings() -> [vk::VertexInputBindingDescription; 1] {
        [vk::VertexInputBindingDescription {
            binding: 0,
            stride: size_of::<Self>() as u32,
            input_rate: vk::VertexInputRate::VERTEX,
        }]
    }

    /// Attribute locations, formats and offsets from the struct layout.
    pub fn attributes() -> [vk::VertexInputAttributeDescription; 5] {
        let attr = |location, format, offset: usize| vk::VertexInputAttributeDescription {
            location,
            binding: 0,
            format,
            offset: offset as u32,
        };
        [
            attr(0, vk::Format::R32G32B32_SFLOAT, offset_of!(Self, position)),
            attr(1, vk::Format::R32G32B32_SFLOAT, offset_of!(Self, normal)),
            attr(2, vk::Format::R32G32_SFLOAT, offset_of!(Self, uv)),
            attr(3, vk::Format::R32G32B32A32_SFLOAT, offset_of!(Self, tangent)),
            attr(4, vk::Format::R8G8B8A8_UNORM, offset_of!(Self, colour)),
        ]
    }
}

/// An indexed triangle list.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Mesh {
    /// Vertices.
    pub vertices: Vec<Vertex>,
    /// Three indices a triangle, counter-clockwise seen from the front.
    pub indices: Vec<u32>,
    /// Whether any vertex's colour is not white (its pipelines read the colour attribute).
    pub coloured: bool,
}

impl Mesh {
    /// A mesh of `vertices` and `indices`, [`Mesh::coloured`] where any vertex colour is not white.
    pub fn new(vertices: Vec<Vertex>, indices: Vec<u32>) -> Self {
        let coloured = vertices.iter().any(|v| v.colour != Vertex::WHITE);
        Self { vertices, indices, coloured }
    }

    /// Adds `other`'s triangles after this mesh's (its indices moved past these vertices).
    pub fn append(&mut self, other: Mesh) {
        let base = self.vertices.len() as u32;
        self.indices.extend(other.indices.iter().map(|i| i + base));
        self.vertices.extend(other.vertices);
        self.coloured |= other.coloured;
    }

    /// Number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }

    /// The three vertices of triangle `t`.
    pub fn triangle(&self, t: usize) -> [&Vertex; 3] {
        let i = &self.indices[3 * t..3 * t + 3];
        [&self.vertices[i[0] as usize], &self.vertices[i[1] as usize], &self.vertices[i[2] as usize]]
    }

    /// Checks the mesh can go to the GPU: triangles only, indices in range, finite attributes.
    pub fn validate(&self) -> Result<(), String> {
        if self.indices.is_empty() || self.vertices.is_empty() {
            return Err("the mesh has no triangles".into());
        }
        if !self.indices.len().is_multiple_of(3) {
            return Err(format!("{} indices is not a whole number of triangles", self.indices.len()));
        }
        if let Some((i, &index)) = self.indices.iter().enumerate().find(|(_, v)| **v as usize >= self.vertices.len()) {
            return Err(format!("index {i} is {index}, but the mesh has {} vertices", self.vertices.len()));
        }
        let finite =
            |v: &Vertex| v.position.iter().chain(&v.normal).chain(&v.uv).chain(&v.tangent).all(|c| c.is_finite());
        if let Some(i) = self.vertices.iter().position(|v| !finite(v)) {
            return Err(format!("vertex {i} has a NaN or infinite attribute"));
        }
        Ok(())
    }
}
