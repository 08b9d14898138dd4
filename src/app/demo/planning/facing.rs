//! Which lights each object's geometry faces ([`lights::facing`], a walk of every triangle), kept by what it
//! depends on so that live planning's restages after an edit that changes none of it do not walk again.

use std::sync::Arc;

use crate::model::scene::{Light, LightKind, Mesh, Object, Scene};
use crate::studies::live::lights;

/// [`lights::facing`] of each object, by what it depends on: the mesh (held, so no other takes its address),
/// the transform, whether the object faces every light anyway, and the lights' places. It walks every triangle,
/// so a restage after a colour edit (a slider dragged) takes it from here instead.
#[derive(Default)]
pub struct Facing {
    kept: Vec<(FacingKey, Vec<bool>)>,
}

struct FacingKey {
    mesh: Arc<Mesh>,
    transform: glam::Mat4,
    always: bool,
    places: Vec<LightKind>,
}

impl FacingKey {
    fn of(lights: &[Light], o: &Object) -> Self {
        Self {
            mesh: o.mesh.clone(),
            transform: o.transform,
            always: o.material.double_sided || o.maps.normal.is_some(),
            places: lights.iter().map(|l| l.kind).collect(),
        }
    }

    fn same(&self, other: &Self) -> bool {
        Arc::ptr_eq(&self.mesh, &other.mesh)
            && self.transform == other.transform
            && self.always == other.always
            && self.places == other.places
    }
}

impl Facing {
    /// [`lights::facing`] of `o` under `lights`: kept, or worked out (then kept).
    pub fn facing(&mut self, lights: &[Light], o: &Object) -> Vec<bool> {
        let key = FacingKey::of(lights, o);
        if let Some((_, f)) = self.kept.iter().find(|(k, _)| k.same(&key)) {
            return f.clone();
        }
        let f = lights::facing(lights, o);
        self.kept.push((key, f.clone()));
        f
    }

    /// Forgets what no object of `scene` uses now (so replaced meshes are freed).
    pub fn keep_only(&mut self, scene: &Scene) {
        self.kept.retain(|(k, _)| scene.objects.iter().any(|o| k.same(&FacingKey::of(&scene.lights, o))));
    }
}
