//! How the loader words its messages: the user's own strings echoed safely, "did you mean" for
//! a near miss, and serde's and toml's wording in the scene format's terms.

/// `s` quoted for a message: control characters escaped (a name cannot move the cursor or
/// colour the terminal), and cut after 60 characters.
pub(crate) fn echo(s: &str) -> String {
    const MAX: usize = 60;
    let mut out: String = s.chars().take(MAX).flat_map(|c| if c.is_control() || c == '"' || c == '\\' { c.escape_default().collect::<Vec<_>>() } else { vec![c] }).collect();
    if s.chars().count() > MAX {
        out.push_str("...");
    }
    format!("\"{out}\"")
}

/// " (did you mean "x"?)" where one of `known` is a near miss of `word`: a few edits away, for
/// its length.
pub(crate) fn did_you_mean<'a>(word: &str, known: impl IntoIterator<Item = &'a str>) -> String {
    let limit = (word.chars().count() / 4).clamp(1, 3);
    let best = known.into_iter().map(|k| (edits(word, k), k)).filter(|&(d, _)| d <= limit).min_by_key(|&(d, _)| d);
    best.map_or(String::new(), |(_, k)| format!(" (did you mean \"{k}\"?)"))
}

/// Edits from `a` to `b`, in characters: insertions, deletions, substitutions and swaps of two
/// neighbours (the optimal string alignment distance).
fn edits(a: &str, b: &str) -> usize {
    let (a, b): (Vec<char>, Vec<char>) = (a.chars().collect(), b.chars().collect());
    let mut d = vec![vec![0usize; b.len() + 1]; a.len() + 1];
    for (i, row) in d.iter_mut().enumerate() {
        row[0] = i;
    }
    for (j, cell) in d[0].iter_mut().enumerate() {
        *cell = j;
    }
    for i in 1..=a.len() {
        for j in 1..=b.len() {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            d[i][j] = (d[i - 1][j] + 1).min(d[i][j - 1] + 1).min(d[i - 1][j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                d[i][j] = d[i][j].min(d[i - 2][j - 2] + 1);
            }
        }
    }
    d[a.len()][b.len()]
}

/// A serde or toml message in the scene format's words: no Rust types (`f64`, `struct
/// RawMaterial`), a TOML date said as one, and "did you mean" for an unknown field.
pub(crate) fn plain(message: &str) -> String {
    if let Some(rest) = message.strip_prefix("invalid type: ") {
        if let Some((got, expected)) = rest.split_once(", expected ") {
            return format!("expected {}, got {}", expected_words(expected), got_words(got));
        }
    }
    if let Some(rest) = message.strip_prefix("unknown field `") {
        if let Some((field, tail)) = rest.split_once("`, expected ") {
            let known: Vec<&str> = tail.trim_start_matches("one of ").split(", ").map(|k| k.trim_matches('`')).collect();
            return format!("unknown field {}{}; expected {tail}", echo(field), did_you_mean(field, known.iter().copied()));
        }
    }
    message.to_string()
}

fn expected_words(expected: &str) -> String {
    match expected {
        e if e.starts_with("struct ") || e == "a map" => "a table".into(),
        "f64" | "f32" => "a number".into(),
        "i64" | "i32" | "u64" | "u32" | "usize" => "an integer".into(),
        "a boolean" | "bool" => "true or false".into(),
        "a sequence" => "an array".into(),
        "a string" => "a string".into(),
        other => other.replace("a sequence", "an array"),
    }
}

fn got_words(got: &str) -> String {
    let value = |prefix: &str| got.strip_prefix(prefix).map(|v| v.trim_matches('`').to_string());
    if got == "map" {
        "a table (or a date or time)".into()
    } else if got == "sequence" {
        "an array".into()
    } else if let Some(v) = value("integer ") {
        format!("the integer {v}")
    } else if let Some(v) = value("floating point ") {
        format!("the number {v}")
    } else if let Some(v) = value("boolean ") {
        v
    } else if let Some(v) = got.strip_prefix("string ") {
        format!("the string {}", echo(v.trim_matches('"')))
    } else {
        got.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn echoes_are_escaped_and_cut() {
        assert_eq!(echo("a\u{1b}[31mb\n"), "\"a\\u{1b}[31mb\\n\"");
        let long = "x".repeat(100);
        assert_eq!(echo(&long), format!("\"{}...\"", "x".repeat(60)));
    }

    #[test]
    fn near_misses_are_suggested_and_far_ones_not() {
        assert_eq!(did_you_mean("bras", ["brass", "bronze"]), " (did you mean \"brass\"?)");
        assert_eq!(did_you_mean("materal", ["mesh", "material"]), " (did you mean \"material\"?)");
        assert_eq!(did_you_mean("xyz", ["brass", "bronze"]), "");
        assert_eq!(did_you_mean("piont", ["point", "spot"]), " (did you mean \"point\"?)");
        assert_eq!(did_you_mean("rgba16", ["rgba8", "rgba32f"]), "");
        assert_eq!(edits("kitten", "sitting"), 3);
    }

    #[test]
    fn serde_words_become_the_formats() {
        assert_eq!(plain("invalid type: integer `5`, expected struct RawMaterial"), "expected a table, got the integer 5");
        assert_eq!(plain("invalid type: map, expected f64"), "expected a number, got a table (or a date or time)");
        assert_eq!(plain("invalid type: string \"one\", expected i64"), "expected an integer, got the string \"one\"");
        assert_eq!(plain("invalid type: floating point `1.5`, expected i64"), "expected an integer, got the number 1.5");
        assert_eq!(
            plain("unknown field `materal`, expected one of `mesh`, `material`"),
            "unknown field \"materal\" (did you mean \"material\"?); expected one of `mesh`, `material`"
        );
    }
}
