//! A planar linkage described by named hardpoints and the rigid bodies that
//! carry them: a point named by two or more bodies is a revolute joint, a
//! point named by one body is a marker (wheel centre, contact point, ...).
//!
//! Coordinates are the front view (y lateral, z up), millimetres, at the
//! design pose the hardpoints were measured in.

use std::collections::BTreeMap;

/// A named hardpoint at the design pose.
#[derive(Debug, Clone, PartialEq)]
pub struct Hardpoint {
    /// Name (e.g. `A`).
    pub name: String,
    /// Position at the design pose, mm.
    pub at: [f64; 2],
}

/// A rigid body: the hardpoints it carries.
#[derive(Debug, Clone, PartialEq)]
pub struct Body {
    /// Name (e.g. `upper-arm`).
    pub name: String,
    /// Indices into the linkage's points; the first is the body's reference.
    pub points: Vec<usize>,
    /// Mass centre at the design pose, mm.
    pub centre: [f64; 2],
}

/// A revolute joint: one hardpoint shared by several bodies.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// The hardpoint.
    pub point: usize,
    /// The bodies pinned together there (at least two).
    pub bodies: Vec<usize>,
}

/// What drives the mechanism.
#[derive(Debug, Clone, PartialEq)]
pub enum Driver {
    /// The angle of a body (its rotation from the design pose, rad).
    BodyAngle {
        /// The body.
        body: usize,
    },
    /// The z coordinate of a hardpoint, mm.
    PointZ {
        /// The hardpoint.
        point: usize,
    },
}

/// Why a linkage description is not a usable single-degree-of-freedom
/// mechanism.
#[derive(Debug, Clone, PartialEq)]
pub enum LinkageError {
    /// A body names a point that does not exist.
    UnknownPoint {
        /// Body.
        body: String,
        /// The name.
        point: String,
    },
    /// A body carries fewer than two points or repeats one.
    BadBody {
        /// Body.
        body: String,
        /// What is wrong.
        why: String,
    },
    /// A hardpoint belongs to no body.
    LoosePoint {
        /// The point.
        point: String,
    },
    /// The mobility is not one.
    Mobility {
        /// Degrees of freedom found (Gruebler).
        dof: i64,
    },
}

impl std::fmt::Display for LinkageError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LinkageError::UnknownPoint { body, point } => {
                write!(
                    f,
                    "body `{body}` names point `{point}`, which is not a hardpoint"
                )
            }
            LinkageError::BadBody { body, why } => write!(f, "body `{body}` {why}"),
            LinkageError::LoosePoint { point } => {
                write!(f, "hardpoint `{point}` belongs to no body")
            }
            LinkageError::Mobility { dof } => write!(
                f,
                "the bodies and joints give {dof} degrees of freedom (Gruebler: 3 per moving body, \
                 -2 per pin)"
            ),
        }
    }
}

/// A body as described: name, point names, mass centre (None: the
/// midpoint of its two farthest points).
#[derive(Debug, Clone, PartialEq)]
pub struct BodySpec {
    /// Name.
    pub name: String,
    /// Point names; the first is the reference.
    pub points: Vec<String>,
    /// Mass centre, mm.
    pub centre: Option<[f64; 2]>,
}

/// A planar single-degree-of-freedom linkage.
#[derive(Debug, Clone, PartialEq)]
pub struct Linkage {
    /// Hardpoints.
    pub points: Vec<Hardpoint>,
    /// Bodies; `ground` is the vehicle body.
    pub bodies: Vec<Body>,
    /// Index of the fixed body.
    pub ground: usize,
    /// Revolute joints.
    pub joints: Vec<Joint>,
    /// For each moving body, its column block in the state vector.
    pub slot: Vec<Option<usize>>,
}

impl Linkage {
    /// Build and check a linkage; `ground` names the fixed body.
    pub fn new(
        points: Vec<Hardpoint>,
        bodies: &[BodySpec],
        ground: &str,
    ) -> Result<Linkage, LinkageError> {
        let index: BTreeMap<&str, usize> = points
            .iter()
            .enumerate()
            .map(|(i, p)| (p.name.as_str(), i))
            .collect();
        let mut built = Vec::new();
        for BodySpec {
            name,
            points: names,
            centre,
        } in bodies
        {
            let mut ids = Vec::new();
            for n in names {
                let Some(&i) = index.get(n.as_str()) else {
                    return Err(LinkageError::UnknownPoint {
                        body: name.clone(),
                        point: n.clone(),
                    });
                };
                if ids.contains(&i) {
                    return Err(LinkageError::BadBody {
                        body: name.clone(),
                        why: format!("names `{n}` twice"),
                    });
                }
                ids.push(i);
            }
            if ids.len() < 2 && name != ground {
                return Err(LinkageError::BadBody {
                    body: name.clone(),
                    why: "carries fewer than two points".into(),
                });
            }
            let centre = centre.unwrap_or_else(|| farthest_midpoint(&points, &ids));
            built.push(Body {
                name: name.clone(),
                points: ids,
                centre,
            });
        }
        let ground = built.iter().position(|b| b.name == ground).unwrap_or(0);
        let mut joints = Vec::new();
        for (i, p) in points.iter().enumerate() {
            let owners: Vec<usize> = (0..built.len())
                .filter(|&b| built[b].points.contains(&i))
                .collect();
            match owners.len() {
                0 => {
                    return Err(LinkageError::LoosePoint {
                        point: p.name.clone(),
                    })
                }
                1 => {}
                _ => joints.push(Joint {
                    point: i,
                    bodies: owners,
                }),
            }
        }
        let mut slot = vec![None; built.len()];
        let mut next = 0;
        for (b, s) in slot.iter_mut().enumerate() {
            if b != ground {
                *s = Some(next);
                next += 1;
            }
        }
        let pins: usize = joints.iter().map(|j| j.bodies.len() - 1).sum();
        let dof = 3 * next as i64 - 2 * pins as i64;
        if dof != 1 {
            return Err(LinkageError::Mobility { dof });
        }
        Ok(Linkage {
            points,
            bodies: built,
            ground,
            joints,
            slot,
        })
    }

    /// Index of a named point.
    pub fn point(&self, name: &str) -> Option<usize> {
        self.points.iter().position(|p| p.name == name)
    }

    /// Index of a named body.
    pub fn body(&self, name: &str) -> Option<usize> {
        self.bodies.iter().position(|b| b.name == name)
    }

    /// The first body carrying a point.
    pub fn owner(&self, point: usize) -> usize {
        self.bodies
            .iter()
            .position(|b| b.points.contains(&point))
            .unwrap_or(self.ground)
    }

    /// Number of unknowns (3 per moving body).
    pub fn unknowns(&self) -> usize {
        3 * (self.bodies.len() - 1)
    }

    /// The design-pose vector from a body's reference point to `at`.
    pub fn local(&self, body: usize, at: [f64; 2]) -> [f64; 2] {
        let r = self.points[self.bodies[body].points[0]].at;
        [at[0] - r[0], at[1] - r[1]]
    }
}

/// Midpoint of the two farthest-apart points of a set.
fn farthest_midpoint(points: &[Hardpoint], ids: &[usize]) -> [f64; 2] {
    let mut best = (f64::NEG_INFINITY, [0.0, 0.0]);
    for (k, &a) in ids.iter().enumerate() {
        for &b in &ids[k..] {
            let (p, q) = (points[a].at, points[b].at);
            let d = (p[0] - q[0]).hypot(p[1] - q[1]);
            if d > best.0 {
                best = (d, [0.5 * (p[0] + q[0]), 0.5 * (p[1] + q[1])]);
            }
        }
    }
    best.1
}
