//! # safenav-io
//!
//! File formats and pictures for safenav: map loaders with typed errors that name the file and the
//! problem, scenario files, and SVG / PNG rendering.
#![deny(missing_docs)]
