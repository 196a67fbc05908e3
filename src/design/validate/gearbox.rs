//! `[gearbox]`: the ratios of the chain from the steering wheel to the
//! non-circular pairs.

use super::{Ctx, Range, K};
use crate::design::raw::RawGearbox;
use crate::design::Gearbox;
use crate::error::Result;

/// A speed ratio of one stage.
const RATIO: Range = Range::open(0.0, 100.0, "(input/output speed)");

/// Sun in, carrier out, ring fixed: 1 + Zr/Zs, so more than 2.
const PLANETARY_RATIO: Range = Range::open(
    2.0,
    20.0,
    "(sun in, carrier out, ring fixed: 1 + Zr/Zs > 2)",
);

pub(super) fn validate(ctx: &Ctx<'_>, g: &RawGearbox) -> Result<Gearbox> {
    let gp = |k| [K("gearbox"), K(k)];
    Ok(Gearbox {
        planetary_ratio: ctx.num(&gp("planetary_ratio"), g.planetary_ratio, PLANETARY_RATIO)?,
        bevel_split_ratio: ctx.num(&gp("bevel_split_ratio"), g.bevel_split_ratio, RATIO)?,
        kingpin_bevel_ratio: ctx.num(&gp("kingpin_bevel_ratio"), g.kingpin_bevel_ratio, RATIO)?,
        rear_transfer_ratio: ctx.num(&gp("rear_transfer_ratio"), g.rear_transfer_ratio, RATIO)?,
    })
}
