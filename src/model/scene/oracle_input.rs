//! What the CPU oracle reads, taken from a scene: its environment (eye, S_amb, lights) and each object's
//! vertices in world space and their lit colours. Kept here so that `shading` knows nothing of scenes.

use glam::{DMat3, DMat4, DVec3};

use super::{Object, Scene};
use crate::model::shading::oracle::{Environment, Lit, OracleLight, SurfacePoint, light};
use crate::model::shading::{Reflection, Terms};

impl Environment {
    /// The environment of a scene.
    pub fn of(scene: &Scene) -> Self {
        Self {
            eye: scene.camera.position.as_dvec3(),
            ambient: scene.ambient.as_dvec3(),
            lights: scene
                .lights
                .iter()
                .map(|l| OracleLight {
                    position: l.homogeneous().as_dvec4(),
                    cone: l.cone(),
                    diffuse: l.diffuse.as_dvec3(),
                    specular: l.specular.as_dvec3(),
                })
                .collect(),
        }
    }
}

impl Object {
    /// Vertex `i` in world space, transformed exactly as the vertex shader does.
    pub fn world_vertex(&self, i: usize) -> SurfacePoint {
        let model: DMat4 = self.transform.as_dmat4();
        let normal_matrix: DMat3 = self.normal_matrix().as_dmat3();
        let v = &self.mesh.vertices[i];
        SurfacePoint {
            position: model.transform_point3(DVec3::from(v.position.map(f64::from))),
            normal: normal_matrix * DVec3::from(v.normal.map(f64::from)),
            tangent: DMat3::from_mat4(model) * DVec3::from([v.tangent[0], v.tangent[1], v.tangent[2]].map(f64::from)),
        }
    }

    /// What Gouraud and flat interpolation light at each vertex.
    pub fn vertex_light(&self, env: &Environment, reflection: Reflection, terms: Terms) -> Vec<Lit> {
        (0..self.mesh.vertices.len())
            .map(|i| light(env, &self.world_vertex(i), &self.material, reflection, terms))
            .collect()
    }

    /// The untextured colour Gouraud and flat interpolation light at each vertex.
    pub fn vertex_colors(&self, env: &Environment, reflection: Reflection, terms: Terms) -> Vec<DVec3> {
        self.vertex_light(env, reflection, terms).into_iter().map(|l| l.total(DVec3::ONE)).collect()
    }
}
