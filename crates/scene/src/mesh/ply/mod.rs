//! Stanford PLY: the header (format, elements, properties) and the loader that reads the
//! `vertex` and `face` elements of an ASCII, binary little-endian or binary big-endian file.
//!
//! Vertex properties `x y z`, `nx ny nz` and texture coordinates (`u v`, `s t`, `texture_u
//! texture_v` or `texture_s texture_t`) of any scalar type are read; the face list
//! `vertex_indices` (or `vertex_index`) may have any count and index type, and polygons become
//! triangle fans. Other elements and properties, lists included, are skipped.

mod body;

use std::path::Path;

use super::{MeshData, MeshError, MeshPlace};

/// A PLY scalar type.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Scalar {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl Scalar {
    fn parse(name: &str) -> Option<Scalar> {
        Some(match name {
            "char" | "int8" => Scalar::I8,
            "uchar" | "uint8" => Scalar::U8,
            "short" | "int16" => Scalar::I16,
            "ushort" | "uint16" => Scalar::U16,
            "int" | "int32" => Scalar::I32,
            "uint" | "uint32" => Scalar::U32,
            "float" | "float32" => Scalar::F32,
            "double" | "float64" => Scalar::F64,
            _ => return None,
        })
    }

    /// The size in bytes in a binary file.
    pub(crate) fn size(self) -> usize {
        match self {
            Scalar::I8 | Scalar::U8 => 1,
            Scalar::I16 | Scalar::U16 => 2,
            Scalar::I32 | Scalar::U32 | Scalar::F32 => 4,
            Scalar::F64 => 8,
        }
    }
}

/// A property of an element: a scalar or a list (count type, item type).
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Kind {
    Scalar(Scalar),
    List(Scalar, Scalar),
}

#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Property {
    pub(crate) name: String,
    pub(crate) kind: Kind,
}

#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Element {
    pub(crate) name: String,
    pub(crate) count: u64,
    pub(crate) props: Vec<Property>,
    /// The header line that declares it.
    pub(crate) line: u64,
}

impl Element {
    pub(crate) fn find(&self, name: &str) -> Option<usize> {
        self.props.iter().position(|p| p.name == name)
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Format {
    Ascii,
    BinaryLittleEndian,
    BinaryBigEndian,
}

#[derive(Debug)]
pub(crate) struct Header {
    pub(crate) format: Format,
    pub(crate) elements: Vec<Element>,
    /// The byte offset where the data begins.
    pub(crate) body_start: usize,
    /// The number of header lines (the data of an ASCII file starts on the next).
    pub(crate) lines: u64,
}

/// Reads the PLY file `path` (ASCII or binary, either byte order).
pub fn load_ply(path: &Path) -> Result<MeshData, MeshError> {
    let bytes = std::fs::read(path)
        .map_err(|e| MeshError::new(path, None, format!("cannot read the file: {e}")))?;
    parse(&bytes, path)
}

pub(crate) fn parse(bytes: &[u8], path: &Path) -> Result<MeshData, MeshError> {
    let header = parse_header(bytes, path)?;
    body::read(bytes, &header, path)
}

/// Parses the header, up to and including the `end_header` line.
fn parse_header(bytes: &[u8], path: &Path) -> Result<Header, MeshError> {
    let mut pos = 0;
    let mut line_no = 0u64;
    let mut format = None;
    let mut elements: Vec<Element> = Vec::new();
    loop {
        let err = |line: u64, m: String| MeshError::new(path, Some(MeshPlace::Line(line)), m);
        let Some(len) = bytes[pos..].iter().position(|&b| b == b'\n') else {
            return Err(err(
                line_no + 1,
                "the header ends without \"end_header\"".into(),
            ));
        };
        line_no += 1;
        let raw = &bytes[pos..pos + len];
        pos += len + 1;
        let line = std::str::from_utf8(raw)
            .map_err(|_| err(line_no, "the header is not ASCII".into()))?
            .trim_end_matches('\r');
        let tokens: Vec<&str> = line.split_ascii_whitespace().collect();
        if line_no == 1 {
            if line.trim() != "ply" {
                return Err(err(
                    1,
                    "not a PLY file (the first line is not \"ply\")".into(),
                ));
            }
            continue;
        }
        let bad = |what: &str| err(line_no, format!("malformed {what} line \"{line}\""));
        match tokens.first().copied() {
            Some("format") => {
                format = Some(match tokens.get(1).copied() {
                    Some("ascii") => Format::Ascii,
                    Some("binary_little_endian") => Format::BinaryLittleEndian,
                    Some("binary_big_endian") => Format::BinaryBigEndian,
                    _ => return Err(bad("format")),
                });
            }
            Some("element") => {
                let [_, name, count] = tokens[..] else {
                    return Err(bad("element"));
                };
                let count = count.parse().map_err(|_| bad("element"))?;
                elements.push(Element {
                    name: name.to_owned(),
                    count,
                    props: Vec::new(),
                    line: line_no,
                });
            }
            Some("property") => {
                let element = elements
                    .last_mut()
                    .ok_or_else(|| err(line_no, "a property before any element".into()))?;
                let scalar = |t: &str| {
                    Scalar::parse(t)
                        .ok_or_else(|| err(line_no, format!("unknown property type \"{t}\"")))
                };
                let (name, kind) = match tokens[..] {
                    [_, "list", count, item, name] => {
                        (name, Kind::List(scalar(count)?, scalar(item)?))
                    }
                    [_, ty, name] => (name, Kind::Scalar(scalar(ty)?)),
                    _ => return Err(bad("property")),
                };
                element.props.push(Property {
                    name: name.to_owned(),
                    kind,
                });
            }
            Some("end_header") => break,
            Some("comment" | "obj_info") | None => {}
            Some(other) => return Err(err(line_no, format!("unknown header keyword \"{other}\""))),
        }
    }
    let format = format.ok_or_else(|| {
        MeshError::new(
            path,
            Some(MeshPlace::Line(2)),
            "the header has no format line",
        )
    })?;
    Ok(Header {
        format,
        elements,
        body_start: pos,
        lines: line_no,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header() {
        let text = b"ply\r\nformat binary_little_endian 1.0\r\ncomment hi\r\n\
                     element vertex 3\r\nproperty float x\r\nproperty list uchar int idx\r\n\
                     end_header\r\nDATA";
        let h = parse_header(text, Path::new("a.ply")).unwrap();
        assert_eq!(h.format, Format::BinaryLittleEndian);
        assert_eq!(h.elements.len(), 1);
        assert_eq!(h.elements[0].count, 3);
        assert_eq!(
            h.elements[0].props[1].kind,
            Kind::List(Scalar::U8, Scalar::I32)
        );
        assert_eq!(&text[h.body_start..], b"DATA");
        assert_eq!(h.lines, 7);
    }

    #[test]
    fn header_errors() {
        let check = |text: &[u8], line: u64| {
            let e = parse_header(text, Path::new("a.ply")).unwrap_err();
            assert_eq!(e.place, Some(MeshPlace::Line(line)), "{e}");
        };
        check(b"plx\nformat ascii 1.0\nend_header\n", 1);
        check(b"ply\nformat ascii 1.0\nelement vertex\nend_header\n", 3);
        check(b"ply\nformat ascii 1.0\nelement vertex -1\nend_header\n", 3);
        check(b"ply\nformat ascii 1.0\nproperty float x\nend_header\n", 3);
        check(
            b"ply\nformat ascii 1.0\nelement v 1\nproperty quad x\nend_header\n",
            4,
        );
        check(b"ply\nformat ascii 1.0\nelement v 1\n", 4);
        check(b"ply\nformat utf8 1.0\nend_header\n", 2);
        check(b"ply\nend_header\n", 2);
    }
}
