//! Scenes shared by the integration tests, small enough to render quickly.

#![allow(dead_code)]

use xbsc::Scene;

/// A straight horizontal stroke from (20, 40) to (100, 40), radius 12 on both sides, flat
/// caps, degree 1: side 1 (above, on screen) `side_one`, side 2 (below) `side_two`.
pub fn bar(side_one: &str, side_two: &str, background: &str, diffusion: &str) -> Scene {
    let text = format!(
        r##"{{
  "format": "xbsc", "version": 1,
  "canvas": {{ "width": 120, "height": 80, "background": "{background}", "diffusion": "{diffusion}" }},
  "strokes": [ {{
    "id": "bar", "degree": 1,
    "caps": {{ "start": {{ "shape": "flat" }}, "end": {{ "shape": "flat" }} }},
    "points": [
      {{ "x": 20, "y": 40, "r": [12, 12], "color": ["{side_one}", "{side_two}"] }},
      {{ "x": 100, "y": 40, "r": [12, 12], "color": ["{side_one}", "{side_two}"] }}
    ]
  }} ]
}}"##
    );
    Scene::from_json_str(&text).unwrap_or_else(|e| panic!("bar scene: {e}"))
}

/// Two curved strokes with round and pointed caps, one a marking inside the other, and
/// varying colours and radii: a small stand-in for the paper's figures.
pub fn leaf() -> Scene {
    let text = r##"{
  "format": "xbsc", "version": 1,
  "canvas": { "width": 160, "height": 120, "background": "#202830" },
  "strokes": [
    {
      "id": "leaf", "degree": 3,
      "caps": { "start": { "shape": "round" }, "end": { "shape": "point", "length": 1.2 } },
      "points": [
        { "x": 20, "y": 90, "r": [8, 8], "color": ["#2f8f3f", "#a0d040"] },
        { "x": 55, "y": 35, "r": [26, 18], "color": ["#3fa04f", "#d0e060"] },
        { "x": 105, "y": 40, "r": [24, 20], "color": ["#208040", "#c0d050"] },
        { "x": 140, "y": 20, "r": [6, 6], "color": ["#106030", "#80b040"] }
      ]
    },
    {
      "id": "vein", "parent": "leaf", "degree": 2,
      "points": [
        { "x": 35, "y": 75, "r": [2, 2], "color": ["#f0f0c0", "#f0f0c0"] },
        { "x": 75, "y": 45, "r": [3, 2], "color": ["#ffffd0", "#e0e0a0"] },
        { "x": 125, "y": 30, "r": [1, 1], "color": ["#f0f0c0", "#f0f0c0"] }
      ]
    }
  ]
}"##;
    Scene::from_json_str(text).unwrap_or_else(|e| panic!("leaf scene: {e}"))
}
