//! Element nesting of XML text, measured before a parser sees it.
//!
//! The XML parser recurses once per element level, so a hostile file of
//! deeply nested elements would overflow the stack. The URDF, SDFormat and
//! MJCF readers refuse such text first with this light scan: comments,
//! CDATA, processing instructions, declarations and quoted attribute values
//! are skipped; it is exact for well-formed XML and leaves malformed XML to
//! the parser. `str::find` keeps it memchr-fast.

/// The byte offset of the first start tag nested deeper than `max`.
pub(crate) fn first_too_deep(text: &str, max: usize) -> Option<usize> {
    let b = text.as_bytes();
    let skip_to = |from: usize, pat: &str| -> usize {
        text.get(from..)
            .and_then(|t| t.find(pat))
            .map_or(b.len(), |p| from + p + pat.len())
    };
    let mut i = 0;
    let mut depth = 0usize;
    while let Some(p) = text.get(i..).and_then(|t| t.find('<')) {
        i += p;
        let rest = &b[i..];
        if rest.starts_with(b"<!--") {
            i = skip_to(i + 4, "-->");
        } else if rest.starts_with(b"<![CDATA[") {
            i = skip_to(i + 9, "]]>");
        } else if rest.starts_with(b"<?") {
            i = skip_to(i + 2, "?>");
        } else if rest.starts_with(b"<!") {
            i = skip_to(i + 2, ">");
        } else if rest.starts_with(b"</") {
            depth = depth.saturating_sub(1);
            i += 2;
        } else {
            let start = i;
            i += 1;
            let mut quote = None;
            while i < b.len() {
                match (quote, b[i]) {
                    (Some(q), c) if c == q => quote = None,
                    (None, c @ (b'"' | b'\'')) => quote = Some(c),
                    (None, b'>') => break,
                    _ => {}
                }
                i += 1;
            }
            if i >= b.len() || b[i - 1] != b'/' {
                depth += 1;
                if depth > max {
                    return Some(start);
                }
            }
            i += 1;
        }
        // Skipped regions may end inside a multi-byte character only in
        // malformed text; resume at the next character boundary.
        while i < b.len() && !text.is_char_boundary(i) {
            i += 1;
        }
    }
    None
}

/// A parse error's message, with the way out where the parser's own words
/// give none.
pub(crate) fn message(e: &roxmltree::Error) -> String {
    match e {
        roxmltree::Error::DtdDetected => {
            "a <!DOCTYPE> declaration (DTD) is not read (its entities \
             could expand without bound): remove it, and write any entity (&name;) out as its value"
                .to_string()
        }
        _ => e.to_string(),
    }
}

/// The offset to report a parse error at: where the text ends for the
/// errors the parser gives no position of its own (the stream ended, the
/// root was never closed); else `None`, and the error's own position holds.
pub(crate) fn end_of_text_error(text: &str, e: &roxmltree::Error) -> Option<usize> {
    matches!(
        e,
        roxmltree::Error::UnexpectedEndOfStream | roxmltree::Error::UnclosedRootNode
    )
    .then(|| text.trim_end().len())
}

#[cfg(test)]
mod tests {
    use super::first_too_deep;

    #[test]
    fn depth_is_counted_through_comments_cdata_quotes_and_empty_tags() {
        assert_eq!(first_too_deep(&"<a>".repeat(5), 5), None);
        assert_eq!(first_too_deep(&"<a>".repeat(6), 5), Some(15));
        let flat = "<a/>".repeat(100);
        assert_eq!(first_too_deep(&flat, 1), None);
        let skipped = "<r><!-- <a><a><a> --><![CDATA[<a><a>]]><?p <a> ?><b x='<a>' y=\"<a>\"/></r>";
        assert_eq!(first_too_deep(skipped, 1), None);
        assert_eq!(first_too_deep("<a><b", 1), Some(3));
        assert_eq!(first_too_deep("<é><ü>", 1), Some(4));
    }
}
