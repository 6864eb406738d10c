//! Error text that stays one short line whatever the input it quotes: the CLI's messages,
//! the `.glb` reader's and any tool built on this crate use [`one_line`].

/// `msg` as one line of at most `max_chars` characters: control characters (line breaks too)
/// become spaces, a closed quoted span (`"…"`, `'…'` or `` `…` ``) keeps its first
/// `quote_keep` characters and then `…`, and what is left over the limit is cut with `…`.
/// A `'` after a letter or digit is an apostrophe, not a quote; an unclosed quote keeps the
/// text after it (the overall limit still applies). Linear in the length of `msg`.
///
/// ```
/// let long = format!("invalid value '{}' for '--seed'", "9".repeat(10_000));
/// let line = creature::text::one_line(&long, 80, 8);
/// assert_eq!(line, "invalid value '99999999…' for '--seed'");
/// assert_eq!(creature::text::one_line(&"x".repeat(500), 80, 8).chars().count(), 80);
/// ```
#[must_use]
pub fn one_line(msg: &str, max_chars: usize, quote_keep: usize) -> String {
    const QUOTES: [char; 3] = ['"', '\'', '`'];
    let max_chars = max_chars.max(1);
    let chars: Vec<char> = msg.chars().map(|c| if c.is_control() { ' ' } else { c }).collect();
    let mut out = String::with_capacity(chars.len().min(4 * max_chars));
    // Per quote character: none closes after the position last searched from.
    let mut unclosed = [false; QUOTES.len()];
    let mut i = 0;
    // Past this many bytes there are more than enough characters.
    while i < chars.len() && out.len() <= 4 * max_chars {
        let c = chars[i];
        if let Some(k) = QUOTES.iter().position(|&q| q == c)
            && !unclosed[k]
            // A single quote after a letter or digit is an apostrophe.
            && (c != '\'' || i == 0 || !chars[i - 1].is_alphanumeric())
        {
            match closing(&chars[i + 1..], c) {
                Some(len) => {
                    let span = &chars[i + 1..i + 1 + len];
                    out.push(c);
                    out.extend(span.iter().take(quote_keep));
                    if span.len() > quote_keep {
                        out.push('…');
                    }
                    out.push(c);
                    i += len + 2;
                    continue;
                }
                None => unclosed[k] = true,
            }
        }
        out.push(c);
        i += 1;
    }
    if out.chars().count() > max_chars {
        out = out.chars().take(max_chars - 1).collect();
        out.push('…');
    }
    out
}

/// Characters before the first unescaped `quote` in `chars`, if there is one.
fn closing(chars: &[char], quote: char) -> Option<usize> {
    let mut escaped = false;
    for (j, &c) in chars.iter().enumerate() {
        if escaped {
            escaped = false;
        } else if c == '\\' {
            escaped = true;
        } else if c == quote {
            return Some(j);
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::one_line;

    #[test]
    fn quotes_are_cut_the_rest_kept_and_the_line_bounded() {
        let long = format!("bad '{}' and `{}` here", "a".repeat(1000), "b".repeat(1000));
        assert_eq!(one_line(&long, 100, 4), "bad 'aaaa…' and `bbbb…` here");
        // An apostrophe is not a quote; short text is unchanged.
        let odd = "creature's file 'x.glb' isn't there";
        assert_eq!(one_line(odd, 100, 40), odd);
        // Line breaks and other control characters become spaces.
        assert_eq!(one_line("one\ntwo\tthree", 100, 4), "one two three");
        // An escaped quote does not close a span.
        assert_eq!(one_line(r#"s "ab\"cdefgh" end"#, 100, 4), "s \"ab\\\"…\" end");
        // Whatever the input, one line of at most the limit.
        for msg in ["\"".repeat(5000), "'x".repeat(5000), "é".repeat(5000), format!("`{}", "\n".repeat(5000))] {
            let line = one_line(&msg, 120, 10);
            assert!(line.chars().count() <= 120 && !line.contains('\n'), "{line}");
        }
    }
}
