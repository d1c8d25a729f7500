//! Progress reporting for long work (demo generation, scatter, binding).
//!
//! Long operations take `&mut dyn Progress`; the bindings forward it to a JS
//! callback (a progress bar), the command line to a terminal bar.

/// Receives `(stage, fraction in [0, 1])` as long work advances.
pub trait Progress {
    fn report(&mut self, stage: &str, fraction: f32);
}

/// Ignores every report.
pub struct NoProgress;

impl Progress for NoProgress {
    fn report(&mut self, _stage: &str, _fraction: f32) {}
}

impl<F: FnMut(&str, f32)> Progress for F {
    fn report(&mut self, stage: &str, fraction: f32) {
        self(stage, fraction)
    }
}

/// Maps the sub-range `[start, end]` of a parent's progress onto a child task.
pub struct SubProgress<'a> {
    pub parent: &'a mut dyn Progress,
    pub start: f32,
    pub end: f32,
}

impl Progress for SubProgress<'_> {
    fn report(&mut self, stage: &str, fraction: f32) {
        let f = self.start + (self.end - self.start) * fraction.clamp(0.0, 1.0);
        self.parent.report(stage, f);
    }
}
