//! Comparison of computed figures with the thesis' printed values, and the
//! thesis inconsistencies the design resolves (docs/design-notes.md).
//!
//! The thesis values are reference data transcribed from the thesis, kept
//! as tables (one per thesis table or section: `Reference` rows, or
//! numeric tables with their columns); the code beside each table computes
//! our side and any explanation that quotes computed figures.

pub mod steering;
pub mod suspension;

pub use steering::RadiusClaim;

use crate::design::Design;
use crate::pipeline::analysis::Analysis;

/// Outcome of one comparison.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Status {
    /// Within tolerance.
    Pass,
    /// Outside tolerance because the thesis is inconsistent; explained.
    Deviation,
    /// Outside tolerance with no explanation: a failure.
    Fail,
}

/// One row: thesis value against computed value.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Comparison {
    /// Identifier.
    pub id: String,
    /// Where in the thesis.
    pub source: &'static str,
    /// What it is.
    pub quantity: String,
    /// As printed.
    pub thesis: f64,
    /// Ours.
    pub computed: f64,
    /// computed - thesis.
    pub deviation: f64,
    /// Allowed |deviation|.
    pub tolerance: f64,
    /// Unit.
    pub unit: &'static str,
    /// Outcome.
    pub status: Status,
    /// Why the tolerance, or why it deviates.
    pub note: String,
}

pub(super) struct Row {
    pub(super) id: String,
    pub(super) source: &'static str,
    pub(super) quantity: String,
    pub(super) thesis: f64,
    pub(super) computed: f64,
    pub(super) tolerance: f64,
    pub(super) unit: &'static str,
    pub(super) note: String,
    /// Set when the thesis is known to be inconsistent here.
    pub(super) explained: Option<String>,
}

impl Row {
    pub(super) fn finish(self) -> Comparison {
        let deviation = self.computed - self.thesis;
        let within = deviation.abs() <= self.tolerance;
        let (status, note) = match (within, self.explained) {
            (true, _) => (Status::Pass, self.note),
            (false, Some(why)) => (Status::Deviation, why),
            (false, None) => (Status::Fail, self.note),
        };
        Comparison {
            id: self.id,
            source: self.source,
            quantity: self.quantity,
            thesis: self.thesis,
            computed: self.computed,
            deviation,
            tolerance: self.tolerance,
            unit: self.unit,
            status,
            note,
        }
    }
}

/// One printed thesis value and how closely ours must match it: a row of a
/// reference table, before the computed side is known.
pub(super) struct Reference {
    /// Identifier.
    pub(super) id: &'static str,
    /// Where in the thesis.
    pub(super) source: &'static str,
    /// What it is.
    pub(super) quantity: &'static str,
    /// As printed.
    pub(super) thesis: f64,
    /// Allowed |deviation|.
    pub(super) tolerance: f64,
    /// Unit.
    pub(super) unit: &'static str,
    /// Why the tolerance.
    pub(super) note: &'static str,
}

impl Reference {
    /// The comparison row of this reference with the computed value.
    pub(super) fn against(&self, computed: f64) -> Row {
        row(
            self.id,
            self.source,
            self.quantity,
            self.thesis,
            computed,
            self.tolerance,
            self.unit,
            self.note,
        )
    }
}

impl Row {
    /// Mark the thesis as known to be inconsistent here, with the reason.
    pub(super) fn explained(mut self, why: String) -> Row {
        self.explained = Some(why);
        self
    }
}

#[allow(clippy::too_many_arguments)] // one argument per table column
pub(super) fn row(
    id: &str,
    source: &'static str,
    quantity: &str,
    thesis: f64,
    computed: f64,
    tolerance: f64,
    unit: &'static str,
    note: &str,
) -> Row {
    Row {
        id: id.to_string(),
        source,
        quantity: quantity.to_string(),
        thesis,
        computed,
        tolerance,
        unit,
        note: note.to_string(),
        explained: None,
    }
}

/// All thesis comparisons for a design whose reference is the thesis.
pub fn comparisons(design: &Design, analysis: &Analysis) -> (Vec<Comparison>, Option<RadiusClaim>) {
    let mut rows: Vec<Row> = Vec::new();
    let claim = match &design.steering {
        Some(sys) => steering::steering_rows(design, sys, analysis, &mut rows),
        None => None,
    };
    if let (Some(s), Some(sa)) = (&design.suspension, &analysis.suspension) {
        rows.extend(suspension::rows(s, sa));
    }
    (rows.into_iter().map(Row::finish).collect(), claim)
}
