//! What the demo's keys and mouse do, as plain state: the variants of up to four viewports, the term mask, the
//! layout, the orbit camera. No window or GPU here, so it is tested directly.

use glam::{Vec2, Vec3};

use crate::model::scene::Camera;
use crate::model::shading::{InterpSpace, Interpolation, Reflection, Terms, Variant};
use crate::studies::truth::ColourModel;

/// How the window is split.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Layout {
    /// One view.
    Single,
    /// Two views side by side.
    Halves,
    /// Three views side by side (flat, Gouraud, Phong by default).
    Thirds,
    /// Four views in a 2 × 2 grid.
    Quarters,
}

impl Layout {
    /// Number of views.
    pub fn count(self) -> usize {
        match self {
            Self::Single => 1,
            Self::Halves => 2,
            Self::Thirds => 3,
            Self::Quarters => 4,
        }
    }

    /// The layout with `n` views.
    pub fn with_count(n: usize) -> Option<Self> {
        [Self::Single, Self::Halves, Self::Thirds, Self::Quarters].into_iter().find(|l| l.count() == n)
    }

    fn next(self) -> Self {
        Self::with_count(self.count() % 4 + 1).expect("1 to 4 views")
    }

    /// The view under window point `at` in a `width` × `height` window, with its rectangle.
    pub fn view_at(self, width: u32, height: u32, at: Vec2) -> Option<(usize, [u32; 4])> {
        self.viewports(width, height).into_iter().enumerate().find(|(_, r)| contains(*r, at))
    }

    /// Pixel rectangles (x, y, width, height) of the views in a `width` × `height` window. Views have equal
    /// sizes, so one camera aspect fits them all.
    pub fn viewports(self, width: u32, height: u32) -> Vec<[u32; 4]> {
        let (cols, rows) = match self {
            Self::Single => (1, 1),
            Self::Halves => (2, 1),
            Self::Thirds => (3, 1),
            Self::Quarters => (2, 2),
        };
        let (w, h) = ((width / cols).max(1), (height / rows).max(1));
        (0..rows).flat_map(|r| (0..cols).map(move |c| [c * w, r * h, w, h])).collect()
    }
}

/// What a view shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shows {
    /// Its own render.
    Image,
    /// The FLIP error map of view N's render against the exact reference.
    ErrorOf(usize),
}

/// One view: its variant, the terms it draws, and what it shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct View {
    /// Interpolation and reflection model.
    pub variant: Variant,
    /// Which terms of the equation are drawn.
    pub terms: Terms,
    /// Its render or another view's error map.
    pub shows: Shows,
}

impl View {
    fn new(variant: Variant) -> Self {
        Self { variant, terms: Terms::ALL, shows: Shows::Image }
    }
}

/// Whether window point `at` lies in the pixel rectangle `r` (x, y, width, height).
pub fn contains(r: [u32; 4], at: Vec2) -> bool {
    at.x >= r[0] as f32 && at.x < (r[0] + r[2]) as f32 && at.y >= r[1] as f32 && at.y < (r[1] + r[3]) as f32
}

/// Something a key asks for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Action {
    /// Next interpolation in the focused view.
    CycleInterpolation,
    /// Next reflection model in the focused view.
    CycleReflection,
    /// Switch one term of the equation on or off in the focused view.
    ToggleTerm(Terms),
    /// Show the focused view's render, or the error map of the next view in turn.
    CycleShows,
    /// Show or hide the per-view labels.
    ToggleLabels,
    /// Show or hide the lab panel.
    TogglePanel,
    /// Put the camera back where the scene's is.
    ResetCamera,
    /// Interpolate in screen space (the lecture's scanline formulas) or perspective-correctly.
    ToggleSpace,
    /// Measure the views against the RGB or the spectral reference.
    ToggleTruth,
    /// 1, 2, 3, 4 views.
    CycleLayout,
    /// Double (+1) or halve (−1) the tessellation of procedural shapes.
    Tessellation(i32),
    /// Multiply m_shi of every material.
    Shininess(f32),
    /// Add to the roughness of every material.
    Roughness(f32),
    /// Orbit the first light around the vertical axis (radians) or raise it (world units).
    MoveLight {
        /// Turn about +Y.
        turn: f32,
        /// Raise along +Y.
        lift: f32,
    },
    /// Save the next frame as a PNG.
    Screenshot,
    /// Save the scene as declared and edited (never live planning's choices) as a scene file.
    SaveScene,
    /// Save live planning's plan (the scene as drawn) as a scene file.
    SavePlan,
    /// Print the key bindings.
    Help,
    /// Close the window.
    Quit,
}

/// The key bindings, as `shadelab demo` prints them.
pub const HELP: &str = "\
keys: F1 lab panel | L labels | I interpolation | R reflection | A D S ambient/diffuse/specular terms
      E error map (this view: its render, then each view's FLIP error in turn) | V 1-2-3-4 views
      N screen-space / perspective-correct interpolation | T RGB / spectral truth | C camera reset
      + - tessellation | [ ] shininess | , . roughness | arrows move light 0
      P screenshot | W save the edited scene | H help | Esc quit
mouse: left-drag orbit | right-drag pan | wheel zoom | click an object: select it for the panel's material
       editor (views: the one under the cursor takes I, R, A, D, S and E)";

/// The action of a key, by its text (letters, digits, symbols) or a named key ("Left", "Escape").
pub fn action_for_key(key: &str) -> Option<Action> {
    Some(match key {
        "i" | "I" => Action::CycleInterpolation,
        "r" | "R" => Action::CycleReflection,
        "a" | "A" => Action::ToggleTerm(Terms::AMBIENT),
        "d" | "D" => Action::ToggleTerm(Terms::DIFFUSE),
        "s" | "S" => Action::ToggleTerm(Terms::SPECULAR),
        "v" | "V" => Action::CycleLayout,
        "e" | "E" => Action::CycleShows,
        "l" | "L" => Action::ToggleLabels,
        "c" | "C" => Action::ResetCamera,
        "F1" => Action::TogglePanel,
        "n" | "N" => Action::ToggleSpace,
        "t" | "T" => Action::ToggleTruth,
        "+" | "=" => Action::Tessellation(1),
        "-" | "_" => Action::Tessellation(-1),
        "]" => Action::Shininess(2.0),
        "[" => Action::Shininess(0.5),
        "." => Action::Roughness(0.05),
        "," => Action::Roughness(-0.05),
        "Left" => Action::MoveLight { turn: -0.2, lift: 0.0 },
        "Right" => Action::MoveLight { turn: 0.2, lift: 0.0 },
        "Up" => Action::MoveLight { turn: 0.0, lift: 0.5 },
        "Down" => Action::MoveLight { turn: 0.0, lift: -0.5 },
        "p" | "P" => Action::Screenshot,
        "w" | "W" => Action::SaveScene,
        "h" | "H" => Action::Help,
        "Escape" | "q" | "Q" => Action::Quit,
        _ => return None,
    })
}

fn next<T: Copy + PartialEq>(all: &[T], current: T) -> T {
    let i = all.iter().position(|&v| v == current).unwrap_or(0);
    all[(i + 1) % all.len()]
}

/// The orbit camera: the scene's camera until the user moves it.
#[derive(Debug, Clone, Copy)]
pub struct Orbit {
    base: Camera,
    yaw: f32,
    pitch: f32,
    distance: f32,
    /// The distance it started at.
    start: f32,
    target: Vec3,
    moved: bool,
}

impl Orbit {
    /// An orbit around the camera's target that starts exactly at the camera.
    pub fn new(camera: Camera) -> Self {
        let offset = camera.position - camera.target;
        let distance = offset.length().max(1e-3);
        Self {
            base: camera,
            yaw: offset.x.atan2(offset.z),
            pitch: (offset.y / distance).clamp(-1.0, 1.0).asin(),
            distance,
            start: distance,
            target: camera.target,
            moved: false,
        }
    }

    /// Rotates by a mouse drag of `delta` pixels.
    pub fn rotate(&mut self, delta: Vec2) {
        self.yaw -= delta.x * 0.01;
        self.pitch = (self.pitch + delta.y * 0.01).clamp(-1.5, 1.5);
        self.moved = true;
    }

    /// Moves the target in the view plane by a drag of `delta` pixels.
    pub fn pan(&mut self, delta: Vec2) {
        let camera = self.camera();
        let forward = (camera.target - camera.position).normalize();
        let right = forward.cross(camera.up).normalize();
        let up = right.cross(forward);
        self.target += (-right * delta.x + up * delta.y) * self.distance * 0.002;
        self.moved = true;
    }

    /// Zooms by wheel `steps` (positive: closer).
    /// Moves towards the target by `steps` wheel steps (out for negative ones): in to twice the near plane, out to
    /// a hundred times the starting distance, however tight the scene's far plane (a model file's is framed just
    /// past the model): the far plane moves out with the camera ([`Orbit::camera`]).
    pub fn zoom(&mut self, steps: f32) {
        let farthest = (self.base.far * 0.5).max(self.start * 100.0);
        self.distance = (self.distance * 0.9f32.powf(steps)).clamp(self.base.near * 2.0, farthest);
        self.moved = true;
    }

    /// The camera to render with.
    pub fn camera(&self) -> Camera {
        if !self.moved {
            return self.base;
        }
        let direction =
            Vec3::new(self.pitch.cos() * self.yaw.sin(), self.pitch.sin(), self.pitch.cos() * self.yaw.cos());
        // Zoomed out past the start, the far plane keeps what it held there.
        let far = self.base.far + (self.distance - self.start).max(0.0);
        Camera { position: self.target + direction * self.distance, target: self.target, far, ..self.base }
    }
}

/// The demo's interactive state.
#[derive(Debug, Clone)]
pub struct Controls {
    /// The four possible views (the layout shows the first 1 to 4).
    pub views: [View; 4],
    /// Where every view interpolates.
    pub space: InterpSpace,
    /// What the views' errors are measured against: the RGB reference, or the spectral one (light carried per
    /// wavelength, so the error includes what RGB itself costs).
    pub truth: ColourModel,
    /// How the window is split.
    pub layout: Layout,
    /// The view that takes interpolation and reflection keys.
    pub focus: usize,
}

impl Controls {
    /// Starts with `first` in view 0; further views compare interpolations (flat, Gouraud, Phong) and then a
    /// physical model, unless `compare` names them.
    pub fn new(first: Variant, compare: &[Variant]) -> Self {
        let r = first.reflection;
        let mut views = [
            first,
            Variant::new(Interpolation::Gouraud, r),
            Variant::new(Interpolation::Phong, r),
            Variant::new(Interpolation::Phong, Reflection::CookTorrance),
        ]
        .map(View::new);
        for (slot, v) in views.iter_mut().zip(compare) {
            slot.variant = *v;
        }
        let layout = Layout::with_count(compare.len().max(1)).unwrap_or(Layout::Quarters);
        Self { views, space: InterpSpace::Perspective, truth: ColourModel::Rgb, layout, focus: 0 }
    }

    /// The visible views.
    pub fn visible(&self) -> &[View] {
        &self.views[..self.layout.count()]
    }

    /// The focused view's index (within the visible ones).
    pub fn focused(&self) -> usize {
        self.focus.min(self.layout.count() - 1)
    }

    /// Applies the actions that only change this state; returns whether it handled `action`.
    pub fn apply(&mut self, action: Action) -> bool {
        let count = self.layout.count();
        let view = &mut self.views[self.focused()];
        let v = &mut view.variant;
        match action {
            Action::CycleInterpolation => v.interpolation = next(Interpolation::ALL, v.interpolation),
            Action::CycleReflection => v.reflection = next(Reflection::ALL, v.reflection),
            Action::ToggleTerm(t) => view.terms = Terms::from_bits(view.terms.bits() ^ t.bits()),
            Action::CycleShows => {
                view.shows = match view.shows {
                    Shows::Image => Shows::ErrorOf(0),
                    Shows::ErrorOf(i) if i + 1 < count => Shows::ErrorOf(i + 1),
                    Shows::ErrorOf(_) => Shows::Image,
                }
            }
            Action::ToggleSpace => {
                self.space = match self.space {
                    InterpSpace::Perspective => InterpSpace::Screen,
                    InterpSpace::Screen => InterpSpace::Perspective,
                }
            }
            Action::ToggleTruth => {
                self.truth = match self.truth {
                    ColourModel::Rgb => ColourModel::Spectral,
                    ColourModel::Spectral => ColourModel::Rgb,
                }
            }
            Action::CycleLayout => {
                self.layout = self.layout.next();
                if self.layout == Layout::Thirds {
                    let r = self.views[0].variant.reflection;
                    for (slot, &i) in self.views.iter_mut().zip(Interpolation::ALL) {
                        slot.variant = Variant::new(i, r);
                    }
                }
                // A view cannot show the error of a view the layout hides.
                let count = self.layout.count();
                for view in &mut self.views {
                    if matches!(view.shows, Shows::ErrorOf(i) if i >= count) {
                        view.shows = Shows::Image;
                    }
                }
            }
            _ => return false,
        }
        true
    }

    /// A one-line description of the views for the window title.
    pub fn describe(&self) -> String {
        let views: Vec<String> = self
            .visible()
            .iter()
            .map(|v| match v.shows {
                Shows::Image if v.terms == Terms::ALL => v.variant.to_string(),
                Shows::Image => format!("{} [{}]", v.variant, v.terms),
                Shows::ErrorOf(i) => format!("error of view {i}"),
            })
            .collect();
        let space = if self.space == InterpSpace::Screen { " screen-space" } else { "" };
        let truth = if self.truth == ColourModel::Spectral { " (against the spectral truth)" } else { "" };
        format!("{}{space}{truth}", views.join(" | "))
    }

    /// Applies a view setting by name, as the panel and the script's `set view.N.…` make it:
    /// `view.N.interp NAME`, `view.N.reflect NAME`, `view.N.terms all|ambient,diffuse,specular`,
    /// `view.N.shows image|error M`, `views COUNT`, `space perspective|screen`, `truth rgb|spectral`.
    pub fn set(&mut self, path: &str, values: &[&str]) -> Result<(), String> {
        let one = || match values {
            [v] => Ok(*v),
            _ => Err(format!("`{path}` takes one value, got {values:?}")),
        };
        let parts: Vec<&str> = path.split('.').collect();
        match parts.as_slice() {
            ["views"] => {
                let n = one()?.parse::<usize>().ok().and_then(Layout::with_count);
                self.layout = n.ok_or(format!("`{path}` takes 1 to 4"))?;
                for view in &mut self.views {
                    if matches!(view.shows, Shows::ErrorOf(i) if i >= self.layout.count()) {
                        view.shows = Shows::Image;
                    }
                }
            }
            ["space"] => self.space = one()?.parse().map_err(|e| format!("`{path}`: {e}"))?,
            ["truth"] => self.truth = one()?.parse().map_err(|e| format!("`{path}`: {e}"))?,
            ["view", index, field] => {
                let count = self.layout.count();
                let i = index.parse::<usize>().ok().filter(|&i| i < count);
                let i = i.ok_or(format!("`{path}`: the window shows views 0 to {}", count - 1))?;
                let view = &mut self.views[i];
                match *field {
                    "interp" => view.variant.interpolation = one()?.parse().map_err(|e| format!("`{path}`: {e}"))?,
                    "reflect" => view.variant.reflection = one()?.parse().map_err(|e| format!("`{path}`: {e}"))?,
                    "terms" => view.terms = one()?.parse().map_err(|e| format!("`{path}`: {e}"))?,
                    "shows" => {
                        view.shows = match values {
                            ["image"] => Shows::Image,
                            ["error", j] => match j.parse::<usize>() {
                                Ok(j) if j < count => Shows::ErrorOf(j),
                                _ => return Err(format!("`{path} error N`: N is a view, 0 to {}", count - 1)),
                            },
                            _ => return Err(format!("`{path}` takes `image` or `error N`")),
                        }
                    }
                    _ => return Err(format!("unknown view setting `{path}`; valid: interp, reflect, terms, shows")),
                }
            }
            _ => return Err(format!("unknown setting `{path}`")),
        }
        Ok(())
    }

    /// Whether `path` names a view setting (for [`Controls::set`]) rather than a scene one.
    pub fn is_view_setting(path: &str) -> bool {
        path == "views" || path == "space" || path == "truth" || path.starts_with("view.")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_cycle_every_variant_and_toggle_terms() {
        let mut c = Controls::new(Variant::default(), &[]);
        let mut seen = std::collections::HashSet::new();
        for _ in Interpolation::ALL {
            for _ in Reflection::ALL {
                seen.insert(c.visible()[0].variant);
                assert!(c.apply(action_for_key("r").unwrap()));
            }
            c.apply(action_for_key("i").unwrap());
        }
        assert_eq!(seen.len(), Variant::all().count(), "I and R reach every variant");
        c.apply(action_for_key("s").unwrap());
        assert_eq!(c.views[0].terms, Terms::ALL.without(Terms::SPECULAR));
        c.apply(action_for_key("S").unwrap());
        assert_eq!(c.views[0].terms, Terms::ALL);
        c.apply(action_for_key("n").unwrap());
        assert_eq!(c.space, InterpSpace::Screen);
        assert!(c.describe().ends_with("screen-space"), "{}", c.describe());
        c.apply(action_for_key("N").unwrap());
        assert_eq!(c.space, InterpSpace::Perspective);
        c.apply(action_for_key("t").unwrap());
        assert_eq!(c.truth, ColourModel::Spectral);
        assert!(c.describe().ends_with("(against the spectral truth)"), "{}", c.describe());
        c.set("truth", &["rgb"]).unwrap();
        assert_eq!(c.truth, ColourModel::Rgb);
        assert!(c.set("truth", &["cmyk"]).unwrap_err().contains("give rgb or spectral"));
        assert!(Controls::is_view_setting("truth"));
    }

    #[test]
    fn layouts_tile_the_window_with_equal_views() {
        for layout in [Layout::Single, Layout::Halves, Layout::Thirds, Layout::Quarters] {
            let views = layout.viewports(800, 600);
            assert_eq!(views.len(), layout.count());
            assert!(views.iter().all(|v| v[2] == views[0][2] && v[3] == views[0][3]));
            assert!(views.iter().all(|v| v[0] + v[2] <= 800 && v[1] + v[3] <= 600));
        }
        let mut c = Controls::new(Variant::default(), &[]);
        c.apply(Action::CycleLayout);
        c.apply(Action::CycleLayout);
        assert_eq!(c.layout, Layout::Thirds);
        assert_eq!(c.visible().iter().map(|v| v.variant.interpolation).collect::<Vec<_>>(), Interpolation::ALL);
    }

    #[test]
    fn view_settings_by_name_and_the_error_view_cycle() {
        let mut c = Controls::new(Variant::default(), &[]);
        c.set("views", &["3"]).unwrap();
        c.set("view.2.reflect", &["cook-torrance"]).unwrap();
        assert_eq!(c.views[2].variant.reflection, Reflection::CookTorrance);
        c.set("view.1.terms", &["diffuse,specular"]).unwrap();
        assert_eq!(c.views[1].terms, Terms::DIFFUSE.with(Terms::SPECULAR));
        c.set("view.0.shows", &["error", "2"]).unwrap();
        assert_eq!(c.views[0].shows, Shows::ErrorOf(2));
        for (path, values, says) in [
            ("view.3.interp", &["phong"][..], "views 0 to 2"),
            ("view.0.shows", &["error", "3"], "0 to 2"),
            ("views", &["5"], "1 to 4"),
            ("view.0.reflect", &["mirror"], "view.0.reflect"),
            ("view.0.zoom", &["1"], "unknown view setting"),
        ] {
            let e = c.set(path, values).unwrap_err();
            assert!(e.contains(says), "{path}: {e}");
        }
        // Fewer views: an error view of a hidden view falls back to the render.
        c.set("views", &["2"]).unwrap();
        assert_eq!(c.views[0].shows, Shows::Image);
        c.focus = 1;
        let cycle: Vec<Shows> = (0..3)
            .map(|_| {
                c.apply(Action::CycleShows);
                c.views[1].shows
            })
            .collect();
        assert_eq!(cycle, [Shows::ErrorOf(0), Shows::ErrorOf(1), Shows::Image]);
        assert!(Controls::is_view_setting("view.0.interp") && !Controls::is_view_setting("object.x.interp"));
    }

    #[test]
    fn the_orbit_starts_exactly_at_the_scene_camera_and_keeps_its_distance() {
        let camera = Camera::default();
        let mut orbit = Orbit::new(camera);
        assert_eq!(orbit.camera(), camera, "an untouched orbit must render exactly the scene's camera");
        orbit.rotate(Vec2::new(0.0, 0.0));
        let moved = orbit.camera();
        assert!((moved.position - camera.position).length() < 1e-4, "a zero drag moved the camera");
        orbit.rotate(Vec2::new(120.0, -40.0));
        let d = (orbit.camera().position - camera.target).length();
        assert!((d - (camera.position - camera.target).length()).abs() < 1e-4);
        orbit.zoom(3.0);
        assert!((orbit.camera().position - camera.target).length() < d);
        // A framed model's far plane lies just past it: zooming out still moves out, and the far plane follows.
        let tight = Camera { far: (camera.position - camera.target).length() * 1.2, ..camera };
        let mut orbit = Orbit::new(tight);
        orbit.zoom(-20.0);
        let out = orbit.camera();
        let d = (out.position - out.target).length();
        assert!(d > 5.0 * (camera.position - camera.target).length(), "zoomed out: {d}");
        assert!(out.far - d >= tight.far - (camera.position - camera.target).length() - 1e-3, "{out:?}");
    }
}
