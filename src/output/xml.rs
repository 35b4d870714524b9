//! XML text escaped, for the documents the simulator writes (an FMU's model
//! description, a screenshot suite's JUnit report). XML 1.0 cannot carry most
//! control characters at all.

/// `s` escaped for an attribute's value: markup escaped, and every control
/// character (a line break too) a space.
pub fn escape_attribute(s: &str) -> String {
    escape(s, false)
}

/// `s` escaped for an element's text: markup escaped, tabs and line breaks
/// kept, the other control characters dropped.
pub fn escape_text(s: &str) -> String {
    escape(s, true)
}

fn escape(s: &str, text: bool) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            '\t' | '\n' | '\r' if text => out.push(c),
            c if (c as u32) < 0x20 => {
                if !text {
                    out.push(' ')
                }
            }
            c => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn markup_is_escaped_and_control_characters_are_not_carried() {
        assert_eq!(escape_attribute("a<b & \"c\"\n'"), "a&lt;b &amp; &quot;c&quot; &apos;");
        assert_eq!(escape_text("a<b>&\"c'\u{1}\n"), "a&lt;b&gt;&amp;&quot;c&apos;\n");
    }
}
