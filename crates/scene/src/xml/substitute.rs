//! `$name` substitution in attribute values: defines given to the loader, then `<default>`s.

/// The variables of a load: those given by the caller (`-D name=value`) and those of
/// `<default name value>` elements, the first definition of a name winning.
#[derive(Debug, Default)]
pub(crate) struct Variables {
    vars: Vec<(String, String)>,
}

impl Variables {
    pub(crate) fn new(defines: &[(String, String)]) -> Self {
        let mut v = Variables::default();
        for (name, value) in defines {
            v.define(name, value);
        }
        v
    }

    /// Defines `name` unless it is defined already (a `<default>` does not override a define).
    pub(crate) fn define(&mut self, name: &str, value: &str) {
        if !self.vars.iter().any(|(n, _)| n == name) {
            self.vars.push((name.to_owned(), value.to_owned()));
        }
    }

    /// `text` with every `$name` replaced by its value (the longest defined name that follows the
    /// `$` is taken, as Mitsuba's longest-first replacement does) and `\$` by a literal `$`.
    /// An undefined variable is an error that names it.
    pub(crate) fn substitute(&self, text: &str) -> Result<String, String> {
        if !text.contains('$') {
            return Ok(text.to_owned());
        }
        let mut out = String::with_capacity(text.len());
        let mut rest = text;
        while let Some(pos) = rest.find('$') {
            let (before, after) = (&rest[..pos], &rest[pos + 1..]);
            if let Some(stripped) = before.strip_suffix('\\') {
                out.push_str(stripped);
                out.push('$');
                rest = after;
                continue;
            }
            out.push_str(before);
            let best = self
                .vars
                .iter()
                .filter(|(name, _)| !name.is_empty() && after.starts_with(name.as_str()))
                .max_by_key(|(name, _)| name.len());
            match best {
                Some((name, value)) => {
                    out.push_str(value);
                    rest = &after[name.len()..];
                }
                None => {
                    let end = after
                        .find(|c: char| !(c.is_alphanumeric() || c == '_'))
                        .unwrap_or(after.len());
                    return Err(format!(
                        "undefined variable ${} (define it with <default name=\"{0}\" \
                         value=\"…\"/> or on the command line)",
                        &after[..end]
                    ));
                }
            }
        }
        out.push_str(rest);
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn substitution() {
        let mut v = Variables::new(&[("spp".into(), "16".into())]);
        v.define("spp", "4");
        v.define("s", "X");
        v.define("res", "256");
        assert_eq!(v.substitute("$spp").unwrap(), "16");
        assert_eq!(v.substitute("a$s-$res,$res").unwrap(), "aX-256,256");
        assert_eq!(v.substitute("$sx").unwrap(), "Xx");
        assert_eq!(v.substitute("\\$spp").unwrap(), "$spp");
        assert_eq!(v.substitute("plain").unwrap(), "plain");
        let e = v.substitute("$width").unwrap_err();
        assert!(e.contains("$width"), "{e}");
    }
}
