//! PNG plots of the evaluation (paper Figs. 12, 16–18): the ROC over ε, per-task affordance F1
//! bars, and class and orientation confusion heat maps; and the noise benchmark's curves.
//!
//! Everything is drawn by this module into an RGB buffer ([`Canvas`]) and encoded with the
//! `png` crate; text uses a built-in bitmap font, so no system or bundled font is needed. The
//! drawing is integer-only and unantialiased and the encoder settings are fixed, so the same
//! data always gives the same bytes. Each `render_*` function returns the pixels and the data
//! area ([`Chart`]); each `*_png` function writes them to a file.

mod bars;
mod canvas;
mod confusion;
mod curves;
mod frame;
mod glyphs;
mod report;
mod roc;
mod text;

pub use bars::{bars_png, render_bars, Bars, BARS_HEIGHT, MAX_CATEGORIES};
pub use canvas::{Canvas, Rgb};
pub use confusion::{confusion_png, heat_colour, render_confusion, ConfusionStyle, MAX_LABELS};
pub use curves::{curves_png, render_curves, Curve, Curves};
pub use frame::{Area, Chart, GRID, INK, MUTED, SERIES};
pub use report::{write_report_plots, PlotFile, ReportPlots};
pub use roc::{render_roc, roc_png, Roc, RocCurve, ROC_SIDE};
