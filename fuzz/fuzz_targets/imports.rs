//! A Label Studio export, and a bundle manifest, as JSON.
#![no_main]
use libfuzzer_sys::fuzz_target;
use taskstudio_datasets::bundle::Manifest;
use taskstudio_datasets::imports::labelstudio;

fuzz_target!(|data: &[u8]| {
    let _ = labelstudio::to_manifest(data, "fuzz", labelstudio::DEFAULT_FPS);
    let _ = serde_json::from_slice::<Manifest>(data);
});
