//! Reading back the scene that [`crate::export_svg`] embeds in an SVG's `<metadata>`.

use crate::RenderError;

/// The XML namespace of the element that holds the scene JSON inside `<metadata>`.
pub const SCENE_NAMESPACE: &str = "urn:x-xbsc:scene";
/// The local name of that element.
pub const SCENE_ELEMENT: &str = "scene";

/// The scene JSON text embedded in an SVG by the exporter: the text of the first
/// `<scene xmlns="urn:x-xbsc:scene">` element inside a `<metadata>` element, unescaped.
/// Errors when the text is not XML, or when it has no such element.
pub fn scene_json_from_svg(svg: &str) -> Result<String, RenderError> {
    let document = roxmltree::Document::parse(svg)
        .map_err(|e| RenderError::Svg(format!("not well-formed XML: {e}")))?;
    let root = document.root_element();
    if root.tag_name().name() != "svg" {
        return Err(RenderError::Svg(format!(
            "the root element is <{}>, not <svg>",
            root.tag_name().name()
        )));
    }
    let scene = root
        .descendants()
        .filter(|node| node.is_element() && node.tag_name().name() == "metadata")
        .flat_map(|metadata| metadata.children())
        .find(|node| {
            node.is_element()
                && node.tag_name().name() == SCENE_ELEMENT
                && node.tag_name().namespace() == Some(SCENE_NAMESPACE)
        })
        .ok_or_else(|| {
            RenderError::Svg(format!(
                "no XBSC scene in the SVG: expected a <{SCENE_ELEMENT} xmlns=\"{SCENE_NAMESPACE}\"> element in <metadata>, as `xbsc export` writes"
            ))
        })?;
    // The text may come in several nodes (text and CDATA); join them.
    let text: String = scene
        .children()
        .filter(|n| n.is_text())
        .filter_map(|n| n.text())
        .collect();
    Ok(text)
}

/// Reads back the scene embedded by the exporter, validated like a scene file.
pub fn scene_from_svg(svg: &str) -> Result<xbsc::Scene, RenderError> {
    let json = scene_json_from_svg(svg)?;
    Ok(xbsc::Scene::from_json_str(&json)?)
}

/// Escapes text for an XML text node: `& < >`, and carriage returns, which XML parsers would
/// otherwise turn into line feeds. Quotes stay as they are, so embedded JSON stays readable.
pub fn escape_xml_text(text: &str) -> String {
    escape(text, false)
}

/// Escapes text for an XML attribute value or text node: as [`escape_xml_text`], and `" '`.
pub fn escape_xml(text: &str) -> String {
    escape(text, true)
}

fn escape(text: &str, quotes: bool) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '\r' => out.push_str("&#13;"),
            '"' if quotes => out.push_str("&quot;"),
            '\'' if quotes => out.push_str("&apos;"),
            _ => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_escaped_metadata() {
        let json = "{\"a\": \"<&>\\\"'\"}\r\n";
        let svg = format!(
            r#"<svg xmlns="http://www.w3.org/2000/svg"><metadata><scene xmlns="{SCENE_NAMESPACE}">{}</scene></metadata></svg>"#,
            escape_xml(json)
        );
        assert_eq!(scene_json_from_svg(&svg).unwrap(), json);
        let svg = format!(
            r#"<svg xmlns="http://www.w3.org/2000/svg"><metadata><scene xmlns="{SCENE_NAMESPACE}">{}</scene></metadata></svg>"#,
            escape_xml_text(json)
        );
        assert_eq!(scene_json_from_svg(&svg).unwrap(), json);
    }

    #[test]
    fn svg_without_scene_is_a_clear_error() {
        let error =
            scene_json_from_svg(r#"<svg xmlns="http://www.w3.org/2000/svg"><metadata/></svg>"#)
                .unwrap_err();
        assert!(error.to_string().contains("no XBSC scene"), "{error}");
        let error = scene_json_from_svg("<svg").unwrap_err();
        assert!(error.to_string().contains("not well-formed"), "{error}");
        let error = scene_json_from_svg("<html/>").unwrap_err();
        assert!(error.to_string().contains("<html>"), "{error}");
    }

    #[test]
    fn a_scene_element_in_another_namespace_is_not_ours() {
        let svg = r#"<svg xmlns="http://www.w3.org/2000/svg"><metadata><scene>{}</scene></metadata></svg>"#;
        assert!(scene_json_from_svg(svg).is_err());
    }
}
