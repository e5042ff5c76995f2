//! The nesting bound: an `.osim` nested thousands of elements deep overflowed the stack. The
//! text is scanned for its element depth before it is parsed (roxmltree 0.20 has a node-count
//! limit but no depth limit), without recursion.

/// The deepest element nesting read. OpenSim 4 models nest about a dozen deep (MoBL-ARMS: 12;
/// `OpenSimDocument/Model/ForceSet/objects/Millard2012EquilibriumMuscle/GeometryPath/
/// PathPointSet/objects/ConditionalPathPoint/...`); 256 leaves room for any real model.
pub const MAX_DEPTH: usize = 256;

/// The first element (its 1-based line) that is nested deeper than `max`, if any. A light scan of
/// the tags: comments, CDATA sections, processing instructions and declarations are passed over,
/// quoted attribute values may hold `>`; malformed text is left to the parser.
pub fn too_deep(text: &str, max: usize) -> Option<u32> {
    let bytes = text.as_bytes();
    let mut depth = 0usize;
    let mut i = 0usize;
    let mut line = 1u32;
    // Lines counted up to `i`, incrementally.
    let mut counted = 0usize;
    let skip_to = |from: usize, end: &[u8]| -> usize { bytes[from..].windows(end.len()).position(|w| w == end).map_or(bytes.len(), |p| from + p + end.len()) };
    while let Some(offset) = bytes[i..].iter().position(|&b| b == b'<') {
        i += offset;
        let rest = &bytes[i..];
        if rest.starts_with(b"<!--") {
            i = skip_to(i + 4, b"-->");
        } else if rest.starts_with(b"<![CDATA[") {
            i = skip_to(i + 9, b"]]>");
        } else if rest.starts_with(b"<?") {
            i = skip_to(i + 2, b"?>");
        } else if rest.starts_with(b"<!") {
            i = skip_to(i + 2, b">");
        } else if rest.starts_with(b"</") {
            depth = depth.saturating_sub(1);
            i = skip_to(i + 2, b">");
        } else {
            // A start tag: to its `>`, past quoted attribute values.
            let mut j = i + 1;
            let mut quote: Option<u8> = None;
            while j < bytes.len() {
                match (quote, bytes[j]) {
                    (Some(q), b) if b == q => quote = None,
                    (None, b'"' | b'\'') => quote = Some(bytes[j]),
                    (None, b'>') => break,
                    _ => {}
                }
                j += 1;
            }
            let self_closing = j > i + 1 && bytes[j - 1] == b'/';
            if !self_closing {
                depth += 1;
                if depth > max {
                    line += bytes[counted..i].iter().filter(|&&b| b == b'\n').count() as u32;
                    return Some(line);
                }
            }
            i = (j + 1).min(bytes.len());
        }
        if i >= bytes.len() {
            break;
        }
        line += bytes[counted..i].iter().filter(|&&b| b == b'\n').count() as u32;
        counted = i;
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn depth_counts_elements_and_passes_over_the_rest() {
        let text = "<?xml version=\"1.0\"?>\n<!-- <a><a><a> -->\n<a x='>'><b/><c><![CDATA[<d><d>]]></c>\n<e>\n<f/></e></a>";
        assert_eq!(too_deep(text, 2), None);
        assert_eq!(too_deep(text, 1), Some(3));
        assert_eq!(too_deep("<a>\n<b>\n<c>\n</c></b></a>", 2), Some(3));
    }
}
