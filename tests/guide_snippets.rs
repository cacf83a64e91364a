//! `docs/guide.md` quotes the guide's examples (`examples/guide/`) and cannot drift from
//! them: every Rust block of the guide follows a marker
//! `<!-- snippet: examples/guide/FILE.rs#NAME -->` and must equal the region of FILE between
//! `// ANCHOR: NAME` and `// ANCHOR_END: NAME` (other anchor lines dropped, the common
//! indentation removed). Every region is quoted, and every step is registered in
//! Cargo.toml and run by `.ci/run` (CI runs the examples, which assert what the guide says).

use std::path::Path;

const MARKER: &str = "<!-- snippet: ";

fn read(path: &str) -> String {
    let full = Path::new(env!("CARGO_MANIFEST_DIR")).join(path);
    std::fs::read_to_string(&full).unwrap_or_else(|e| panic!("{}: {e}", full.display()))
}

fn is_anchor(line: &str) -> bool {
    let t = line.trim_start();
    t.starts_with("// ANCHOR: ") || t.starts_with("// ANCHOR_END: ")
}

/// The region `name` of `source`, without anchor lines and common indentation.
fn region(source: &str, name: &str) -> Option<String> {
    let start = format!("// ANCHOR: {name}");
    let end = format!("// ANCHOR_END: {name}");
    let mut lines = source.lines().skip_while(|l| l.trim() != start).skip(1);
    let mut body = Vec::new();
    loop {
        let line = lines.next()?; // no ANCHOR_END: no region
        if line.trim() == end {
            break;
        }
        if !is_anchor(line) {
            body.push(line);
        }
    }
    let indent = body
        .iter()
        .filter(|l| !l.trim().is_empty())
        .map(|l| l.len() - l.trim_start().len())
        .min()
        .unwrap_or(0);
    let text: Vec<&str> = body
        .iter()
        .map(|l| if l.len() >= indent { &l[indent..] } else { "" })
        .collect();
    Some(text.join("\n"))
}

/// The guide's snippets: (file, region name, the Rust block that follows the marker).
fn snippets(guide: &str) -> Vec<(String, String, String)> {
    let mut out = Vec::new();
    let mut lines = guide.lines();
    while let Some(line) = lines.next() {
        let Some(rest) = line.trim().strip_prefix(MARKER) else {
            continue;
        };
        let target = rest.trim_end_matches("-->").trim();
        let (file, name) = target
            .split_once('#')
            .unwrap_or_else(|| panic!("snippet marker {target:?} has no #region"));
        assert_eq!(
            lines.next().map(str::trim_end),
            Some("```rust"),
            "the marker {target} must be followed by a ```rust block"
        );
        let block: Vec<&str> = lines
            .by_ref()
            .take_while(|l| l.trim_end() != "```")
            .collect();
        out.push((file.to_string(), name.to_string(), block.join("\n")));
    }
    out
}

#[test]
fn every_rust_block_of_the_guide_is_a_verbatim_region_of_an_example() {
    let guide = read("docs/guide.md");
    let quoted = snippets(&guide);
    assert!(quoted.len() >= 10, "only {} snippets found", quoted.len());
    for (file, name, block) in &quoted {
        let want = region(&read(file), name)
            .unwrap_or_else(|| panic!("{file} has no region {name} (ANCHOR / ANCHOR_END)"));
        assert!(
            *block == want,
            "docs/guide.md quotes {file}#{name}, which now reads:\n{want}\n--- guide:\n{block}"
        );
    }
    // No hand-written Rust in the guide: every ```rust block follows a marker.
    let blocks = guide.lines().filter(|l| l.trim_end() == "```rust").count();
    assert_eq!(
        blocks,
        quoted.len(),
        "a ```rust block without a snippet marker"
    );
}

#[test]
fn every_region_is_quoted_and_every_step_registered_and_run() {
    let guide = read("docs/guide.md");
    let quoted = snippets(&guide);
    let cargo = read("Cargo.toml");
    let ci = read(".ci/run");
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/guide");
    let mut steps = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        let file = format!("examples/guide/{name}");
        let source = read(&file);
        for line in source.lines() {
            if let Some(region) = line.trim().strip_prefix("// ANCHOR: ") {
                assert!(
                    quoted.iter().any(|(f, r, _)| *f == file && r == region),
                    "{file}#{region} is not quoted in docs/guide.md"
                );
            }
        }
        if let Some(step) = name.strip_suffix(".rs").filter(|n| n.starts_with("guide_")) {
            steps += 1;
            assert!(
                cargo.contains(&format!("path = \"{file}\"")),
                "{file} not in Cargo.toml"
            );
            assert!(ci.contains(step), "{step} is not run by .ci/run");
            assert!(guide.contains(&file), "docs/guide.md does not name {file}");
        }
    }
    assert_eq!(steps, 4, "the guide has four steps");
}

#[test]
fn a_changed_line_is_caught() {
    let source = "fn main() {\n    // ANCHOR: a\n    let x = 1;\n    // ANCHOR: inner\n    let y = x;\n    // ANCHOR_END: inner\n    // ANCHOR_END: a\n}\n";
    assert_eq!(region(source, "a").unwrap(), "let x = 1;\nlet y = x;");
    assert_eq!(region(source, "inner").unwrap(), "let y = x;");
    assert!(region(source, "missing").is_none());
    let guide = "text\n<!-- snippet: f.rs#a -->\n```rust\nlet x = 2;\nlet y = x;\n```\n";
    let quoted = snippets(guide);
    assert_eq!(quoted.len(), 1);
    assert_ne!(quoted[0].2, region(source, "a").unwrap());
}
