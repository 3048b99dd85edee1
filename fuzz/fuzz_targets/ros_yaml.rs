//! ROS map_server yaml: the header parser and its field checks.
#![no_main]

use indoorsim_core::grid::ros_yaml::RosMapYaml;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    if let Ok(meta) = RosMapYaml::from_str_at(text, "fuzz/map.yaml") {
        let _ = meta.georef();
    }
});
