//! Animated images: a sequence of frames of one size as an APNG (the `png` crate) or a GIF
//! (the `gif` crate, each frame with its own 256-colour palette from NeuQuant), encoded into
//! memory one frame at a time, so that a caller need not hold every frame's pixels.
//!
//! Timing: an APNG frame shows for `1/fps` s exactly where `fps` is a whole number (the delay
//! fraction is `1/fps`), otherwise to 1/10 000 s. A GIF's delays are whole centiseconds: frame
//! `k` shows `round(100 (k+1) / fps) − round(100 k / fps)` cs, so the delays alternate (at 24
//! fps: 4, 4, 5, 4, 4, 4, …) and the whole animation keeps its duration to within 1 cs.
//! Browsers play a delay below 2 cs as 10 cs, so a GIF above [`MAX_GIF_FPS`] fps is refused.

use crate::{Image, RenderError};

/// The most pixels a whole sequence may have (frames × width × height): 2³⁰, about 2,000
/// frames of 700 × 700. Beyond it a run takes hours or fills a disk; `xbsc animate` and the
/// editor's export refuse it before anything is rendered.
pub const MAX_SEQUENCE_PIXELS: u64 = 1 << 30;

/// The highest frame rate a GIF is written at: 50 fps is 2 cs a frame, the shortest delay
/// browsers honour.
pub const MAX_GIF_FPS: f64 = 50.0;

/// NeuQuant's sampling factor for GIF palettes (1: every pixel, best and slowest; 30:
/// fastest). At 10 a 700 × 700 frame takes a few tens of milliseconds and its palette keeps
/// the smooth gradients of a diffused picture without visible bands.
const GIF_QUANTIZER_SPEED: i32 = 10;

/// What kind of animated image.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SequenceFormat {
    Apng,
    Gif,
}

/// How a sequence plays.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SequenceTiming {
    /// Frames per second, finite and > 0.
    pub fps: f64,
    /// Play again from the first frame after the last, forever; otherwise once.
    pub looping: bool,
}

/// An APNG or GIF being written into `out`, one frame at a time.
pub struct SequenceEncoder<'a> {
    inner: Inner<'a>,
    width: u32,
    height: u32,
    frames: u32,
    written: u32,
    timing: SequenceTiming,
}

enum Inner<'a> {
    Apng(png::Writer<&'a mut Vec<u8>>),
    Gif(gif::Encoder<&'a mut Vec<u8>>),
}

fn png_error(e: png::EncodingError) -> RenderError {
    RenderError::Png(e.to_string())
}

fn gif_error(e: gif::EncodingError) -> RenderError {
    RenderError::Png(format!("GIF: {e}"))
}

/// The APNG delay fraction of one frame at `fps`: `1/fps` for a whole `fps`, else the nearest
/// tenth of a millisecond.
pub fn apng_delay(fps: f64) -> (u16, u16) {
    if fps.fract() == 0.0 && (1.0..=f64::from(u16::MAX)).contains(&fps) {
        (1, fps as u16)
    } else {
        let numerator = (10_000.0 / fps).round().clamp(1.0, f64::from(u16::MAX));
        (numerator as u16, 10_000)
    }
}

/// The GIF delay of frame `k` at `fps`, centiseconds (see the module docs).
pub fn gif_delay(fps: f64, k: u32) -> u16 {
    let at = |k: u32| (100.0 * f64::from(k) / fps).round();
    (at(k + 1) - at(k)).clamp(1.0, f64::from(u16::MAX)) as u16
}

impl<'a> SequenceEncoder<'a> {
    /// Starts a sequence of `frames` frames of `width × height` in `out`. Checks the timing
    /// and, for a GIF, the frame rate and the size (at most 65 535 a side).
    pub fn new(
        out: &'a mut Vec<u8>,
        format: SequenceFormat,
        width: u32,
        height: u32,
        frames: u32,
        timing: SequenceTiming,
    ) -> Result<SequenceEncoder<'a>, RenderError> {
        crate::image::check_size(width, height)?;
        if frames == 0 {
            return Err(RenderError::Size(
                "an animated image needs at least 1 frame".into(),
            ));
        }
        if !(timing.fps.is_finite() && timing.fps > 0.0) {
            return Err(RenderError::Size(format!(
                "the frame rate must be a number above 0, got {}",
                timing.fps
            )));
        }
        let inner = match format {
            SequenceFormat::Apng => {
                let mut encoder = png::Encoder::new(out, width, height);
                encoder.set_color(png::ColorType::Rgba);
                encoder.set_depth(png::BitDepth::Eight);
                encoder.set_compression(png::Compression::Fast);
                encoder
                    .set_animated(frames, if timing.looping { 0 } else { 1 })
                    .map_err(png_error)?;
                let (numerator, denominator) = apng_delay(timing.fps);
                encoder
                    .set_frame_delay(numerator, denominator)
                    .map_err(png_error)?;
                // Each frame replaces the last whole: no blending of a transparent background
                // over the previous frame.
                encoder
                    .set_blend_op(png::BlendOp::Source)
                    .map_err(png_error)?;
                encoder
                    .set_dispose_op(png::DisposeOp::None)
                    .map_err(png_error)?;
                Inner::Apng(encoder.write_header().map_err(png_error)?)
            }
            SequenceFormat::Gif => {
                if timing.fps > MAX_GIF_FPS {
                    return Err(RenderError::Size(format!(
                        "a GIF plays at most {MAX_GIF_FPS} fps (its delays are whole centiseconds, and browsers slow delays below 2 cs to 10 cs); got {} fps: lower --fps, or write an APNG",
                        timing.fps
                    )));
                }
                let side = |v: u32| u16::try_from(v).ok();
                let (Some(w), Some(h)) = (side(width), side(height)) else {
                    return Err(RenderError::Size(format!(
                        "a GIF is at most 65535 pixels a side, got {width}x{height}"
                    )));
                };
                let mut encoder = gif::Encoder::new(out, w, h, &[]).map_err(gif_error)?;
                let repeat = if timing.looping {
                    gif::Repeat::Infinite
                } else {
                    gif::Repeat::Finite(0)
                };
                encoder.set_repeat(repeat).map_err(gif_error)?;
                Inner::Gif(encoder)
            }
        };
        Ok(SequenceEncoder {
            inner,
            width,
            height,
            frames,
            written: 0,
            timing,
        })
    }

    /// Adds the next frame; it must have the sequence's size, and there may be no more than
    /// the frames announced.
    pub fn push(&mut self, image: &Image) -> Result<(), RenderError> {
        if (image.width(), image.height()) != (self.width, self.height) {
            return Err(RenderError::Size(format!(
                "frame {} is {}x{} pixels; the sequence is {}x{}",
                self.written,
                image.width(),
                image.height(),
                self.width,
                self.height
            )));
        }
        if self.written == self.frames {
            return Err(RenderError::Size(format!(
                "the sequence was announced with {} frames; frame {} is one too many",
                self.frames, self.written
            )));
        }
        match &mut self.inner {
            Inner::Apng(writer) => writer.write_image_data(image.pixels()).map_err(png_error)?,
            Inner::Gif(encoder) => {
                let mut pixels = image.pixels().to_vec();
                // Sides checked in `new`.
                let mut frame = gif::Frame::from_rgba_speed(
                    self.width as u16,
                    self.height as u16,
                    &mut pixels,
                    GIF_QUANTIZER_SPEED,
                );
                frame.delay = gif_delay(self.timing.fps, self.written);
                frame.dispose = gif::DisposalMethod::Background;
                encoder.write_frame(&frame).map_err(gif_error)?;
            }
        }
        self.written += 1;
        Ok(())
    }

    /// Ends the sequence; every announced frame must have been pushed.
    pub fn finish(self) -> Result<(), RenderError> {
        if self.written != self.frames {
            return Err(RenderError::Size(format!(
                "the sequence was announced with {} frames and has {}",
                self.frames, self.written
            )));
        }
        match self.inner {
            Inner::Apng(writer) => writer.finish().map_err(png_error),
            Inner::Gif(encoder) => encoder
                .into_inner()
                .map(drop)
                .map_err(|e| RenderError::Png(format!("GIF: {e}"))),
        }
    }
}

/// A whole sequence at once: for callers that hold the frames (the editor's export).
pub fn encode_sequence(
    format: SequenceFormat,
    frames: &[Image],
    timing: SequenceTiming,
) -> Result<Vec<u8>, RenderError> {
    let first = frames
        .first()
        .ok_or_else(|| RenderError::Size("an animated image needs at least 1 frame".into()))?;
    let count = u32::try_from(frames.len())
        .map_err(|_| RenderError::Size(format!("{} frames are too many", frames.len())))?;
    let mut out = Vec::new();
    let mut encoder = SequenceEncoder::new(
        &mut out,
        format,
        first.width(),
        first.height(),
        count,
        timing,
    )?;
    for frame in frames {
        encoder.push(frame)?;
    }
    encoder.finish()?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frames() -> Vec<Image> {
        (0..5u8)
            .map(|k| Image::filled(8, 6, [40 * k, 255 - 40 * k, 100, 255]).unwrap())
            .collect()
    }

    #[test]
    fn delays_add_up_to_the_duration() {
        assert_eq!(apng_delay(24.0), (1, 24));
        assert_eq!(apng_delay(29.97), (334, 10_000));
        let delays: Vec<u16> = (0..24).map(|k| gif_delay(24.0, k)).collect();
        assert_eq!(delays.iter().map(|&d| u32::from(d)).sum::<u32>(), 100);
        assert!(delays.iter().all(|&d| d == 4 || d == 5), "{delays:?}");
        assert_eq!(gif_delay(10.0, 3), 10);
    }

    #[test]
    fn an_apng_decodes_to_its_frames() {
        let timing = SequenceTiming {
            fps: 24.0,
            looping: true,
        };
        let bytes = encode_sequence(SequenceFormat::Apng, &frames(), timing).unwrap();
        let decoder = png::Decoder::new(std::io::Cursor::new(&bytes));
        let mut reader = decoder.read_info().unwrap();
        let control = reader.info().animation_control.unwrap();
        assert_eq!((control.num_frames, control.num_plays), (5, 0));
        let mut buffer = vec![0; reader.output_buffer_size().unwrap()];
        for (k, frame) in frames().iter().enumerate() {
            reader.next_frame(&mut buffer).unwrap();
            let fc = reader.info().frame_control.unwrap();
            assert_eq!((fc.delay_num, fc.delay_den), (1, 24), "frame {k}");
            assert_eq!(&buffer[..frame.pixels().len()], frame.pixels(), "frame {k}");
        }
    }

    #[test]
    fn a_gif_decodes_to_its_frames_and_delays() {
        let timing = SequenceTiming {
            fps: 24.0,
            looping: false,
        };
        let bytes = encode_sequence(SequenceFormat::Gif, &frames(), timing).unwrap();
        let mut options = gif::DecodeOptions::new();
        options.set_color_output(gif::ColorOutput::RGBA);
        let mut decoder = options.read_info(std::io::Cursor::new(&bytes)).unwrap();
        assert_eq!((decoder.width(), decoder.height()), (8, 6));
        let mut count = 0;
        while let Some(frame) = decoder.read_next_frame().unwrap() {
            assert_eq!(frame.delay, gif_delay(24.0, count));
            // Five flat colours: each palette holds its frame's colour exactly.
            assert_eq!(&frame.buffer[..4], &frames()[count as usize].pixels()[..4]);
            count += 1;
        }
        assert_eq!(count, 5);
        assert_eq!(decoder.repeat(), gif::Repeat::Finite(0));
    }

    #[test]
    fn bad_sequences_are_errors() {
        let timing = SequenceTiming {
            fps: 60.0,
            looping: true,
        };
        let error = encode_sequence(SequenceFormat::Gif, &frames(), timing).unwrap_err();
        assert!(error.to_string().contains("at most 50 fps"), "{error}");
        let timing = SequenceTiming {
            fps: 24.0,
            looping: true,
        };
        assert!(encode_sequence(SequenceFormat::Apng, &[], timing).is_err());
        let mut mixed = frames();
        mixed.push(Image::filled(4, 4, [0, 0, 0, 255]).unwrap());
        let error = encode_sequence(SequenceFormat::Apng, &mixed, timing).unwrap_err();
        assert!(
            error.to_string().contains("frame 5 is 4x4 pixels"),
            "{error}"
        );
    }
}
