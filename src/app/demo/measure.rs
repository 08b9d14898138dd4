//! Each view's error against the exact reference, measured off the frame loop: the window hands over what its
//! views drew (before the UI is drawn over them) with the scene as it was, a worker thread renders the exact
//! reference for each view's reflection model and terms and compares with FLIP, and the window picks the result
//! up when it is ready. A measurement starts only once the views have been still for a moment, so the worker
//! then takes every core (ray casting by rows, FLIP by tiles): the window is idle, and the label's number
//! arrives in a fraction of the time one core would take. Each view's result is sent as soon as it is measured,
//! so a label shows its number while the next view is measured.

use std::sync::mpsc::{self, Receiver, Sender};

use crate::model::image::{FloatImage, Rgba8Image};
use crate::model::scene::Scene;
use crate::studies::truth::Difference;
use crate::studies::truth::bound::ObjectError;
use crate::studies::truth::flip_tiles::FlipMemory;
use crate::studies::truth::{ColourModel, ReferenceRenderer, ReferenceRequest};

use super::controls::{Shows, View};

/// What to measure: the frame's views as the window drew them.
pub struct Job {
    /// The demo's state generation the frame shows.
    pub generation: u64,
    /// The scene (camera included) the frame was drawn from.
    pub scene: Scene,
    /// Bumped whenever the scene's geometry (objects, meshes, transforms, textures) changes: while it stays, the
    /// worker keeps the geometry it prepared for ray casting.
    pub geometry: u64,
    /// The visible views and their rectangles (x, y, width, height) in `frame`.
    pub views: Vec<(View, [u32; 4])>,
    /// The window's pixels before the UI overlay.
    pub frame: Rgba8Image,
    /// Reference samples per pixel side: 1 (pixel centres) without MSAA, 2 with it.
    pub samples_per_side: u32,
    /// The reference's colour model (the lab's truth).
    pub colour: ColourModel,
    /// FLIP's viewing condition, pixels per degree.
    pub ppd: f64,
    /// Groups of the scene's objects (live planning's tables) to measure each over its own pixels too (for the
    /// plan's verification); empty for none.
    pub groups: Vec<Vec<usize>>,
}

/// One group of objects' error over its own pixels in a view.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GroupError {
    /// FLIP mean and tail over the pixels the reference says the group's objects cover.
    pub error: ObjectError,
    /// How many pixels that is.
    pub pixels: usize,
}

/// One view's error.
#[derive(Clone)]
pub struct ViewError {
    /// Mean FLIP over the view.
    pub flip: f64,
    /// The FLIP map (magma: black no error, yellow-white 1), the view's size.
    pub map: Rgba8Image,
    /// Per group of the job's: its error over its own pixels (zero pixels where it covers none).
    pub groups: Vec<GroupError>,
}

/// The errors of one frame's views (`None` for a view that showed an error map, not a render).
pub struct Measured {
    /// The generation measured.
    pub generation: u64,
    /// Per visible view.
    pub views: Vec<Option<ViewError>>,
    /// Seconds the measurement took.
    pub seconds: f64,
}

/// What the worker sends: each view's error as soon as it is measured (so a label shows it while the next view
/// is measured), then the whole measurement.
enum Report {
    View(PartialView),
    Done(Result<Measured, String>),
}

/// One view's error, measured before the rest of its frame's views.
pub struct PartialView {
    /// The generation measured.
    pub generation: u64,
    /// Which visible view.
    pub view: usize,
    /// Its error.
    pub error: ViewError,
}

/// The worker thread and its channels.
pub struct Measurer {
    jobs: Option<Sender<Job>>,
    reports: Receiver<Report>,
    /// Views measured, taken off the channel, not yet handed out by [`Measurer::take_views`].
    views: Vec<PartialView>,
    /// A result taken off the channel, not yet handed out by [`Measurer::poll`].
    arrived: Option<Result<Measured, String>>,
    busy: bool,
}

impl Measurer {
    /// Starts the worker (a thread that sleeps until a job comes).
    pub fn new() -> Self {
        let (jobs, inbox) = mpsc::channel::<Job>();
        let (outbox, reports) = mpsc::channel();
        let spawned = std::thread::Builder::new().name("shadelab-measure".into()).spawn(move || {
            let cores = std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get);
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(cores)
                .thread_name(|i| format!("shadelab-measure-{i}"))
                .build();
            let mut prepared: Option<(u64, ReferenceRenderer)> = None;
            // The last references rendered, by what they depend on: a view whose scene and model did not change
            // (another view's variant did, or its own interpolation) is measured against the one it had.
            let mut rendered = Rendered::default();
            // Per visible view: its last measurement, whose unchanged tiles keep their FLIP.
            let mut memories = Vec::new();
            while let Ok(job) = inbox.recv() {
                let report = |view: usize, error: &ViewError| {
                    let partial = PartialView { generation: job.generation, view, error: error.clone() };
                    // A window gone is seen by the send below.
                    let _ = outbox.send(Report::View(partial));
                };
                let result = match &pool {
                    Ok(pool) => pool.install(|| {
                        let renderer = match prepared.take() {
                            Some((geometry, mut r)) if geometry == job.geometry => {
                                r.restage(&job.scene);
                                r
                            }
                            _ => ReferenceRenderer::new(&job.scene),
                        };
                        let result = measure(&job, &renderer, &mut memories, &mut rendered, &report);
                        prepared = Some((job.geometry, renderer));
                        result
                    }),
                    Err(e) => Err(format!("cannot start the measuring thread pool: {e}")),
                };
                if outbox.send(Report::Done(result)).is_err() {
                    break;
                }
            }
        });
        if let Err(e) = &spawned {
            log::warn!("cannot start the error measurement thread ({e}); views show no FLIP");
        }
        Self { jobs: spawned.ok().map(|_| jobs), reports, views: Vec::new(), arrived: None, busy: false }
    }

    /// Takes what the worker has sent off the channel.
    fn receive(&mut self) {
        while let Ok(report) = self.reports.try_recv() {
            match report {
                Report::View(v) => self.views.push(v),
                Report::Done(result) => self.arrived = Some(result),
            }
        }
    }

    /// Whether a job is being measured (one whose result has arrived is not).
    pub fn busy(&mut self) -> bool {
        if self.busy {
            self.receive();
        }
        self.busy && self.arrived.is_none()
    }

    /// Whether views measured ahead of their job's end wait to be taken (a frame should show them).
    pub fn has_views(&mut self) -> bool {
        self.receive();
        !self.views.is_empty()
    }

    /// The views measured since the last call, each as soon as it was (before its job's result).
    pub fn take_views(&mut self) -> Vec<PartialView> {
        self.receive();
        std::mem::take(&mut self.views)
    }

    /// Hands over a job (call only when not busy).
    pub fn submit(&mut self, job: Job) {
        if let Some(jobs) = &self.jobs {
            self.busy = jobs.send(job).is_ok();
        }
    }

    /// The finished job's result, if one finished (take its views first: they were sent before it).
    pub fn poll(&mut self) -> Option<Result<Measured, String>> {
        self.receive();
        let result = self.arrived.take()?;
        self.busy = false;
        Some(result)
    }
}

impl Default for Measurer {
    fn default() -> Self {
        Self::new()
    }
}

/// What an exact reference of a scene depends on: everything but the rasteriser's own choices (variants'
/// interpolations, tessellations of shapes, which are ray cast as the surfaces they approximate, and the lights
/// dropped for the rasteriser). Meshes from files and textures are compared by identity, held so that no other
/// can take their address.
#[derive(Clone)]
struct SceneKey {
    text: String,
    meshes: Vec<Option<std::sync::Arc<crate::model::scene::Mesh>>>,
    textures: Vec<std::sync::Arc<crate::model::scene::Texture>>,
}

impl SceneKey {
    fn of(scene: &Scene) -> Self {
        use std::fmt::Write as _;
        let mut text = format!("{:?}|{:?}|{:?}|{:?}", scene.camera, scene.ambient, scene.background, scene.lights);
        let mut meshes = Vec::new();
        let mut textures = Vec::new();
        for o in &scene.objects {
            let _ = write!(
                text,
                "|{:?}|{:?}|{:?}|{:?}|{:?}",
                o.transform,
                o.material,
                o.variant.reflection,
                o.shape.map(|s| s.0),
                o.normals
            );
            meshes.push(o.shape.is_none().then(|| o.mesh.clone()));
            for t in [&o.texture, &o.maps.ambient, &o.maps.emission, &o.maps.normal] {
                let _ = write!(text, "|{}", t.is_some());
                textures.extend(t.iter().cloned());
            }
        }
        Self { text, meshes, textures }
    }

    fn same(&self, other: &Self) -> bool {
        use std::sync::Arc;
        self.text == other.text
            && self.meshes.len() == other.meshes.len()
            && self.meshes.iter().zip(&other.meshes).all(|(a, b)| match (a, b) {
                (Some(a), Some(b)) => Arc::ptr_eq(a, b),
                (None, None) => true,
                _ => false,
            })
            && self.textures.len() == other.textures.len()
            && self.textures.iter().zip(&other.textures).all(|(a, b)| Arc::ptr_eq(a, b))
    }
}

/// References kept between measurements (the most recent few).
#[derive(Default)]
struct Rendered {
    kept: Vec<(SceneKey, ReferenceRequest, std::sync::Arc<crate::studies::truth::Reference>)>,
}

/// How many references are kept.
const KEPT_REFERENCES: usize = 4;

impl Rendered {
    /// The reference of `scene` for `request`: the one kept, or `render`'s (then kept).
    fn get(
        &mut self,
        scene: &SceneKey,
        request: ReferenceRequest,
        render: impl FnOnce() -> crate::studies::truth::Reference,
    ) -> std::sync::Arc<crate::studies::truth::Reference> {
        if let Some((_, _, r)) = self.kept.iter().find(|(k, q, _)| *q == request && k.same(scene)) {
            return r.clone();
        }
        let r = std::sync::Arc::new(render());
        self.kept.push((scene.clone(), request, r.clone()));
        if self.kept.len() > KEPT_REFERENCES {
            self.kept.remove(0);
        }
        r
    }
}

/// Measures every view that shows its render; one reference per reflection model and term set. `memories` holds
/// each view's last measurement (and takes this one's): only what changed in a view is measured again. Each
/// view's error goes to `report` as soon as it is measured.
fn measure(
    job: &Job,
    renderer: &ReferenceRenderer,
    memories: &mut Vec<Option<FlipMemory>>,
    rendered: &mut Rendered,
    report: &dyn Fn(usize, &ViewError),
) -> Result<Measured, String> {
    memories.resize_with(job.views.len(), || None);
    let start = std::time::Instant::now();
    let scene = SceneKey::of(&job.scene);
    let mut views = Vec::new();
    for &(view, rect) in &job.views {
        if view.shows != Shows::Image || rect[0] + rect[2] > job.frame.width || rect[1] + rect[3] > job.frame.height {
            views.push(None);
            continue;
        }
        // The reference does not depend on the interpolation: key it by the model alone.
        let request = ReferenceRequest {
            reflection: view.variant.reflection,
            terms: view.terms,
            width: rect[2],
            height: rect[3],
            samples_per_side: job.samples_per_side,
            colour: job.colour,
        };
        let reference = rendered.get(&scene, request, || {
            let began = std::time::Instant::now();
            let r = renderer.render(&request);
            log::debug!("the exact reference of view {} took {:.3} s", views.len(), began.elapsed().as_secs_f64());
            r
        });
        let test = FloatImage::from_srgb8(&job.frame.crop(rect));
        let began = std::time::Instant::now();
        let i = views.len();
        let (difference, kept) = Difference::reusing(&reference.image, &test, memories[i].as_ref(), job.ppd)
            .map_err(|e| format!("{e:#}"))?;
        memories[i] = Some(difference.memory());
        let map = &reference.objects;
        let groups = job
            .groups
            .iter()
            .map(|objects| {
                let m = difference.measure(Some(&|p: usize| map.object(p).is_some_and(|o| objects.contains(&o))));
                GroupError { error: m.object_error(), pixels: m.pixels }
            })
            .collect();
        let error = ViewError { flip: difference.measure(None).flip, map: difference.flip_map_png(), groups };
        report(i, &error);
        views.push(Some(error));
        log::debug!("FLIP of view {i} took {:.3} s ({kept} tiles unchanged)", began.elapsed().as_secs_f64());
    }
    Ok(Measured { generation: job.generation, views, seconds: start.elapsed().as_secs_f64() })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::shading::{Interpolation, Reflection, Terms, Variant};

    #[test]
    fn a_view_equal_to_its_reference_measures_zero_and_a_black_one_does_not() {
        let scene = Scene::default_scene();
        let request = ReferenceRequest {
            reflection: Reflection::Phong,
            terms: Terms::ALL,
            width: 48,
            height: 32,
            samples_per_side: 1,
            colour: ColourModel::Rgb,
        };
        let exact = ReferenceRenderer::new(&scene).render(&request).image.to_srgb8();
        // Two views side by side: the exact image, then black.
        let mut frame = Rgba8Image { width: 96, height: 32, pixels: vec![0; 96 * 32 * 4] };
        for y in 0..32 {
            for x in 0..48 {
                let i = 4 * (y * 96 + x) as usize;
                frame.pixels[i..i + 4].copy_from_slice(&exact.get(x, y));
            }
        }
        let view = View {
            variant: Variant::new(Interpolation::Phong, Reflection::Phong),
            terms: Terms::ALL,
            shows: Shows::Image,
        };
        let job = Job {
            generation: 7,
            geometry: 0,
            scene,
            views: vec![
                (view, [0, 0, 48, 32]),
                (view, [48, 0, 48, 32]),
                (View { shows: Shows::ErrorOf(0), ..view }, [0, 0, 48, 32]),
            ],
            frame,
            samples_per_side: 1,
            colour: ColourModel::Rgb,
            ppd: crate::studies::truth::bound::DEFAULT_PPD,
            groups: vec![vec![0], vec![1], vec![0, 1]],
        };
        let spectral = Job {
            colour: ColourModel::Spectral,
            generation: 8,
            frame: job.frame.clone(),
            scene: job.scene.clone(),
            views: job.views.clone(),
            groups: job.groups.clone(),
            ..job
        };
        let mut measurer = Measurer::new();
        measurer.submit(job);
        assert!(measurer.busy());
        let measured = loop {
            if let Some(r) = measurer.poll() {
                break r.unwrap();
            }
            std::thread::sleep(std::time::Duration::from_millis(5));
        };
        assert!(!measurer.busy());
        assert_eq!(measured.generation, 7);
        // Each measured view was sent ahead of the whole result, as it was measured.
        let ahead = measurer.take_views();
        assert_eq!(ahead.iter().map(|v| (v.generation, v.view)).collect::<Vec<_>>(), [(7, 0), (7, 1)]);
        for v in &ahead {
            assert_eq!(Some(v.error.flip), measured.views[v.view].as_ref().map(|e| e.flip));
        }
        assert!(!measurer.has_views(), "taken");
        let exact = measured.views[0].as_ref().unwrap();
        let black = measured.views[1].as_ref().unwrap();
        assert!(exact.flip < 0.01, "the reference against itself: {}", exact.flip);
        assert!(black.flip > 0.1, "black against the reference: {}", black.flip);
        assert_eq!((black.map.width, black.map.height), (48, 32));
        assert!(measured.views[2].is_none(), "an error view is not measured");
        // Each group over its own pixels: the sphere and the floor each cover some of the view, both together the
        // two (their shares of the black view's FLIP add up to it less the background's, black against the
        // scene's near-black background, a third of this small view).
        let [sphere, floor, both] = black.groups[..] else { panic!("three groups: {:?}", black.groups) };
        assert!(sphere.pixels > 0 && floor.pixels > 0 && both.pixels == sphere.pixels + floor.pixels);
        let share = |g: GroupError| g.error.mean * g.pixels as f64 / (48.0 * 32.0);
        assert!((share(both) - share(sphere) - share(floor)).abs() < 1e-9);
        assert!(share(both) > 0.5 * black.flip && share(both) < black.flip, "{both:?} of {}", black.flip);
        assert!(black.groups.iter().all(|g| g.error.mean > 0.1 && g.error.tail >= g.error.mean), "{:?}", black.groups);
        assert!(exact.groups.iter().all(|g| g.error.mean < 0.01), "{:?}", exact.groups);
        // Against the spectral truth the RGB reference itself has an error: the default scene's blue light on its
        // red sphere is a product RGB only approximates.
        measurer.submit(spectral);
        let measured = loop {
            if let Some(r) = measurer.poll() {
                break r.unwrap();
            }
            std::thread::sleep(std::time::Duration::from_millis(5));
        };
        let rgb_exact = measured.views[0].as_ref().unwrap().flip;
        assert!(rgb_exact > exact.flip && rgb_exact < 0.05, "{rgb_exact} against {}", exact.flip);
    }

    #[test]
    fn a_reference_is_rendered_again_only_when_what_it_depends_on_changed() {
        let scene = Scene::default_scene();
        let request = ReferenceRequest {
            reflection: Reflection::Phong,
            terms: Terms::ALL,
            width: 8,
            height: 6,
            samples_per_side: 1,
            colour: ColourModel::Rgb,
        };
        let renderer = ReferenceRenderer::new(&scene);
        let mut rendered = Rendered::default();
        let renders = std::cell::Cell::new(0);
        let mut get = |scene: &Scene, request: ReferenceRequest| {
            rendered.get(&SceneKey::of(scene), request, || {
                renders.set(renders.get() + 1);
                renderer.render(&request)
            });
            renders.get()
        };
        assert_eq!(get(&scene, request), 1);
        assert_eq!(get(&scene, request), 1, "the same scene and request: kept");
        let mut planned = scene.clone();
        planned.objects[0].variant.interpolation = Some(Interpolation::Gouraud);
        planned.objects[0].retessellate(16);
        planned.objects[0].raster_lights = 1;
        assert_eq!(get(&planned, request), 1, "interpolation, a shape's tessellation, dropped lights: kept");
        assert_eq!(get(&scene, ReferenceRequest { reflection: Reflection::BlinnPhong, ..request }), 2);
        let mut moved = scene.clone();
        moved.camera.position.x += 0.01;
        assert_eq!(get(&moved, request), 3, "the camera moved");
        let mut tinted = scene.clone();
        tinted.objects[1].material.diffuse.x *= 0.5;
        assert_eq!(get(&tinted, request), 4, "a material changed");
        let mut modelled = scene.clone();
        modelled.objects[0].shape = None;
        let copy = std::sync::Arc::new((*modelled.objects[0].mesh).clone());
        assert_eq!(get(&modelled, request), 5, "a mesh from a file");
        assert_eq!(get(&modelled, request), 5);
        modelled.objects[0].mesh = copy;
        assert_eq!(get(&modelled, request), 6, "another mesh, however alike, is another mesh");
    }
}
