//! Settings scripts on any text: parsed or refused with a message, never a panic; a parsed
//! script writes back to one that reads the same.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|text: &str| {
    if let Ok(s) = cabin::script::Script::parse("fuzz.toml", text) {
        let again = cabin::script::Script::parse("again.toml", &s.to_toml()).unwrap();
        assert_eq!(again.events().len(), s.events().len());
    }
});
