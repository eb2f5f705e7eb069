//! printf-style output patterns for sequences: `out/frame_%04d.png`.

use std::path::PathBuf;

/// A file name with one integer conversion (`%d`, `%5d`, `%05d`) for the frame number; `%%` is a
/// literal `%`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Pattern {
    before: String,
    after: String,
    width: usize,
    zero_pad: bool,
}

impl Pattern {
    /// Parses `text`; the error says what is wrong with it.
    pub fn parse(text: &str) -> Result<Pattern, String> {
        let (mut before, mut after) = (String::new(), String::new());
        let mut conversion: Option<(usize, bool)> = None;
        let mut chars = text.chars().peekable();
        while let Some(c) = chars.next() {
            let out = if conversion.is_some() { &mut after } else { &mut before };
            if c != '%' {
                out.push(c);
                continue;
            }
            if chars.peek() == Some(&'%') {
                chars.next();
                out.push('%');
                continue;
            }
            let zero_pad = chars.peek() == Some(&'0');
            let mut digits = String::new();
            while let Some(d) = chars.peek().copied().filter(char::is_ascii_digit) {
                digits.push(d);
                chars.next();
            }
            if chars.next() != Some('d') {
                return Err(format!("{text}: a pattern's only conversion is %d (with an optional width, e.g. %04d)"));
            }
            if conversion.is_some() {
                return Err(format!("{text}: a pattern takes one %d, the frame number"));
            }
            let width = if digits.is_empty() { 0 } else { digits.parse().map_err(|_| format!("{text}: width too large"))? };
            if width > 12 {
                return Err(format!("{text}: a width of at most 12 digits"));
            }
            conversion = Some((width, zero_pad));
        }
        let Some((width, zero_pad)) = conversion else {
            return Err(format!("{text}: no %d for the frame number (e.g. frame_%04d.png)"));
        };
        Ok(Pattern { before, after, width, zero_pad })
    }

    /// Whether `text` holds a conversion at all (an ordinary file name does not).
    pub fn is_pattern(text: &str) -> bool {
        text.replace("%%", "").contains('%')
    }

    /// The file for frame `n`.
    pub fn path(&self, n: u32) -> PathBuf {
        let number = if self.zero_pad { format!("{n:0width$}", width = self.width) } else { format!("{n:width$}", width = self.width) };
        PathBuf::from(format!("{}{number}{}", self.before, self.after))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn patterns_number_their_frames() {
        let p = Pattern::parse("out/frame_%04d.png").unwrap();
        assert_eq!(p.path(7), PathBuf::from("out/frame_0007.png"));
        assert_eq!(p.path(12345), PathBuf::from("out/frame_12345.png"));
        assert_eq!(Pattern::parse("f%d.png").unwrap().path(42), PathBuf::from("f42.png"));
        assert_eq!(Pattern::parse("100%%_%3d.png").unwrap().path(5), PathBuf::from("100%_  5.png"));
        assert!(Pattern::parse("frame.png").unwrap_err().contains("no %d"));
        assert!(Pattern::parse("f%d_%d.png").unwrap_err().contains("one %d"));
        assert!(Pattern::parse("f%s.png").unwrap_err().contains("only conversion is %d"));
        assert!(Pattern::is_pattern("a_%04d.png") && !Pattern::is_pattern("a.png") && !Pattern::is_pattern("100%%.png"));
    }
}
