//! RGBA8 images: the validated output of every render, PNG in and out (as bytes, no file I/O),
//! and the comparisons the golden tests use.

use crate::RenderError;

/// The largest side, in pixels, that a render may ask for.
pub const MAX_SIDE: u32 = 16_384;
/// The largest pixel count that a render may ask for (2²⁶, 256 MiB of RGBA8).
pub const MAX_PIXELS: u64 = 1 << 26;

/// An image of `width × height` pixels, row-major from the top-left, 4 bytes a pixel:
/// sRGB red, green, blue and straight (not premultiplied) alpha.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Image {
    width: u32,
    height: u32,
    pixels: Vec<u8>,
}

/// A buffer of `len` copies of `value`, allocated fallibly: when the memory is not there, an
/// error naming `what` rather than an abort of the whole program.
pub fn try_filled<T: Clone>(len: usize, value: T, what: &str) -> Result<Vec<T>, RenderError> {
    let mut buffer = try_with_capacity(len, what)?;
    buffer.resize(len, value);
    Ok(buffer)
}

/// An empty buffer with room for `len` elements, allocated fallibly (see [`try_filled`]).
pub fn try_with_capacity<T>(len: usize, what: &str) -> Result<Vec<T>, RenderError> {
    let mut buffer = Vec::new();
    buffer.try_reserve_exact(len).map_err(|_| {
        RenderError::Size(format!(
            "out of memory: cannot allocate {what} ({len} x {} bytes)",
            std::mem::size_of::<T>()
        ))
    })?;
    Ok(buffer)
}

/// Checks that `width × height` is a size a render may allocate: both sides in
/// `1..=MAX_SIDE`, at most [`MAX_PIXELS`] pixels. Call it before allocating anything.
pub fn check_size(width: u32, height: u32) -> Result<(), RenderError> {
    if width == 0 || height == 0 {
        return Err(RenderError::Size(format!(
            "the image would be {width}x{height} pixels; both sides must be at least 1"
        )));
    }
    if width > MAX_SIDE || height > MAX_SIDE {
        return Err(RenderError::Size(format!(
            "the image would be {width}x{height} pixels; at most {MAX_SIDE} pixels a side are allowed"
        )));
    }
    let pixels = u64::from(width) * u64::from(height);
    if pixels > MAX_PIXELS {
        return Err(RenderError::Size(format!(
            "the image would be {width}x{height} = {pixels} pixels; at most {MAX_PIXELS} are allowed"
        )));
    }
    Ok(())
}

/// RGBA8 from `data` in pixels of `channels` bytes, each spread by `rgba`, into a buffer
/// allocated fallibly.
fn expand(
    data: &[u8],
    channels: usize,
    rgba: impl Fn(&[u8]) -> [u8; 4],
) -> Result<Vec<u8>, RenderError> {
    let mut pixels = try_with_capacity(data.len() / channels * 4, "the image")?;
    for pixel in data.chunks_exact(channels) {
        pixels.extend_from_slice(&rgba(pixel));
    }
    Ok(pixels)
}

impl Image {
    /// An image filled with one straight-alpha RGBA colour.
    pub fn filled(width: u32, height: u32, rgba: [u8; 4]) -> Result<Image, RenderError> {
        check_size(width, height)?;
        let count = width as usize * height as usize;
        let mut pixels = try_with_capacity(count * 4, "the image pixels")?;
        for _ in 0..count {
            pixels.extend_from_slice(&rgba);
        }
        Ok(Image {
            width,
            height,
            pixels,
        })
    }

    /// Wraps RGBA8 pixels; `pixels.len()` must be `4 × width × height`.
    pub fn from_rgba(width: u32, height: u32, pixels: Vec<u8>) -> Result<Image, RenderError> {
        check_size(width, height)?;
        let expected = width as usize * height as usize * 4;
        if pixels.len() != expected {
            return Err(RenderError::Size(format!(
                "{} bytes given for a {width}x{height} RGBA image, which needs {expected}",
                pixels.len()
            )));
        }
        Ok(Image {
            width,
            height,
            pixels,
        })
    }

    pub fn width(&self) -> u32 {
        self.width
    }

    pub fn height(&self) -> u32 {
        self.height
    }

    /// The RGBA8 bytes, row-major from the top-left.
    pub fn pixels(&self) -> &[u8] {
        &self.pixels
    }

    pub fn pixels_mut(&mut self) -> &mut [u8] {
        &mut self.pixels
    }

    pub fn into_pixels(self) -> Vec<u8> {
        self.pixels
    }

    /// The pixel at column `x`, row `y`, or `None` outside the image.
    pub fn pixel(&self, x: u32, y: u32) -> Option<[u8; 4]> {
        if x >= self.width || y >= self.height {
            return None;
        }
        let i = (y as usize * self.width as usize + x as usize) * 4;
        Some([
            self.pixels[i],
            self.pixels[i + 1],
            self.pixels[i + 2],
            self.pixels[i + 3],
        ])
    }

    /// Encodes as an 8-bit RGBA PNG.
    pub fn encode_png(&self) -> Result<Vec<u8>, RenderError> {
        // Room for the worst case up front, fallibly: deflate's stored blocks for data that does
        // not compress (5 bytes a 64 KiB block), a filter byte a row, the chunks' headers.
        let raw = self.pixels.len() + self.height as usize;
        let mut bytes = try_with_capacity(raw + raw / 8192 + 4096, "the PNG file")?;
        {
            let mut encoder = png::Encoder::new(&mut bytes, self.width, self.height);
            encoder.set_color(png::ColorType::Rgba);
            encoder.set_depth(png::BitDepth::Eight);
            // fdeflate's PNG-tuned compressor. The default level spent more time encoding a busy
            // 700² picture than rendering it (466 ms against 11 ms, for files 6 % smaller on a
            // scene of 1,000 strokes, 37 % smaller on the apple).
            encoder.set_compression(png::Compression::Fast);
            let mut writer = encoder
                .write_header()
                .map_err(|e| RenderError::Png(e.to_string()))?;
            writer
                .write_image_data(&self.pixels)
                .map_err(|e| RenderError::Png(e.to_string()))?;
            writer
                .finish()
                .map_err(|e| RenderError::Png(e.to_string()))?;
        }
        Ok(bytes)
    }

    /// Decodes a PNG of any colour type and bit depth into RGBA8 (grey is spread to RGB, a
    /// missing alpha channel is opaque, 16-bit channels keep their high byte). The size is
    /// checked against [`MAX_SIDE`] and [`MAX_PIXELS`] before the pixels are allocated.
    pub fn decode_png(bytes: &[u8]) -> Result<Image, RenderError> {
        let mut decoder = png::Decoder::new(std::io::Cursor::new(bytes));
        decoder.set_transformations(png::Transformations::normalize_to_color8());
        let header = decoder
            .read_header_info()
            .map_err(|e| RenderError::Png(e.to_string()))?;
        check_size(header.width, header.height)?;
        let mut reader = decoder
            .read_info()
            .map_err(|e| RenderError::Png(e.to_string()))?;
        let size = reader
            .output_buffer_size()
            .ok_or_else(|| RenderError::Png("the PNG is too large to decode".to_string()))?;
        let mut buffer = try_filled(size, 0u8, "the decoded PNG")?;
        let info = reader
            .next_frame(&mut buffer)
            .map_err(|e| RenderError::Png(e.to_string()))?;
        let (width, height) = (info.width, info.height);
        let count = width as usize * height as usize;
        let data = &buffer[..info.buffer_size()];
        let pixels: Vec<u8> = match info.color_type {
            png::ColorType::Rgba => {
                let mut pixels = try_filled(data.len(), 0u8, "the image")?;
                pixels.copy_from_slice(data);
                pixels
            }
            png::ColorType::Rgb => expand(data, 3, |p| [p[0], p[1], p[2], 255])?,
            png::ColorType::GrayscaleAlpha => expand(data, 2, |p| [p[0], p[0], p[0], p[1]])?,
            png::ColorType::Grayscale => expand(data, 1, |p| [p[0], p[0], p[0], 255])?,
            png::ColorType::Indexed => {
                return Err(RenderError::Png(
                    "an indexed PNG was not expanded to RGB".to_string(),
                ));
            }
        };
        if pixels.len() != count * 4 {
            return Err(RenderError::Png(format!(
                "the PNG's {width}x{height} pixel data is truncated"
            )));
        }
        Image::from_rgba(width, height, pixels)
    }

    /// The image at half size: each output pixel is the mean of a 2×2 block, averaged in
    /// premultiplied alpha so that transparent pixels do not darken edges. Odd last rows and
    /// columns are dropped.
    pub fn downsample_2x(&self) -> Result<Image, RenderError> {
        let (w, h) = (self.width / 2, self.height / 2);
        check_size(w, h)?;
        let mut out = try_with_capacity(w as usize * h as usize * 4, "the half-size image")?;
        for y in 0..h {
            for x in 0..w {
                let mut sum = [0.0f64; 4];
                for (dx, dy) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                    let p = self.pixel(2 * x + dx, 2 * y + dy).unwrap_or([0; 4]);
                    let alpha = f64::from(p[3]) / 255.0;
                    for c in 0..3 {
                        sum[c] += f64::from(p[c]) * alpha;
                    }
                    sum[3] += alpha;
                }
                let alpha = sum[3] / 4.0;
                let colour = |c: usize| if sum[3] > 0.0 { sum[c] / sum[3] } else { 0.0 };
                out.extend_from_slice(&[
                    to_u8(colour(0)),
                    to_u8(colour(1)),
                    to_u8(colour(2)),
                    to_u8(alpha * 255.0),
                ]);
            }
        }
        Image::from_rgba(w, h, out)
    }
}

fn to_u8(value: f64) -> u8 {
    value.round().clamp(0.0, 255.0) as u8
}

/// How far apart two images of the same size are, over all four channels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Difference {
    /// The peak signal-to-noise ratio `10 log₁₀(255² / MSE)` in dB; infinite for equal images.
    pub psnr_db: f64,
    /// The largest absolute difference of any channel of any pixel.
    pub max_error: u8,
    /// The share of pixels with some channel more than 8 levels apart.
    pub differing_share: f64,
}

/// Compares two images of the same size; an error names the two sizes when they differ.
pub fn compare(a: &Image, b: &Image) -> Result<Difference, RenderError> {
    if a.width != b.width || a.height != b.height {
        return Err(RenderError::Size(format!(
            "cannot compare a {}x{} image with a {}x{} one",
            a.width, a.height, b.width, b.height
        )));
    }
    let mut squared = 0.0f64;
    let mut max_error = 0u8;
    let mut differing = 0usize;
    for (pa, pb) in a.pixels.chunks_exact(4).zip(b.pixels.chunks_exact(4)) {
        let mut pixel_max = 0u8;
        for c in 0..4 {
            let d = pa[c].abs_diff(pb[c]);
            squared += f64::from(d) * f64::from(d);
            pixel_max = pixel_max.max(d);
        }
        max_error = max_error.max(pixel_max);
        if pixel_max > 8 {
            differing += 1;
        }
    }
    let mse = squared / a.pixels.len() as f64;
    let psnr_db = if mse == 0.0 {
        f64::INFINITY
    } else {
        10.0 * (255.0f64 * 255.0 / mse).log10()
    };
    Ok(Difference {
        psnr_db,
        max_error,
        differing_share: differing as f64 / (a.pixels.len() / 4) as f64,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_allocation_too_large_for_memory_is_an_error_not_an_abort() {
        let error = try_filled(usize::MAX / 4, 0u8, "a huge buffer").unwrap_err();
        assert!(error
            .to_string()
            .contains("out of memory: cannot allocate a huge buffer"));
        assert_eq!(try_filled(3, 7u32, "a small one").unwrap(), [7, 7, 7]);
        let error = try_with_capacity::<[f32; 4]>(usize::MAX / 32, "the picture").unwrap_err();
        assert!(
            error.to_string().contains(&format!(
                "cannot allocate the picture ({} x 16 bytes)",
                usize::MAX / 32
            )),
            "{error}"
        );
        let room: Vec<u8> = try_with_capacity(100, "a small one").unwrap();
        assert!(room.is_empty() && room.capacity() >= 100);
    }

    #[test]
    fn size_limits_are_checked() {
        assert!(check_size(0, 10).is_err());
        assert!(check_size(10, 0).is_err());
        assert!(check_size(MAX_SIDE + 1, 1).is_err());
        assert!(
            check_size(MAX_SIDE, MAX_SIDE).is_err(),
            "2^28 pixels exceed the pixel limit"
        );
        assert!(check_size(8192, 8192).is_ok());
        assert!(check_size(1, 1).is_ok());
    }

    #[test]
    fn png_round_trips() {
        let pixels: Vec<u8> = (0..3 * 2 * 4).map(|i| (i * 11) as u8).collect();
        let image = Image::from_rgba(3, 2, pixels).unwrap();
        let decoded = Image::decode_png(&image.encode_png().unwrap()).unwrap();
        assert_eq!(decoded, image);
    }

    #[test]
    fn rgb_png_decodes_opaque() {
        let mut bytes = Vec::new();
        {
            let mut encoder = png::Encoder::new(&mut bytes, 2, 1);
            encoder.set_color(png::ColorType::Rgb);
            let mut writer = encoder.write_header().unwrap();
            writer.write_image_data(&[1, 2, 3, 4, 5, 6]).unwrap();
        }
        let image = Image::decode_png(&bytes).unwrap();
        assert_eq!(image.pixels(), &[1, 2, 3, 255, 4, 5, 6, 255]);
    }

    #[test]
    fn garbage_is_not_a_png() {
        assert!(matches!(
            Image::decode_png(b"not a png"),
            Err(RenderError::Png(_))
        ));
    }

    #[test]
    fn wrong_pixel_count_is_rejected() {
        assert!(Image::from_rgba(2, 2, vec![0; 15]).is_err());
    }

    #[test]
    fn downsample_averages_premultiplied() {
        // One opaque red pixel and three transparent ones: a quarter-covered red pixel.
        let mut image = Image::filled(2, 2, [0, 0, 0, 0]).unwrap();
        image.pixels_mut()[..4].copy_from_slice(&[255, 0, 0, 255]);
        let half = image.downsample_2x().unwrap();
        assert_eq!(half.pixel(0, 0), Some([255, 0, 0, 64]));
    }

    #[test]
    fn compare_measures_psnr() {
        let a = Image::filled(4, 4, [100, 100, 100, 255]).unwrap();
        let b = Image::filled(4, 4, [110, 100, 100, 255]).unwrap();
        let d = compare(&a, &b).unwrap();
        assert_eq!(d.max_error, 10);
        // MSE = 10² / 4 channels = 25.
        assert!((d.psnr_db - 10.0 * (65025.0f64 / 25.0).log10()).abs() < 1e-9);
        assert_eq!(compare(&a, &a).unwrap().psnr_db, f64::INFINITY);
    }
}
