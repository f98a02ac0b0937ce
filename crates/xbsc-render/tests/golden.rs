//! Golden images: every example scene rendered in every mode, compared with the PNG under
//! `tests/images/<mode>/<example>.png` at the workspace root by PSNR, not byte equality, since
//! floating-point results differ slightly across platforms and compilers.
//!
//! `XBSC_BLESS=1 cargo test -p xbsc-render --test golden` rewrites the goldens from the
//! current renders; look at them before committing.

use std::path::{Path, PathBuf};
use xbsc_render::image::compare;
use xbsc_render::{render_rgba, Image, RenderMode, RenderOptions};

/// Goldens are rendered at half the canvas size to keep the suite quick.
const GOLDEN_SCALE: f64 = 0.5;
/// The least PSNR a render may have against its golden.
const MIN_PSNR_DB: f64 = 40.0;

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn examples() -> Vec<(String, xbsc::Scene)> {
    let directory = workspace_root().join("examples");
    let mut paths: Vec<PathBuf> = std::fs::read_dir(&directory)
        .unwrap_or_else(|e| panic!("cannot list {}: {e}", directory.display()))
        .map(|entry| entry.unwrap().path())
        .filter(|path| path.extension().is_some_and(|e| e == "json"))
        .collect();
    paths.sort();
    paths
        .into_iter()
        .map(|path| {
            let name = path.file_stem().unwrap().to_string_lossy().into_owned();
            let text = std::fs::read_to_string(&path).unwrap();
            let scene = xbsc::Scene::from_json_str(&text)
                .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            (name, scene)
        })
        .collect()
}

fn check_goldens(mode: RenderMode) {
    let bless = std::env::var_os("XBSC_BLESS").is_some_and(|v| v == "1");
    let directory = workspace_root().join("tests/images").join(mode.name());
    let options = RenderOptions::DEFAULT.with_scale(GOLDEN_SCALE);
    let mut failures = Vec::new();
    let scenes = examples();
    assert!(!scenes.is_empty(), "no example scenes found");
    for (name, scene) in scenes {
        let image =
            render_rgba(&scene, mode, &options).unwrap_or_else(|e| panic!("{name} ({mode}): {e}"));
        let path = directory.join(format!("{name}.png"));
        if bless {
            std::fs::create_dir_all(&directory).unwrap();
            std::fs::write(&path, image.encode_png().unwrap()).unwrap();
            continue;
        }
        let golden = match std::fs::read(&path) {
            Ok(bytes) => Image::decode_png(&bytes).unwrap(),
            Err(e) => {
                failures.push(format!("{}: {e} (XBSC_BLESS=1 writes it)", path.display()));
                continue;
            }
        };
        match compare(&image, &golden) {
            Ok(difference) if difference.psnr_db >= MIN_PSNR_DB => {}
            Ok(difference) => failures.push(format!(
                "{name} ({mode}): PSNR {:.1} dB < {MIN_PSNR_DB} dB, {difference:?}",
                difference.psnr_db
            )),
            Err(e) => failures.push(format!("{name} ({mode}): {e}")),
        }
    }
    assert!(
        failures.is_empty(),
        "golden mismatches:\n{}",
        failures.join("\n")
    );
}

#[test]
fn outline_goldens() {
    check_goldens(RenderMode::Outline);
}

#[test]
fn flat_goldens() {
    check_goldens(RenderMode::Flat);
}

#[test]
fn diffuse_goldens() {
    check_goldens(RenderMode::Diffuse);
}
