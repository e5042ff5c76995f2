//! Reading OpenSim XML properties with errors that name the file, the element and the line.

use crate::ImportError;
use roxmltree::{Document, Node};

/// The document being read, and the warnings gathered so far.
pub(crate) struct Reader<'a, 'input> {
    pub file: &'a str,
    pub doc: &'a Document<'input>,
    pub warnings: Vec<String>,
}

pub(crate) type Result<T> = std::result::Result<T, ImportError>;

impl<'a, 'input> Reader<'a, 'input> {
    /// An error located at `node`.
    pub fn error(&self, node: Node, message: impl Into<String>) -> ImportError {
        ImportError {
            file: self.file.to_string(),
            element: element_path(node),
            line: Some(self.doc.text_pos_at(node.range().start).row),
            message: message.into(),
        }
    }

    /// A warning located at `node`.
    pub fn warn(&mut self, node: Node, message: impl AsRef<str>) {
        let line = self.doc.text_pos_at(node.range().start).row;
        self.warnings.push(format!("{} (line {line}): {}", element_path(node), message.as_ref()));
    }

    /// The required child element `tag`.
    pub fn child<'n>(&self, node: Node<'n, 'input>, tag: &str) -> Result<Node<'n, 'input>> {
        child(node, tag).ok_or_else(|| self.error(node, format!("missing <{tag}>")))
    }

    /// The trimmed text of the required child element `tag`.
    pub fn text<'n>(&self, node: Node<'n, 'input>, tag: &str) -> Result<&'n str> {
        Ok(self.child(node, tag)?.text().unwrap_or("").trim())
    }

    /// The numbers in the text of `node`, each finite.
    pub fn numbers(&self, node: Node) -> Result<Vec<f64>> {
        let text = node.text().unwrap_or("");
        text.split_whitespace()
            .map(|token| match token.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                Ok(v) => Err(self.error(node, format!("{v} is not a finite number"))),
                Err(_) => Err(self.error(node, format!("\"{token}\" is not a number"))),
            })
            .collect()
    }

    /// Exactly `N` numbers in the child element `tag`.
    pub fn array<const N: usize>(&self, node: Node, tag: &str) -> Result<[f64; N]> {
        let element = self.child(node, tag)?;
        let values = self.numbers(element)?;
        values.as_slice().try_into().map_err(|_| self.error(element, format!("expected {N} numbers, found {}", values.len())))
    }

    /// The number in the required child element `tag`.
    pub fn number(&self, node: Node, tag: &str) -> Result<f64> {
        Ok(self.array::<1>(node, tag)?[0])
    }

    /// The number in the required child element `tag`, which must be positive (or, with
    /// `allow_zero`, not negative).
    pub fn positive(&self, node: Node, tag: &str, allow_zero: bool) -> Result<f64> {
        let value = self.number(node, tag)?;
        if value > 0.0 || (allow_zero && value == 0.0) {
            Ok(value)
        } else {
            let rule = if allow_zero { "must not be negative" } else { "must be positive" };
            Err(self.error(self.child(node, tag)?, format!("{tag} {rule}, is {value}")))
        }
    }

    /// The number in the child element `tag`, or `default` when it is absent.
    pub fn number_or(&self, node: Node, tag: &str, default: f64) -> Result<f64> {
        if child(node, tag).is_some() {
            self.number(node, tag)
        } else {
            Ok(default)
        }
    }

    /// The boolean in the child element `tag`, or `default` when it is absent.
    pub fn boolean_or(&self, node: Node, tag: &str, default: bool) -> Result<bool> {
        let Some(element) = child(node, tag) else { return Ok(default) };
        match element.text().unwrap_or("").trim() {
            "true" | "1" => Ok(true),
            "false" | "0" => Ok(false),
            other => Err(self.error(element, format!("\"{other}\" is not true or false"))),
        }
    }

    /// The `name` attribute, required.
    pub fn name(&self, node: Node<'_, 'input>) -> Result<String> {
        match node.attribute("name") {
            Some(name) if !name.trim().is_empty() => Ok(name.trim().to_string()),
            _ => Err(self.error(node, format!("<{}> has no name", node.tag_name().name()))),
        }
    }
}

/// The first child element called `tag`.
pub(crate) fn child<'n, 'input>(node: Node<'n, 'input>, tag: &str) -> Option<Node<'n, 'input>> {
    node.children().find(|c| c.is_element() && c.tag_name().name() == tag)
}

/// The child elements of `<tag><objects>…</objects></tag>`, or none.
pub(crate) fn set_objects<'n, 'input>(node: Node<'n, 'input>, tag: &str) -> Vec<Node<'n, 'input>> {
    child(node, tag).and_then(|set| child(set, "objects")).map(|objects| objects.children().filter(|c| c.is_element()).collect()).unwrap_or_default()
}

/// `OpenSimDocument/Model[Right]/ForceSet/objects/Millard2012EquilibriumMuscle[DELT1]/…`.
fn element_path(node: Node) -> String {
    let mut parts: Vec<String> = node
        .ancestors()
        .filter(|n| n.is_element())
        .map(|n| match n.attribute("name") {
            Some(name) => format!("{}[{name}]", n.tag_name().name()),
            None => n.tag_name().name().to_string(),
        })
        .collect();
    parts.reverse();
    parts.join("/")
}

/// The last component of a socket path: `/bodyset/humerus` → `humerus`.
pub(crate) fn last_component(path: &str) -> &str {
    path.trim().trim_end_matches('/').rsplit('/').next().unwrap_or("")
}
