//! The `version` attribute and the upgrade of Mitsuba 0.6 scenes (version < 2.0): camelCase
//! parameter names become snake_case, `<lookAt>` becomes `<lookat>`, and `diffuse`'s
//! `diffuse_reflectance` becomes `reflectance`, as Mitsuba 3's parser does.

use super::Tag;

/// A scene format version `major.minor.patch`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) struct Version(pub(crate) u32, pub(crate) u32, pub(crate) u32);

impl Version {
    /// Parses `3.0.0` (one to three dot-separated numbers; missing parts are 0).
    pub(crate) fn parse(text: &str) -> Result<Version, String> {
        let parts: Vec<&str> = text.trim().split('.').collect();
        let bad = || format!("could not parse version \"{text}\" (expected e.g. \"3.0.0\")");
        if parts.len() > 3 {
            return Err(bad());
        }
        let mut n = [0u32; 3];
        for (slot, part) in n.iter_mut().zip(&parts) {
            if part.is_empty() || !part.bytes().all(|b| b.is_ascii_digit()) {
                return Err(bad());
            }
            *slot = part.parse().map_err(|_| bad())?;
        }
        Ok(Version(n[0], n[1], n[2]))
    }

    /// Whether files of this version are upgraded (written for Mitsuba 0.x).
    pub(crate) fn needs_upgrade(self) -> bool {
        self < Version(2, 0, 0)
    }
}

/// Mitsuba's `camel_to_underscore_case`: where a lower-case letter is followed by an upper-case
/// one, insert `_` and lower the run of upper-case letters (`intIOR` → `int_ior`,
/// `maxDepth` → `max_depth`).
pub(crate) fn camel_to_snake(name: &str) -> String {
    let chars: Vec<char> = name.chars().collect();
    let mut out = String::with_capacity(name.len() + 4);
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        if i > 0 && chars[i - 1].is_ascii_lowercase() && c.is_ascii_uppercase() {
            out.push('_');
            out.push(c.to_ascii_lowercase());
            while i + 1 < chars.len() && chars[i + 1].is_ascii_uppercase() {
                i += 1;
                out.push(chars[i].to_ascii_lowercase());
            }
        } else {
            out.push(c);
        }
        i += 1;
    }
    out
}

/// The name of a property or named child of an object (`tag`, `plugin`) in a file of version
/// `version`, after the upgrade rules.
pub(crate) fn upgrade_name(version: Version, tag: Tag, plugin: &str, name: &str) -> String {
    if !version.needs_upgrade() {
        return name.to_owned();
    }
    let name = camel_to_snake(name);
    if tag == Tag::Bsdf && plugin == "diffuse" && name == "diffuse_reflectance" {
        return "reflectance".into();
    }
    name
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn versions() {
        assert_eq!(Version::parse("3.0.0").unwrap(), Version(3, 0, 0));
        assert_eq!(Version::parse("0.6").unwrap(), Version(0, 6, 0));
        assert!(Version::parse("0.6.0").unwrap().needs_upgrade());
        assert!(!Version::parse("2.0.0").unwrap().needs_upgrade());
        for bad in ["", "a.b", "1..2", "1.2.3.4", "-1.0.0", "3.0.0x"] {
            assert!(Version::parse(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn names() {
        assert_eq!(camel_to_snake("intIOR"), "int_ior");
        assert_eq!(camel_to_snake("maxDepth"), "max_depth");
        assert_eq!(camel_to_snake("sampleCount"), "sample_count");
        assert_eq!(camel_to_snake("toWorld"), "to_world");
        assert_eq!(camel_to_snake("alphaU"), "alpha_u");
        assert_eq!(camel_to_snake("already_snake"), "already_snake");
        assert_eq!(camel_to_snake("IOR"), "IOR");
        let v = Version(0, 6, 0);
        let diffuse = |n| upgrade_name(v, Tag::Bsdf, "diffuse", n);
        assert_eq!(diffuse("diffuseReflectance"), "reflectance");
        assert_eq!(diffuse("diffuse_reflectance"), "reflectance");
        assert_eq!(
            upgrade_name(v, Tag::Bsdf, "plastic", "diffuseReflectance"),
            "diffuse_reflectance"
        );
        assert_eq!(
            upgrade_name(Version(3, 0, 0), Tag::Bsdf, "diffuse", "maxDepth"),
            "maxDepth"
        );
    }
}
