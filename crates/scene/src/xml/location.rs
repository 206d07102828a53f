//! Source locations: a file with a line and column, as error messages print them.

use std::fmt;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// A position in a scene file: `file:line:column`, both 1-based.
///
/// A location with `line == 0` stands for the file as a whole (for example when it cannot be
/// read) and prints as just the file name.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Location {
    /// The file, as it was given to the parser or found by `<include>` (not canonicalised).
    pub file: Arc<PathBuf>,
    /// Line number, 1-based (0: the whole file).
    pub line: u32,
    /// Column in characters, 1-based (0: the whole line or file).
    pub column: u32,
}

impl Location {
    /// A location at `line:column` of `file`.
    pub fn new(file: Arc<PathBuf>, line: u32, column: u32) -> Self {
        Location { file, line, column }
    }

    /// A location standing for the whole of `file`.
    pub fn whole_file(file: impl AsRef<Path>) -> Self {
        Location {
            file: Arc::new(file.as_ref().to_path_buf()),
            line: 0,
            column: 0,
        }
    }

    /// The directory holding the file (empty for a bare file name, i.e. the working directory).
    pub fn dir(&self) -> &Path {
        self.file.parent().unwrap_or(Path::new(""))
    }
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file.display())?;
        if self.line > 0 {
            write!(f, ":{}", self.line)?;
            if self.column > 0 {
                write!(f, ":{}", self.column)?;
            }
        }
        Ok(())
    }
}

/// Maps byte offsets of a text to line and column numbers (binary search over line starts).
#[derive(Debug)]
pub(crate) struct LineIndex {
    starts: Vec<usize>,
}

impl LineIndex {
    pub(crate) fn new(text: &str) -> Self {
        let mut starts = vec![0];
        starts.extend(
            text.bytes()
                .enumerate()
                .filter(|&(_, b)| b == b'\n')
                .map(|(i, _)| i + 1),
        );
        LineIndex { starts }
    }

    /// 1-based (line, column in characters) of byte offset `pos` in `text`.
    pub(crate) fn line_col(&self, text: &str, pos: usize) -> (u32, u32) {
        let pos = pos.min(text.len());
        let line = self.starts.partition_point(|&s| s <= pos) - 1;
        let start = self.starts[line];
        let column = text
            .get(start..pos)
            .map_or(pos - start, |s| s.chars().count());
        (line as u32 + 1, column as u32 + 1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_and_column() {
        let text = "ab\ncdé\n\nx";
        let index = LineIndex::new(text);
        assert_eq!(index.line_col(text, 0), (1, 1));
        assert_eq!(index.line_col(text, 1), (1, 2));
        assert_eq!(index.line_col(text, 3), (2, 1));
        // After the two-byte 'é' the column counts characters, not bytes.
        assert_eq!(index.line_col(text, 7), (2, 4));
        assert_eq!(index.line_col(text, 8), (3, 1));
        assert_eq!(index.line_col(text, 9), (4, 1));
        assert_eq!(index.line_col(text, 100), (4, 2));
    }

    #[test]
    fn display() {
        let file = Arc::new(PathBuf::from("scenes/a.xml"));
        assert_eq!(
            Location::new(file.clone(), 3, 7).to_string(),
            "scenes/a.xml:3:7"
        );
        assert_eq!(Location::whole_file("a.xml").to_string(), "a.xml");
        assert_eq!(Location::new(file, 3, 7).dir(), Path::new("scenes"));
    }
}
