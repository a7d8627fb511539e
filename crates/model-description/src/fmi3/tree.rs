//! A whole XML document as a tree of elements and their attributes: the FMI 3.0 checks compare
//! both model descriptions attribute by attribute, so they read both files this way.

use std::collections::BTreeMap;

use quick_xml::events::Event;
use quick_xml::Reader;

use crate::attributes;

#[derive(Debug)]
pub(crate) struct Element {
    pub(crate) name: String,
    pub(crate) attributes: BTreeMap<String, String>,
    pub(crate) children: Vec<Element>,
}

impl Element {
    /// The document's root element.
    pub(crate) fn parse(source: &str) -> Result<Element, String> {
        let mut reader = Reader::from_str(source);
        // The open elements, innermost last; the root is left at the bottom when it closes.
        let mut open: Vec<Element> = Vec::new();
        let mut root = None;
        loop {
            let event =
                reader.read_event().map_err(|e| format!("XML error at byte {}: {e}", reader.buffer_position()))?;
            let (start, is_empty) = match &event {
                Event::Start(e) => (e, false),
                Event::Empty(e) => (e, true),
                Event::End(_) => {
                    let element = open.pop().expect("quick-xml matches end tags");
                    match open.last_mut() {
                        Some(parent) => parent.children.push(element),
                        None => root = Some(element),
                    }
                    continue;
                }
                Event::Eof => break,
                _ => continue,
            };
            let element = Element {
                name: start.name().into_inner().to_owned(),
                attributes: attributes(start)?,
                children: Vec::new(),
            };
            match (is_empty, open.last_mut()) {
                (false, _) => open.push(element),
                (true, Some(parent)) => parent.children.push(element),
                (true, None) => root = Some(element),
            }
        }
        root.ok_or_else(|| "the document has no root element".into())
    }

    pub(crate) fn attribute(&self, key: &str) -> Option<&str> {
        self.attributes.get(key).map(String::as_str)
    }

    /// The first child of this name.
    pub(crate) fn child(&self, name: &str) -> Option<&Element> {
        self.children.iter().find(|c| c.name == name)
    }

    pub(crate) fn children_named<'a>(&'a self, name: &'a str) -> impl Iterator<Item = &'a Element> {
        self.children.iter().filter(move |c| c.name == name)
    }

    /// The children of the first child of this name, none if there is no such child.
    pub(crate) fn grandchildren<'a>(&'a self, name: &str) -> impl Iterator<Item = &'a Element> {
        self.child(name).into_iter().flat_map(|c| c.children.iter())
    }
}

#[cfg(test)]
mod tests {
    use super::Element;

    #[test]
    fn a_document_becomes_its_tree() {
        let root =
            Element::parse(r#"<?xml version="1.0"?><!-- c --><a x="1"><b y="&lt;2"/><c><d/></c><b y="3"></b></a>"#)
                .unwrap();
        assert_eq!((root.name.as_str(), root.attribute("x")), ("a", Some("1")));
        let ys: Vec<_> = root.children_named("b").map(|b| b.attribute("y").unwrap()).collect();
        assert_eq!(ys, ["<2", "3"]);
        assert_eq!(root.grandchildren("c").map(|d| d.name.as_str()).collect::<Vec<_>>(), ["d"]);
        assert_eq!(root.grandchildren("e").count(), 0);
        assert!(Element::parse("<a><b></a>").is_err());
        let twice = Element::parse(r#"<a x="1" x="2"/>"#).unwrap_err();
        assert!(twice.contains("duplicated attribute"), "{twice}");
    }
}
