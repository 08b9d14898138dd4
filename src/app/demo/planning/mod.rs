//! Live planning in the demo (`--auto TOLERANCE`, the panel's "Live planning"): every frame each `[[object]]`
//! table gets the cheapest variant and tessellation its [`ErrorModel`] predicts within its [`Bound`] at its
//! current size on screen. The bound is each object's over its own pixels — its FLIP mean within the tolerance
//! and its 99th percentile within the tail bound tied to it — so a small object is as right as a large one
//! ([`crate::studies::truth::bound`]). The view-share meaning (`--weight image`: the tolerance bounds a view's mean
//! FLIP, the sum over objects of their mean times the share of the view they cover, each of n objects given 1/n)
//! stays as an explicit choice.
//!
//! Off the frame path: the models are fitted (or read from the cache) by a thread with its own headless device,
//! and new tessellations are built by another; until a mesh arrives the old one is drawn. When the views settle,
//! the lab's measurement checks the plan: each object's measured mean and tail beside its prediction, one over
//! its bound marked `OVER`, and a model that predicted less than was measured corrected (and stored so).

mod facing;
mod fitting;
mod judge;
mod verification;
mod workers;

use std::path::PathBuf;
use std::sync::Arc;
use std::sync::mpsc::{self, Receiver};

use glam::Vec3;

use crate::gpu::vk::DeviceSelector;
use crate::model::scene::{Mesh, Object, Scene};
use crate::model::shading::{Interpolation, Reflection, VariantOverride};
use crate::studies::live::fit::FitOptions;
use crate::studies::live::planner::{self, Decision};
use crate::studies::live::{ErrorModel, bounding_sphere, lights, projected_diameter};
use crate::studies::truth::bound::{Bound, ObjectError, Weight};
use facing::Facing;
pub(crate) use judge::BASELINE_EVERY;
use judge::Judge;
pub use judge::savings;
use workers::{Fitter, Tessellator};

/// A plan's choice for one table checked by measurement.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Verified {
    /// What its model predicted.
    pub predicted: ObjectError,
    /// What was measured over its pixels in view 0.
    pub measured: ObjectError,
    /// How many pixels those were.
    pub pixels: usize,
    /// The bound it was checked against.
    pub bound: Bound,
}

impl Verified {
    /// `within` or `OVER` its bound, as measured.
    pub fn verdict(&self) -> &'static str {
        if self.bound.holds(self.measured) { "within" } else { "OVER" }
    }
}

/// The tolerance live planning starts at when the panel turns it on.
pub const DEFAULT_TOLERANCE: f64 = 0.02;

/// A projected diameter as the lines show it.
pub fn size_text(size: f64) -> String {
    if size.is_finite() { format!("{size:.0} px") } else { "the eye within its bounds".into() }
}

/// One `[[object]]` table under planning.
pub struct Unit {
    /// Its index in the scene file.
    pub entry: usize,
    /// Its (first part's) name.
    pub name: String,
    /// Its objects' indices.
    pub objects: Vec<usize>,
    /// Each object's variant as the scene declares it.
    declared: Vec<VariantOverride>,
    /// Each object's variant as measured: declared, its reflection the model's truth where it declares none.
    truth: Vec<VariantOverride>,
    /// Each object's lights as declared ([`Object::raster_lights`]).
    declared_lights: Vec<u32>,
    /// Each object's mesh and shape as declared (what it is drawn with when planning is off).
    declared_meshes: Vec<DeclaredMesh>,
    /// Per object, per light: a bound on what the light adds to its pixels (0: it cannot reach it).
    light_bounds: Vec<Vec<f64>>,
    sphere: (Vec3, f32),
    /// The model, once fitted.
    pub model: Option<ErrorModel>,
    /// Why fitting failed.
    pub failed: Option<String>,
    /// The current choice.
    pub decision: Option<Decision>,
    /// The projected diameter it was made at.
    pub size: f64,
    /// The bound it was made for.
    pub bound: Bound,
    /// Held by the user: the planner leaves it as it is.
    pub pinned: bool,
    /// The tessellation asked of the builder and not yet arrived.
    pending: Option<u32>,
    /// Per object: the tessellation asked for whose mesh it has now (the one built may be less).
    asked: Vec<Option<u32>>,
    /// Choices made so far.
    pub switches: u64,
    /// Lights dropped from its objects (summed over them) by the current plan.
    pub dropped_lights: u32,
    /// The last verification in view 0: predicted and measured error over its own pixels, and how many.
    pub verified: Option<Verified>,
}

/// The planning state.
pub struct Planning {
    /// Whether the planner decides (off: every object as the scene declares).
    pub on: bool,
    /// The tolerance: each object's largest mean FLIP over its own pixels (its tail bound tied to it), or under
    /// [`Weight::Image`] a view's.
    pub tolerance: f64,
    /// How the tolerance bounds an object.
    pub weight: Weight,
    /// The reflection model of objects that declare none (the truth the models are fitted against).
    reflection: Reflection,
    /// The tables.
    pub units: Vec<Unit>,
    /// Finished tessellations: the object, the tessellation asked for, the one built and its mesh (zooming back
    /// needs no rebuild).
    meshes: Vec<(usize, u32, u32, Arc<Mesh>)>,
    fitter: Fitter,
    tessellator: Tessellator,
    /// Tables sent to the fitter, not yet back.
    fitting: usize,
    /// Bumped at each restage: a model fitted for an earlier one is dropped.
    epoch: u64,
    /// When the last restage began fitting.
    restaged: std::time::Instant,
    /// Which lights each object's geometry faces, kept across restages (a material edit changes none of it).
    facing: Facing,
    /// The baseline's meshes (each shape at the top of its ladder), built off the frame path after a restage.
    finest: Option<Vec<Finest>>,
    finest_rx: Option<Receiver<(u64, Vec<Finest>)>>,
    /// The baseline's meshes changed (arrived, or dropped by a restage) since the last frame.
    finest_changed: bool,
    /// The plan judged by the window's timings against the all-finest choice.
    judge: Judge,
}

/// An object's mesh and shape (with its tessellation) as the scene declares them.
type DeclaredMesh = (Arc<Mesh>, Option<(crate::model::scene::Shape, u32)>);

/// One object's finest mesh for the baseline: the object, its mesh and tessellation.
type Finest = (usize, Arc<Mesh>, u32);

/// How many built meshes are kept for reuse.
const KEPT_MESHES: usize = 24;

/// What one frame's planning changed.
#[derive(Debug, Default, Clone, Copy, PartialEq, Eq)]
pub struct Changed {
    /// A variant changed (the view's pixels change).
    pub variants: bool,
    /// A mesh arrived (the scene must be uploaded again).
    pub meshes: bool,
    /// The baseline's meshes arrived or were dropped ([`Planning::baseline`] changed: upload it again).
    pub baseline: bool,
}

impl Planning {
    /// Planning of `scene` at `tolerance` weighted by `weight`, fitting on `device` with `options` (against its
    /// reflection model where an object declares none).
    pub fn new(
        scene: &Scene,
        (tolerance, weight): (f64, Weight),
        options: FitOptions,
        validation: bool,
        device: DeviceSelector,
        folder: Option<PathBuf>,
    ) -> Self {
        let mut planning = Self {
            on: true,
            tolerance,
            weight,
            reflection: options.reflection,
            units: Vec::new(),
            meshes: Vec::new(),
            fitter: Fitter::new(validation, device, options, folder),
            tessellator: Tessellator::new(),
            fitting: 0,
            epoch: 0,
            restaged: std::time::Instant::now(),
            facing: Facing::default(),
            finest: None,
            finest_rx: None,
            finest_changed: false,
            judge: Judge::default(),
        };
        planning.restage(scene);
        planning
    }

    /// Forgets the tables of a scene that was replaced (their indices name other objects now).
    pub fn forget(&mut self) {
        self.units.clear();
    }

    /// Starts again for a scene opened or edited: the tables, their bounds, and their models fitted (or loaded).
    pub fn restage(&mut self, scene: &Scene) {
        self.judge.reset();
        let pins: Vec<(usize, bool)> = self.units.iter().map(|u| (u.entry, u.pinned)).collect();
        let (reflection, tolerance) = (self.reflection, self.tolerance);
        let truth = |v: VariantOverride| VariantOverride { reflection: v.reflection.or(Some(reflection)), ..v };
        self.units.clear();
        self.meshes.clear();
        for (i, o) in scene.objects.iter().enumerate() {
            match self.units.iter_mut().find(|u| u.entry == o.entry) {
                Some(u) => {
                    u.objects.push(i);
                    u.declared.push(o.variant);
                    u.truth.push(truth(o.variant));
                    u.declared_lights.push(o.raster_lights);
                    u.declared_meshes.push((o.mesh.clone(), o.shape));
                    u.asked.push(None);
                }
                None => self.units.push(Unit {
                    entry: o.entry,
                    name: o.name.clone(),
                    objects: vec![i],
                    declared: vec![o.variant],
                    truth: vec![truth(o.variant)],
                    declared_lights: vec![o.raster_lights],
                    declared_meshes: vec![(o.mesh.clone(), o.shape)],
                    light_bounds: Vec::new(),
                    sphere: (Vec3::ZERO, 0.0),
                    model: None,
                    failed: None,
                    decision: None,
                    size: 0.0,
                    bound: Bound::object(tolerance),
                    pinned: pins.iter().any(|&(e, p)| e == o.entry && p),
                    pending: None,
                    asked: vec![None],
                    switches: 0,
                    dropped_lights: 0,
                    verified: None,
                }),
            }
        }
        let declared = self.declared(scene);
        self.epoch += 1;
        self.restaged = std::time::Instant::now();
        self.finest = None;
        self.finest_changed = true;
        let (tx, rx) = mpsc::channel();
        let (epoch, shapes) = (self.epoch, scene.objects.iter().cloned().enumerate().collect::<Vec<_>>());
        let spawned = std::thread::Builder::new().name("shadelab-baseline".into()).spawn(move || {
            let finest = shapes
                .into_iter()
                .filter_map(|(i, mut o)| {
                    let top = *crate::studies::live::tessellations(o.shape?.0).last()?;
                    let t = o.retessellate_within(top, super::LIVE_MESH_BYTES)?;
                    Some((i, o.mesh, t))
                })
                .collect();
            let _ = tx.send((epoch, finest));
        });
        self.finest_rx = spawned.ok().map(|_| rx);
        for u in &mut self.units {
            let objects: Vec<&Object> = u.objects.iter().map(|&i| &scene.objects[i]).collect();
            u.sphere = bounding_sphere(&objects);
            u.light_bounds = u
                .objects
                .iter()
                .map(|&i| {
                    let o = &scene.objects[i];
                    let facing = self.facing.facing(&scene.lights, o);
                    lights::bounds_facing(&scene.lights, o, self.reflection, &facing)
                })
                .collect();
        }
        self.facing.keep_only(scene);
        // The objects largest on screen first: their models save the most, and a scene of many materials is
        // planned where it matters while the rest are fitted.
        let mut order: Vec<(f64, usize)> =
            self.units.iter().map(|u| (projected_diameter(&scene.camera, u.sphere, 1000, 1.0), u.entry)).collect();
        order.sort_by(|a, b| b.0.total_cmp(&a.0));
        for (_, entry) in order {
            if self.fitter.jobs.send((self.epoch, declared.clone(), entry)).is_ok() {
                self.fitting += 1;
            }
        }
    }

    /// Puts every object back as the scene declares it — variant, lights, mesh and tessellation — before the
    /// scene is edited and planned again, or when planning is off. Returns whether a mesh changed (the scene must
    /// be uploaded again).
    pub fn restore(&mut self, scene: &mut Scene) -> bool {
        for u in &mut self.units {
            // The planned meshes are gone from the scene: the next plan asks for them again.
            u.asked.iter_mut().for_each(|a| *a = None);
        }
        self.put_back(scene)
    }

    /// `scene` with every object as the scene declares it (what saving writes: the user's scene, not the plan).
    pub fn as_declared(&self, scene: &Scene) -> Scene {
        let mut s = scene.clone();
        self.put_back(&mut s);
        s
    }

    /// Sets each planned object's variant, lights, mesh and tessellation to the declared ones; whether a mesh
    /// changed.
    fn put_back(&self, scene: &mut Scene) -> bool {
        let mut meshes = false;
        for u in &self.units {
            let declared = u.declared.iter().zip(&u.declared_lights).zip(&u.declared_meshes);
            for (&i, ((&v, &lights), (mesh, shape))) in u.objects.iter().zip(declared) {
                if let Some(o) = scene.objects.get_mut(i) {
                    o.variant = v;
                    o.raster_lights = lights;
                    meshes |= !Arc::ptr_eq(&o.mesh, mesh);
                    o.mesh = mesh.clone();
                    o.shape = *shape;
                }
            }
        }
        meshes
    }

    /// The scene as measured: each object's variant as declared, its reflection the models' truth where it
    /// declares none; the meshes as drawn now.
    pub fn declared(&self, scene: &Scene) -> Scene {
        let mut s = scene.clone();
        for u in &self.units {
            for (&i, &v) in u.objects.iter().zip(&u.truth) {
                if let Some(o) = s.objects.get_mut(i) {
                    o.variant = v;
                }
            }
        }
        s
    }

    /// The baseline the plan is timed against, as `scene` is now: every object as declared at Phong
    /// interpolation of its truth, every shape at the top of its ladder (`None` until those meshes are built).
    pub fn baseline(&self, scene: &Scene) -> Option<Scene> {
        let finest = self.finest.as_ref()?;
        let mut s = self.declared(scene);
        for o in &mut s.objects {
            o.variant.interpolation = Some(crate::model::shading::Interpolation::Phong);
            o.variant.reflection = o.variant.reflection.or(Some(self.reflection));
        }
        for (i, mesh, t) in finest {
            if let Some(o) = s.objects.get_mut(*i)
                && let Some((shape, _)) = o.shape
            {
                o.mesh = mesh.clone();
                o.shape = Some((shape, *t));
            }
        }
        Some(s)
    }

    /// One frame's planning for `scene` seen in views of `view` pixels (width, height); `budget` bounds a new
    /// mesh's bytes. Sets each planned object's variant, asks for meshes, and takes the ones that arrived.
    pub fn plan(&mut self, scene: &mut Scene, view: [u32; 2], budget: u64) -> Changed {
        let mut changed = Changed::default();
        self.take_models();
        while let Ok(built) = self.tessellator.results.try_recv() {
            if built.epoch != self.epoch {
                continue;
            }
            if let Some(o) = scene.objects.get_mut(built.object)
                && let Some((shape, _)) = o.shape
            {
                o.mesh = built.mesh.clone();
                o.shape = Some((shape, built.tessellation));
                changed.meshes = true;
            }
            for u in &mut self.units {
                if let Some(k) = u.objects.iter().position(|&i| i == built.object) {
                    u.pending = None;
                    u.asked[k] = Some(built.requested);
                }
            }
            self.meshes.push((built.object, built.requested, built.tessellation, built.mesh));
            if self.meshes.len() > KEPT_MESHES {
                self.meshes.remove(0);
            }
        }
        if let Some(rx) = &self.finest_rx
            && let Ok((epoch, finest)) = rx.try_recv()
            && epoch == self.epoch
        {
            self.finest = Some(finest);
            self.finest_changed = true;
        }
        changed.baseline = std::mem::take(&mut self.finest_changed);
        if !self.on {
            let before: Vec<(VariantOverride, u32)> =
                scene.objects.iter().map(|o| (o.variant, o.raster_lights)).collect();
            changed.meshes |= self.restore(scene);
            changed.variants = scene.objects.iter().zip(before).any(|(o, b)| (o.variant, o.raster_lights) != b);
            return changed;
        }
        let pixels = f64::from(view[0]) * f64::from(view[1]);
        let aspect = f64::from(view[0].max(1)) / f64::from(view[1].max(1));
        let share = self.tolerance / self.units.len().max(1) as f64;
        let mut decided_anew = false;
        for u in &mut self.units {
            let Some(model) = u.model.as_ref() else { continue };
            if u.pinned {
                continue;
            }
            let size = projected_diameter(&scene.camera, u.sphere, view[1], aspect);
            let bound = match self.weight {
                Weight::Object => Bound::object(self.tolerance),
                Weight::Image => Bound::mean_only(model.mean_allowed(share, size, pixels)),
            };
            let Some(d) = planner::decide(model, size, bound, u.decision.map(|d| d.curve)) else { continue };
            if u.decision.map(|d| d.curve) != Some(d.curve) {
                u.switches += 1;
                decided_anew = true;
            }
            u.decision = Some(d);
            u.size = size;
            u.bound = bound;
        }
        if decided_anew {
            self.judge.reset();
        }
        let finest = if self.judge.given_up() { self.finest.as_deref() } else { None };
        for u in &mut self.units {
            let (Some(model), Some(d)) = (u.model.as_ref(), u.decision) else { continue };
            if u.pinned {
                continue;
            }
            let curve = &model.curves[d.curve];
            u.dropped_lights = 0;
            for (k, &i) in u.objects.iter().enumerate() {
                let o = &mut scene.objects[i];
                // Fallen back: as the baseline draws it, Phong interpolation of its truth at its finest mesh.
                let v = match finest {
                    Some(_) => VariantOverride { interpolation: Some(Interpolation::Phong), ..u.truth[k] },
                    None => VariantOverride::from(curve.variant),
                };
                // Only lights the scene gives it: a light it declares none of stays dropped.
                let lights = lights::mask(&u.light_bounds[k], self.tolerance) & u.declared_lights[k];
                changed.variants |= o.variant != v || o.raster_lights != lights;
                o.variant = v;
                o.raster_lights = lights;
                u.dropped_lights += (u.declared_lights[k] & ((1u32 << scene.lights.len().min(16)) - 1)).count_ones()
                    - lights.count_ones();
                if let Some((_, mesh, t)) = finest.and_then(|f| f.iter().find(|f| f.0 == i)) {
                    if let Some((shape, _)) = o.shape
                        && !Arc::ptr_eq(&o.mesh, mesh)
                    {
                        o.mesh = mesh.clone();
                        o.shape = Some((shape, *t));
                        // The planned mesh is gone from the scene: asked for again once the plan is drawn.
                        u.asked[k] = None;
                        changed.meshes = true;
                    }
                    continue;
                }
                let (Some(t), Some((_, now))) = (curve.tessellation, o.shape) else { continue };
                if t == now || u.asked[k] == Some(t) || u.pending == Some(t) {
                    continue;
                }
                if let Some((_, _, built, mesh)) = self.meshes.iter().find(|m| m.0 == i && m.1 == t) {
                    o.mesh = mesh.clone();
                    o.shape = o.shape.map(|(s, _)| (s, *built));
                    u.asked[k] = Some(t);
                    changed.meshes = true;
                } else if self.tessellator.jobs.send((self.epoch, i, o.clone(), t, budget)).is_ok() {
                    u.pending = Some(t);
                }
            }
        }
        changed
    }

    /// Takes one frame's GPU times of view 0 as planned and of the all-finest choice (drawn in the same frame):
    /// a plan measured slower is given up for the all-finest choice until the plan changes ([`Judge`]). A plan
    /// that is the all-finest choice itself (a model from a file whose declared variant is its only one within the
    /// bound) is not judged: two timings of one drawing differ by noise alone.
    pub fn timed(&mut self, planned_ms: f64, finest_ms: f64) {
        if self.on && !self.plan_is_finest() {
            self.judge.timed(planned_ms, finest_ms);
        }
    }

    /// Whether every table is drawn as the all-finest baseline draws it.
    fn plan_is_finest(&self) -> bool {
        self.units.iter().all(|u| match (&u.model, u.decision) {
            (Some(m), Some(d)) => m.finest().is_some_and(|f| std::ptr::eq(f, &m.curves[d.curve])),
            _ => false,
        })
    }

    /// The objects of each table, in order: what a measurement checks each table's choice over.
    pub fn groups(&self) -> Vec<Vec<usize>> {
        self.units.iter().map(|u| u.objects.clone()).collect()
    }

    /// Whether a model is being fitted (the window redraws still views only now and then meanwhile).
    pub fn fitting(&self) -> bool {
        self.fitting > 0
    }

    /// Whether a tessellation or a model is still on its way (a script's `settle` waits for them).
    pub fn busy(&self) -> bool {
        self.fitting > 0 || self.units.iter().any(|u| u.pending.is_some())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::studies::live::planner::tests::{curve, model_of};

    /// A sphere's model: coarse Gouraud within any tolerance and cheapest, fine Phong exact and dearest.
    fn sphere_model() -> ErrorModel {
        model_of(vec![
            curve(Interpolation::Gouraud, 16, [0.001; 3], [1.0; 3]),
            curve(Interpolation::Phong, 64, [0.0; 3], [5.0; 3]),
        ])
    }

    #[test]
    fn a_plan_that_is_the_all_finest_choice_is_not_judged_against_itself() {
        let mut scene = Scene::default_scene();
        let device = DeviceSelector::Name("no such device, on purpose".into());
        let options = FitOptions::quick(Reflection::BlinnPhong, crate::model::Samples::default());
        let mut p = Planning::new(&scene, (0.02, Weight::Object), options, false, device, None);
        for u in &mut p.units {
            // The finest candidate is the only one: the plan is the baseline.
            u.model = Some(model_of(vec![curve(Interpolation::Phong, 64, [0.0; 3], [5.0; 3])]));
        }
        p.plan(&mut scene, [640, 480], crate::model::scene::MAX_MESH_BYTES);
        assert!(p.plan_is_finest());
        for _ in 0..2 * planner::JUDGED_AFTER {
            p.timed(12.0, 10.0);
        }
        assert!(!p.judge.given_up(), "noise between two timings of one drawing gives nothing up");
        p.units[0].model = Some(sphere_model());
        p.plan(&mut scene, [640, 480], crate::model::scene::MAX_MESH_BYTES);
        assert!(!p.plan_is_finest(), "coarse Gouraud is not the baseline");
    }

    #[test]
    fn a_plan_measured_slower_than_the_all_finest_choice_is_given_up_until_the_plan_changes() {
        let mut scene = Scene::default_scene();
        let sphere = scene.objects.iter().position(|o| o.name == "sphere").expect("the default scene's sphere");
        // No device to fit on: the models are this test's.
        let device = DeviceSelector::Name("no such device, on purpose".into());
        let options = FitOptions::quick(Reflection::BlinnPhong, crate::model::Samples::default());
        let mut p = Planning::new(&scene, (0.02, Weight::Object), options, false, device, None);
        for u in &mut p.units {
            u.model = (u.name == "sphere").then(sphere_model);
        }
        let (view, budget) = ([640, 480], crate::model::scene::MAX_MESH_BYTES);
        // The baseline's finest meshes are built off this thread.
        let start = std::time::Instant::now();
        while p.finest.is_none() {
            assert!(start.elapsed().as_secs() < 60, "the finest meshes never arrived");
            p.plan(&mut scene, view, budget);
            std::thread::sleep(std::time::Duration::from_millis(5));
        }
        p.plan(&mut scene, view, budget);
        assert_eq!(scene.objects[sphere].variant.interpolation, Some(Interpolation::Gouraud), "the cheap choice");
        // Timed slower than the all-finest choice, but in too few frames: kept.
        for _ in 1..planner::JUDGED_AFTER {
            p.timed(12.0, 10.0);
        }
        p.plan(&mut scene, view, budget);
        assert_eq!(scene.objects[sphere].variant.interpolation, Some(Interpolation::Gouraud));
        p.timed(12.0, 10.0);
        let changed = p.plan(&mut scene, view, budget);
        let (finest_mesh, finest_tess) = {
            let finest = p.finest.as_ref().unwrap().iter().find(|f| f.0 == sphere).unwrap();
            (finest.1.clone(), finest.2)
        };
        let o = &scene.objects[sphere];
        assert_eq!(o.variant.interpolation, Some(Interpolation::Phong), "given up for the all-finest choice");
        assert!(Arc::ptr_eq(&o.mesh, &finest_mesh) && o.shape.map(|s| s.1) == Some(finest_tess));
        assert!(changed.variants && changed.meshes, "{changed:?}");
        assert!(p.label_lines().iter().any(|l| l.contains("all-finest drawn")), "{:?}", p.label_lines());
        assert!(p.verify(0.001, &[], None).iter().any(|l| l.contains("plan measured slower (12.00 ms")));
        assert_eq!(p.plan(&mut scene, view, budget), Changed::default(), "settled: nothing changes frame to frame");
        // Another plan (a tolerance that coarse Gouraud misses): timed afresh, drawn.
        p.tolerance = 1e-9;
        p.plan(&mut scene, view, budget);
        let o = &scene.objects[sphere];
        assert_eq!(o.variant.interpolation, Some(Interpolation::Phong));
        assert!(!p.label_lines().iter().any(|l| l.contains("all-finest drawn")), "{:?}", p.label_lines());
        assert_eq!(p.judge.times, 1);
        assert!(p.summary().iter().any(|l| l.contains("given up for the all-finest choice 1 time(s)")));
    }
}
