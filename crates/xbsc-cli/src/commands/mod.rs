//! One module per subcommand.

pub mod animate;
pub mod deform;
pub mod diffuse;
pub mod error;
pub mod export;
pub mod files;
pub mod fit;
pub mod geometry;
pub mod memory;
pub mod output;
pub mod render;
pub mod threads;
pub mod validate;

pub use error::CliError;
