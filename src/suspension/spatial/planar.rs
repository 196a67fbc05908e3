//! A front-view [`Suspension`] as a spatial model: every pivot axis
//! parallel to x. The planar frame (y lateral, z up, the thesis' left
//! quarter at y < 0) maps to ISO 8855 as (y, z) -> (x0, -y, z), so the
//! quarter lies at y > 0. The pins of a spanning tree of the bodies become
//! revolute joints (axis from the pin to an added point 100 mm ahead); every
//! other pin closes a loop and becomes a point-on-line joint along x, which
//! leaves the same single degree of freedom without redundant equations
//! (5 per tree pin and 2 per loop pin: 6 per body less their sum is the
//! planar mobility 3 per body less 2 per pin).

use super::figures::Roles;
use super::model::{Body, Joint, Model, ModelError, Point};
use crate::suspension::Suspension;

/// Length of the added revolute axes, mm.
const AXIS_LENGTH: f64 = 100.0;

/// The spatial model of a planar suspension at longitudinal position `x0`
/// (mm), with its roles: the spin axis is the normal to the wheel plane
/// (the plane through the wheel centre, the contact point and x) through
/// the wheel centre, its inner point 100 mm inboard.
pub fn from_planar(s: &Suspension, x0: f64) -> Result<(Model, Roles), ModelError> {
    let l = &s.linkage;
    let iso = |p: [f64; 2]| [x0, -p[0], p[1]];
    let mut points: Vec<Point> = l
        .points
        .iter()
        .map(|p| Point {
            name: p.name.clone(),
            at: iso(p.at),
        })
        .collect();
    let mut bodies: Vec<Body> = l
        .bodies
        .iter()
        .map(|b| Body {
            name: b.name.clone(),
            points: b.points.clone(),
        })
        .collect();
    let mut component: Vec<usize> = (0..bodies.len()).collect();
    let mut joints = Vec::new();
    for pin in &l.joints {
        let a = pin.bodies[0];
        for &b in &pin.bodies[1..] {
            let (ca, cb) = (component[a], component[b]);
            if ca != cb {
                for c in component.iter_mut() {
                    if *c == cb {
                        *c = ca;
                    }
                }
                let at = points[pin.point].at;
                let name = format!("{}'{}", points[pin.point].name, joints.len());
                points.push(Point {
                    name,
                    at: [at[0] + AXIS_LENGTH, at[1], at[2]],
                });
                let ahead = points.len() - 1;
                bodies[a].points.push(ahead);
                bodies[b].points.push(ahead);
                joints.push(Joint::Revolute {
                    bodies: [a, b],
                    axis: [pin.point, ahead],
                });
            } else {
                joints.push(Joint::PointOnLine {
                    bodies: [a, b],
                    point: pin.point,
                    direction: [1.0, 0.0, 0.0],
                });
            }
        }
    }
    let (m, n) = (s.roles.wheel_centre, s.roles.contact);
    let (pm, pn) = (points[m].at, points[n].at);
    let (dy, dz) = (pm[1] - pn[1], pm[2] - pn[2]);
    let length = dy.hypot(dz);
    let outward = if pm[1] >= 0.0 { 1.0 } else { -1.0 };
    let normal = if dz * outward >= 0.0 {
        [dz / length, -dy / length]
    } else {
        [-dz / length, dy / length]
    };
    points.push(Point {
        name: "spin-axis-inner".into(),
        at: [
            x0,
            pm[1] - AXIS_LENGTH * normal[0],
            pm[2] - AXIS_LENGTH * normal[1],
        ],
    });
    let spin_inner = points.len() - 1;
    bodies[s.roles.knuckle].points.push(spin_inner);
    let model = Model::new(points, bodies, l.ground, joints)?;
    let roles = Roles {
        wheel_centre: m,
        spin_inner,
        contact: n,
        kingpin: s.roles.kingpin,
        spring: s.roles.spring,
    };
    Ok((model, roles))
}
