//! One frame's recording, written once for the headless renderer, the benchmark and the window: begin
//! rendering into the attachments (clearing them), draw each view, end (copying the image out when asked).

use ash::vk;

use super::scope::{self, Attachments, Scope};
use super::{DrawSettings, ForwardPass, GpuScene};
use crate::gpu::vk::{Buffer, Context, Recording};
use crate::model::scene::Scene;
use crate::model::shading::Store;

/// What one frame draws and where.
pub struct Frame<'a> {
    /// The pipelines (prepared for every view's settings).
    pub pass: &'a ForwardPass,
    /// The scene.
    pub scene: &'a Scene,
    /// Its uploaded data.
    pub gpu: &'a GpuScene,
    /// The frame slot whose uniforms the draws read.
    pub slot: usize,
    /// The images drawn into.
    pub attachments: &'a Attachments<'a>,
    /// The clear colour.
    pub clear: [f32; 4],
    /// Where to copy the colour image when the pass ends (tightly packed rows).
    pub readback: Option<&'a Buffer>,
    /// The colour image's layout afterwards.
    pub final_layout: vk::ImageLayout,
}

impl Frame<'_> {
    /// Records the frame into `rec`: each view is drawn with its settings into its rectangle.
    pub fn record(&self, ctx: &Context, rec: &mut Recording<'_>, views: &[(DrawSettings, vk::Rect2D)]) {
        let scope = self.begin(ctx, rec);
        for (settings, area) in views {
            self.view(&scope, settings, *area);
        }
        scope::end(ctx, scope, self.attachments, self.readback, self.final_layout);
    }

    /// Opens the frame's rendering scope, clearing the attachments (what `record` does first).
    pub fn begin<'s, 'r>(&self, ctx: &Context, rec: &'s mut Recording<'r>) -> Scope<'s, 'r> {
        scope::begin(ctx, rec, self.attachments, self.clear)
    }

    /// Draws one view into `area` inside the frame's scope.
    ///
    /// # Panics
    /// When the settings are for another colour format, or another way of storing colour, than the
    /// attachments': the pipelines would write what the image does not hold.
    pub fn view(&self, scope: &Scope<'_, '_>, settings: &DrawSettings, area: vk::Rect2D) {
        let store = Store::for_target(settings.color_format, settings.encode);
        assert!(
            settings.color_format == self.attachments.format() && store == self.attachments.store(),
            "a view of {:?} ({store:?}) drawn into a {:?} ({:?}) target",
            settings.color_format,
            self.attachments.format(),
            self.attachments.store()
        );
        self.pass.record(scope, self.scene, self.gpu, self.slot, settings, area);
    }
}
