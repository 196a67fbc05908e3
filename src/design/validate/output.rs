//! `[output]`: table sampling and DXF settings.

use super::{Ctx, Range, K};
use crate::design::raw::RawOutput;
use crate::design::Output;
use crate::error::Result;

pub(super) fn validate(ctx: &Ctx<'_>, o: &RawOutput) -> Result<Output> {
    let table_samples = o.table_samples.unwrap_or(1441);
    if !(721..=100_001).contains(&table_samples) || table_samples % 2 == 0 {
        return Err(ctx.err(
            &[K("output"), K("table_samples")],
            table_samples.to_string(),
            "an odd whole number in [721, 100001] (odd so that zero is a sample)",
        ));
    }
    let dxf_tolerance = ctx.num(
        &[K("output"), K("dxf_tolerance_mm")],
        o.dxf_tolerance_mm.unwrap_or(0.001),
        Range::closed(1e-5, 1.0, "mm"),
    )?;
    Ok(Output {
        table_samples: table_samples as usize,
        dxf_tolerance,
        dxf_r12: o.dxf_r12.unwrap_or(false),
    })
}
