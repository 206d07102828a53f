//! One scene object (`<bsdf type="diffuse">…`) with its properties and the typed queries that
//! plugin builders use; every query marks the property as used, so that what no builder read can
//! be reported as an unknown parameter.

use std::sync::atomic::{AtomicBool, Ordering};

use glam::DMat4;

use super::{Child, Location, Tag, Value, XmlError};

/// A property of an object: its name, value, where it is written, and whether it was read.
#[derive(Debug)]
pub(crate) struct Property {
    pub(crate) name: String,
    pub(crate) value: Value,
    pub(crate) loc: Location,
    used: AtomicBool,
}

impl Property {
    pub(crate) fn new(name: String, value: Value, loc: Location) -> Self {
        Property {
            name,
            value,
            loc,
            used: AtomicBool::new(false),
        }
    }
}

/// A scene object: its tag, plugin, optional id, properties and nested objects.
#[derive(Debug)]
pub struct Object {
    /// The element that opened it (`shape`, `bsdf`, …).
    pub tag: Tag,
    /// The `type` attribute (`"scene"` for the `<scene>` root).
    pub plugin: String,
    /// The `id` attribute, if any.
    pub id: Option<String>,
    /// Where the opening tag is.
    pub loc: Location,
    /// Nested objects and `<ref>`s, in file order.
    pub children: Vec<Child>,
    pub(crate) props: Vec<Property>,
}

impl Object {
    pub(crate) fn new(tag: Tag, plugin: String, id: Option<String>, loc: Location) -> Self {
        Object {
            tag,
            plugin,
            id,
            loc,
            children: Vec::new(),
            props: Vec::new(),
        }
    }

    fn find(&self, name: &str) -> Option<&Property> {
        self.props.iter().find(|p| p.name == name)
    }

    fn get(&self, name: &str) -> Option<&Property> {
        let p = self.find(name)?;
        p.used.store(true, Ordering::Relaxed);
        Some(p)
    }

    fn mismatch(&self, p: &Property, expected: &str) -> XmlError {
        XmlError::at(
            p.loc.clone(),
            Some(&self.plugin),
            Some(&p.name),
            format!("expected {expected}, found <{}>", p.value.type_name()),
        )
    }

    /// The value of property `name`, of any type (marks it used).
    pub fn value(&self, name: &str) -> Option<&Value> {
        self.get(name).map(|p| &p.value)
    }

    /// A `<float>` (an `<integer>` is accepted too).
    pub fn float(&self, name: &str) -> Result<Option<f64>, XmlError> {
        match self.get(name) {
            None => Ok(None),
            Some(Property {
                value: Value::Float(v),
                ..
            }) => Ok(Some(*v)),
            Some(Property {
                value: Value::Integer(v),
                ..
            }) => Ok(Some(*v as f64)),
            Some(p) => Err(self.mismatch(p, "a <float>")),
        }
    }

    /// A `<float>`, or `default` where absent.
    pub fn float_or(&self, name: &str, default: f64) -> Result<f64, XmlError> {
        Ok(self.float(name)?.unwrap_or(default))
    }

    /// An `<integer>` (a `<float>` with an integral value is accepted too).
    pub fn integer(&self, name: &str) -> Result<Option<i64>, XmlError> {
        match self.get(name) {
            None => Ok(None),
            Some(Property {
                value: Value::Integer(v),
                ..
            }) => Ok(Some(*v)),
            Some(Property {
                value: Value::Float(v),
                ..
            }) if v.fract() == 0.0 && v.abs() < 9.0e15 => Ok(Some(*v as i64)),
            Some(p) => Err(self.mismatch(p, "an <integer>")),
        }
    }

    /// An `<integer>`, or `default` where absent.
    pub fn integer_or(&self, name: &str, default: i64) -> Result<i64, XmlError> {
        Ok(self.integer(name)?.unwrap_or(default))
    }

    /// A `<boolean>`.
    pub fn boolean(&self, name: &str) -> Result<Option<bool>, XmlError> {
        match self.get(name) {
            None => Ok(None),
            Some(Property {
                value: Value::Boolean(v),
                ..
            }) => Ok(Some(*v)),
            Some(p) => Err(self.mismatch(p, "a <boolean>")),
        }
    }

    /// A `<boolean>`, or `default` where absent.
    pub fn boolean_or(&self, name: &str, default: bool) -> Result<bool, XmlError> {
        Ok(self.boolean(name)?.unwrap_or(default))
    }

    /// A `<string>` (for `filename`: the resolved absolute path).
    pub fn string(&self, name: &str) -> Result<Option<&str>, XmlError> {
        match self.get(name) {
            None => Ok(None),
            Some(Property {
                value: Value::String(v),
                ..
            }) => Ok(Some(v)),
            Some(p) => Err(self.mismatch(p, "a <string>")),
        }
    }

    /// A `<string>`, or `default` where absent.
    pub fn string_or<'a>(&'a self, name: &str, default: &'a str) -> Result<&'a str, XmlError> {
        Ok(self.string(name)?.unwrap_or(default))
    }

    fn triple(&self, name: &str, expected: &str) -> Result<Option<[f64; 3]>, XmlError> {
        match self.get(name) {
            None => Ok(None),
            Some(Property {
                value: Value::Point(v) | Value::Vector(v),
                ..
            }) => Ok(Some(*v)),
            Some(p) => Err(self.mismatch(p, expected)),
        }
    }

    /// A `<point>` (a `<vector>` is accepted too, as in Mitsuba).
    pub fn point(&self, name: &str) -> Result<Option<[f64; 3]>, XmlError> {
        self.triple(name, "a <point>")
    }

    /// A `<vector>` (a `<point>` is accepted too, as in Mitsuba).
    pub fn vector(&self, name: &str) -> Result<Option<[f64; 3]>, XmlError> {
        self.triple(name, "a <vector>")
    }

    /// A `<transform>`.
    pub fn transform(&self, name: &str) -> Result<Option<DMat4>, XmlError> {
        match self.get(name) {
            None => Ok(None),
            Some(Property {
                value: Value::Transform(m),
                ..
            }) => Ok(Some(*m)),
            Some(p) => Err(self.mismatch(p, "a <transform>")),
        }
    }

    /// A `<transform>`, or the identity where absent.
    pub fn transform_or_identity(&self, name: &str) -> Result<DMat4, XmlError> {
        Ok(self.transform(name)?.unwrap_or(DMat4::IDENTITY))
    }

    /// Where property `name` is written. Does not mark it used.
    pub fn property_loc(&self, name: &str) -> Option<Location> {
        self.find(name).map(|p| p.loc.clone())
    }

    /// Whether property `name` is given. Does not mark it used.
    pub fn has(&self, name: &str) -> bool {
        self.find(name).is_some()
    }

    /// Marks property `name` used without reading it (e.g. a parameter accepted but ignored).
    pub fn mark_used(&self, name: &str) {
        self.get(name);
    }

    /// All properties in file order, as (name, value, location). Does not mark them used.
    pub fn properties(&self) -> impl Iterator<Item = (&str, &Value, &Location)> {
        self.props
            .iter()
            .map(|p| (p.name.as_str(), &p.value, &p.loc))
    }

    /// The properties that no query has read, as (name, location), in file order.
    pub fn unused_properties(&self) -> Vec<(String, Location)> {
        self.props
            .iter()
            .filter(|p| !p.used.load(Ordering::Relaxed))
            .map(|p| (p.name.clone(), p.loc.clone()))
            .collect()
    }

    /// The first nested object or `<ref>` with `name="…"`.
    pub fn child(&self, name: &str) -> Option<&Child> {
        self.children
            .iter()
            .find(|c| c.name.as_deref() == Some(name))
    }

    /// An error about parameter `name` of this object, at the property's location if it is
    /// given and at the object's otherwise.
    pub fn param_error(&self, name: &str, message: impl Into<String>) -> XmlError {
        let loc = self.property_loc(name).unwrap_or_else(|| self.loc.clone());
        XmlError::at(loc, Some(&self.plugin), Some(name), message)
    }

    /// An error about this object as a whole, at its opening tag.
    pub fn error(&self, message: impl Into<String>) -> XmlError {
        XmlError::at(self.loc.clone(), Some(&self.plugin), None, message)
    }
}
