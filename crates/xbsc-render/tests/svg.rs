//! SVG export: well-formed XML with the scene in its metadata, read back exactly.

mod common;

use base64::Engine;
use xbsc_render::svg_read::{scene_json_from_svg, SCENE_NAMESPACE};
use xbsc_render::{export_svg, scene_from_svg, Image, RenderOptions};

const SVG_NAMESPACE: &str = "http://www.w3.org/2000/svg";

#[test]
fn export_is_xml_with_the_scene_in_its_metadata() {
    let scene = common::leaf();
    let svg = export_svg(&scene, &RenderOptions::DEFAULT).unwrap();
    let document = roxmltree::Document::parse(&svg).unwrap();
    let root = document.root_element();
    assert_eq!(root.tag_name().name(), "svg");
    assert_eq!(root.tag_name().namespace(), Some(SVG_NAMESPACE));
    assert_eq!(root.attribute("viewBox"), Some("0 0 160 120"));

    let metadata = root
        .children()
        .find(|n| n.has_tag_name((SVG_NAMESPACE, "metadata")))
        .unwrap();
    let embedded = metadata
        .children()
        .find(|n| n.has_tag_name((SCENE_NAMESPACE, "scene")))
        .unwrap();
    assert_eq!(
        embedded.text(),
        Some(scene.to_json_string().as_str()),
        "the metadata holds the scene JSON exactly"
    );
    assert_eq!(scene_json_from_svg(&svg).unwrap(), scene.to_json_string());
    assert_eq!(scene_from_svg(&svg).unwrap(), scene);
}

#[test]
fn export_has_a_filled_path_and_gradient_per_stroke() {
    let scene = common::leaf();
    let svg = export_svg(&scene, &RenderOptions::DEFAULT).unwrap();
    let document = roxmltree::Document::parse(&svg).unwrap();
    let flat = document
        .descendants()
        .find(|n| n.attribute("id") == Some("flat"))
        .unwrap();
    let paths: Vec<_> = flat
        .children()
        .filter(|n| n.has_tag_name((SVG_NAMESPACE, "path")))
        .collect();
    assert_eq!(paths.len(), scene.strokes.len());
    for (path, stroke) in paths.iter().zip(&scene.strokes) {
        assert_eq!(path.attribute("data-stroke-id"), Some(stroke.id.as_str()));
        assert!(path.attribute("d").unwrap().starts_with('M'));
        let fill = path.attribute("fill").unwrap();
        let id = fill
            .strip_prefix("url(#")
            .and_then(|f| f.strip_suffix(')'))
            .unwrap();
        let gradient = document
            .descendants()
            .find(|n| n.attribute("id") == Some(id))
            .unwrap();
        assert!(gradient.has_tag_name((SVG_NAMESPACE, "linearGradient")));
        let offsets: Vec<f64> = gradient
            .children()
            .filter_map(|s| s.attribute("offset"))
            .map(|o| o.parse().unwrap())
            .collect();
        assert!(offsets.len() > 2);
        assert!(
            offsets.windows(2).all(|w| w[0] <= w[1]),
            "offsets must increase: {offsets:?}"
        );
        assert!(offsets.iter().all(|o| (0.0..=1.0).contains(o)));
    }
}

#[test]
fn export_embeds_the_diffused_image_clipped_to_the_strokes() {
    let scene = common::leaf();
    let options = RenderOptions::DEFAULT.with_scale(0.5);
    let svg = export_svg(&scene, &options).unwrap();
    let document = roxmltree::Document::parse(&svg).unwrap();
    let group = document
        .descendants()
        .find(|n| n.attribute("id") == Some("diffused"))
        .unwrap();
    assert_eq!(group.attribute("clip-path"), Some("url(#strokes)"));
    let clip = document
        .descendants()
        .find(|n| n.attribute("id") == Some("strokes"))
        .unwrap();
    assert!(clip.has_tag_name((SVG_NAMESPACE, "clipPath")));
    assert_eq!(
        clip.children().filter(|n| n.is_element()).count(),
        scene.strokes.len()
    );

    let image = group
        .children()
        .find(|n| n.has_tag_name((SVG_NAMESPACE, "image")))
        .unwrap();
    let href = image.attribute("href").unwrap();
    let data = href.strip_prefix("data:image/png;base64,").unwrap();
    let png = base64::engine::general_purpose::STANDARD
        .decode(data)
        .unwrap();
    let decoded = Image::decode_png(&png).unwrap();
    assert_eq!((decoded.width(), decoded.height()), (80, 60));
    let direct =
        xbsc_render::render_rgba(&scene, xbsc_render::RenderMode::Diffuse, &options).unwrap();
    assert_eq!(decoded, direct);
}

#[test]
fn canvas_wide_diffusion_is_not_clipped() {
    let scene = common::bar("#ff0000", "#0000ff", "#ffffff", "canvas");
    let svg = export_svg(&scene, &RenderOptions::DEFAULT).unwrap();
    let document = roxmltree::Document::parse(&svg).unwrap();
    let group = document
        .descendants()
        .find(|n| n.attribute("id") == Some("diffused"))
        .unwrap();
    assert_eq!(group.attribute("clip-path"), None);
}

#[test]
fn odd_ids_are_escaped_and_round_trip() {
    let mut scene = common::bar("#ff0000", "#0000ff", "#ffffff", "strokes");
    scene.strokes[0].id = "a<b>&\"c\"'d'".into();
    let svg = export_svg(&scene, &RenderOptions::DEFAULT).unwrap();
    let document = roxmltree::Document::parse(&svg).unwrap();
    assert!(document
        .descendants()
        .any(|n| n.attribute("data-stroke-id") == Some("a<b>&\"c\"'d'")));
    assert_eq!(scene_from_svg(&svg).unwrap(), scene);
}

#[test]
fn a_foreign_svg_is_a_clear_error() {
    let error = scene_from_svg(
        r#"<svg xmlns="http://www.w3.org/2000/svg"><rect width="1" height="1"/></svg>"#,
    )
    .unwrap_err();
    assert!(error.to_string().contains("no XBSC scene"), "{error}");
}
