//! `vkshade bench`: its table and its one JSON object.

use crate::common;


#[test]
fn bench_prints_gpu_frame_and_encode_times_and_one_json_object() {
    if common::renderer().is_none() {
        return;
    }
    let scene = common::scene_path("multiple_lights.toml");
    let run = |extra: &[&str]| {
        let out = common::command()
            .args(["bench", scene.to_str().unwrap(), "--frames", "3", "--warmup", "1", "--width", "64", "--height", "48"])
            .args(extra)
            .output()
            .unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        String::from_utf8(out.stdout).unwrap()
    };
    let table = run(&[]);
    for line in ["64x48, 1 sample(s), specialised", "3 frames after 1 warm-up", "  gpu     median", "  frame   median", "  encode  median"] {
        assert!(table.contains(line), "{line:?} in {table}");
    }
    let json = run(&["--json", "--uber"]);
    assert_eq!(json.lines().count(), 1, "{json}");
    let json = json.trim();
    assert!(json.starts_with('{') && json.ends_with('}'), "{json}");
    for key in ["\"scene\": ", "\"device\": ", "\"width\": 64", "\"height\": 48", "\"frames\": 3", "\"gpu_ms\": {\"median\": ", "\"frame_ms\": {\"median\": ", "\"encode_ms\": {\"median\": ", "\"pipeline_ms\": ", "\"variant\": \"uber\""] {
        assert!(json.contains(key), "{key:?} in {json}");
    }
    // Every time is a positive number.
    let number = |key: &str| -> f64 {
        let at = json.find(key).unwrap() + key.len();
        json[at..].split([',', '}']).next().unwrap().trim().parse().unwrap()
    };
    for key in ["\"gpu_ms\": {\"median\": ", "\"frame_ms\": {\"median\": ", "\"encode_ms\": {\"median\": "] {
        assert!(number(key) > 0.0, "{key} in {json}");
    }
}
