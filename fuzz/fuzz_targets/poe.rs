//! POE files: read; whatever is accepted must build a model that evaluates
//! at random configurations without a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Some(model) = fkin::poe::PoeChain::from_toml(text, "fuzz.toml")
        .ok()
        .and_then(|c| fkin::convert::poe_to_model(&c).ok())
    {
        let mut data = fkin::Data::new(&model);
        for q in fkin::random::configurations(&model, 2, 1) {
            let _ = fkin::forward_kinematics_frames(&model, &mut data, &q);
        }
    }
});
