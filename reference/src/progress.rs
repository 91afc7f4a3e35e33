//! A render's progress, band by band: the bar on stderr (indicatif; drawn only when stderr is a
//! terminal) when [`Settings::progress`] asks for one, and the caller's [`Control`] (its bands
//! done, its cancel flag). Apart from the renderer so that the bands' loop reads as the work.

use indicatif::{ProgressBar, ProgressStyle};

use crate::settings::{Control, Settings};

/// The progress of one render of `bands` bands.
pub(crate) struct Progress<'s> {
    bar: Option<ProgressBar>,
    control: Option<&'s Control>,
}

impl<'s> Progress<'s> {
    /// A render of scene `name` in `bands` bands starts.
    pub(crate) fn start(settings: &'s Settings, name: &str, bands: u64) -> Self {
        let bar = settings.progress.then(|| {
            let bar = ProgressBar::new(bands);
            bar.set_style(
                ProgressStyle::with_template("{spinner} reference {prefix} [{bar:40}] {percent}% {elapsed}/{duration}")
                    .unwrap_or_else(|_| ProgressStyle::default_bar())
                    .progress_chars("=> "),
            );
            bar.set_prefix(name.to_owned());
            bar
        });
        let control = settings.control.as_ref();
        if let Some(c) = control {
            c.start(bands);
        }
        Self { bar, control }
    }

    /// Whether the caller cancelled the render.
    pub(crate) fn cancelled(&self) -> bool {
        self.control.is_some_and(Control::is_cancelled)
    }

    /// One more band is done.
    pub(crate) fn band_done(&self) {
        if let Some(c) = self.control {
            c.band_done();
        }
        if let Some(bar) = &self.bar {
            bar.inc(1);
        }
    }

    /// The render is over (done or cancelled): the bar is cleared.
    pub(crate) fn finish(self) {
        if let Some(bar) = self.bar {
            bar.finish_and_clear();
        }
    }
}
