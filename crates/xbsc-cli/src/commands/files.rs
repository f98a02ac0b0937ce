//! Reading the input files of the subcommands, with messages that name the file, its size
//! limit and, when it is not what the subcommand reads, what it looks like.

use super::CliError;
use std::fs;
use std::io::Read;
use std::path::Path;

/// What a file looks like, from its first bytes (not its name).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// Starts with `{`: a JSON scene file.
    Json,
    /// XML with an `<svg` element.
    Svg,
    /// XML with a `<curve_set` element: a diffusion-curve file (Orzan et al.).
    DiffusionCurves,
    /// Other XML.
    Xml,
    /// The PNG signature.
    Png,
    /// None of these.
    Unknown,
}

impl Format {
    /// The format as a message names it: "a JSON file", "an SVG image", ...
    pub fn description(self) -> &'static str {
        match self {
            Format::Json => "a JSON file",
            Format::Svg => "an SVG image",
            Format::DiffusionCurves => "a diffusion-curve XML file",
            Format::Xml => "an XML file",
            Format::Png => "a PNG image",
            Format::Unknown => "none of the formats xbsc reads",
        }
    }
}

/// How many leading bytes are searched for the root element of an XML file.
const SNIFF_BYTES: usize = 4096;

/// What `bytes` look like, after a UTF-8 byte-order mark and white space.
pub fn sniff(bytes: &[u8]) -> Format {
    const PNG_SIGNATURE: [u8; 8] = [0x89, b'P', b'N', b'G', b'\r', b'\n', 0x1a, b'\n'];
    if bytes.starts_with(&PNG_SIGNATURE) {
        return Format::Png;
    }
    let text = bytes.strip_prefix(b"\xef\xbb\xbf").unwrap_or(bytes);
    let start = text
        .iter()
        .position(|b| !b.is_ascii_whitespace())
        .unwrap_or(text.len());
    let text = &text[start..];
    match text.first() {
        Some(b'{') => Format::Json,
        Some(b'<') => {
            let head = &text[..text.len().min(SNIFF_BYTES)];
            let contains = |needle: &[u8]| head.windows(needle.len()).any(|w| w == needle);
            if contains(b"<svg") {
                Format::Svg
            } else if contains(b"<curve_set") {
                Format::DiffusionCurves
            } else {
                Format::Xml
            }
        }
        _ => Format::Unknown,
    }
}

/// Reads at most `limit` bytes of a file; a larger file is an error naming its size and the
/// limit, found without reading more than the limit.
pub fn read_bytes(path: &Path, limit: usize) -> Result<Vec<u8>, CliError> {
    let fail = |e: std::io::Error| CliError::new(format!("cannot read {}: {e}", path.display()));
    let file = fs::File::open(path).map_err(fail)?;
    let too_big = |size: String| {
        CliError::new(format!(
            "{}: the file is {size} bytes; xbsc reads files of at most {limit} bytes ({} MiB)",
            path.display(),
            limit >> 20
        ))
    };
    // The size of a regular file is known up front; a FIFO's only once read.
    if let Ok(metadata) = file.metadata() {
        if metadata.is_file() && metadata.len() > limit as u64 {
            return Err(too_big(metadata.len().to_string()));
        }
    }
    let mut bytes = Vec::new();
    file.take(limit as u64 + 1)
        .read_to_end(&mut bytes)
        .map_err(fail)?;
    if bytes.len() > limit {
        return Err(too_big(format!("more than {limit}")));
    }
    Ok(bytes)
}

/// Reads a text file (a scene, an SVG, a diffusion-curve file) of at most
/// [`xbsc::MAX_FILE_BYTES`], with what it looks like. `subcommand` and `reads` name, for a file
/// that is not UTF-8, what the subcommand reads.
pub fn read_text(path: &Path, subcommand: &str, reads: &str) -> Result<(String, Format), CliError> {
    let bytes = read_bytes(path, xbsc::MAX_FILE_BYTES)?;
    let format = sniff(&bytes);
    if format == Format::Png {
        return Err(wrong_format(path, subcommand, reads, format));
    }
    let text = String::from_utf8(bytes).map_err(|e| {
        CliError::new(format!(
            "{}: not UTF-8 text (byte {} is invalid); xbsc {subcommand} reads {reads}",
            path.display(),
            e.utf8_error().valid_up_to()
        ))
    })?;
    Ok((text, format))
}

/// The error for a file that is not in a format the subcommand reads.
pub fn wrong_format(path: &Path, subcommand: &str, reads: &str, format: Format) -> CliError {
    let hint = match format {
        Format::DiffusionCurves | Format::Svg => " (xbsc render reads it)",
        Format::Png => " (xbsc diffuse reads constraint PNGs)",
        _ => "",
    };
    CliError::new(format!(
        "{}: xbsc {subcommand} reads {reads}; this file looks like {}{hint}",
        path.display(),
        format.description()
    ))
}

/// What `validate` and `geometry` read.
pub const SCENE_JSON: &str = "scene files (JSON)";

/// Reads and validates a JSON scene file, for the subcommands that read only those. The error
/// names the file, and lists the problems in it one a line, each as `FILE: path: message`.
pub fn read_scene_json(path: &Path, subcommand: &str) -> Result<xbsc::Scene, CliError> {
    let (text, format) = read_text(path, subcommand, SCENE_JSON)?;
    if !matches!(format, Format::Json | Format::Unknown) {
        return Err(wrong_format(path, subcommand, SCENE_JSON, format));
    }
    parse_scene(path, &text)
}

/// A scene from JSON text; errors as [`read_scene_json`] gives them.
pub fn parse_scene(path: &Path, text: &str) -> Result<xbsc::Scene, CliError> {
    xbsc::Scene::from_json_str(text)
        .map_err(|errors| CliError::new(errors.in_file(&path.display().to_string())))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formats_are_told_by_their_content() {
        assert_eq!(sniff(b"  {\"format\": \"xbsc\"}"), Format::Json);
        assert_eq!(sniff(b"\xef\xbb\xbf{}"), Format::Json);
        assert_eq!(
            sniff(b"<?xml version=\"1.0\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\"/>"),
            Format::Svg
        );
        assert_eq!(
            sniff(b"<!DOCTYPE CurveSetXML>\n<curve_set image_width=\"1\"/>"),
            Format::DiffusionCurves
        );
        assert_eq!(sniff(b"<?xml version=\"1.0\"?><note/>"), Format::Xml);
        assert_eq!(sniff(b"\x89PNG\r\n\x1a\n...."), Format::Png);
        assert_eq!(sniff(b"hello"), Format::Unknown);
        assert_eq!(sniff(b""), Format::Unknown);
    }

    #[test]
    fn a_file_over_the_limit_names_its_size_and_the_limit() {
        let directory = tempfile::tempdir().unwrap();
        let path = directory.path().join("big.json");
        fs::write(&path, vec![b' '; 2 << 20]).unwrap();
        let error = read_bytes(&path, 1 << 20).unwrap_err().to_string();
        assert!(error.contains("2097152 bytes"), "{error}");
        assert!(error.contains("at most 1048576 bytes (1 MiB)"), "{error}");
        assert_eq!(read_bytes(&path, 2 << 20).unwrap().len(), 2 << 20);
    }
}
