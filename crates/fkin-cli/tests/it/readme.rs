//! The README's file formats and examples run as written.

use crate::pose::fkin;

fn readme() -> String {
    std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../README.md")).unwrap()
}

/// The README's ```toml blocks, in order.
fn toml_blocks(text: &str) -> Vec<String> {
    text.split("```toml\n")
        .skip(1)
        .map(|b| b.split("```").next().unwrap().to_string())
        .collect()
}

#[test]
fn readme_dh_and_poe_formats_are_files_fkin_reads() {
    let text = readme();
    let blocks = toml_blocks(&text);
    assert_eq!(blocks.len(), 2, "a DH and a POE example");
    let dir = crate::inputs::scratch("readme");
    for (block, option) in blocks.iter().zip(["--dh", "--poe"]) {
        let path = dir.join("f.toml");
        std::fs::write(&path, block).unwrap();
        let (code, _, err) = fkin(&["pose", option, path.to_str().unwrap()]);
        assert_eq!(code, 0, "{option}: {err}\n{block}");
        assert!(!err.contains("warning"), "{option}: {err}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn readme_code_fences_are_closed_and_say_how_to_install() {
    let text = readme();
    assert_eq!(text.matches("```").count() % 2, 0, "an unclosed code fence");
    assert!(text.contains("cargo install --path crates/fkin-cli"));
    assert!(text.contains("cargo test --workspace"));
    // A random generator's `seed=0` is fine; the Puma is not "the seed".
    for line in text.lines().map(str::to_lowercase) {
        assert!(
            !(line.contains("seed") && line.contains("puma")),
            "the Puma table is Craig's: {line}"
        );
    }
}
