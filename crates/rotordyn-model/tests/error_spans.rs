//! What a model error carries for a source snippet: the byte span of the
//! offending key or value (starting at the message's `line:col`), a short
//! label and a hint (`did you mean`, the allowed values).

use rotordyn_model::{presets, Model, ModelError};

fn paper_with(from: &str, to: &str) -> String {
    let text = presets::toml("paper").expect("paper preset");
    assert!(text.contains(from), "`{from}` not in the paper preset");
    text.replacen(from, to, 1)
}

fn error_of(text: &str) -> ModelError {
    Model::from_toml_str(text, "m.toml").expect_err("the edit makes the model invalid")
}

/// The spanned text, and the span's start as 1-based (line, col).
fn spanned<'t>(text: &'t str, e: &ModelError) -> (&'t str, (usize, usize)) {
    let span = e.span().expect("error has a span");
    let before = &text[..span.start];
    let line = before.matches('\n').count() + 1;
    let col = span.start - before.rfind('\n').map_or(0, |i| i + 1) + 1;
    (&text[span], (line, col))
}

#[test]
fn unknown_variant_in_the_tagged_support_table_is_at_its_key() {
    for (from, to, path, word) in [
        (
            "form = \"continuous\"",
            "form = \"smooth\"",
            "pedestals[0].support.form",
            "\"smooth\"",
        ),
        (
            "pieces = \"two-piece\"",
            "pieces = \"four-piece\"",
            "pedestals[0].support.pieces",
            "\"four-piece\"",
        ),
        (
            "law = \"looseness\"",
            "law = \"loose\"",
            "pedestals[0].support.law",
            "\"loose\"",
        ),
    ] {
        let text = paper_with(from, to);
        let e = error_of(&text);
        let ModelError::Parse {
            path: p, location, ..
        } = &e
        else {
            panic!("not a parse error: {e}");
        };
        assert_eq!(p, path, "{e}");
        let (s, lc) = spanned(&text, &e);
        assert_eq!(s, word, "{e}");
        assert_eq!(location.line_col, Some(lc), "{e}");
        assert!(
            e.to_string().starts_with(&format!(
                "m.toml:{}:{}: {path}: unknown variant",
                lc.0, lc.1
            )),
            "{e}"
        );
        assert!(e.label().starts_with("unknown variant `"), "{}", e.label());
        assert!(
            e.help()
                .is_some_and(|h| h.starts_with("expected `") || h.starts_with("expected one of `")),
            "{:?}",
            e.help()
        );
    }
}

#[test]
fn misspelled_pedestal_reference_before_the_unused_pedestal() {
    let text = paper_with(
        "pedestal = \"middle pedestal\"",
        "pedestal = \"middle pedestl\"",
    );
    let e = error_of(&text);
    let msg = e.to_string();
    assert!(
        msg.contains(": bearings[1].pedestal = \"middle pedestl\": unknown pedestal (defined: middle pedestal)"),
        "{msg}"
    );
    assert_eq!(spanned(&text, &e).0, "\"middle pedestl\"");
    assert_eq!(e.label(), "unknown pedestal");
    assert_eq!(
        e.help().as_deref(),
        Some("did you mean \"middle pedestal\"? (defined: middle pedestal)")
    );
    // a pedestal that really carries no bearing is still reported
    let text = paper_with("pedestal = \"middle pedestal\"\n", "");
    let msg = error_of(&text).to_string();
    assert!(
        msg.contains("pedestals[0]: pedestal \"middle pedestal\" carries no bearing"),
        "{msg}"
    );
}

#[test]
fn range_errors_label_the_value_with_the_rule_and_have_no_hint() {
    let text = paper_with("\nk = 2e5", "\nk = -2e5");
    let e = error_of(&text);
    assert_eq!(spanned(&text, &e).0, "-2e5");
    assert_eq!(e.label(), "must be finite and >= 0 (N/m)");
    assert_eq!(e.help(), None);
}

#[test]
fn unknown_key_suggests_the_nearest_one() {
    let text = paper_with("\nk = 2e5", "\nkk = 2e5");
    let e = error_of(&text);
    assert_eq!(spanned(&text, &e).0, "kk");
    assert_eq!(e.label(), "unknown field `kk`");
    let help = e.help().unwrap_or_default();
    assert!(
        help.starts_with("did you mean `k`? (expected one of `name`"),
        "{help}"
    );
    // far from every key: the list alone
    let text = paper_with("\nk = 2e5", "\nstiffness_of_it = 2e5");
    let help = error_of(&text).help().unwrap_or_default();
    assert!(help.starts_with("expected one of `name`"), "{help}");
}

#[test]
fn syntax_errors_have_a_span_and_no_empty_hint() {
    let text = "title = = 1\n";
    let e = error_of(text);
    assert!(e.to_string().starts_with("m.toml:1:"), "{e}");
    assert!(e.span().is_some_and(|s| s.start <= text.len()));
    assert!(!e.label().starts_with("TOML syntax error"), "{}", e.label());
    assert_ne!(e.help().as_deref(), Some("expected nothing"));
}

#[test]
fn models_built_in_code_have_no_span() {
    let mut m = Model::from_toml_str(presets::toml("paper").unwrap(), "p").unwrap();
    m.operating.speed_rpm = -1.0;
    let e = m.validate().expect_err("negative speed");
    assert_eq!(e.span(), None);
    assert!(e.location().is_some_and(|l| l.line_col.is_none()));
}
