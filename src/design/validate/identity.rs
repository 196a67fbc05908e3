//! The file's identity: `schema_version`, `name` and `reference`.

use super::{Ctx, K};
use crate::design::raw::RawDesign;
use crate::design::Reference;
use crate::error::Result;

/// Check the schema version and the name; the reference to compare with.
pub(super) fn validate(ctx: &Ctx<'_>, raw: &RawDesign) -> Result<Reference> {
    if raw.schema_version != 1 {
        return Err(ctx.err(
            &[K("schema_version")],
            raw.schema_version.to_string(),
            "1 (the only schema this version reads)",
        ));
    }
    let name_ok = !raw.name.is_empty()
        && raw.name.len() <= 64
        && raw
            .name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_');
    if !name_ok {
        return Err(ctx.err(
            &[K("name")],
            crate::error::excerpt(&raw.name),
            "1 to 64 characters from a-z, A-Z, 0-9, '-', '_' (it names the output directory)",
        ));
    }
    match raw.reference.as_deref() {
        None | Some("none") => Ok(Reference::None),
        Some("thesis") => Ok(Reference::Thesis),
        Some(other) => Err(ctx.err(
            &[K("reference")],
            format!("{other:?}"),
            "\"thesis\" or \"none\"",
        )),
    }
}
