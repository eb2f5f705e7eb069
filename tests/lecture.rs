//! docs/lecture.md stays true: every file it links exists, the code a link names is on the line
//! it links to, and every command in its code blocks runs (validation on) in a folder with the
//! example scenes.

use crate::common;

use std::path::Path;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

fn lecture() -> String {
    std::fs::read_to_string(Path::new(ROOT).join("docs/lecture.md")).unwrap()
}

/// Every `[text](../path#Lline)` link: the text without backticks, the path, the line if any.
fn links(doc: &str) -> Vec<(String, String, Option<usize>)> {
    let mut found = Vec::new();
    let mut rest = doc;
    while let Some(start) = rest.find("](../") {
        let text_start = rest[..start].rfind('[').expect("a link's text");
        let text = rest[text_start + 1..start].replace('`', "");
        let target_end = rest[start..].find(')').expect("a link's end") + start;
        let target = &rest[start + 5..target_end];
        let (path, line) = match target.split_once("#L") {
            Some((path, line)) => (path.to_string(), Some(line.parse().expect("a line number"))),
            None => (target.to_string(), None),
        };
        found.push((text, path, line));
        rest = &rest[target_end..];
    }
    found
}

#[test]
fn every_link_names_the_code_on_its_line() {
    let doc = lecture();
    let links = links(&doc);
    assert!(links.len() > 50, "{} links", links.len());
    let mut failures = Vec::new();
    for (text, path, line) in &links {
        let file = Path::new(ROOT).join(path);
        let Ok(content) = std::fs::read_to_string(&file) else {
            failures.push(format!("{path}: no such file"));
            continue;
        };
        if let Some(line) = line {
            let name = text.rsplit("::").next().unwrap().trim_end_matches("()");
            match content.lines().nth(line - 1) {
                Some(code) if code.contains(name) => {}
                Some(code) => failures.push(format!("{path}:{line} is `{}`, not `{name}`", code.trim())),
                None => failures.push(format!("{path} has no line {line}")),
            }
        }
    }
    assert!(failures.is_empty(), "docs/lecture.md:\n{}", failures.join("\n"));
}

/// Breaking a link is caught: the check above is not vacuous.
#[test]
fn a_link_to_the_wrong_line_is_caught() {
    let doc = lecture();
    let (text, path, line) = links(&doc).into_iter().find(|l| l.1 == "glsl/lighting.glsl" && l.2.is_some()).unwrap();
    let line = line.unwrap();
    let shifted = doc.replace(&format!("lighting.glsl#L{line}"), &format!("lighting.glsl#L{}", line + 1));
    let (text_after, _, moved) = links(&shifted).into_iter().find(|l| l.0 == text && l.1 == path).unwrap();
    assert_eq!((text_after.as_str(), moved), (text.as_str(), Some(line + 1)));
    let code = std::fs::read_to_string(Path::new(ROOT).join(&path)).unwrap().lines().nth(line).unwrap().to_string();
    assert!(!code.contains(text.trim_end_matches("()")), "line {} of {path} would still name {text}", line + 1);
}

#[test]
fn every_command_runs() {
    if common::renderer().is_none() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    std::os::unix::fs::symlink(Path::new(ROOT).join("scenes"), dir.path().join("scenes")).unwrap();
    std::os::unix::fs::symlink(Path::new(ROOT).join("glsl"), dir.path().join("glsl")).unwrap();
    let doc = lecture();
    let mut in_block = false;
    let mut commands = 0;
    for line in doc.lines() {
        if line.starts_with("```") {
            in_block = line == "```sh";
            continue;
        }
        let Some(args) = line.strip_prefix("vkshade ").filter(|_| in_block) else { continue };
        let args: Vec<&str> = args.split_whitespace().collect();
        let out = common::vkshade(dir.path(), &args);
        assert!(out.status.success(), "vkshade {}: {}{}", args.join(" "), String::from_utf8_lossy(&out.stdout), common::stderr(&out));
        commands += 1;
    }
    assert!(commands >= 20, "{commands} commands");
}
