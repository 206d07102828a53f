//! Property elements (`<float>`, `<point>`, `<rgb>`, …) and transform operations, read from their
//! attributes after `$name` substitution.

use glam::{DMat4, DVec3};

use super::transform;
use super::value::{
    parse_boolean, parse_float, parse_floats, parse_integer, parse_spectrum_value, tokenize,
};
use super::Value;

/// The attributes of one element after substitution: (name, value, byte offset of the
/// attribute in its file).
#[derive(Debug, Default)]
pub(crate) struct Attrs {
    pub(crate) list: Vec<(String, String, usize)>,
}

impl Attrs {
    /// The value of attribute `name`.
    pub(crate) fn get(&self, name: &str) -> Option<&str> {
        self.list
            .iter()
            .find(|(n, _, _)| n == name)
            .map(|(_, v, _)| v.as_str())
    }

    /// The byte offset of attribute `name`.
    pub(crate) fn pos(&self, name: &str) -> Option<usize> {
        self.list.iter().find(|(n, _, _)| n == name).map(|a| a.2)
    }

    fn require(&self, name: &str) -> Result<&str, String> {
        self.get(name)
            .ok_or_else(|| format!("missing attribute \"{name}\""))
    }
}

/// The property element names.
pub(crate) const PROPERTY_TAGS: [&str; 9] = [
    "float",
    "integer",
    "boolean",
    "string",
    "point",
    "vector",
    "rgb",
    "spectrum",
    "transform",
];

/// The transform operation element names.
pub(crate) const TRANSFORM_OPS: [&str; 5] = ["translate", "rotate", "scale", "matrix", "lookat"];

/// The attributes an element may have and those it must have.
pub(crate) fn attribute_rules(element: &str) -> (&'static [&'static str], &'static [&'static str]) {
    match element {
        "float" | "integer" | "boolean" | "string" | "rgb" => {
            (&["name", "value"], &["name", "value"])
        }
        "point" | "vector" => (&["name", "value", "x", "y", "z"], &["name"]),
        "spectrum" => (&["name", "value", "filename"], &["name"]),
        "transform" => (&["name"], &["name"]),
        "translate" | "scale" => (&["value", "x", "y", "z"], &[]),
        "rotate" => (&["value", "x", "y", "z", "angle"], &["angle"]),
        "matrix" => (&["value"], &["value"]),
        "lookat" => (&["origin", "target", "up"], &["origin", "target"]),
        "ref" => (&["id", "name"], &["id"]),
        "include" => (&["filename", "name"], &["filename"]),
        "alias" => (&["id", "as"], &["id", "as"]),
        "default" => (&["name", "value"], &["name", "value"]),
        "path" => (&["value"], &["value"]),
        _ => (&["type", "id", "name"], &["type"]),
    }
}

/// The value of a property element other than `<transform>` and `<spectrum filename>` (which
/// need the file resolver and the element's children).
pub(crate) fn parse_property(element: &str, attrs: &Attrs) -> Result<Value, String> {
    Ok(match element {
        "float" => Value::Float(parse_float(attrs.require("value")?)?),
        "integer" => Value::Integer(parse_integer(attrs.require("value")?)?),
        "boolean" => Value::Boolean(parse_boolean(attrs.require("value")?)?),
        "string" => Value::String(attrs.require("value")?.to_owned()),
        "point" => Value::Point(xyz(attrs, 0.0)?.to_array()),
        "vector" => Value::Vector(xyz(attrs, 0.0)?.to_array()),
        "rgb" => {
            let v = parse_floats(attrs.require("value")?, 3, true)?;
            Value::Rgb([v[0], v[1], v[2]])
        }
        "spectrum" => Value::Spectrum(parse_spectrum_value(attrs.require("value")?)?),
        other => return Err(format!("<{other}> is not a property")),
    })
}

/// A 3-vector from `value` (one number, repeated, or three) or from `x`, `y`, `z` (each
/// `default` where absent); mixing the two forms is an error.
fn xyz(attrs: &Attrs, default: f64) -> Result<DVec3, String> {
    let components = ["x", "y", "z"].map(|c| attrs.get(c));
    if let Some(value) = attrs.get("value") {
        if components.iter().any(Option::is_some) {
            return Err("give either \"value\" or \"x\", \"y\", \"z\", not both".into());
        }
        return Ok(DVec3::from_slice(&parse_floats(value, 3, true)?));
    }
    let mut v = [default; 3];
    for (slot, text) in v.iter_mut().zip(components) {
        if let Some(text) = text {
            *slot = parse_float(text)?;
        }
    }
    Ok(DVec3::from_array(v))
}

/// A vector written as `"x, y, z"` (the `origin`, `target`, `up` of `<lookat>`).
fn named_vector(attrs: &Attrs, name: &str) -> Result<DVec3, String> {
    let text = attrs.require(name)?;
    parse_floats(text, 3, false)
        .map(|v| DVec3::from_slice(&v))
        .map_err(|e| format!("\"{name}\": {e}"))
}

/// The matrix of one transform operation element.
pub(crate) fn transform_op(element: &str, attrs: &Attrs) -> Result<DMat4, String> {
    match element {
        "translate" => Ok(transform::translate(xyz(attrs, 0.0)?)),
        "scale" => Ok(transform::scale(xyz(attrs, 1.0)?)),
        "rotate" => {
            let angle = parse_float(attrs.require("angle")?)?;
            transform::rotate(xyz(attrs, 0.0)?, angle)
        }
        "matrix" => {
            let values = tokenize(attrs.require("value")?)
                .into_iter()
                .map(parse_float)
                .collect::<Result<Vec<_>, _>>()?;
            transform::matrix(&values)
        }
        "lookat" => {
            let up = match attrs.get("up") {
                Some(_) => named_vector(attrs, "up")?,
                None => DVec3::ZERO,
            };
            transform::look_at(
                named_vector(attrs, "origin")?,
                named_vector(attrs, "target")?,
                up,
            )
        }
        other => Err(format!("<{other}> is not a transform operation")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn attrs(list: &[(&str, &str)]) -> Attrs {
        Attrs {
            list: list
                .iter()
                .map(|(n, v)| (n.to_string(), v.to_string(), 0))
                .collect(),
        }
    }

    #[test]
    fn vectors() {
        let v = parse_property("point", &attrs(&[("name", "p"), ("value", "1 2, 3")])).unwrap();
        assert_eq!(v, Value::Point([1.0, 2.0, 3.0]));
        let v = parse_property("vector", &attrs(&[("name", "p"), ("y", "2")])).unwrap();
        assert_eq!(v, Value::Vector([0.0, 2.0, 0.0]));
        assert!(parse_property("point", &attrs(&[("value", "1"), ("x", "2")])).is_err());
        let s = transform_op("scale", &attrs(&[("x", "2")])).unwrap();
        assert_eq!(s, DMat4::from_scale(DVec3::new(2.0, 1.0, 1.0)));
        let s = transform_op("scale", &attrs(&[("value", "3")])).unwrap();
        assert_eq!(s, DMat4::from_scale(DVec3::splat(3.0)));
    }
}
