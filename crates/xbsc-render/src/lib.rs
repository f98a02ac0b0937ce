//! Pictures of XBSC scenes: the outline view, flat fills and diffused colours, as RGBA images,
//! PNG and SVG.
//!
//! No file I/O and no clocks, so the crate builds for `wasm32-unknown-unknown`: callers read
//! and write the bytes and time the stages.

pub mod compose;
pub mod diffuse;
mod error;
pub mod flat;
pub mod flat_edit;
pub mod image;
pub mod layers;
pub mod options;
pub mod orzan;
pub mod outline_view;
pub mod painter;
pub mod raster;
pub mod sequence;
pub mod svg_read;
pub mod svg_write;

pub use diffuse::{
    render_once, render_once_within, DiffusionProblem, DiffusionReport, DiffusionSession,
    DomainSize,
};
pub use error::RenderError;
pub use image::Image;
pub use options::{OutputSize, RenderMode, RenderOptions, Viewport};
pub use svg_read::scene_from_svg;
pub use svg_write::{export_animated_svg, export_svg, export_svg_with_image};
/// What [`DiffusionSession::solve`] and [`DiffusionProblem::solve`] return.
pub use xbsc_diffuse::Solution;

use xbsc::Scene;

/// A render's picture and, for the diffuse mode, what the diffusion did.
#[derive(Clone, Debug, PartialEq)]
pub struct Rendered {
    pub image: Image,
    pub diffusion: Option<DiffusionReport>,
}

/// Renders `scene` in `mode`. The output size is checked before anything is allocated.
pub fn render(
    scene: &Scene,
    mode: RenderMode,
    options: &RenderOptions,
) -> Result<Rendered, RenderError> {
    options.check()?;
    let viewport = Viewport::new(scene.canvas.width, scene.canvas.height, options.size)?;
    match mode {
        RenderMode::Outline => Ok(Rendered {
            image: outline_view::render_outline(scene, &viewport, options)?,
            diffusion: None,
        }),
        RenderMode::Flat => Ok(Rendered {
            image: flat::render_flat(scene, &viewport, options)?,
            diffusion: None,
        }),
        RenderMode::Diffuse => {
            let (image, report) = diffuse::render_once(scene, options)?;
            Ok(Rendered {
                image,
                diffusion: Some(report),
            })
        }
    }
}

/// [`render`]'s picture alone: RGBA8, straight alpha, row-major from the top-left.
pub fn render_rgba(
    scene: &Scene,
    mode: RenderMode,
    options: &RenderOptions,
) -> Result<Image, RenderError> {
    render(scene, mode, options).map(|rendered| rendered.image)
}
