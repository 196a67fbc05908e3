//! Interference and travel clearance of a suspension quarter and the body
//! (pure geometry, parry3d queries; no I/O).
//!
//! - [`shapes`]: parry solids of the parts, the wheel and keep-outs.
//! - [`quarter`]: the parts at any (wheel travel, steer) pose and their
//!   motion bounds.
//! - [`search`]: the smallest clearance of each pair over the whole pose
//!   rectangle, proved by branch and bound.

pub mod quarter;
pub mod search;
pub mod shapes;

use crate::suspension::layout::{SPRING_DAMPER, WHEEL};
pub use quarter::{KeepOut, Quarter, QuarterError};
pub use search::{search, Cell, PairResult, PairSpec, Settings};

/// Requirement categories, as named in spec files.
pub const CATEGORIES: [&str; 4] = [
    "wheel-suspension",
    "wheel-body",
    "suspension-body",
    "damper-suspension",
];

/// The pairs checked: the wheel against every suspension group (arms,
/// carriage, rocker, knuckle, spring-damper) and every keep-out; every
/// suspension group against every keep-out; the spring-damper against
/// every group it is not mounted on (`damper_mounts`). `required` gives
/// the clearance for (category, pair id).
pub fn pairs(
    q: &Quarter<'_>,
    damper_mounts: &[String],
    required: &dyn Fn(&str, &str) -> f64,
) -> Vec<PairSpec> {
    let mut groups: Vec<&str> = Vec::new();
    for p in &q.parts {
        if !groups.contains(&p.group.as_str()) {
            groups.push(&p.group);
        }
    }
    let members = |g: &str| -> Vec<usize> {
        (0..q.parts.len())
            .filter(|&i| q.parts[i].group == g)
            .collect()
    };
    let is_body = |g: &str| g.starts_with("body:");
    let suspension: Vec<&str> = groups
        .iter()
        .copied()
        .filter(|g| *g != WHEEL && !is_body(g))
        .collect();
    let bodies: Vec<&str> = groups.iter().copied().filter(|g| is_body(g)).collect();
    let mut out = Vec::new();
    let mut add = |category: &str, a: &str, b: &str| {
        let id = format!("{a}/{b}");
        let (ma, mb) = (members(a), members(b));
        if ma.is_empty() || mb.is_empty() {
            return;
        }
        out.push(PairSpec {
            required: required(category, &id),
            id,
            category: category.to_string(),
            a: ma,
            b: mb,
        });
    };
    if groups.contains(&WHEEL) {
        for g in &suspension {
            add(CATEGORIES[0], WHEEL, g);
        }
        for b in &bodies {
            add(CATEGORIES[1], WHEEL, b);
        }
    }
    for g in &suspension {
        for b in &bodies {
            add(CATEGORIES[2], g, b);
        }
    }
    if groups.contains(&SPRING_DAMPER) {
        for g in &suspension {
            if *g != SPRING_DAMPER && !damper_mounts.iter().any(|m| m == g) {
                add(CATEGORIES[3], SPRING_DAMPER, g);
            }
        }
    }
    out
}
