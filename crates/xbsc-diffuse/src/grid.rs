use crate::DiffuseError;

/// The largest number of pixels a grid may have: 8192 x 8192 = 2^26.
///
/// A one-shot solve on one thread keeps about 65 bytes a pixel for RGB at its peak (the
/// multigrid hierarchy, one channel's vectors, the constraints and the solution; see
/// [`crate::Solver`]), so the largest grid needs about 4.4 GB; each further thread solving a
/// channel of its own adds 19 bytes a pixel.
pub const MAX_PIXELS: u64 = 8192 * 8192;

/// The size of a diffusion problem: `width` x `height` pixels, `channels` interleaved `f32`
/// values per pixel (3 for RGB, 4 for RGBA).
///
/// Pixel `(x, y)` has its centre at `(x + 0.5, y + 0.5)`, y pointing down; its values start at
/// index `(y * width + x) * channels`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Grid {
    width: u32,
    height: u32,
    channels: usize,
}

impl Grid {
    /// A validated grid: both sides at least 1, at most [`MAX_PIXELS`] pixels, 3 or 4 channels.
    /// Checked before anything is allocated.
    pub fn new(width: u32, height: u32, channels: usize) -> Result<Self, DiffuseError> {
        if width == 0 || height == 0 {
            return Err(DiffuseError::ZeroSize { width, height });
        }
        if u64::from(width) * u64::from(height) > MAX_PIXELS {
            return Err(DiffuseError::TooLarge {
                width,
                height,
                max_pixels: MAX_PIXELS,
            });
        }
        if channels != 3 && channels != 4 {
            return Err(DiffuseError::Channels { channels });
        }
        Ok(Grid {
            width,
            height,
            channels,
        })
    }

    pub fn width(&self) -> u32 {
        self.width
    }

    pub fn height(&self) -> u32 {
        self.height
    }

    pub fn channels(&self) -> usize {
        self.channels
    }

    /// `width * height`.
    pub fn pixel_count(&self) -> usize {
        self.width as usize * self.height as usize
    }

    /// `width * height * channels`: the length of a value buffer.
    pub fn value_count(&self) -> usize {
        self.pixel_count() * self.channels
    }
}

/// A zero-filled vector of `len` elements, or [`DiffuseError::OutOfMemory`] instead of an abort.
pub(crate) fn try_filled<T: Clone>(len: usize, value: T) -> Result<Vec<T>, DiffuseError> {
    let mut vector = Vec::new();
    try_refill(&mut vector, len, value)?;
    Ok(vector)
}

/// Resizes `vector` to `len` elements all equal to `value`, reusing its allocation.
pub(crate) fn try_refill<T: Clone>(
    vector: &mut Vec<T>,
    len: usize,
    value: T,
) -> Result<(), DiffuseError> {
    vector.clear();
    vector
        .try_reserve_exact(len)
        .map_err(|_| DiffuseError::OutOfMemory {
            bytes: len.saturating_mul(std::mem::size_of::<T>()),
        })?;
    vector.resize(len, value);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_allocation_that_cannot_be_made_is_an_error_naming_its_size() {
        // More than the address space holds: refused without an attempt, never an abort.
        let len = usize::MAX / 8;
        let error = try_filled(len, 0.0f32).unwrap_err();
        assert_eq!(error, DiffuseError::OutOfMemory { bytes: len * 4 });
        let message = error.to_string();
        assert!(
            message.contains(&format!("({} bytes)", len * 4)),
            "{message}"
        );
        assert!(message.starts_with("out of memory"), "{message}");
        // The vector given back is still usable.
        let mut vector = vec![1.0f32; 3];
        assert!(try_refill(&mut vector, len, 0.0).is_err());
        try_refill(&mut vector, 2, 5.0).unwrap();
        assert_eq!(vector, [5.0, 5.0]);
    }
}
