//! The one error type of the scene reader: a message with the file position, plugin and
//! parameter it is about.

use std::fmt;

use super::Location;

/// An error in a scene file (or found by a builder in a scene object), printed as
/// `file:line:col: <plugin> '<parameter>': message`; the parts that are not known are left out.
#[derive(Clone, Debug, PartialEq)]
pub struct XmlError {
    /// Where in which file (absent for errors that belong to no file, e.g. a bad define).
    pub loc: Option<Location>,
    /// The plugin (e.g. `diffuse`) whose object the error is about.
    pub plugin: Option<String>,
    /// The parameter (property name) or XML attribute the error is about.
    pub parameter: Option<String>,
    /// What is wrong, without the location prefix.
    pub message: String,
}

impl XmlError {
    /// An error that belongs to no place in a file.
    pub fn new(message: impl Into<String>) -> Self {
        XmlError {
            loc: None,
            plugin: None,
            parameter: None,
            message: message.into(),
        }
    }

    /// An error at `loc` about `parameter` of `plugin` (each optional). Builders use this for
    /// their own checks, e.g. `XmlError::at(loc, Some("diffuse"), Some("reflectance"),
    /// "must not be negative")`.
    pub fn at(
        loc: impl Into<Option<Location>>,
        plugin: Option<&str>,
        parameter: Option<&str>,
        message: impl Into<String>,
    ) -> Self {
        XmlError {
            loc: loc.into(),
            plugin: plugin.map(str::to_owned),
            parameter: parameter.map(str::to_owned),
            message: message.into(),
        }
    }

    /// The same error, with `plugin` filled in where it was not known.
    pub fn or_plugin(mut self, plugin: &str) -> Self {
        if self.plugin.is_none() {
            self.plugin = Some(plugin.to_owned());
        }
        self
    }
}

impl fmt::Display for XmlError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some(loc) = &self.loc {
            write!(f, "{loc}: ")?;
        }
        match (&self.plugin, &self.parameter) {
            (Some(plugin), Some(parameter)) => write!(f, "{plugin} '{parameter}': ")?,
            (Some(plugin), None) => write!(f, "{plugin}: ")?,
            (None, Some(parameter)) => write!(f, "'{parameter}': ")?,
            (None, None) => {}
        }
        f.write_str(&self.message)
    }
}

impl std::error::Error for XmlError {}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::PathBuf;
    use std::sync::Arc;

    #[test]
    fn display_names_file_plugin_and_parameter() {
        let loc = Location::new(Arc::new(PathBuf::from("a.xml")), 4, 9);
        let e = XmlError::at(
            loc.clone(),
            Some("diffuse"),
            Some("reflectance"),
            "negative",
        );
        assert_eq!(e.to_string(), "a.xml:4:9: diffuse 'reflectance': negative");
        let e = XmlError::at(loc.clone(), None, Some("filename"), "not found");
        assert_eq!(e.to_string(), "a.xml:4:9: 'filename': not found");
        let e = XmlError::at(loc, Some("sphere"), None, "bad");
        assert_eq!(e.to_string(), "a.xml:4:9: sphere: bad");
        assert_eq!(XmlError::new("oops").to_string(), "oops");
    }
}
