//! B-rep solids (truck): plane contours extruded to a thickness. Holes are
//! inner wires of the base face (no boolean operations).

use crate::geometry::arcfit::{point_on_segment, BulgePolyline};
use truck_modeling::{builder, Edge, Point3, Solid, Vector3, Vertex, Wire};

/// A wire from a closed bulge polyline in the plane z = 0: one line or
/// circle-arc edge per segment (arcs stay exact).
fn wire(contour: &BulgePolyline) -> Wire {
    let n = contour.points.len();
    let vertices: Vec<Vertex> = contour
        .points
        .iter()
        .map(|p| builder::vertex(Point3::new(p[0], p[1], 0.0)))
        .collect();
    let edges: Vec<Edge> = (0..n)
        .map(|i| {
            let (a, b) = (&vertices[i], &vertices[(i + 1) % n]);
            let bulge = contour.bulges[i];
            if bulge.abs() < 1e-12 {
                builder::line(a, b)
            } else {
                let mid =
                    point_on_segment(contour.points[i], contour.points[(i + 1) % n], bulge, 0.5);
                builder::circle_arc(a, b, Point3::new(mid[0], mid[1], 0.0))
            }
        })
        .collect();
    edges.into()
}

/// The solid of revolution of a closed polygon of (r, z) points about the
/// z axis (exact: planes, cones and cylinders).
pub fn revolve(profile: &[[f64; 2]]) -> Result<Solid, String> {
    let vertices: Vec<Vertex> = profile
        .iter()
        .map(|p| builder::vertex(Point3::new(p[0], 0.0, p[1])))
        .collect();
    let n = vertices.len();
    let edges: Vec<Edge> = (0..n)
        .map(|i| builder::line(&vertices[i], &vertices[(i + 1) % n]))
        .collect();
    let wire: Wire = edges.into();
    let face = builder::try_attach_plane(&[wire])
        .map_err(|e| format!("cannot make the profile face: {e:?}"))?;
    Ok(builder::rsweep(
        &face,
        Point3::new(0.0, 0.0, 0.0),
        Vector3::new(0.0, 0.0, 1.0),
        truck_modeling::Rad(7.0),
    ))
}

/// Extrude `outline` (counter-clockwise) with `holes` (clockwise) along +z
/// by `thickness`.
pub fn extrude(
    outline: &BulgePolyline,
    holes: &[&BulgePolyline],
    thickness: f64,
) -> Result<Solid, String> {
    let mut wires = vec![wire(outline)];
    wires.extend(holes.iter().map(|h| wire(h)));
    let face = builder::try_attach_plane(&wires)
        .map_err(|e| format!("cannot make the base face: {e:?}"))?;
    Ok(builder::tsweep(&face, Vector3::new(0.0, 0.0, thickness)))
}
