//! Error text fit for one line of a terminal or a log.
//!
//! Messages echo what the user gave (file names, TOML keys, values read from
//! a file), and that can hold newlines, NUL bytes or terminal escape
//! sequences. Both faces pass every message through [`one_line`] so it stays
//! one line and no raw control character reaches a terminal.

/// `text` on one line: each newline becomes a space and every other control
/// character is escaped as Rust writes it (`\0`, `\t`, `\u{1b}`).
///
/// ```
/// use indoorsim_sim::one_line;
/// assert_eq!(one_line("bad key \"a\u{0}b\"\nin x.toml"), "bad key \"a\\0b\" in x.toml");
/// assert_eq!(one_line("\u{1b}[31mred"), "\\u{1b}[31mred");
/// ```
pub fn one_line(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '\n' => out.push(' '),
            c if c.is_control() => out.extend(c.escape_debug()),
            c => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::one_line;

    #[test]
    fn printable_text_is_unchanged() {
        assert_eq!(
            one_line("scenario \"lobby\": robot.radius 1e300 is not in (0, 1414]"),
            "scenario \"lobby\": robot.radius 1e300 is not in (0, 1414]"
        );
        assert_eq!(one_line("é → ∞"), "é → ∞");
    }

    #[test]
    fn every_control_character_is_escaped() {
        for c in (0u32..0x20).chain(0x7f..0xa0).filter_map(char::from_u32).filter(|&c| c != '\n') {
            let text = one_line(&format!("a{c}b"));
            assert!(!text.chars().any(char::is_control), "{c:?} came through in {text:?}");
            assert!(text.starts_with('a') && text.ends_with('b'));
        }
        assert_eq!(one_line("a\r\nb"), "a\\r b");
    }
}
