//! Reading MJCF elements: attributes through default classes, numbers, keywords and angles,
//! with errors that name the element and its line.

use crate::MjcfError;
use roxmltree::{Document, Node};
use std::collections::HashMap;

pub(crate) type Result<T> = std::result::Result<T, MjcfError>;

/// The document being read.
pub(crate) struct Reader<'a, 'input> {
    pub file: &'a str,
    pub doc: &'a Document<'input>,
}

impl<'a, 'input> Reader<'a, 'input> {
    /// An error located at `node`.
    pub fn error(&self, node: Node, message: impl Into<String>) -> MjcfError {
        let tag = node.tag_name().name();
        let element = match node.attribute("name") {
            Some(name) => format!("{tag}[{name}]"),
            None => tag.to_string(),
        };
        MjcfError { file: self.file.to_string(), element, line: Some(self.doc.text_pos_at(node.range().start).row), message: message.into() }
    }

    /// An error unless every attribute of `node` is in `allowed`.
    pub fn check_attributes(&self, node: Node, allowed: &[&str]) -> Result<()> {
        match node.attributes().find(|a| !allowed.contains(&a.name())) {
            Some(a) => Err(self.error(node, format!("attribute {}=\"{}\" is outside the supported subset", a.name(), a.value()))),
            None => Ok(()),
        }
    }

    /// An error unless every child element of `node` is in `allowed`.
    pub fn check_children(&self, node: Node, allowed: &[&str]) -> Result<()> {
        match elements(node).find(|c| !allowed.contains(&c.tag_name().name())) {
            Some(c) => Err(self.error(c, format!("<{}> in <{}> is outside the supported subset", c.tag_name().name(), node.tag_name().name()))),
            None => Ok(()),
        }
    }

    /// The required `name` attribute.
    pub fn name(&self, node: Node) -> Result<String> {
        match node.attribute("name") {
            Some(name) if !name.trim().is_empty() => Ok(name.trim().to_string()),
            _ => Err(self.error(node, format!("<{}> needs a name here", node.tag_name().name()))),
        }
    }
}

/// The element children of `node`.
pub(crate) fn elements<'n, 'input>(node: Node<'n, 'input>) -> impl Iterator<Item = Node<'n, 'input>> {
    node.children().filter(|c| c.is_element())
}

/// MuJoCo's default classes: for each class, its parent and its default elements by kind
/// (`joint`, `geom`, `site`, `tendon`, `general`, `mesh`, `equality`).
pub(crate) struct Defaults<'n, 'input> {
    classes: HashMap<String, (Option<String>, Vec<Node<'n, 'input>>)>,
}

/// The kinds of element a default class may set.
pub(crate) const DEFAULT_KINDS: &[&str] = &["joint", "geom", "site", "tendon", "general", "mesh", "equality"];

impl<'n, 'input> Defaults<'n, 'input> {
    /// Reads every `<default>` under `root` (the top one is class `main`).
    pub fn read(reader: &Reader<'_, 'input>, root: Node<'n, 'input>, allowed: &dyn Fn(&str) -> &'static [&'static str]) -> Result<Self> {
        let mut defaults = Defaults { classes: HashMap::new() };
        defaults.classes.insert("main".to_string(), (None, Vec::new()));
        for top in elements(root).filter(|c| c.tag_name().name() == "default") {
            defaults.read_class(reader, top, None, allowed)?;
        }
        Ok(defaults)
    }

    fn read_class(
        &mut self,
        reader: &Reader<'_, 'input>,
        node: Node<'n, 'input>,
        parent: Option<&str>,
        allowed: &dyn Fn(&str) -> &'static [&'static str],
    ) -> Result<()> {
        reader.check_attributes(node, &["class"])?;
        let name = match (node.attribute("class"), parent) {
            (Some(c), _) => c.to_string(),
            (None, None) => "main".to_string(),
            (None, Some(_)) => return Err(reader.error(node, "a nested <default> needs a class")),
        };
        if parent.is_some() && self.classes.contains_key(&name) {
            return Err(reader.error(node, format!("default class {name} is defined twice")));
        }
        let mut kinds = Vec::new();
        for child in elements(node) {
            let kind = child.tag_name().name();
            if kind == "default" {
                continue;
            }
            if !DEFAULT_KINDS.contains(&kind) {
                return Err(reader.error(child, format!("<{kind}> in <default> is outside the supported subset")));
            }
            let permitted: Vec<&str> = allowed(kind).iter().copied().filter(|a| *a != "name" && *a != "class").collect();
            reader.check_attributes(child, &permitted)?;
            kinds.push(child);
        }
        let parent_name = if name == "main" { None } else { Some(parent.unwrap_or("main").to_string()) };
        self.classes.insert(name.clone(), (parent_name, kinds));
        for child in elements(node).filter(|c| c.tag_name().name() == "default") {
            self.read_class(reader, child, Some(&name), allowed)?;
        }
        Ok(())
    }

    /// Whether `class` is defined.
    pub fn has(&self, class: &str) -> bool {
        self.classes.contains_key(class)
    }

    /// The value of `attribute` for a `kind` element of `class`: the class's own default, or
    /// the nearest ancestor class's.
    pub fn lookup(&self, class: &str, kind: &str, attribute: &str) -> Option<Node<'n, 'input>> {
        self.chain(class, kind, attribute).next()
    }

    /// Every default of `attribute` for a `kind` element of `class`, nearest class first.
    pub fn chain<'s>(&'s self, class: &'s str, kind: &'s str, attribute: &'s str) -> impl Iterator<Item = Node<'n, 'input>> + 's {
        let mut current = Some(class);
        std::iter::from_fn(move || {
            while let Some(c) = current {
                let (parent, nodes) = self.classes.get(c)?;
                current = parent.as_deref();
                if let Some(node) = nodes.iter().find(|n| n.tag_name().name() == kind && n.attribute(attribute).is_some()) {
                    return Some(*node);
                }
            }
            None
        })
    }
}

/// An element read with its default class: attributes come from the element, else from the
/// class chain.
pub(crate) struct Element<'r, 'a, 'n, 'input> {
    pub reader: &'r Reader<'a, 'input>,
    pub defaults: &'r Defaults<'n, 'input>,
    pub node: Node<'n, 'input>,
    pub class: String,
    pub kind: &'static str,
}

impl<'r, 'a, 'n, 'input> Element<'r, 'a, 'n, 'input> {
    /// An element of class `main` (sections without classes: compiler, option).
    pub fn main(reader: &'r Reader<'a, 'input>, defaults: &'r Defaults<'n, 'input>, node: Node<'n, 'input>, kind: &'static str) -> Self {
        Element { reader, defaults, node, class: "main".to_string(), kind }
    }

    /// An error located at the element.
    pub fn error(&self, message: impl Into<String>) -> MjcfError {
        self.reader.error(self.node, message)
    }

    /// The attribute's text and the node it was found on (the element or a default).
    fn raw(&self, attribute: &str) -> Option<(&'n str, Node<'n, 'input>)> {
        if let Some(v) = self.node.attribute(attribute) {
            return Some((v, self.node));
        }
        self.defaults.lookup(&self.class, self.kind, attribute).and_then(|n| n.attribute(attribute).map(|v| (v, n)))
    }

    /// Whether the attribute is set, on the element or by its class.
    pub fn has(&self, attribute: &str) -> bool {
        self.raw(attribute).is_some()
    }

    /// The attribute's text.
    pub fn text(&self, attribute: &str) -> Option<&'n str> {
        self.raw(attribute).map(|(v, _)| v)
    }

    /// The attribute's numbers, each finite; `None` when absent.
    pub fn numbers(&self, attribute: &str) -> Result<Option<Vec<f64>>> {
        let Some((text, node)) = self.raw(attribute) else { return Ok(None) };
        self.parse_numbers(attribute, text, node).map(Some)
    }

    fn parse_numbers(&self, attribute: &str, text: &str, node: Node) -> Result<Vec<f64>> {
        text.split_whitespace()
            .map(|token| match token.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                _ => Err(self.reader.error(node, format!("{attribute}=\"{text}\": \"{token}\" is not a finite number"))),
            })
            .collect::<Result<Vec<f64>>>()
    }

    /// Exactly `N` numbers, or `default` when absent.
    pub fn array<const N: usize>(&self, attribute: &str, default: [f64; N]) -> Result<[f64; N]> {
        match self.numbers(attribute)? {
            None => Ok(default),
            Some(values) => values.as_slice().try_into().map_err(|_| self.error(format!("{attribute} needs {N} numbers, has {}", values.len()))),
        }
    }

    /// Up to `N` numbers, the rest kept from the class chain's values and then from
    /// `default` (MuJoCo's rule for sizes and parameters: a class's `gainprm` of 9 numbers
    /// keeps its 9th where an actuator gives 8).
    pub fn prefix<const N: usize>(&self, attribute: &str, default: [f64; N]) -> Result<[f64; N]> {
        let mut out = default;
        let mut layers: Vec<(&str, Node)> =
            self.defaults.chain(&self.class, self.kind, attribute).filter_map(|n| n.attribute(attribute).map(|v| (v, n))).collect();
        if let Some(own) = self.node.attribute(attribute) {
            layers.insert(0, (own, self.node));
        }
        for (text, node) in layers.into_iter().rev() {
            let values = self.parse_numbers(attribute, text, node)?;
            if values.len() > N {
                return Err(self.reader.error(node, format!("{attribute} has {} numbers, at most {N} are read", values.len())));
            }
            out[..values.len()].copy_from_slice(&values);
        }
        Ok(out)
    }

    /// One number, or `default` when absent.
    pub fn number(&self, attribute: &str, default: f64) -> Result<f64> {
        Ok(self.array::<1>(attribute, [default])?[0])
    }

    /// One of `allowed` keywords, or `default` when absent.
    pub fn keyword(&self, attribute: &str, allowed: &[&'static str], default: &'static str) -> Result<&'static str> {
        match self.raw(attribute) {
            None => Ok(default),
            Some((text, node)) => allowed
                .iter()
                .find(|k| **k == text.trim())
                .copied()
                .ok_or_else(|| self.reader.error(node, format!("{attribute}=\"{text}\" is outside the supported subset ({})", allowed.join(", ")))),
        }
    }

    /// `true`/`false`, or `default` when absent.
    pub fn boolean(&self, attribute: &str, default: bool) -> Result<bool> {
        Ok(self.keyword(attribute, &["true", "false"], if default { "true" } else { "false" })? == "true")
    }
}
