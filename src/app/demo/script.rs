//! Scripted input for the demo (`--script FILE`), so behaviour can be tested without a person: one command a
//! line, `#` starts a comment (but in a path, which is the rest of its line, `#` and spaces included). The demo
//! exits when the script ends — an empty one, or one of comments only, at once.
//!
//! ```text
//! frames 3             render three frames
//! key r                press a key (the names `shadelab demo` lists: letters, + - [ ] , . Left Right Up Down Escape)
//! resize 640 480       ask for a new window size; `resize 0 0` minimises (X11 has no 0 × 0 window, so the
//!                      demo is handed the 0 × 0 size a minimised window reports)
//! drag 40 -10          orbit as a left-drag of that many pixels; `pan DX DY` right-drags; `zoom STEPS` wheels
//! focus 2              make view 2 take interpolation and reflection keys
//! click 320 200        click at that window pixel: selects the object there for the panel's material editor
//! open model.obj       open a scene file or a model file (framed as `--scene model.obj` frames it), as a drop does
//! set light.0.position 1 4 2    change one setting by name, as the panel does: the scene's (scene::edit:
//!                      materials, lights, camera, objects' variants, tessellation), e.g.
//!                      `set object.ball.material.shininess 128`, or the views' (`set view.1.reflect blinn`,
//!                      `set view.0.terms diffuse,specular`, `set view.2.shows error 0`, `set views 3`,
//!                      `set space screen`)
//! settle               wait until the views' FLIP error against the exact reference is measured for the
//!                      current state (labels and error views show it)
//! save edited.toml     save the scene as it is now (materials, lights, camera, variants) as a scene file
//! screenshot out.png   save the next frame
//! quit                 close the window
//! ```

use std::path::{Path, PathBuf};

use glam::Vec2;

use super::controls::{Action, action_for_key};

/// One scripted step.
#[derive(Debug, Clone, PartialEq)]
pub enum Step {
    /// Render this many frames before the next step.
    Frames(u32),
    /// Ask for a window size in physical pixels.
    Resize(u32, u32),
    /// Press a key.
    Key(String, Action),
    /// Left-drag (orbit).
    Drag(Vec2),
    /// Right-drag (pan).
    Pan(Vec2),
    /// Wheel steps.
    Zoom(f32),
    /// Focus a view.
    Focus(usize),
    /// Click at a window pixel (picks an object).
    Click(f32, f32),
    /// Wait for the error measurement of the current state.
    Settle,
    /// Open a scene file or an OBJ model in place of the current scene.
    Open(PathBuf),
    /// Change one setting by name (`scene::edit`).
    Set(String, Vec<String>),
    /// Save the scene as declared (the user's materials, models and tessellations; never live planning's).
    Save(PathBuf),
    /// Save live planning's plan: the scene as it is drawn now, each object at its planned variant, tessellation
    /// and lights.
    SavePlan(PathBuf),
    /// Save the next frame.
    Screenshot(PathBuf),
    /// Close.
    Quit,
}

/// One step and where the script says it, so that a step failing while it runs names its file and line as a
/// parse error does.
#[derive(Debug, Clone, PartialEq)]
pub struct Line {
    /// `FILE:LINE`.
    pub at: String,
    /// The step.
    pub step: Step,
}

/// Parses a script; errors name the file and line.
pub fn parse(path: &Path, text: &str) -> Result<Vec<Line>, String> {
    let mut steps = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        let whole = raw.trim();
        let line = raw.split('#').next().unwrap_or("").trim();
        let words: Vec<&str> = line.split_whitespace().collect();
        let Some(&command) = words.first() else { continue };
        // The commands that take a path read the rest of the raw line: a `#` there is part of the file name.
        let takes_path = matches!(command, "open" | "save" | "save-plan" | "screenshot");
        let line = if takes_path && whole.starts_with(command) { whole } else { line };
        let here = format!("{}:{}", path.display(), i + 1);
        let at = |message: String| format!("{}:{}: {message}", path.display(), i + 1);
        let number = |k: usize| -> Result<f32, String> {
            let w = words.get(k).ok_or_else(|| at(format!("`{command}` needs {k} number(s)")))?;
            w.parse::<f32>().ok().filter(|v| v.is_finite()).ok_or_else(|| at(format!("{w:?} is not a number")))
        };
        let count = |k: usize| -> Result<u32, String> {
            let w = words.get(k).ok_or_else(|| at(format!("`{command}` needs a whole number")))?;
            w.parse::<u32>().map_err(|_| at(format!("{w:?} is not a whole number")))
        };
        // Each command takes this many words after it (`set` at least two): more is a mistake, not ignored.
        let arity = match command {
            "frames" | "key" | "zoom" | "focus" => Some(1),
            "resize" | "drag" | "pan" | "click" => Some(2),
            "settle" | "quit" => Some(0),
            _ => None,
        };
        if let Some(n) = arity.filter(|&n| words.len() > n + 1) {
            let extra = words[n + 1..].join(" ");
            return Err(at(format!("`{command}` takes {n} value(s); remove {extra:?}")));
        }
        // A path is the rest of the line, spaces and all.
        let path = || {
            let rest = line[command.len()..].trim();
            if rest.is_empty() { Err(at(format!("`{command}` needs a path"))) } else { Ok(PathBuf::from(rest)) }
        };
        let step = match command {
            "frames" => Step::Frames(count(1)?),
            "resize" => Step::Resize(count(1)?, count(2)?),
            "key" => {
                let name = words.get(1).ok_or_else(|| at("`key` needs a key name".into()))?;
                let action = action_for_key(name).ok_or_else(|| {
                    at(format!("key {name:?} does nothing (see the key list in `shadelab demo --help`)"))
                })?;
                Step::Key(name.to_string(), action)
            }
            "drag" => Step::Drag(Vec2::new(number(1)?, number(2)?)),
            "pan" => Step::Pan(Vec2::new(number(1)?, number(2)?)),
            "zoom" => Step::Zoom(number(1)?),
            "focus" => Step::Focus(count(1)? as usize),
            "click" => Step::Click(number(1)?, number(2)?),
            "settle" => Step::Settle,
            "open" => Step::Open(path()?),
            "set" => {
                let path = words.get(1).ok_or_else(|| at("`set` needs a setting and its value".into()))?;
                if words.len() < 3 {
                    return Err(at(format!("`set {path}` needs a value")));
                }
                Step::Set(path.to_string(), words[2..].iter().map(|w| w.to_string()).collect())
            }
            "save" => Step::Save(path()?),
            "save-plan" => Step::SavePlan(path()?),
            "screenshot" => Step::Screenshot(path()?),
            "quit" => Step::Quit,
            other => {
                return Err(at(format!(
                    "unknown command {other:?}; valid: frames, resize, key, drag, pan, zoom, focus, click, open, set, settle, save, save-plan, screenshot, quit"
                )));
            }
        };
        steps.push(Line { at: here, step });
    }
    Ok(steps)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse_steps(path: &Path, text: &str) -> Result<Vec<Step>, String> {
        parse(path, text).map(|lines| lines.into_iter().map(|l| l.step).collect())
    }

    #[test]
    fn scripts_parse_and_errors_name_the_line() {
        let steps = parse_steps(
            Path::new("s.txt"),
            "frames 2\n# comment\nkey r\nresize 0 0 # minimise\nscreenshot a.png\nquit\n",
        )
        .unwrap();
        assert_eq!(steps.len(), 5);
        assert_eq!(parse(Path::new("s.txt"), "frames 2\n# comment\nkey r\n").unwrap()[1].at, "s.txt:3");
        // A path is the rest of its line, `#` and spaces included.
        let shots = parse(Path::new("s.txt"), "screenshot out/x#y.png\nsave out/a #b.toml\n").unwrap();
        assert!(matches!(&shots[0].step, Step::Screenshot(p) if p == Path::new("out/x#y.png")));
        assert!(matches!(&shots[1].step, Step::Save(p) if p == Path::new("out/a #b.toml")));
        assert!(parse(Path::new("s.txt"), "# only a comment\n\n").unwrap().is_empty());
        assert_eq!(steps[1], Step::Key("r".into(), Action::CycleReflection));
        assert_eq!(steps[2], Step::Resize(0, 0));
        assert_eq!(
            parse_steps(Path::new("s.txt"), "frames 1\njump 3\n").unwrap_err(),
            "s.txt:2: unknown command \"jump\"; valid: frames, resize, key, drag, pan, zoom, focus, click, open, set, settle, save, save-plan, screenshot, quit"
        );
        assert!(
            parse_steps(Path::new("s.txt"), "key F13\n").unwrap_err().starts_with("s.txt:1: key \"F13\" does nothing")
        );
        assert!(parse_steps(Path::new("s.txt"), "frames -1\n").unwrap_err().contains("not a whole number"));
        assert!(
            parse_steps(Path::new("s.txt"), "settle 3\n")
                .unwrap_err()
                .contains("`settle` takes 0 value(s); remove \"3\"")
        );
        assert!(parse_steps(Path::new("s.txt"), "click 1 2 3\n").unwrap_err().starts_with("s.txt:1: `click` takes 2"));
        assert_eq!(parse_steps(Path::new("s.txt"), "set lights.add point 1 2 3\n").unwrap().len(), 1);
        assert_eq!(
            parse_steps(Path::new("s.txt"), "save my scenes/edited one.toml  \n").unwrap(),
            [Step::Save(PathBuf::from("my scenes/edited one.toml"))]
        );
        assert!(parse_steps(Path::new("s.txt"), "screenshot\n").unwrap_err().contains("`screenshot` needs a path"));
    }
}
