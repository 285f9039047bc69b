//! How deeply the elements of an XML text nest, measured before the text
//! reaches roxmltree. roxmltree's parser recurses once per level of
//! nesting, so a hostile file of a few hundred thousand nested elements (a
//! megabyte of `<a>`) overflows the stack and aborts the whole process; an
//! ELAN document nests about five deep.
//!
//! [`max_depth`] reads the text once, front to back, in constant memory and
//! without recursion. It knows just enough XML to count elements only: it
//! skips comments (`<!-- -->`), CDATA sections, processing instructions and
//! the XML declaration (`<? ?>`), and the DOCTYPE (with its internal subset)
//! and other `<!` declarations; it reads a tag up to the first `>` outside a
//! quoted attribute value. A self-closing tag (`<x/>`) is an element at its
//! level but opens none; an end tag closes one. It checks nothing else:
//! where the text stops being well-formed (an unterminated comment, a `<`
//! inside an attribute value) the scan ends, and roxmltree, which stops no
//! later, says what is wrong.

use super::TranscriptError;

/// The deepest element nesting accepted; the root element is level 1.
pub const MAX_XML_DEPTH: usize = 64;

/// The deepest level of element nesting in `text` (0 when it has no
/// element), or an error at the first element below level `limit`, with the
/// line and column (in characters, from 1) of its `<`.
pub fn max_depth(text: &str, limit: usize) -> Result<usize, TranscriptError> {
    let bytes = text.as_bytes();
    let (mut depth, mut deepest) = (0usize, 0usize);
    let mut at = 0;
    while let Some(open) = find(bytes, at, b"<") {
        let rest = &bytes[open..];
        let end = if rest.starts_with(b"<!--") {
            find(bytes, open + 4, b"-->").map(|e| e + 3)
        } else if rest.starts_with(b"<![CDATA[") {
            find(bytes, open + 9, b"]]>").map(|e| e + 3)
        } else if rest.starts_with(b"<?") {
            find(bytes, open + 2, b"?>").map(|e| e + 2)
        } else if rest.starts_with(b"<!") {
            declaration_end(bytes, open + 2)
        } else if rest.starts_with(b"</") {
            depth = depth.saturating_sub(1);
            tag_end(bytes, open + 2).map(|(e, _)| e)
        } else {
            let level = depth + 1;
            if level > limit {
                return Err(too_deep(text, open, limit));
            }
            deepest = deepest.max(level);
            tag_end(bytes, open + 1).map(|(e, self_closing)| {
                if !self_closing {
                    depth = level;
                }
                e
            })
        };
        match end {
            Some(e) => at = e,
            None => break,
        }
    }
    Ok(deepest)
}

/// Where `needle` next starts at or after `from`.
fn find(bytes: &[u8], from: usize, needle: &[u8]) -> Option<usize> {
    let rest = bytes.get(from..)?;
    match needle {
        [b] => rest.iter().position(|c| c == b),
        _ => rest.windows(needle.len()).position(|w| w == needle),
    }
    .map(|p| p + from)
}

/// One past the `>` that ends the tag whose name starts at `from`, and
/// whether the tag closes itself (`/>`); `None` where the tag never ends
/// or holds a `<` (which XML allows in no tag and no attribute value).
fn tag_end(bytes: &[u8], from: usize) -> Option<(usize, bool)> {
    let mut quote = None;
    for (i, &b) in bytes.iter().enumerate().skip(from) {
        match (quote, b) {
            (_, b'<') => return None,
            (Some(q), _) if b == q => quote = None,
            (Some(_), _) => {}
            (None, b'"' | b'\'') => quote = Some(b),
            (None, b'>') => return Some((i + 1, bytes[i - 1] == b'/')),
            (None, _) => {}
        }
    }
    None
}

/// One past the `>` that ends a `<!…` declaration whose keyword starts at
/// `from`: the first `>` outside quotes and outside a `[ … ]` internal
/// subset, skipping the comments and processing instructions a subset may
/// hold. `None` where it never ends.
fn declaration_end(bytes: &[u8], from: usize) -> Option<usize> {
    let (mut quote, mut subset) = (None, 0usize);
    let mut i = from;
    while let Some(&b) = bytes.get(i) {
        match (quote, b) {
            (Some(q), _) if b == q => quote = None,
            (Some(_), _) => {}
            (None, b'"' | b'\'') => quote = Some(b),
            (None, b'<') if bytes[i..].starts_with(b"<!--") => {
                i = find(bytes, i + 4, b"-->")? + 2;
            }
            (None, b'<') if bytes[i..].starts_with(b"<?") => {
                i = find(bytes, i + 2, b"?>")? + 1;
            }
            (None, b'[') => subset += 1,
            (None, b']') => subset = subset.saturating_sub(1),
            (None, b'>') if subset == 0 => return Some(i + 1),
            (None, _) => {}
        }
        i += 1;
    }
    None
}

fn too_deep(text: &str, at: usize, limit: usize) -> TranscriptError {
    let before = &text[..at];
    let line_start = before.rfind('\n').map_or(0, |n| n + 1);
    TranscriptError {
        line: 1 + before.bytes().filter(|&b| b == b'\n').count(),
        column: Some(1 + before[line_start..].chars().count()),
        message: format!(
            "elements are nested too deeply: this one is at level {}, and at most {limit} levels are read (an ELAN document has about 5)",
            limit + 1
        ),
    }
}
