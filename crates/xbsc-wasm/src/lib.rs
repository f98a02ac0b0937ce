//! WebAssembly facade.
