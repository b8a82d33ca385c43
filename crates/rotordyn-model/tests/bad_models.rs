//! Bad model files (`tests/bad_models/*.toml`): each must fail with its own
//! one-line message naming the file, the line of the offending value (the
//! line marked `# <- error here`), the field path, the rule and the value.
//! The expected message fragment is the `# expect:` comment of each file.

use rotordyn_model::Model;
use std::path::PathBuf;

fn cases() -> Vec<(String, String)> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/bad_models");
    let mut out: Vec<(String, String)> = std::fs::read_dir(&dir)
        .expect("bad_models folder")
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .map(|p| {
            let name = p.file_name().unwrap().to_string_lossy().to_string();
            (name, std::fs::read_to_string(&p).unwrap())
        })
        .collect();
    out.sort();
    out
}

#[test]
fn each_bad_model_gives_its_one_line_message() {
    let cases = cases();
    assert!(cases.len() >= 20, "expected the full set of bad models");
    let mut failures = Vec::new();
    for (name, text) in &cases {
        let expect = text
            .lines()
            .find_map(|l| l.strip_prefix("# expect: "))
            .unwrap_or_else(|| panic!("{name}: no `# expect:` line"));
        let line = text
            .lines()
            .position(|l| l.contains("# <- error here"))
            .unwrap_or_else(|| panic!("{name}: no error marker"))
            + 1;
        let result = std::panic::catch_unwind(|| Model::from_toml_str(text, name));
        let msg = match result {
            Err(_) => {
                failures.push(format!("{name}: PANIC"));
                continue;
            }
            Ok(Ok(_)) => {
                failures.push(format!("{name}: accepted"));
                continue;
            }
            Ok(Err(e)) => e.to_string(),
        };
        println!("{msg}");
        let prefix = format!("{name}:{line}:");
        if !msg.starts_with(&prefix) || !msg.contains(expect) || msg.contains('\n') {
            failures.push(format!(
                "{name}: got `{msg}`, want prefix `{prefix}` and `{expect}`"
            ));
        }
    }
    assert!(failures.is_empty(), "\n{}", failures.join("\n"));
}

/// The good base model of the bad files parses (so each failure is due to
/// its one change).
#[test]
fn base_model_is_valid() {
    let (_, text) = cases()
        .into_iter()
        .find(|c| c.0 == "negative_stiffness.toml")
        .unwrap();
    let fixed = text.replace("k = -5", "k = 5");
    Model::from_toml_str(&fixed, "fixed.toml").unwrap();
}
