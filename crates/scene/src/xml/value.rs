//! Property values as the file states them, and the number parsing shared by all property tags.

use std::path::PathBuf;

use glam::DMat4;

/// The value of one property (`<float>`, `<rgb>`, `<transform>`, …) of a scene object.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    /// `<float name value>`; integer text is accepted.
    Float(f64),
    /// `<integer name value>`; the text must be integral.
    Integer(i64),
    /// `<boolean name value="true|false">` (case-insensitive).
    Boolean(bool),
    /// `<string name value>`; a property named `filename` holds the resolved absolute path.
    String(String),
    /// `<point name x y z>` or `<point name value="x, y, z">`.
    Point([f64; 3]),
    /// `<vector name x y z>` or `<vector name value="x, y, z">`.
    Vector([f64; 3]),
    /// `<rgb name value="r, g, b">`; a single number `v` is the grey `(v, v, v)`.
    Rgb([f64; 3]),
    /// `<spectrum name value=… | filename=…>`.
    Spectrum(SpectrumValue),
    /// `<transform name>` with its operations composed (each left-multiplied onto the previous).
    Transform(DMat4),
}

/// The value of a `<spectrum>` property.
#[derive(Clone, Debug, PartialEq)]
pub enum SpectrumValue {
    /// `value="v"`: one number, the constant spectrum.
    Uniform(f64),
    /// `value="λ:v, λ:v, …"`: (wavelength in nm, value) pairs, wavelengths strictly increasing.
    Pairs(Vec<(f64, f64)>),
    /// `filename="…"`: the resolved path of a `.spd` file, read by the builder.
    File(PathBuf),
}

impl Value {
    /// The XML tag that writes this kind of value (`float`, `rgb`, …), for messages.
    pub fn type_name(&self) -> &'static str {
        match self {
            Value::Float(_) => "float",
            Value::Integer(_) => "integer",
            Value::Boolean(_) => "boolean",
            Value::String(_) => "string",
            Value::Point(_) => "point",
            Value::Vector(_) => "vector",
            Value::Rgb(_) => "rgb",
            Value::Spectrum(_) => "spectrum",
            Value::Transform(_) => "transform",
        }
    }
}

/// Splits a list of numbers at commas and whitespace (empty pieces are dropped).
pub(crate) fn tokenize(text: &str) -> Vec<&str> {
    text.split(|c: char| c == ',' || c.is_whitespace())
        .filter(|t| !t.is_empty())
        .collect()
}

/// Parses one floating-point number (surrounding whitespace allowed).
pub(crate) fn parse_float(text: &str) -> Result<f64, String> {
    text.trim()
        .parse::<f64>()
        .map_err(|_| format!("could not parse \"{text}\" as a number"))
}

/// Parses a list of exactly `n` numbers; `allow_one` also accepts a single number, repeated.
pub(crate) fn parse_floats(text: &str, n: usize, allow_one: bool) -> Result<Vec<f64>, String> {
    let tokens = tokenize(text);
    let values = tokens
        .iter()
        .map(|t| parse_float(t))
        .collect::<Result<Vec<_>, _>>()?;
    match values.len() {
        len if len == n => Ok(values),
        1 if allow_one => Ok(vec![values[0]; n]),
        len => Err(format!(
            "expected {}{n} numbers, found {len} in \"{text}\"",
            if allow_one { "1 or " } else { "" }
        )),
    }
}

/// Parses an integer (surrounding whitespace allowed; no fraction, no exponent).
pub(crate) fn parse_integer(text: &str) -> Result<i64, String> {
    text.trim()
        .parse::<i64>()
        .map_err(|_| format!("could not parse \"{text}\" as an integer"))
}

/// Parses `true` or `false` in any case.
pub(crate) fn parse_boolean(text: &str) -> Result<bool, String> {
    match text.trim().to_ascii_lowercase().as_str() {
        "true" => Ok(true),
        "false" => Ok(false),
        _ => Err(format!(
            "could not parse \"{text}\" as a boolean (expected \"true\" or \"false\")"
        )),
    }
}

/// Parses the `value` of a `<spectrum>`: one number, or `λ:v` pairs with increasing λ.
pub(crate) fn parse_spectrum_value(text: &str) -> Result<SpectrumValue, String> {
    let tokens = tokenize(text);
    if tokens.is_empty() {
        return Err("empty spectrum value".into());
    }
    if tokens.len() == 1 && !tokens[0].contains(':') {
        return parse_float(tokens[0]).map(SpectrumValue::Uniform);
    }
    let mut pairs: Vec<(f64, f64)> = Vec::with_capacity(tokens.len());
    for token in tokens {
        let (lambda, value) = token
            .split_once(':')
            .ok_or_else(|| format!("expected wavelength:value pairs, found \"{token}\""))?;
        let pair = (parse_float(lambda)?, parse_float(value)?);
        if let Some(&(previous, _)) = pairs.last() {
            if pair.0.partial_cmp(&previous) != Some(std::cmp::Ordering::Greater) {
                return Err(format!(
                    "wavelengths must increase ({} nm follows {previous} nm)",
                    pair.0
                ));
            }
        }
        pairs.push(pair);
    }
    Ok(SpectrumValue::Pairs(pairs))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_and_lists() {
        assert_eq!(tokenize(" 1, 2 ,3\t4 "), ["1", "2", "3", "4"]);
        assert_eq!(parse_float(" 2 ").unwrap(), 2.0);
        assert!(parse_float("1.0x").is_err());
        assert_eq!(parse_floats("0.5", 3, true).unwrap(), [0.5; 3]);
        assert!(parse_floats("0.5, 1", 3, true).is_err());
        assert!(parse_floats("0.5", 3, false).is_err());
        assert_eq!(parse_integer("-12").unwrap(), -12);
        assert!(parse_integer("1.5").is_err());
        assert!(parse_boolean("TRUE").unwrap());
        assert!(parse_boolean("yes").is_err());
    }

    #[test]
    fn spectra() {
        assert_eq!(
            parse_spectrum_value("2").unwrap(),
            SpectrumValue::Uniform(2.0)
        );
        assert_eq!(
            parse_spectrum_value("400:0.1, 500:0.2 600:0.3").unwrap(),
            SpectrumValue::Pairs(vec![(400.0, 0.1), (500.0, 0.2), (600.0, 0.3)])
        );
        assert!(parse_spectrum_value("500:0.1, 400:0.2").is_err());
        assert!(parse_spectrum_value("400:0.1, 500").is_err());
        assert!(parse_spectrum_value("").is_err());
    }
}
