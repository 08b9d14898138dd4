//! The camera: position, target, up, field of view (vertical, or across the image's shorter side), near and far
//! planes.

use glam::{Mat4, Vec3, Vec4};

/// Which side of the image the field of view spans.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum FovAxis {
    /// The height, whatever the aspect: a portrait image shows less at the sides.
    #[default]
    Vertical,
    /// The shorter side: a sphere framed for the field of view fits a portrait image as it fits a landscape one
    /// (what a model opened as it is uses).
    Shorter,
}

/// A perspective camera.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    /// Eye position (the lecture's observer; v points from the surface to here).
    pub position: Vec3,
    /// The point looked at.
    pub target: Vec3,
    /// World up.
    pub up: Vec3,
    /// Field of view in degrees, in (0, 180), across the side `fov_axis` names.
    pub fov_y_degrees: f32,
    /// Which side of the image the field of view spans.
    pub fov_axis: FovAxis,
    /// Near plane distance, > 0.
    pub near: f32,
    /// Far plane distance, > near.
    pub far: f32,
}

impl Camera {
    /// World to view (right-handed, looking down −z).
    pub fn view(&self) -> Mat4 {
        let f = (self.target - self.position).normalize();
        let s = f.cross(self.up).normalize();
        let u = s.cross(f);
        let e = self.position;
        Mat4::from_cols(
            Vec4::new(s.x, u.x, -f.x, 0.0),
            Vec4::new(s.y, u.y, -f.y, 0.0),
            Vec4::new(s.z, u.z, -f.z, 0.0),
            Vec4::new(-s.dot(e), -u.dot(e), f.dot(e), 1.0),
        )
    }

    /// tan(half the vertical field of view) for a target of `aspect` (width / height), in f64 (the reference's
    /// rays), from which the f32 projection is rounded.
    pub fn tan_half_height(&self, aspect: f64) -> f64 {
        let t = (0.5 * f64::from(self.fov_y_degrees).to_radians()).tan();
        match self.fov_axis {
            FovAxis::Shorter if aspect < 1.0 => t / aspect,
            _ => t,
        }
    }

    /// View to Vulkan clip space: depth in [0, 1], y flipped so +y is up on screen.
    pub fn projection(&self, aspect: f32) -> Mat4 {
        let f = match self.fov_axis {
            FovAxis::Vertical => 1.0 / (0.5 * self.fov_y_degrees.to_radians()).tan(),
            FovAxis::Shorter => (1.0 / self.tan_half_height(f64::from(aspect))) as f32,
        };
        let (n, far) = (self.near, self.far);
        Mat4::from_cols(
            Vec4::new(f / aspect, 0.0, 0.0, 0.0),
            Vec4::new(0.0, -f, 0.0, 0.0),
            Vec4::new(0.0, 0.0, far / (n - far), -1.0),
            Vec4::new(0.0, 0.0, n * far / (n - far), 0.0),
        )
    }

    /// World to clip for a target of the given aspect ratio (width / height).
    pub fn view_projection(&self, aspect: f32) -> Mat4 {
        self.projection(aspect) * self.view()
    }

    /// Checks the camera describes a valid projection.
    pub fn validate(&self) -> Result<(), String> {
        if !(self.position.is_finite() && self.target.is_finite() && self.up.is_finite()) {
            return Err("camera position, target and up must be finite".into());
        }
        let forward = self.target - self.position;
        // Any distance whose square is a normal f32 gives a view direction; a model's size is checked elsewhere.
        if forward.length_squared() < f32::MIN_POSITIVE {
            return Err("camera target equals its position".into());
        }
        if forward.cross(self.up).length_squared()
            < 1e-12 * forward.length_squared() * self.up.length_squared().max(1e-30)
        {
            return Err("camera up is zero or parallel to the view direction".into());
        }
        if !(self.fov_y_degrees > 0.0 && self.fov_y_degrees < 180.0) {
            return Err(format!("camera fov {} must be in (0, 180) degrees", self.fov_y_degrees));
        }
        if !(self.near > 0.0 && self.far > self.near && self.far.is_finite()) {
            return Err(format!("camera near {} and far {} need 0 < near < far", self.near, self.far));
        }
        Ok(())
    }
}

impl Default for Camera {
    fn default() -> Self {
        Self {
            position: Vec3::new(0.0, 2.0, 5.0),
            target: Vec3::new(0.0, 0.9, 0.0),
            up: Vec3::Y,
            fov_y_degrees: 45.0,
            fov_axis: FovAxis::Vertical,
            near: 0.1,
            far: 100.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn target_projects_to_the_centre_and_near_far_to_depth_zero_one() {
        let c = Camera::default();
        let vp = c.view_projection(1.5);
        let t = vp * c.target.extend(1.0);
        assert!((t.x / t.w).abs() < 1e-6 && (t.y / t.w).abs() < 1e-6);
        let dir = (c.target - c.position).normalize();
        let near = vp * (c.position + dir * c.near).extend(1.0);
        let far = vp * (c.position + dir * c.far).extend(1.0);
        assert!((near.z / near.w).abs() < 1e-5 && (far.z / far.w - 1.0).abs() < 1e-5);
        // World up is screen up: Vulkan's y points down, so a point above the target has negative NDC y.
        let above = vp * (c.target + Vec3::Y * 0.1).extend(1.0);
        assert!(above.y / above.w < 0.0);
    }
}
