//! Fuzz target `model_file`: arbitrary bytes → `Model::from_toml_str`.
//!
//! Properties checked on every input:
//! - parsing never panics (errors are `ModelError` values);
//! - every error renders as exactly one line (the CLI prints it after
//!   `error: `);
//! - a model that parses writes back as TOML (`to_toml_string`) that parses
//!   again to an equal model (the round trip `Model::model_hash` relies on).
#![no_main]

use libfuzzer_sys::fuzz_target;
use rotordyn_model::Model;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    match Model::from_toml_str(text, "fuzz.toml") {
        Err(e) => {
            let msg = e.to_string();
            assert!(!msg.contains('\n'), "multi-line error: {msg:?}");
        }
        Ok(model) => {
            let back = model.to_toml_string().expect("a valid model serialises");
            let again = Model::from_toml_str(&back, "round-trip.toml")
                .expect("the canonical TOML of a valid model parses");
            assert_eq!(model, again, "round trip changed the model");
        }
    }
});
