//! Which way an opened model is seen: its up axis (`--up`: Y for most OBJ and glTF files, Z for many scans and
//! CAD models), the side the camera looks from (`--view`) and an orbit about the model (`--orbit AZ,EL`).

use std::fmt;

use glam::Vec3;

/// A model's up axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum Axis {
    /// +X.
    #[value(name = "x")]
    X,
    /// +Y (OBJ, glTF).
    #[default]
    #[value(name = "y")]
    Y,
    /// +Z (many scans, CAD, Blender).
    #[value(name = "z")]
    Z,
    /// −X.
    #[value(name = "-x")]
    NegX,
    /// −Y.
    #[value(name = "-y")]
    NegY,
    /// −Z.
    #[value(name = "-z")]
    NegZ,
}

impl Axis {
    /// The unit vector.
    pub fn vector(self) -> Vec3 {
        match self {
            Self::X => Vec3::X,
            Self::Y => Vec3::Y,
            Self::Z => Vec3::Z,
            Self::NegX => Vec3::NEG_X,
            Self::NegY => Vec3::NEG_Y,
            Self::NegZ => Vec3::NEG_Z,
        }
    }

    /// Where the model's front faces, for this up axis: +Z for a Y-up model (OBJ's and glTF's convention), −Y
    /// for a Z-up one (Blender's front view looks along +Y), +Z when X is up.
    fn front(self) -> Vec3 {
        match self {
            Self::Y | Self::NegY | Self::X | Self::NegX => Vec3::Z,
            Self::Z => Vec3::NEG_Y,
            Self::NegZ => Vec3::Y,
        }
    }
}

impl fmt::Display for Axis {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::X => "+x",
            Self::Y => "+y",
            Self::Z => "+z",
            Self::NegX => "-x",
            Self::NegY => "-y",
            Self::NegZ => "-z",
        })
    }
}

/// The side of the model the camera looks from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Side {
    /// From the front.
    Front,
    /// From behind.
    Back,
    /// From the model's left.
    Left,
    /// From the model's right.
    Right,
    /// From above.
    Top,
    /// From below.
    Bottom,
}

impl Side {
    /// Azimuth and elevation, degrees.
    fn angles(self) -> (f32, f32) {
        match self {
            Self::Front => (0.0, 0.0),
            Self::Right => (90.0, 0.0),
            Self::Back => (180.0, 0.0),
            Self::Left => (-90.0, 0.0),
            Self::Top => (0.0, 90.0),
            Self::Bottom => (0.0, -90.0),
        }
    }
}

/// How an opened model is seen. The default is the three-quarter view from the front, right and above that the
/// default scene has.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ModelView {
    /// The model's up axis.
    pub up: Axis,
    /// The side looked from (`None`: the three-quarter view, or the front when `orbit` is given).
    pub side: Option<Side>,
    /// Degrees about the up axis (towards the model's right) and above the horizon, added to `side`'s.
    pub orbit: Option<(f32, f32)>,
    /// The file's own camera N (`--view camera:N`, glTF's cameras), instead of a framing one.
    pub camera: Option<usize>,
}

/// What `--view` names: a side of the model, or one of the file's cameras.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ViewChoice {
    /// Looking from this side.
    Side(Side),
    /// The file's camera N.
    Camera(usize),
}

/// Parses `--view`: a side (front, back, left, right, top, bottom) or `camera:N`.
pub fn parse_view(s: &str) -> Result<ViewChoice, String> {
    if let Some(n) = s.strip_prefix("camera:") {
        return n.trim().parse().map(ViewChoice::Camera).map_err(|_| {
            format!("invalid view {s:?}: camera:N takes the index of one of the file's cameras, e.g. camera:0")
        });
    }
    <Side as clap::ValueEnum>::from_str(s, true).map(ViewChoice::Side).map_err(|_| {
        format!("invalid view {s:?}: expected front, back, left, right, top, bottom or camera:N (a glTF file's camera)")
    })
}

/// The default scene's view direction from its target, in its Y-up frame: in front, to the right and above.
const THREE_QUARTER: Vec3 = Vec3::new(0.35, 0.45, 1.0);

impl ModelView {
    /// The model's right, up and front axes.
    fn basis(&self) -> (Vec3, Vec3, Vec3) {
        let (up, front) = (self.up.vector(), self.up.front());
        (up.cross(front), up, front)
    }

    /// Azimuth and elevation in degrees, when the view is not the default three-quarter one.
    fn angles(&self) -> Option<(f32, f32)> {
        if self.side.is_none() && self.orbit.is_none() {
            return None;
        }
        let (az, el) = self.side.map_or((0.0, 0.0), Side::angles);
        let (d_az, d_el) = self.orbit.unwrap_or_default();
        Some((az + d_az, (el + d_el).clamp(-90.0, 90.0)))
    }

    /// The unit direction from the model's centre to the camera, and the camera's up (perpendicular to it).
    pub fn direction_and_up(&self) -> (Vec3, Vec3) {
        let (right, up, front) = self.basis();
        let Some((az, el)) = self.angles() else {
            let d = THREE_QUARTER;
            return ((d.x * right + d.y * up + d.z * front).normalize(), up);
        };
        let (az, el) = (az.to_radians(), el.to_radians());
        let level = az.cos() * front + az.sin() * right;
        let direction = el.cos() * level + el.sin() * up;
        let camera_up = -el.sin() * level + el.cos() * up;
        (direction.normalize(), camera_up.normalize())
    }

    /// A vector of the default scene's Y-up frame (a light's offset or direction) in the model's frame, turned
    /// about the up axis with the camera, so the lights stay in front of what is seen.
    pub fn place(&self, v: Vec3) -> Vec3 {
        let (right, up, front) = self.basis();
        let az = self.angles().map_or(0.0, |(az, _)| az.to_radians());
        let (level_front, level_right) = (az.cos() * front + az.sin() * right, az.cos() * right - az.sin() * front);
        v.x * level_right + v.y * up + v.z * level_front
    }

    /// The flags that give this view, for the scene file's comment (empty for the default).
    pub fn flags(&self) -> String {
        let mut flags = Vec::new();
        if self.up != Axis::Y {
            flags.push(format!("--up {}", self.up.to_string().trim_start_matches('+')));
        }
        if let Some(side) = self.side {
            flags.push(format!("--view {}", clap::ValueEnum::to_possible_value(&side).expect("named").get_name()));
        }
        if let Some((az, el)) = self.orbit {
            flags.push(format!("--orbit {az},{el}"));
        }
        if let Some(n) = self.camera {
            flags.push(format!("--view camera:{n}"));
        }
        flags.join(" ")
    }
}

/// Parses `--orbit AZIMUTH,ELEVATION` (degrees; elevation from −90 to 90).
pub fn parse_orbit(s: &str) -> Result<(f32, f32), String> {
    let bad =
        || format!("invalid orbit {s:?}: expected AZIMUTH,ELEVATION in degrees, e.g. 30,20 (elevation -90 to 90)");
    let (az, el) = s.split_once(',').ok_or_else(bad)?;
    let az: f32 = az.trim().parse().map_err(|_| bad())?;
    let el: f32 = el.trim().parse().map_err(|_| bad())?;
    if !az.is_finite() || !(-90.0..=90.0).contains(&el) {
        return Err(bad());
    }
    Ok((az, el))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: Vec3, b: Vec3) -> bool {
        (a - b).length() < 1e-6
    }

    #[test]
    fn the_default_is_the_default_scenes_three_quarter_view() {
        let (d, up) = ModelView::default().direction_and_up();
        assert_eq!(d, THREE_QUARTER.normalize());
        assert_eq!(up, Vec3::Y);
        assert_eq!(ModelView::default().place(Vec3::new(1.0, 2.0, 3.0)), Vec3::new(1.0, 2.0, 3.0));
    }

    #[test]
    fn sides_look_along_the_models_axes_with_its_up_on_screen() {
        let z_up = |side| ModelView { up: Axis::Z, side: Some(side), ..Default::default() }.direction_and_up();
        assert!(close(z_up(Side::Front).0, Vec3::NEG_Y) && close(z_up(Side::Front).1, Vec3::Z));
        assert!(close(z_up(Side::Right).0, Vec3::X), "a Z-up model's right is +X, as in Blender");
        assert!(close(z_up(Side::Back).0, Vec3::Y));
        assert!(close(z_up(Side::Top).0, Vec3::Z) && close(z_up(Side::Top).1, Vec3::Y), "top: front at the bottom");
        assert!(close(z_up(Side::Bottom).0, Vec3::NEG_Z));
        let y_up = ModelView { side: Some(Side::Left), ..Default::default() }.direction_and_up();
        assert!(close(y_up.0, Vec3::NEG_X) && close(y_up.1, Vec3::Y));
        for up in [Axis::X, Axis::NegX, Axis::NegY, Axis::NegZ] {
            for side in [Side::Front, Side::Top, Side::Left] {
                let (d, camera_up) =
                    ModelView { up, side: Some(side), orbit: Some((10.0, 5.0)), camera: None }.direction_and_up();
                assert!(d.dot(camera_up).abs() < 1e-6 && (d.length() - 1.0).abs() < 1e-6, "{up:?} {side:?}");
            }
        }
    }

    #[test]
    fn orbits_add_to_the_side_and_lights_turn_with_the_camera() {
        let v = ModelView { side: Some(Side::Front), orbit: Some((90.0, 0.0)), ..Default::default() };
        assert!(close(v.direction_and_up().0, Vec3::X), "front + 90° = right");
        assert!(close(v.place(Vec3::Z), Vec3::X), "a light in front of the camera stays in front of it");
        let over = ModelView { orbit: Some((0.0, 80.0)), side: Some(Side::Top), ..Default::default() };
        assert!(close(over.direction_and_up().0, Vec3::Y), "elevation stops at 90°");
        assert_eq!(parse_orbit(" 30, -20"), Ok((30.0, -20.0)));
        for bad in ["30", "a,b", "0,91", "inf,0", "0,NaN"] {
            assert!(parse_orbit(bad).is_err(), "{bad}");
        }
    }
}
