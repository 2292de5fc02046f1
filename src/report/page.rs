//! The page: a fixed template with the report's JSON, the style sheet and
//! the renderer filled in. Everything the reader sees is drawn by
//! `page.js` from the JSON.

use super::Report;

const TEMPLATE: &str = include_str!("page.html");
const STYLE: &str = include_str!("page.css");
const SCRIPT: &str = include_str!("page.js");

/// The id of the `<script type="application/json">` element that holds
/// the report's data.
pub const DATA_ID: &str = "report-data";

/// The whole page of `report`.
pub fn html(report: &Report) -> Result<String, serde_json::Error> {
    let data = embeddable(&serde_json::to_string(report)?);
    Ok(TEMPLATE
        .replace("{{title}}", &escape_text(&report.title))
        .replacen("/*{{style}}*/", STYLE, 1)
        .replacen("{{data}}", &data, 1)
        .replacen("/*{{script}}*/", SCRIPT, 1))
}

/// The report data of a page written by [`html`] (for tests and tools).
pub fn data_of(page: &str) -> Option<serde_json::Value> {
    let open = format!("<script type=\"application/json\" id=\"{DATA_ID}\">");
    let start = page.find(&open)? + open.len();
    let end = start + page[start..].find("</script>")?;
    serde_json::from_str(&page[start..end]).ok()
}

/// JSON that cannot end its `<script>` element early: every `<` is
/// written as the JSON escape `\u003c` (the same string to a parser).
fn embeddable(json: &str) -> String {
    json.replace('<', "\\u003c")
}

fn escape_text(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_data_survives_a_closing_script_tag_in_a_string() {
        let json = serde_json::json!({"text": "</script><b>"}).to_string();
        let page = format!(
            "<script type=\"application/json\" id=\"{DATA_ID}\">{}</script>",
            embeddable(&json)
        );
        let back = data_of(&page).unwrap();
        assert_eq!(back["text"], "</script><b>");
    }
}
