//! The gearbox chain of Figs 7.20, 7.22 and 7.23, stage by stage with an
//! explicit sense of rotation per stage.
//!
//! Every member's angle is measured about a stated reference axis (ISO
//! vehicle frame: x forward, y left, z up). A stage maps its input angle to
//! its output angle as `sense * input / ratio` (gear stages) or
//! `sense * psi(input)` (non-circular pairs, where the driven gear turns
//! against its drive: sense -1). The senses below are the thesis layout's:
//!
//! - steering wheel -> planetary sun -> carrier: same sense (sun in, carrier
//!   out, ring fixed), ratio 1 + Zr/Zs;
//! - carrier -> two crown bevels on one lateral axis, facing each other: the
//!   left one turns +1 about +y, the right one -1 (this opposite sense is what
//!   lets two identical pairs serve both wheels);
//! - non-circular pair: driven turns -psi(theta) about +y;
//! - propeller shaft 1:1, +1;
//! - kingpin bevel: +y -> +z, sense -1 on the left and, mirrored, +1 on the
//!   right (front); the rear bevels are mounted the other way round so the
//!   rear wheels counter-steer.
//! - 4WS: transfer bevels from the front left drive-gear shaft to the rear
//!   gearbox (+1, ratio from the design), rear split bevel 1:1 like the front.

use super::law::PairLaw;
use super::Mode;
use crate::math::jet::Jet;

/// A rotating member of the chain.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Member {
    /// Identifier.
    pub id: String,
    /// The axis its angle is measured about (ISO vehicle frame).
    pub axis: &'static str,
}

/// What a stage does.
#[derive(Debug, Clone, PartialEq)]
pub enum StageKind {
    /// A constant-ratio gear stage or shaft.
    Gear {
        /// Input speed / output speed.
        ratio: f64,
        /// +1 or -1: output sense relative to the input, about the members'
        /// reference axes.
        sense: f64,
    },
    /// A non-circular pair with its law.
    Pair {
        /// Index into the chain's pairs.
        pair: usize,
        /// +1 or -1.
        sense: f64,
    },
}

/// One stage: input member -> output member.
#[derive(Debug, Clone, PartialEq)]
pub struct Stage {
    /// Identifier.
    pub id: String,
    /// Index of the input member.
    pub from: usize,
    /// Index of the output member.
    pub to: usize,
    /// What it does.
    pub kind: StageKind,
}

/// A pair of the chain, named.
#[derive(Debug, Clone, PartialEq)]
pub struct ChainPair {
    /// Identifier (`front-2ws`, `front-4ws`, `rear-4ws`).
    pub id: &'static str,
    /// Its law.
    pub law: PairLaw,
}

/// The whole chain of one mode.
#[derive(Debug, Clone, PartialEq)]
pub struct Chain {
    /// The mode.
    pub mode: Mode,
    /// Members, the steering wheel first.
    pub members: Vec<Member>,
    /// Stages in evaluation order.
    pub stages: Vec<Stage>,
    /// The non-circular pairs the stages use.
    pub pairs: Vec<ChainPair>,
}

/// Ratios the chain needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ratios {
    /// Planetary stage.
    pub planetary: f64,
    /// Bevel split.
    pub bevel_split: f64,
    /// Kingpin bevels.
    pub kingpin: f64,
    /// Transfer to the rear gearbox.
    pub rear_transfer: f64,
}

struct Builder {
    members: Vec<Member>,
    stages: Vec<Stage>,
}

impl Builder {
    fn member(&mut self, id: String, axis: &'static str) -> usize {
        self.members.push(Member { id, axis });
        self.members.len() - 1
    }
    fn stage(&mut self, id: String, from: usize, to: usize, kind: StageKind) {
        self.stages.push(Stage { id, from, to, kind });
    }
    fn gear(&mut self, id: String, from: usize, to: usize, ratio: f64, sense: f64) {
        self.stage(id, from, to, StageKind::Gear { ratio, sense });
    }
}

impl Chain {
    /// Build the chain of `mode`: `front` drives the front axle, `rear` (4WS)
    /// the rear one.
    pub fn new(mode: Mode, ratios: Ratios, front: ChainPair, rear: Option<ChainPair>) -> Self {
        let mut b = Builder {
            members: Vec::new(),
            stages: Vec::new(),
        };
        let wheel = b.member("steering_wheel".into(), "column axis, toward the driver");
        let carrier = b.member("planet_carrier".into(), "column axis, toward the driver");
        b.gear("planetary".into(), wheel, carrier, ratios.planetary, 1.0);
        let mut pairs = vec![front];
        let front_left_drive = Self::axle(
            &mut b,
            "front",
            carrier,
            ratios.bevel_split,
            ratios.kingpin,
            0,
            -1.0,
        );
        if let Some(rear) = rear {
            pairs.push(rear);
            let rear_input = b.member("rear_gearbox_input".into(), "+y");
            b.gear(
                "rear_transfer".into(),
                front_left_drive,
                rear_input,
                ratios.rear_transfer,
                1.0,
            );
            Self::axle(&mut b, "rear", rear_input, 1.0, ratios.kingpin, 1, 1.0);
        }
        Chain {
            mode,
            members: b.members,
            stages: b.stages,
            pairs,
        }
    }

    /// Add one axle's split, pairs, shafts and kingpin bevels; returns the
    /// left drive gear's member index. `kingpin_sense` is the left side's.
    fn axle(
        b: &mut Builder,
        axle: &str,
        input: usize,
        split: f64,
        kingpin: f64,
        pair: usize,
        kingpin_sense: f64,
    ) -> usize {
        let mut left_drive = 0;
        for (side, split_sense, side_kingpin_sense) in [
            ("left", 1.0, kingpin_sense),
            ("right", -1.0, -kingpin_sense),
        ] {
            let name = |part: &str| format!("{axle}_{side}_{part}");
            let drive = b.member(name("drive_gear"), "+y");
            let driven = b.member(name("driven_gear"), "+y");
            let shaft = b.member(name("propeller_shaft"), "+y");
            let wheel = b.member(name("wheel"), "+z (steer, ISO 8855)");
            b.gear(name("bevel_split"), input, drive, split, split_sense);
            b.stage(
                name("pair"),
                drive,
                driven,
                StageKind::Pair { pair, sense: -1.0 },
            );
            b.gear(name("propeller"), driven, shaft, 1.0, 1.0);
            b.gear(
                name("kingpin_bevel"),
                shaft,
                wheel,
                kingpin,
                side_kingpin_sense,
            );
            if side == "left" {
                left_drive = drive;
            }
        }
        left_drive
    }

    /// Angles of every member (rad) for a steering-wheel angle (rad).
    pub fn evaluate(&self, steering_wheel: f64) -> Vec<f64> {
        let mut angles = vec![f64::NAN; self.members.len()];
        angles[0] = steering_wheel;
        for stage in &self.stages {
            let input = angles[stage.from];
            angles[stage.to] = match stage.kind {
                StageKind::Gear { ratio, sense } => sense * input / ratio,
                StageKind::Pair { pair, sense } => {
                    sense * self.pairs[pair].law.psi(Jet::from_re(input)).re
                }
            };
        }
        angles
    }

    /// Index of a member by id.
    pub fn member_index(&self, id: &str) -> Option<usize> {
        self.members.iter().position(|m| m.id == id)
    }

    /// Overall speed ratio steering wheel -> drive gear (the stages' product).
    pub fn drive_ratio(&self) -> f64 {
        self.stages
            .iter()
            .take_while(|s| !matches!(s.kind, StageKind::Pair { .. }))
            .filter_map(|s| match s.kind {
                StageKind::Gear { ratio, .. } => Some(ratio),
                StageKind::Pair { .. } => None,
            })
            .product()
    }
}
