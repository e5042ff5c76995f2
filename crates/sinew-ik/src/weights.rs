//! Marker weights for [`crate::MarkerIk`] from a file: OpenSim's own IK task set (an
//! `<IKTaskSet>` file, or an IK setup file holding one) or a plain list of `name weight` lines.

use thiserror::Error;

/// Why a weights file cannot be read.
#[derive(Debug, Error, Clone, PartialEq)]
#[error("{file}:{line}: {message}")]
pub struct WeightsError {
    /// The file.
    pub file: String,
    /// The line (1-based).
    pub line: usize,
    /// What is wrong.
    pub message: String,
}

/// Marker weights read from a file, and what was passed over.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MarkerWeights {
    /// `(marker name, weight)`, in the file's order (0 for an OpenSim task with `apply` false).
    pub weights: Vec<(String, f64)>,
    /// Parts read but not used (OpenSim coordinate tasks), each naming the line.
    pub warnings: Vec<String>,
}

impl MarkerWeights {
    /// Parses `text`; `file` names it in errors. Text starting with `<` is OpenSim XML: every
    /// `<IKMarkerTask name="…">` gives its `<weight>`, or 0 when its `<apply>` is false or the
    /// weight is absent (OpenSim's default weight is 0: such a task adds nothing there either); `<IKCoordinateTask>`s that apply are listed in the warnings (marker IK here has
    /// no coordinate tasks). Other text holds one `name weight` per line (whitespace or a comma
    /// between; `#` starts a comment). A weight that is not a finite number ≥ 0 and a name given
    /// twice are errors at their line.
    pub fn parse(text: &str, file: &str) -> Result<MarkerWeights, WeightsError> {
        if text.trim_start().starts_with('<') {
            Self::parse_xml(text, file)
        } else {
            Self::parse_lines(text, file)
        }
    }

    /// Reads a weights file (see [`MarkerWeights::parse`]).
    pub fn read(path: impl AsRef<std::path::Path>) -> Result<MarkerWeights, WeightsError> {
        let path = path.as_ref();
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| WeightsError { file: file.clone(), line: 0, message: e.to_string() })?;
        Self::parse(&text, &file)
    }

    fn push(&mut self, name: &str, weight: f64, line: usize, file: &str) -> Result<(), WeightsError> {
        let error = |message: String| WeightsError { file: file.to_string(), line, message };
        if !weight.is_finite() || weight < 0.0 {
            return Err(error(format!("marker {name}: weight {weight} is not a finite number ≥ 0")));
        }
        if self.weights.iter().any(|(n, _)| n == name) {
            return Err(error(format!("marker {name} is given a weight twice")));
        }
        self.weights.push((name.to_string(), weight));
        Ok(())
    }

    fn parse_lines(text: &str, file: &str) -> Result<MarkerWeights, WeightsError> {
        let mut out = MarkerWeights::default();
        for (index, raw) in text.lines().enumerate() {
            let line = index + 1;
            let content = raw.split('#').next().unwrap_or("").trim();
            if content.is_empty() {
                continue;
            }
            let cells: Vec<&str> = content.split([' ', '\t', ',']).filter(|c| !c.is_empty()).collect();
            let [name, weight] = cells[..] else {
                return Err(WeightsError { file: file.to_string(), line, message: format!("expected `name weight`, found {} cells", cells.len()) });
            };
            let weight: f64 = weight.parse().map_err(|_| WeightsError { file: file.to_string(), line, message: format!("\"{weight}\" is not a number") })?;
            out.push(name, weight, line, file)?;
        }
        Ok(out)
    }

    fn parse_xml(text: &str, file: &str) -> Result<MarkerWeights, WeightsError> {
        let options = roxmltree::ParsingOptions { allow_dtd: false, nodes_limit: 1_000_000 };
        let doc = roxmltree::Document::parse_with_options(text, options).map_err(|e| WeightsError {
            file: file.to_string(),
            line: e.pos().row as usize,
            message: format!("malformed XML: {e}"),
        })?;
        let line_of = |node: roxmltree::Node| doc.text_pos_at(node.range().start).row as usize;
        let mut out = MarkerWeights::default();
        for node in doc.descendants().filter(|n| n.is_element()) {
            let tag = node.tag_name().name();
            if tag != "IKMarkerTask" && tag != "IKCoordinateTask" {
                continue;
            }
            let line = line_of(node);
            let apply = match child_text(node, "apply") {
                None => true,
                Some((_, v)) if v == "true" => true,
                Some((_, v)) if v == "false" => false,
                Some((c, v)) => {
                    return Err(WeightsError { file: file.to_string(), line: line_of(c), message: format!("<apply> \"{v}\" is not true or false") })
                }
            };
            let name = node.attribute("name").map(str::trim).filter(|n| !n.is_empty()).ok_or_else(|| WeightsError {
                file: file.to_string(),
                line,
                message: format!("<{tag}> has no name"),
            })?;
            if tag == "IKCoordinateTask" {
                if apply {
                    out.warnings.push(format!("{file}:{line}: coordinate task {name} is not used (marker tasks only)"));
                }
                continue;
            }
            let weight = match child_text(node, "weight") {
                None => 0.0,
                Some((c, v)) => {
                    v.parse().map_err(|_| WeightsError { file: file.to_string(), line: line_of(c), message: format!("<weight> \"{v}\" is not a number") })?
                }
            };
            out.push(name, if apply { weight } else { 0.0 }, line, file)?;
        }
        if out.weights.is_empty() {
            return Err(WeightsError { file: file.to_string(), line: 1, message: "no <IKMarkerTask> in the file".into() });
        }
        Ok(out)
    }
}

/// The child element `tag` of `node` and its trimmed text.
fn child_text<'a, 'input>(node: roxmltree::Node<'a, 'input>, tag: &str) -> Option<(roxmltree::Node<'a, 'input>, String)> {
    node.children().find(|c| c.has_tag_name(tag)).map(|c| (c, c.text().unwrap_or("").trim().to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plain_lines_and_opensim_task_sets_give_the_same_weights() {
        let plain = MarkerWeights::parse("# marker weights\nHandle 10\nC7, 0\n\nR.Bicep\t2.5 # upper arm\nR.Ulna 0\n", "w.txt").unwrap();
        let xml = MarkerWeights::parse(
            r#"<?xml version="1.0"?>
<OpenSimDocument Version="40000"><IKTaskSet name="tasks"><objects>
  <IKMarkerTask name="Handle"><apply>true</apply><weight>10</weight></IKMarkerTask>
  <IKMarkerTask name="C7"><apply>false</apply><weight>3</weight></IKMarkerTask>
  <IKMarkerTask name="R.Bicep"><weight>2.5</weight></IKMarkerTask>
  <IKMarkerTask name="R.Ulna"><apply>true</apply></IKMarkerTask>
  <IKCoordinateTask name="elbow_flexion"><apply>true</apply><weight>1</weight></IKCoordinateTask>
</objects></IKTaskSet></OpenSimDocument>"#,
            "tasks.xml",
        )
        .unwrap();
        // R.Ulna's task has no <weight>: OpenSim's default, 0.
        let expected = vec![("Handle".to_string(), 10.0), ("C7".to_string(), 0.0), ("R.Bicep".to_string(), 2.5), ("R.Ulna".to_string(), 0.0)];
        assert_eq!(plain.weights, expected);
        assert_eq!(xml.weights, expected);
        assert_eq!(xml.warnings.len(), 1, "{:?}", xml.warnings);
        assert!(xml.warnings[0].starts_with("tasks.xml:7:"), "{:?}", xml.warnings);
    }

    #[test]
    fn bad_weights_are_named_by_line() {
        let cases = [
            ("Handle 10\nC7 heavy\n", 2, "\"heavy\" is not a number"),
            ("Handle -1\n", 1, "not a finite number ≥ 0"),
            ("Handle 1\nHandle 2\n", 2, "twice"),
            ("Handle\n", 1, "expected `name weight`"),
            ("<IKTaskSet><objects>\n<IKMarkerTask name=\"a\">\n<weight>x</weight></IKMarkerTask></objects></IKTaskSet>", 3, "<weight> \"x\" is not a number"),
            // A root left open is reported where it opens.
            ("<IKTaskSet>\n<objects>", 1, "malformed XML"),
        ];
        for (text, line, expected) in cases {
            let e = MarkerWeights::parse(text, "w").unwrap_err();
            assert_eq!(e.line, line, "{text:?}: {e}");
            assert!(e.to_string().contains(expected), "{text:?}: {e}");
        }
    }
}
