//! `<include filename>`: the included file is found like any other, must not be one of the
//! files being read (no cycles), and its `<scene>` root's children are spliced into the
//! including object (any other root object becomes one child).

use std::path::PathBuf;
use std::sync::Arc;

use super::{canonical, parent_dir, IncludeSite, Parser, MAX_INCLUDE_DEPTH};
use crate::xml::props::Attrs;
use crate::xml::resolve::resolve;
use crate::xml::tree::{ObjectId, Tag};
use crate::xml::{Location, XmlError};

impl Parser {
    /// Reads an included file: the children of its `<scene>` root are spliced into the
    /// including object; any other root object becomes one child.
    fn included_document(
        &mut self,
        text: &str,
        path: Arc<PathBuf>,
        site: &IncludeSite,
    ) -> Result<(), XmlError> {
        let (doc, src) = self.open(text, path)?;
        let root = doc.root_element();
        match Tag::from_name(root.tag_name().name()) {
            Some(Tag::Scene) => {
                let (allowed, required) = (&["version"][..], &["version"][..]);
                self.attrs(&src, root, allowed, required)?;
                for node in root.children() {
                    self.child(&src, node, site.parent)?;
                }
                Ok(())
            }
            Some(_) => {
                let (id, name) = self.object(&src, root, true)?;
                let name = site.name.clone().or(name);
                self.attach_child(site.parent, name, id, site.loc.clone())
            }
            None => Err(XmlError::at(
                src.node_loc(root),
                None,
                None,
                format!(
                    "an included file's root must be <scene> or an object, found <{}>",
                    root.tag_name().name()
                ),
            )),
        }
    }

    /// Reads the file named by an `<include>` into object `parent`.
    pub(super) fn include(
        &mut self,
        attrs: &Attrs,
        parent: ObjectId,
        loc: Location,
    ) -> Result<(), XmlError> {
        let filename = attrs.get("filename").unwrap_or_default();
        let error = |m: String| XmlError::at(loc.clone(), None, Some("filename"), m);
        let path = resolve(filename, &self.search_dirs(), false)
            .map_err(|m| error(format!("<include>: {m}")))?;
        let canon = canonical(&path);
        if self.files.iter().any(|(f, _)| *f == canon) {
            return Err(error(format!(
                "<include> of \"{}\" forms a cycle (the file is already being read)",
                path.display()
            )));
        }
        if self.files.len() > MAX_INCLUDE_DEPTH {
            return Err(error(format!(
                "<include>s nest deeper than {MAX_INCLUDE_DEPTH} files"
            )));
        }
        let text = std::fs::read_to_string(&path)
            .map_err(|e| error(format!("cannot read \"{}\": {e}", path.display())))?;
        let name = attrs.get("name").map(str::to_owned);
        let site = IncludeSite { parent, name, loc };
        self.files.push((canon, parent_dir(&path)));
        let result = self.included_document(&text, Arc::new(path), &site);
        self.files.pop();
        result.map_err(|mut e| {
            if e.loc.as_ref().is_some_and(|l| l.file != site.loc.file) {
                e.message
                    .push_str(&format!(" (in the file included at {})", site.loc));
            }
            e
        })
    }
}
