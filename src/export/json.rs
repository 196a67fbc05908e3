//! JSON text as every written JSON file has it.

/// Pretty JSON text with a final newline.
pub fn to_text(value: &serde_json::Value) -> String {
    let mut text =
        serde_json::to_string_pretty(value).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"));
    text.push('\n');
    text
}
