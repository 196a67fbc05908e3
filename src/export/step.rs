//! STEP (ISO 10303-21) writing through truck-stepio, with the header mended
//! in one place: truck-stepio 0.3.0 names the schema 'ISO-10303-042', nests
//! empty author/organisation lists twice and stamps the current time.
//! Its uncertainty value is untyped and its product unnamed. Written as
//! AP214 (AUTOMOTIVE_DESIGN) with a fixed time stamp, the product named.

use truck_modeling::Solid;
use truck_stepio::out::{CompleteStepDisplay, StepHeaderDescriptor, StepModel};

/// The schema we declare.
pub const SCHEMA: &str = "AUTOMOTIVE_DESIGN { 1 0 10303 214 1 1 1 1 }";

/// STEP text of one solid named `name`.
pub fn step_text(solid: &Solid, name: &str) -> String {
    let compressed = solid.compress();
    let text = CompleteStepDisplay::new(
        StepModel::from(&compressed),
        StepHeaderDescriptor {
            file_name: format!("{name}.step"),
            time_stamp: "2000-01-01T00:00:00".to_string(),
            organization_system: "ackerforge".to_string(),
            ..Default::default()
        },
    )
    .to_string();
    mend_header(&text, name)
}

/// Header, uncertainty and product-name fixes (see the module comment).
pub fn mend_header(text: &str, name: &str) -> String {
    let text = text
        .replace(
            "FILE_SCHEMA(('ISO-10303-042'));",
            &format!("FILE_SCHEMA(('{SCHEMA}'));"),
        )
        .replace("(('')), (('')),", "(''), (''),")
        .replacen("PRODUCT('','',", &format!("PRODUCT('{name}','{name}',"), 1);
    // The uncertainty value must be typed: LENGTH_MEASURE(value).
    let key = "UNCERTAINTY_MEASURE_WITH_UNIT(";
    match text.find(key) {
        Some(at) => {
            let start = at + key.len();
            let end = text[start..].find(',').map_or(start, |i| start + i);
            let value = text[start..end].trim();
            if value.parse::<f64>().is_ok() {
                format!("{}LENGTH_MEASURE({value}){}", &text[..start], &text[end..])
            } else {
                text
            }
        }
        None => text,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::arcfit::BulgePolyline;

    #[test]
    fn header_schema_names_and_uncertainty_are_mended() {
        let square = BulgePolyline {
            points: vec![[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]],
            bulges: vec![0.0, 0.5, 0.0, 0.0],
        };
        let solid = crate::solid::extrude(&square, &[], 2.0).unwrap();
        let text = step_text(&solid, "part-7");
        assert!(text.contains("FILE_SCHEMA(('AUTOMOTIVE_DESIGN { 1 0 10303 214 1 1 1 1 }'));"));
        assert!(!text.contains("ISO-10303-042") && !text.contains("((''))"));
        assert!(text.contains("PRODUCT('part-7','part-7',"));
        assert!(text.contains("UNCERTAINTY_MEASURE_WITH_UNIT(LENGTH_MEASURE("));
        assert!(text.contains("'2000-01-01T00:00:00'"));
        assert_eq!(text.matches("MANIFOLD_SOLID_BREP(").count(), 1);
        // Deterministic.
        assert_eq!(text, step_text(&solid, "part-7"));
    }
}
