//! Source excerpts for error messages: a bounded window of the offending
//! line with a caret under the column, shared by every file reader (URDF,
//! DH, POE). A 100 MB one-line file with an error at its end prints about a
//! hundred characters, and control characters are never echoed.
//!
//! ```
//! let shown = fkin::diagnostic::caret(3, "  <origin xyz=\"1 oops 2\"/>", 18);
//! assert_eq!(shown, "    3 |   <origin xyz=\"1 oops 2\"/>\n      |                  ^");
//! ```

/// Characters shown at most on each side of the column.
pub const CONTEXT: usize = 60;

/// The part of `line` around the 1-based character `column` — at most
/// [`CONTEXT`] characters on each side, a cut end marked `…`, tabs shown as
/// spaces and other control characters as `�` — and the 1-based column of
/// the caret in it. Columns past the end point just after the last character.
pub fn excerpt(line: &str, column: usize) -> (String, usize) {
    let pos = line
        .char_indices()
        .nth(column.saturating_sub(1))
        .map_or(line.len(), |(i, _)| i);
    let start = line[..pos]
        .char_indices()
        .rev()
        .take(CONTEXT)
        .last()
        .map_or(pos, |(i, _)| i);
    let end = line[pos..]
        .char_indices()
        .nth(CONTEXT)
        .map_or(line.len(), |(i, _)| pos + i);
    let mut text = String::with_capacity(end - start + 8);
    if start > 0 {
        text.push('…');
    }
    let clean = |c: char| match c {
        '\t' => ' ',
        c if c.is_control() => '\u{FFFD}',
        c => c,
    };
    text.extend(line[start..end].chars().map(clean));
    let caret = usize::from(start > 0) + line[start..pos].chars().count() + 1;
    if end < line.len() {
        text.push('…');
    }
    (text, caret)
}

/// Two lines for a message: the numbered excerpt of `line` (see
/// [`excerpt`]) and a caret under `column`.
pub fn caret(line_number: usize, line: &str, column: usize) -> String {
    let (text, at) = excerpt(line, column);
    render(line_number, &text, at)
}

/// The two lines of [`caret`] for an excerpt already cut (by [`excerpt`]),
/// with the caret at its 1-based column `at`.
pub fn render(line_number: usize, excerpt: &str, at: usize) -> String {
    format!(
        "{line_number:>5} | {excerpt}\n      | {}^",
        " ".repeat(at.saturating_sub(1))
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn toml_type_errors_name_what_to_write() {
        assert_eq!(
            toml_type_error("invalid type: string \"zero\", expected f64"),
            "string \"zero\" where a number is expected: write it without quotes, as 0.5, -90 or 1e-3"
        );
        assert_eq!(
            toml_type_error("invalid type: sequence, expected f64"),
            "a list where a number is expected: write it without quotes, as 0.5, -90 or 1e-3"
        );
        assert_eq!(
            toml_type_error("invalid type: integer `3`, expected a sequence"),
            "integer `3` where a list is expected, in brackets: [0, 0, 1]"
        );
        assert_eq!(toml_type_error("missing field `a`"), "missing field `a`");
    }

    #[test]
    fn short_lines_are_shown_whole() {
        assert_eq!(excerpt("abc", 2), ("abc".to_string(), 2));
        assert_eq!(excerpt("abc", 9), ("abc".to_string(), 4));
        assert_eq!(excerpt("", 1), (String::new(), 1));
    }

    #[test]
    fn regression_a_huge_line_shows_a_bounded_window_at_the_column() {
        let line = format!("{}X{}", "é".repeat(1_000_000), "b".repeat(1_000_000));
        let (text, at) = excerpt(&line, 1_000_001);
        assert!(text.chars().count() <= 2 * CONTEXT + 3, "{}", text.len());
        assert_eq!(text.chars().nth(at - 1), Some('X'));
        assert!(text.starts_with('…') && text.ends_with('…'));
        let shown = caret(1, &line, 1_000_001);
        assert!(shown.len() < 600, "{}", shown.len());
    }

    #[test]
    fn control_characters_are_never_echoed() {
        let (text, at) = excerpt("a\0b\tc\u{1b}[31m", 3);
        assert_eq!(text, "a\u{FFFD}b c\u{FFFD}[31m");
        assert_eq!(at, 3);
    }
}

/// A TOML reader's type error in a robot file's words: serde's
/// `invalid type: string "zero", expected f64` says what Rust wanted, not
/// what to write, so the expected type is named as the file's author knows
/// it (`string "zero" where a number is expected: write it without quotes,
/// as 0.5, -90 or 1e-3`). Other messages pass unchanged.
pub fn toml_type_error(message: &str) -> String {
    let Some(rest) = message.strip_prefix("invalid type: ") else {
        return message.to_string();
    };
    let Some((got, want)) = rest.rsplit_once(", expected ") else {
        return message.to_string();
    };
    let (want, hint) = match want {
        "f64" | "f32" => ("a number", ": write it without quotes, as 0.5, -90 or 1e-3"),
        "i64" | "u64" | "u32" | "usize" | "i32" => ("a whole number", ": write it without quotes"),
        "a sequence" => ("a list", ", in brackets: [0, 0, 1]"),
        "a boolean" => ("true or false", ""),
        other => (other, ""),
    };
    let got = match got {
        "sequence" => "a list",
        "map" => "a table",
        g => g,
    };
    format!("{got} where {want} is expected{hint}")
}

/// Where a file that is not UTF-8 goes wrong: the 1-based line and column
/// (in characters) of its first bad byte, and what to do — "this is not a
/// text file" when it holds a NUL byte, else "save the file as UTF-8" —
/// as `"byte 0xe9 is not UTF-8 text; save the file as UTF-8"`.
pub fn not_utf8(e: &std::string::FromUtf8Error) -> (usize, usize, String) {
    let bytes = e.as_bytes();
    let at = e.utf8_error().valid_up_to();
    let before = String::from_utf8_lossy(&bytes[..at]);
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    // UTF-16 (a Windows editor's "Unicode"): a byte-order mark, or every
    // other byte zero in ASCII text.
    let utf16 = bytes.starts_with(&[0xff, 0xfe])
        || bytes.starts_with(&[0xfe, 0xff])
        || (bytes.len() >= 4 && (bytes[1] == 0 && bytes[3] == 0 || bytes[0] == 0 && bytes[2] == 0));
    let fix = if utf16 {
        "this is UTF-16 text; save it as UTF-8 (e.g. iconv -f UTF-16 -t UTF-8 IN > OUT)"
    } else if bytes.contains(&0) {
        "this is not a text file"
    } else {
        "save the file as UTF-8"
    };
    let byte = bytes.get(at).copied().unwrap_or(0);
    (
        line,
        column,
        format!("byte 0x{byte:02x} is not UTF-8 text; {fix}"),
    )
}

#[cfg(test)]
mod utf8_tests {
    use super::not_utf8;

    #[test]
    fn the_first_bad_byte_is_placed_by_line_and_character() {
        let e = String::from_utf8(b"ab\ncd\xc3\xa9e\xe9".to_vec()).unwrap_err();
        let (line, column, what) = not_utf8(&e);
        assert_eq!((line, column), (2, 5));
        assert_eq!(what, "byte 0xe9 is not UTF-8 text; save the file as UTF-8");
        let e = String::from_utf8(b"\x00\xff\x01\x00".to_vec()).unwrap_err();
        assert_eq!(
            not_utf8(&e).2,
            "byte 0xff is not UTF-8 text; this is not a text file"
        );
        // UTF-16, little-endian with its mark and big-endian without.
        for bytes in [&b"\xff\xfe<\x00r\x00"[..], b"\x00<\x00r\xff"] {
            let e = String::from_utf8(bytes.to_vec()).unwrap_err();
            assert!(
                not_utf8(&e)
                    .2
                    .contains("this is UTF-16 text; save it as UTF-8"),
                "{bytes:?}"
            );
        }
    }
}

/// A long duration as people say it, for estimates of long runs:
/// minutes, or hours from two hours on.
///
/// ```
/// assert_eq!(fkin::diagnostic::about_duration(200.0), "3 minutes");
/// assert_eq!(fkin::diagnostic::about_duration(18_000.0), "5 hours");
/// ```
pub fn about_duration(seconds: f64) -> String {
    if seconds >= 7200.0 {
        format!("{:.0} hours", seconds / 3600.0)
    } else {
        format!("{:.0} minutes", (seconds / 60.0).max(1.0))
    }
}
