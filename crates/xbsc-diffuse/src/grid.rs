use crate::DiffuseError;

/// The largest number of pixels a grid may have: 8192 x 8192 = 2^26.
///
/// A one-shot solve of RGB on one thread with [`crate::solve_owned`] keeps about 41 bytes a
/// pixel at its peak (the values, which become the solution, 12; the multigrid hierarchy, 10;
/// one channel's vectors and its solution, 19; see [`crate::Solver`]), so the largest grid
/// needs about 2.8 GB; [`crate::solve`] keeps the constraints besides the solution, 13 bytes
/// a pixel more (17 for constraints drawn from curves). On grids of at most
/// [`crate::SIDE_BY_SIDE_MAX_PIXELS`] pixels each further channel's solution adds 4 bytes a
/// pixel, and each further thread solving a channel of its own 15 (larger grids solve one
/// channel at a time on all the threads).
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

/// Element types of the solver's buffers whose all-zero bytes are a valid value (0 or
/// `false`), so that a zero-filled buffer can come straight from the allocator.
///
/// # Safety
///
/// All-zero bytes must be a valid value of the type, and the type must not be zero-sized.
pub(crate) unsafe trait Element: Clone {
    /// Whether the value's bytes are all zero.
    fn is_zero(&self) -> bool;
}

// SAFETY: all-zero bytes are 0.0, 0, `false` and arrays of 0.0; none is zero-sized.
unsafe impl Element for f32 {
    fn is_zero(&self) -> bool {
        self.to_bits() == 0
    }
}
unsafe impl Element for f64 {
    fn is_zero(&self) -> bool {
        self.to_bits() == 0
    }
}
unsafe impl Element for u8 {
    fn is_zero(&self) -> bool {
        *self == 0
    }
}
unsafe impl Element for u32 {
    fn is_zero(&self) -> bool {
        *self == 0
    }
}
unsafe impl Element for bool {
    fn is_zero(&self) -> bool {
        !*self
    }
}

/// Writes 0 to one value of every 4 KB page of `buffer`: the first write to a page of a zeroed
/// allocation is what makes the system give it memory (a page fault), so that this puts the
/// cost where the caller wants it (see [`crate::Solver::prepare`]). For the solver's planes
/// and vectors, which are 0 off their cells, and whose cells a solve writes before it reads
/// them. Volatile, so that the compiler, which knows a zeroed allocation is 0, keeps the
/// writes.
pub(crate) fn touch_pages(buffer: &mut [f32]) {
    const PAGE_VALUES: usize = 4096 / std::mem::size_of::<f32>();
    for page in buffer.chunks_mut(PAGE_VALUES) {
        // SAFETY: `page[0]` is a valid, aligned `f32` of a slice borrowed mutably.
        unsafe { std::ptr::write_volatile(&mut page[0], 0.0) };
    }
}

/// A vector of `len` elements all equal to `value`, or [`DiffuseError::OutOfMemory`] instead
/// of an abort.
pub(crate) fn try_filled<T: Element>(len: usize, value: T) -> Result<Vec<T>, DiffuseError> {
    let mut vector = Vec::new();
    try_refill(&mut vector, len, value)?;
    Ok(vector)
}

/// `vector` made a copy of `values`, reusing its allocation when it is large enough.
pub(crate) fn try_copy<T: Clone>(vector: &mut Vec<T>, values: &[T]) -> Result<(), DiffuseError> {
    vector.clear();
    vector
        .try_reserve_exact(values.len())
        .map_err(|_| DiffuseError::OutOfMemory {
            bytes: std::mem::size_of_val(values),
        })?;
    vector.extend_from_slice(values);
    Ok(())
}

/// Resizes `vector` to `len` elements all equal to `value`, reusing its allocation when it is
/// large enough. A zero-filled buffer that needs a new allocation takes zeroed memory from the
/// allocator: a large one is fresh pages, already zero, so nothing passes over it until it is
/// used (a one-shot solve would otherwise write each buffer twice, and fault its pages in
/// before their first use).
pub(crate) fn try_refill<T: Element>(
    vector: &mut Vec<T>,
    len: usize,
    value: T,
) -> Result<(), DiffuseError> {
    let out_of_memory = || DiffuseError::OutOfMemory {
        bytes: len.saturating_mul(std::mem::size_of::<T>()),
    };
    vector.clear();
    if value.is_zero() && vector.capacity() < len {
        // Released first, so that the old and the new buffer are never held together.
        *vector = Vec::new();
        let layout = std::alloc::Layout::array::<T>(len).map_err(|_| out_of_memory())?;
        // SAFETY: the layout's size is not zero (`len > capacity >= 0` elements of a type
        // that is not zero-sized).
        let pointer = unsafe { std::alloc::alloc_zeroed(layout) }.cast::<T>();
        if pointer.is_null() {
            return Err(out_of_memory());
        }
        // SAFETY: allocated by the global allocator with the layout of `len` elements of `T`
        // (so the capacity is `len`), all of them initialised: zero bytes are a valid `T`.
        *vector = unsafe { Vec::from_raw_parts(pointer, len, len) };
        return Ok(());
    }
    vector.try_reserve_exact(len).map_err(|_| out_of_memory())?;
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
        assert!(try_refill(&mut vector, len, 1.0).is_err());
        try_refill(&mut vector, 2, 5.0).unwrap();
        assert_eq!(vector, [5.0, 5.0]);
    }

    #[test]
    fn a_refilled_vector_holds_the_value_whether_it_is_reused_or_allocated_anew() {
        let mut vector = vec![1.0f32; 3];
        // Reused (large enough), then grown (a zeroed allocation), then reused again.
        try_refill(&mut vector, 2, 0.0).unwrap();
        assert_eq!(vector, [0.0, 0.0]);
        try_refill(&mut vector, 1000, 0.0).unwrap();
        assert!(vector.len() == 1000 && vector.iter().all(|&v| v == 0.0));
        vector[7] = 3.0;
        try_refill(&mut vector, 10, 0.0).unwrap();
        assert_eq!(vector, [0.0; 10]);
        try_refill(&mut vector, 2000, 2.5).unwrap();
        assert!(vector.len() == 2000 && vector.iter().all(|&v| v == 2.5));
        // -0.0 is not all-zero bytes: filled, not taken from zeroed memory.
        let negative = try_filled(5000, -0.0f32).unwrap();
        assert!(negative.iter().all(|v| v.to_bits() == (-0.0f32).to_bits()));
        assert_eq!(try_filled(0, 0.0f64).unwrap(), Vec::<f64>::new());
        assert_eq!(try_filled(4, false).unwrap(), [false; 4]);
    }
}
