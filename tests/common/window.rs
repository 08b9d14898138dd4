//! The demo on a display — X (the session's, or an Xvfb the test starts and stops) or Wayland (a headless weston
//! the test starts) — run as a process with its exit summary checked, and headless renders to compare its
//! screenshots with.

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

use shadelab::gpu::capture::{HeadlessRenderer, RenderRequest};

use shadelab::model::image::Rgba8Image;
use shadelab::model::scene::Scene;
use shadelab::model::shading::Variant;

/// A display for the demo: an X display (the session's own or an Xvfb) or a Wayland compositor (a headless
/// weston), stopped when dropped if the test started it.
pub struct Display {
    /// The DISPLAY value, or the WAYLAND_DISPLAY socket's name.
    pub name: String,
    /// The Wayland compositor's XDG_RUNTIME_DIR (where its socket is); `None` on X.
    wayland: Option<PathBuf>,
    server: Option<Child>,
}

impl Display {
    /// Points `command` at this display, and away from any other (a session with both DISPLAY and WAYLAND_DISPLAY
    /// would otherwise open its windows on Wayland whichever the test meant).
    pub fn apply<'a>(&self, command: &'a mut Command) -> &'a mut Command {
        match &self.wayland {
            Some(runtime) => {
                command.env_remove("DISPLAY").env("WAYLAND_DISPLAY", &self.name).env("XDG_RUNTIME_DIR", runtime)
            }
            None => command.env_remove("WAYLAND_DISPLAY").env("DISPLAY", &self.name),
        }
    }
}

impl Drop for Display {
    fn drop(&mut self) {
        if let Some(server) = self.server.as_mut() {
            // SIGTERM lets Xvfb (weston) remove its lock file and socket; SIGKILL would leave them behind.
            let _ = Command::new("kill").args(["-TERM", &server.id().to_string()]).status();
            let start = Instant::now();
            while server.try_wait().ok().flatten().is_none() && start.elapsed() < Duration::from_secs(5) {
                std::thread::sleep(Duration::from_millis(20));
            }
            let _ = server.kill();
            let _ = server.wait();
        }
        if let Some(runtime) = &self.wayland {
            let _ = std::fs::remove_dir_all(runtime);
        }
    }
}

/// Skips the test outside CI when `what` cannot start; under CI=true that is a failure.
fn unavailable(what: &str, fix: &str) -> Option<Display> {
    assert!(!super::under_ci(), "CI=true but {what}; {fix}");
    eprintln!("skipping: {what}");
    None
}

/// The session's X display, or a new Xvfb that picks a free display number itself (`-displayfd`), so parallel
/// tests never share (and kill) one server.
pub fn display() -> Option<Display> {
    if let Some(name) = std::env::var("DISPLAY").ok().filter(|d| !d.is_empty()) {
        return Some(Display { name, wayland: None, server: None });
    }
    let spawned = Command::new("Xvfb")
        .args(["-displayfd", "1", "-screen", "0", "1280x1024x24", "-nolisten", "tcp"])
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn();
    let mut server = match spawned {
        Ok(s) => s,
        Err(e) => return unavailable(&format!("no DISPLAY and Xvfb cannot start ({e})"), "install xvfb"),
    };
    // Xvfb writes the display number once it accepts connections, and closes stdout if it fails.
    let mut line = String::new();
    let stdout = server.stdout.take().expect("piped");
    let read = std::io::BufRead::read_line(&mut std::io::BufReader::new(stdout), &mut line);
    match read.ok().and_then(|_| line.trim().parse::<u32>().ok()) {
        Some(n) => Some(Display { name: format!(":{n}"), wayland: None, server: Some(server) }),
        None => {
            let _ = server.kill();
            let _ = server.wait();
            unavailable("Xvfb did not start", "see `Xvfb -displayfd 1`")
        }
    }
}

/// A new headless weston (its own runtime folder and socket, so parallel tests never share one), for the demo as
/// a native Wayland client.
pub fn wayland() -> Option<Display> {
    let runtime = temp_dir(&format!("wayland-{}", unique()));
    // The compositor refuses a runtime folder others can read.
    std::fs::set_permissions(&runtime, std::os::unix::fs::PermissionsExt::from_mode(0o700)).unwrap();
    let name = "wayland-shadelab".to_string();
    let spawned = Command::new("weston")
        .args(["--backend=headless-backend.so", "--idle-time=0", "--width=1280", "--height=1024"])
        .arg(format!("--socket={name}"))
        .env("XDG_RUNTIME_DIR", &runtime)
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn();
    let mut server = match spawned {
        Ok(s) => s,
        Err(e) => return unavailable(&format!("weston cannot start ({e})"), "install weston"),
    };
    // weston binds its socket once it is set up; clients that connect then are served.
    let socket = runtime.join(&name);
    let start = Instant::now();
    while !socket.exists() {
        if server.try_wait().ok().flatten().is_some() || start.elapsed() > Duration::from_secs(20) {
            let _ = server.kill();
            let _ = server.wait();
            return unavailable("weston did not start", "see `weston --backend=headless-backend.so`");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    Some(Display { name, wayland: Some(runtime), server: Some(server) })
}

/// A number no other call in this process gets.
fn unique() -> usize {
    static NEXT: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed)
}

pub fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("shadelab-window-{name}-{}-{}", std::process::id(), unique()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Runs the demo; without `--labels` in `args` the labels are off, so frames show only the views, and without
/// `--encode` the codes are exact, so frames equal headless PNGs code for code (the window's default is the
/// driver's encode: tests/encode.rs and `under_the_drivers_encode_…` test it).
pub fn demo(display: &Display, dir: &Path, args: &[&str]) -> Output {
    demo_as(display, dir, args, None)
}

/// [`demo`] with the device made to lack what `mask` names (`SHADELAB_DEVICE_MASK`).
pub fn demo_as(display: &Display, dir: &Path, args: &[&str], mask: Option<&str>) -> Output {
    let labels: &[&str] = if args.contains(&"--labels") { &[] } else { &["--labels", "off"] };
    let encode: &[&str] = if args.contains(&"--encode") { &[] } else { &["--encode", "exact"] };
    let mut command = Command::new(env!("CARGO_BIN_EXE_shadelab"));
    display.apply(command.arg("demo").args(labels).args(encode).args(args).current_dir(dir));
    match mask {
        Some(mask) => command.env("SHADELAB_DEVICE_MASK", mask),
        None => command.env_remove("SHADELAB_DEVICE_MASK"),
    };
    let out = command.output().expect("the binary runs");
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "demo {args:?} failed ({}):\n{stdout}\n{stderr}", out.status);
    assert!(stdout.contains(", 0 validation messages"), "{stdout}\n{stderr}");
    out
}

/// The headless render of the default scene.
pub fn headless(variant: Variant, size: (u32, u32)) -> Option<Rgba8Image> {
    headless_of(Scene::default_scene(), variant, size)
}

/// The headless render of `scene` (`None` without a device outside CI).
pub fn headless_of(scene: Scene, variant: Variant, size: (u32, u32)) -> Option<Rgba8Image> {
    headless_request(scene, &RenderRequest::new(variant, size.0, size.1))
}

/// The headless render of the default scene's default variant at `samples` per pixel.
pub fn headless_msaa(samples: u32, size: (u32, u32)) -> Option<Rgba8Image> {
    let samples = shadelab::model::Samples::new(samples).unwrap();
    let request = RenderRequest { samples, ..RenderRequest::new(Variant::default(), size.0, size.1) };
    headless_request(Scene::default_scene(), &request)
}

fn headless_request(scene: Scene, request: &RenderRequest) -> Option<Rgba8Image> {
    let mut image = None;
    super::with_gpu(|ctx| {
        let mut r = HeadlessRenderer::new(ctx, scene).unwrap();
        image = Some(r.render_srgb8(request).unwrap());
    });
    image
}

/// Largest per-channel difference; the window and headless paths share shaders and rasterisation.
pub fn max_diff(a: &Rgba8Image, b: &Rgba8Image) -> u8 {
    assert_eq!((a.width, a.height), (b.width, b.height));
    a.pixels.iter().zip(&b.pixels).map(|(x, y)| x.abs_diff(*y)).max().unwrap_or(0)
}
