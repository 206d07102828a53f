//! The error of the mesh loaders: a file, a place in it and a message.

use std::fmt;
use std::path::{Path, PathBuf};

/// Where in a mesh file an error is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MeshPlace {
    /// A line of a text file (OBJ, PLY header, ASCII PLY), 1-based.
    Line(u64),
    /// A byte offset in a binary file (from the start of the file).
    Byte(u64),
}

/// An error while loading a mesh, printed as `file:line: message` or `file: byte N: message`.
#[derive(Clone, Debug, PartialEq)]
pub struct MeshError {
    /// The mesh file.
    pub file: PathBuf,
    /// Where in the file, if the error belongs to a place.
    pub place: Option<MeshPlace>,
    /// What is wrong.
    pub message: String,
}

impl MeshError {
    /// An error at `place` of `file`.
    pub fn new(file: &Path, place: Option<MeshPlace>, message: impl Into<String>) -> Self {
        MeshError {
            file: file.to_path_buf(),
            place,
            message: message.into(),
        }
    }
}

impl fmt::Display for MeshError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let file = self.file.display();
        match self.place {
            Some(MeshPlace::Line(line)) => write!(f, "{file}:{line}: {}", self.message),
            Some(MeshPlace::Byte(byte)) => write!(f, "{file}: byte {byte}: {}", self.message),
            None => write!(f, "{file}: {}", self.message),
        }
    }
}

impl std::error::Error for MeshError {}
