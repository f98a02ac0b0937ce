//! Diffusion of colours on a pixel grid: the Laplace equation with fixed pixels.
