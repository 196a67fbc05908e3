//! DXF R2000 (and R12) writing and reading of contours (millimetres).
//!
//! Closed contours are written as LINE and ARC entities (a full circle as
//! one CIRCLE), which every importer reads with the exact shape, bulged
//! polylines being ignored by some (OpenSCAD); open curves stay
//! LWPOLYLINEs (R12: POLYLINEs). The reader chains LINE and ARC entities of
//! a layer back into contours by shared end points and still reads bulged
//! polylines. The header carries limits and extents around the drawing and
//! a 2.5 mm text size. The `dxf` crate stamps the current time and random
//! GUIDs into the header; both are fixed here so the files are
//! byte-identical for the same design.

use crate::error::{Error, Result};
use crate::export::dxf_text::EntityText;
use crate::geometry::arcfit::{arc_centre, BulgePolyline};
use chrono::TimeZone;
use dxf::entities::{EntityType, Vertex};
use dxf::enums::{AcadVersion, DrawingUnits, Units};
use dxf::tables::{Layer, LineType, Style};
use dxf::{Drawing, Point};

/// A DXF drawing being assembled: the `dxf` crate's drawing holds the
/// header and the tables, the entities are formatted as text as they are
/// added ([`EntityText`]) with the handles the crate would give them.
pub struct DxfDocument {
    drawing: Drawing,
    r12: bool,
    /// Lower-left and upper-right corners of everything drawn so far.
    extent: Option<([f64; 2], [f64; 2])>,
    entities: EntityText,
}

/// A segment whose arc lies closer than this to its chord (mm) is written
/// as a LINE: an ARC that flat has its centre so far away that its end
/// points, recomputed from angles written to 12 decimals of a degree, would
/// move by more than the deviation dropped.
const FLAT_SAGITTA: f64 = 1e-8;

/// End points of LINE and ARC entities closer than this (mm) are one
/// vertex when contours are chained on reading.
pub const CHAIN_TOLERANCE: f64 = 1e-6;

/// Default text height written to $TEXTSIZE, mm.
const TEXT_SIZE: f64 = 2.5;

/// A polyline read back from a DXF file.
#[derive(Debug, Clone, PartialEq)]
pub struct ReadPolyline {
    /// Layer name.
    pub layer: String,
    /// Whether it is closed.
    pub closed: bool,
    /// Its vertices and bulges.
    pub polyline: BulgePolyline,
}

impl Default for DxfDocument {
    fn default() -> Self {
        Self::new()
    }
}

/// The groups that open the ENTITIES section in the crate's output.
const ENTITIES_HEAD: &[u8] = b"  0\r\nSECTION\r\n  2\r\nENTITIES\r\n";

impl DxfDocument {
    /// An empty R2000 drawing in millimetres with a fixed header.
    pub fn new() -> Self {
        let mut drawing = Drawing::new();
        let h = &mut drawing.header;
        h.version = AcadVersion::R2000;
        h.default_drawing_units = Units::Millimeters;
        h.drawing_units = DrawingUnits::Metric;
        let fixed = chrono::Local
            .with_ymd_and_hms(2000, 1, 1, 0, 0, 0)
            .single()
            .unwrap_or_else(|| chrono::Local.timestamp_opt(946_684_800, 0).unwrap());
        let fixed_utc = chrono::Utc.with_ymd_and_hms(2000, 1, 1, 0, 0, 0).unwrap();
        h.creation_date = fixed;
        h.update_date = fixed;
        h.creation_date_universal = fixed_utc;
        h.update_date_universal = fixed_utc;
        h.time_in_drawing = std::time::Duration::ZERO;
        h.user_elapsed_timer = std::time::Duration::ZERO;
        h.fingerprint_guid = uuid::Uuid::nil();
        h.version_guid = uuid::Uuid::nil();
        h.default_text_height = TEXT_SIZE;
        DxfDocument {
            drawing,
            r12: false,
            extent: None,
            entities: EntityText::new(false, true),
        }
    }

    /// An R12 drawing for old CAM: contours as LINE, ARC and CIRCLE, open
    /// curves as POLYLINE/VERTEX entities with bulges (R12 has no
    /// LWPOLYLINE and no $INSUNITS).
    pub fn r12() -> Self {
        let mut doc = Self::new();
        doc.drawing.header.version = AcadVersion::R12;
        doc.r12 = true;
        doc.entities = EntityText::new(true, doc.drawing.header.handles_enabled);
        doc
    }

    /// Make sure a layer exists.
    pub fn layer(&mut self, name: &str) {
        if !self.drawing.layers().any(|l| l.name == name) {
            self.drawing.add_layer(Layer {
                name: name.to_string(),
                ..Default::default()
            });
        }
    }

    /// The next handle, as the crate's drawing hands them out.
    fn next_handle(&mut self) -> u64 {
        let handle = self.drawing.header.next_available_handle;
        self.drawing.header.next_available_handle = handle.next_handle_value();
        handle.0
    }

    /// A handle for a new entity on `layer`, then the table entries the
    /// crate adds with an entity ([`Self::ensure_tables`]).
    fn entity_handle(&mut self, layer: &str, is_text: bool) -> u64 {
        let handle = self.next_handle();
        self.ensure_tables(layer, is_text);
        handle
    }

    /// The table entries the crate adds with an entity where they are
    /// missing, in its order: the entity's layer, the BYLAYER line type
    /// and, for a TEXT, the STANDARD style.
    fn ensure_tables(&mut self, layer: &str, is_text: bool) {
        self.layer(layer);
        if !self.drawing.line_types().any(|t| t.name == "BYLAYER") {
            self.drawing.add_line_type(LineType {
                name: "BYLAYER".to_string(),
                ..Default::default()
            });
        }
        if is_text && !self.drawing.styles().any(|s| s.name == "STANDARD") {
            self.drawing.add_style(Style {
                name: "STANDARD".to_string(),
                ..Default::default()
            });
        }
    }

    /// Widen the drawing's extent to hold `p`.
    fn cover(&mut self, p: [f64; 2]) {
        let (lo, hi) = self.extent.get_or_insert((p, p));
        for k in 0..2 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }

    /// Add a LINE on `layer`.
    fn line(&mut self, layer: &str, p: [f64; 2], q: [f64; 2]) {
        let handle = self.entity_handle(layer, false);
        self.entities.line(handle, layer, p, q);
    }

    /// Add a contour or curve with bulges on `layer`: a closed one as LINE
    /// and ARC entities (one CIRCLE when it is a full circle), an open one
    /// as a polyline.
    pub fn polyline(&mut self, layer: &str, poly: &BulgePolyline, closed: bool) {
        self.layer(layer);
        if closed {
            self.contour(layer, poly);
            return;
        }
        for p in &poly.points {
            self.cover(*p);
        }
        let n = poly.points.len();
        for i in 0..n.saturating_sub(1) {
            if let Some((c, r)) = arc_centre(poly.points[i], poly.points[i + 1], poly.bulges[i]) {
                let (start, end) =
                    arc_angles(poly.points[i], poly.points[i + 1], poly.bulges[i], c);
                self.cover_arc(c, r, start, end);
            }
        }
        if self.r12 {
            // The crate numbers the vertices as they are added, then the
            // POLYLINE and its SEQEND.
            let first_vertex = self.drawing.header.next_available_handle.0;
            for _ in 0..poly.points.len().min(poly.bulges.len()) {
                self.next_handle();
            }
            let handle = self.next_handle();
            let seqend = self.next_handle();
            self.ensure_tables(layer, false);
            self.entities
                .polyline((handle, first_vertex, seqend), layer, poly, closed);
            return;
        }
        let handle = self.entity_handle(layer, false);
        self.entities.lw_polyline(handle, layer, poly, closed);
    }

    /// A closed contour as LINE and ARC entities in its order (or a CIRCLE).
    fn contour(&mut self, layer: &str, poly: &BulgePolyline) {
        if let Some((c, r)) = full_circle(poly) {
            self.cover([c[0] - r, c[1] - r]);
            self.cover([c[0] + r, c[1] + r]);
            let handle = self.entity_handle(layer, false);
            self.entities.circle(handle, layer, c, r);
            return;
        }
        let n = poly.points.len();
        for i in 0..n {
            let (p, q, b) = (poly.points[i], poly.points[(i + 1) % n], poly.bulges[i]);
            self.cover(p);
            let sagitta = 0.5 * b.abs() * (q[0] - p[0]).hypot(q[1] - p[1]);
            match arc_centre(p, q, b).filter(|_| sagitta >= FLAT_SAGITTA) {
                Some((c, r)) => {
                    let (start, end) = arc_angles(p, q, b, c);
                    self.cover_arc(c, r, start, end);
                    let handle = self.entity_handle(layer, false);
                    self.entities.arc(handle, layer, c, r, start, end);
                }
                None => self.line(layer, p, q),
            }
        }
    }

    /// Widen the extent by the axis extremes a counter-clockwise arc
    /// (degrees) passes.
    fn cover_arc(&mut self, c: [f64; 2], r: f64, start: f64, end: f64) {
        let sweep = (end - start).rem_euclid(360.0);
        for quarter in 0..4 {
            let at = 90.0 * f64::from(quarter);
            if (at - start).rem_euclid(360.0) <= sweep {
                let t = at.to_radians();
                self.cover([c[0] + r * t.cos(), c[1] + r * t.sin()]);
            }
        }
    }

    /// A single-line text of height `height` at `at`.
    pub fn text(&mut self, layer: &str, at: [f64; 2], height: f64, value: &str) {
        self.layer(layer);
        let handle = self.entity_handle(layer, true);
        self.entities.text(handle, layer, at, height, value);
        // The text's box, at a generous character width.
        self.cover(at);
        let width = 0.9 * height * value.chars().count() as f64;
        self.cover([at[0] + width, at[1] + height]);
    }

    /// A centre mark: two crossing lines of half-length `size` at `at`.
    pub fn centre_mark(&mut self, layer: &str, at: [f64; 2], size: f64) {
        self.layer(layer);
        for (dx, dy) in [(size, 0.0), (0.0, size)] {
            self.line(layer, [at[0] - dx, at[1] - dy], [at[0] + dx, at[1] + dy]);
        }
        self.cover([at[0] - size, at[1] - size]);
        self.cover([at[0] + size, at[1] + size]);
    }

    /// The file's bytes; $EXTMIN/$EXTMAX hold the drawing's extent and
    /// $LIMMIN/$LIMMAX the same box with a 5 % margin. The crate writes the
    /// header and tables (of a drawing without entities), the entities'
    /// text goes into its ENTITIES section.
    pub fn to_bytes(&self) -> Result<Vec<u8>> {
        let mut drawing = self.drawing.clone();
        let (lo, hi) = self.extent.unwrap_or(([0.0; 2], [0.0; 2]));
        let margin = 0.05 * (hi[0] - lo[0]).max(hi[1] - lo[1]).max(1.0);
        let h = &mut drawing.header;
        h.minimum_drawing_extents = Point::new(lo[0], lo[1], 0.0);
        h.maximum_drawing_extents = Point::new(hi[0], hi[1], 0.0);
        h.minimum_drawing_limits = Point::new(lo[0] - margin, lo[1] - margin, 0.0);
        h.maximum_drawing_limits = Point::new(hi[0] + margin, hi[1] + margin, 0.0);
        let mut frame = Vec::new();
        drawing
            .save(&mut frame)
            .map_err(|e| Error::io("(dxf in memory)", e))?;
        let frame = with_table_handles(&frame);
        let at = frame
            .windows(ENTITIES_HEAD.len())
            .position(|w| w == ENTITIES_HEAD)
            .map(|i| i + ENTITIES_HEAD.len())
            .ok_or_else(|| Error::io("(dxf in memory)", "no ENTITIES section written"))?;
        let entities = self.entities.as_str().as_bytes();
        let mut out = Vec::with_capacity(frame.len() + entities.len());
        out.extend_from_slice(&frame[..at]);
        out.extend_from_slice(entities);
        out.extend_from_slice(&frame[at..]);
        Ok(out)
    }
}

/// Centre and radius when `poly` is a closed full circle of two equal
/// semicircular arcs.
fn full_circle(poly: &BulgePolyline) -> Option<([f64; 2], f64)> {
    match (poly.points.as_slice(), poly.bulges.as_slice()) {
        ([p, q], [a, b]) if (a.abs() - 1.0).abs() < 1e-12 && (a - b).abs() < 1e-12 => {
            let r = 0.5 * (q[0] - p[0]).hypot(q[1] - p[1]);
            (r > 0.0).then(|| ([0.5 * (p[0] + q[0]), 0.5 * (p[1] + q[1])], r))
        }
        _ => None,
    }
}

/// Start and end angles (degrees, counter-clockwise, in [0, 360)) of the
/// arc from `p` to `q` with bulge `b` about `c`: a clockwise arc is the
/// counter-clockwise one from `q` to `p`.
fn arc_angles(p: [f64; 2], q: [f64; 2], b: f64, c: [f64; 2]) -> (f64, f64) {
    let angle = |x: [f64; 2]| {
        (x[1] - c[1])
            .atan2(x[0] - c[0])
            .to_degrees()
            .rem_euclid(360.0)
    };
    if b > 0.0 {
        (angle(p), angle(q))
    } else {
        (angle(q), angle(p))
    }
}

/// The `dxf` crate writes symbol-table heads (`0 TABLE`) without the handle
/// and owner R2000 requires (real readers "fix" them). Give each head a new
/// handle (from $HANDSEED on) and owner 0, and advance $HANDSEED: the one
/// place this is mended.
fn with_table_handles(bytes: &[u8]) -> Vec<u8> {
    let text = String::from_utf8_lossy(bytes);
    let newline = if text.contains("\r\n") { "\r\n" } else { "\n" };
    let lines: Vec<&str> = text.split(newline).collect();
    let seed_at = lines
        .iter()
        .position(|l| l.trim() == "$HANDSEED")
        .map(|i| i + 2);
    let Some(seed) = seed_at
        .and_then(|i| lines.get(i))
        .and_then(|h| u64::from_str_radix(h.trim(), 16).ok())
    else {
        return bytes.to_vec();
    };
    let mut next = seed;
    let mut out: Vec<String> = Vec::with_capacity(lines.len() + 64);
    let mut i = 0;
    while i < lines.len() {
        out.push(lines[i].to_string());
        // Pairs are (code line, value line); a table head is 0/TABLE then 2/name.
        if i % 2 == 1
            && lines[i - 1].trim() == "0"
            && lines[i].trim() == "TABLE"
            && i + 2 < lines.len()
            && lines[i + 1].trim() == "2"
        {
            out.push(lines[i + 1].to_string());
            out.push(lines[i + 2].to_string());
            out.extend([
                "  5".to_string(),
                format!("{next:X}"),
                "330".to_string(),
                "0".to_string(),
            ]);
            next += 1;
            i += 3;
            continue;
        }
        i += 1;
    }
    if let Some(at) = seed_at {
        out[at] = format!("{next:X}");
    }
    out.join(newline).into_bytes()
}

#[cfg(test)]
mod tests {
    use super::*;
    use dxf::entities::{Arc, Circle, Entity, Line, LwPolyline, Polyline, Text};
    use dxf::LwPolylineVertex;

    /// What a drawing is made of, to build it both ways.
    enum Op<'a> {
        Closed(&'a str, BulgePolyline),
        Open(&'a str, BulgePolyline),
        Mark(&'a str, [f64; 2], f64),
        Text(&'a str, [f64; 2], f64, &'a str),
    }

    /// The file the `dxf` crate's own writer makes of the same drawing: its
    /// entities added through the crate (which numbers them and keeps the
    /// tables complete), the header as [`DxfDocument`] sets it, the
    /// extent given.
    fn by_the_crate(ops: &[Op], r12: bool, extent: ([f64; 2], [f64; 2])) -> Vec<u8> {
        let doc = if r12 {
            DxfDocument::r12()
        } else {
            DxfDocument::new()
        };
        let mut drawing = doc.drawing.clone();
        let layer_of = |drawing: &mut Drawing, layer: &str| {
            if !drawing.layers().any(|l| l.name == layer) {
                drawing.add_layer(Layer {
                    name: layer.to_string(),
                    ..Default::default()
                });
            }
        };
        let add = |drawing: &mut Drawing, layer: &str, specific: EntityType| {
            layer_of(drawing, layer);
            let mut entity = Entity::new(specific);
            entity.common.layer = layer.to_string();
            drawing.add_entity(entity);
        };
        let point = |p: [f64; 2]| Point::new(p[0], p[1], 0.0);
        for op in ops {
            match op {
                Op::Closed(layer, poly) => {
                    if let Some((c, r)) = full_circle(poly) {
                        add(
                            &mut drawing,
                            layer,
                            EntityType::Circle(Circle::new(point(c), r)),
                        );
                        continue;
                    }
                    let n = poly.points.len();
                    for i in 0..n {
                        let (p, q, b) = (poly.points[i], poly.points[(i + 1) % n], poly.bulges[i]);
                        let sagitta = 0.5 * b.abs() * (q[0] - p[0]).hypot(q[1] - p[1]);
                        let specific = match arc_centre(p, q, b).filter(|_| sagitta >= FLAT_SAGITTA)
                        {
                            Some((c, r)) => {
                                let (start, end) = arc_angles(p, q, b, c);
                                EntityType::Arc(Arc::new(point(c), r, start, end))
                            }
                            None => EntityType::Line(Line::new(point(p), point(q))),
                        };
                        add(&mut drawing, layer, specific);
                    }
                }
                Op::Open(layer, poly) if r12 => {
                    // DxfDocument::polyline makes the layer before the vertices
                    // take their handles.
                    layer_of(&mut drawing, layer);
                    let mut pl = Polyline::default();
                    for (p, b) in poly.points.iter().zip(&poly.bulges) {
                        let vertex = Vertex {
                            location: point(*p),
                            bulge: *b,
                            ..Default::default()
                        };
                        pl.add_vertex(&mut drawing, vertex);
                    }
                    add(&mut drawing, layer, EntityType::Polyline(pl));
                }
                Op::Open(layer, poly) => {
                    let mut lw = LwPolyline::default();
                    for (p, b) in poly.points.iter().zip(&poly.bulges) {
                        lw.vertices.push(LwPolylineVertex {
                            x: p[0],
                            y: p[1],
                            bulge: *b,
                            ..Default::default()
                        });
                    }
                    add(&mut drawing, layer, EntityType::LwPolyline(lw));
                }
                Op::Mark(layer, at, size) => {
                    for (dx, dy) in [(*size, 0.0), (0.0, *size)] {
                        let line = Line::new(
                            point([at[0] - dx, at[1] - dy]),
                            point([at[0] + dx, at[1] + dy]),
                        );
                        add(&mut drawing, layer, EntityType::Line(line));
                    }
                }
                Op::Text(layer, at, height, value) => {
                    let text = Text {
                        location: point(*at),
                        text_height: *height,
                        value: value.to_string(),
                        ..Default::default()
                    };
                    add(&mut drawing, layer, EntityType::Text(text));
                }
            }
        }
        let (lo, hi) = extent;
        let margin = 0.05 * (hi[0] - lo[0]).max(hi[1] - lo[1]).max(1.0);
        let h = &mut drawing.header;
        h.minimum_drawing_extents = point(lo);
        h.maximum_drawing_extents = point(hi);
        h.minimum_drawing_limits = point([lo[0] - margin, lo[1] - margin]);
        h.maximum_drawing_limits = point([hi[0] + margin, hi[1] + margin]);
        let mut out = Vec::new();
        drawing.save(&mut out).unwrap();
        with_table_handles(&out)
    }

    #[test]
    fn the_entities_text_is_byte_for_byte_what_the_crate_writes() {
        let wavy = BulgePolyline {
            points: (0..40)
                .map(|k| {
                    let t = f64::from(k) * 0.157;
                    [1e3 * t.cos() / 7.0, -t.sin() * 1e-3]
                })
                .collect(),
            bulges: (0..40).map(|k| 0.01 * f64::from(k % 5) - 0.02).collect(),
        };
        let ops = [
            Op::Text("NOTES", [-3.0, 7.5], 2.5, "Zahnrad ø 20 ^ tab\there 1/3"),
            Op::Closed("OUTLINE", keyhole()),
            Op::Closed("BORE", BulgePolyline::circle([5.0, 3.0], 1.0 / 3.0)),
            Op::Open("PITCH", wavy.clone()),
            Op::Closed("OUTLINE", wavy),
            Op::Mark("CENTER", [5.0, 3.0], 0.5),
            Op::Mark("0", [1e-13, -123456.789], 2.0),
            Op::Text("NOTES", [0.0, 0.0], 1.0, ""),
        ];
        for r12 in [false, true] {
            let mut doc = if r12 {
                DxfDocument::r12()
            } else {
                DxfDocument::new()
            };
            for op in &ops {
                match op {
                    Op::Closed(layer, poly) => doc.polyline(layer, poly, true),
                    Op::Open(layer, poly) => doc.polyline(layer, poly, false),
                    Op::Mark(layer, at, size) => doc.centre_mark(layer, *at, *size),
                    Op::Text(layer, at, height, value) => doc.text(layer, *at, *height, value),
                }
            }
            let ours = String::from_utf8(doc.to_bytes().unwrap()).unwrap();
            let theirs = String::from_utf8(by_the_crate(&ops, r12, doc.extent.unwrap())).unwrap();
            let first = ours.lines().zip(theirs.lines()).position(|(a, b)| a != b);
            let around = |t: &str| {
                t.lines()
                    .skip(first.unwrap_or(0).saturating_sub(6))
                    .take(12)
                    .collect::<Vec<_>>()
                    .join("|")
            };
            assert_eq!(
                first,
                None,
                "r12 {r12}: {} vs {}",
                around(&ours),
                around(&theirs)
            );
            assert_eq!(ours, theirs, "r12 {r12}");
        }
    }

    #[test]
    fn every_table_head_gets_a_fresh_handle_and_the_seed_moves_on() {
        let mut doc = DxfDocument::new();
        doc.centre_mark("CENTER", [0.0, 0.0], 1.0);
        let text = String::from_utf8(doc.to_bytes().unwrap()).unwrap();
        let lines: Vec<&str> = text.lines().map(str::trim).collect();
        let mut handles = Vec::new();
        for i in (0..lines.len() - 1).step_by(2) {
            let is_seed = i >= 2 && lines[i - 1] == "$HANDSEED";
            if (lines[i] == "5" || lines[i] == "105") && !is_seed {
                handles.push(u64::from_str_radix(lines[i + 1], 16).unwrap());
            }
            if lines[i] == "0" && lines[i + 1] == "TABLE" {
                assert_eq!(
                    (lines[i + 4], lines[i + 6]),
                    ("5", "330"),
                    "table head at line {i}"
                );
            }
        }
        let seed = lines.iter().position(|l| *l == "$HANDSEED").unwrap();
        let seed = u64::from_str_radix(lines[seed + 2], 16).unwrap();
        assert!(handles.iter().all(|h| *h < seed), "{handles:?} vs {seed}");
        let mut unique = handles.clone();
        unique.sort();
        unique.dedup();
        assert_eq!(unique.len(), handles.len(), "duplicate handles");
        // Still readable by the dxf crate.
        assert_eq!(read(text.as_bytes(), "t").unwrap().lines, 2);
    }

    /// A contour of lines, a counter-clockwise and a clockwise arc.
    fn keyhole() -> BulgePolyline {
        BulgePolyline {
            points: vec![[0.0, 0.0], [10.0, 0.0], [10.0, 6.0], [4.0, 6.0], [0.0, 6.0]],
            bulges: vec![0.0, 0.4, -0.3, 0.0, 0.0],
        }
    }

    fn assert_same(a: &BulgePolyline, b: &BulgePolyline) {
        assert_eq!(a.points.len(), b.points.len(), "{a:?} vs {b:?}");
        for (p, q) in a.points.iter().zip(&b.points) {
            assert!((p[0] - q[0]).hypot(p[1] - q[1]) < 1e-9, "{p:?} vs {q:?}");
        }
        for (p, q) in a.bulges.iter().zip(&b.bulges) {
            assert!((p - q).abs() < 1e-9, "{a:?} vs {b:?}");
        }
    }

    #[test]
    fn contours_are_lines_arcs_and_circles_and_read_back_exactly() {
        for r12 in [false, true] {
            let mut doc = if r12 {
                DxfDocument::r12()
            } else {
                DxfDocument::new()
            };
            doc.polyline("OUTLINE", &keyhole(), true);
            doc.polyline(
                "BORE",
                &BulgePolyline::circle([5.0, 3.0], 1.0).reversed(),
                true,
            );
            let pitch = BulgePolyline {
                points: vec![[0.0, -1.0], [10.0, -1.0]],
                bulges: vec![0.2, 0.0],
            };
            doc.polyline("PITCH", &pitch, false);
            doc.centre_mark("CENTER", [5.0, 3.0], 0.5);
            let bytes = doc.to_bytes().unwrap();
            let text = String::from_utf8(bytes.clone()).unwrap();
            let lines: Vec<&str> = text.lines().map(str::trim).collect();
            let count = |kind: &str| lines.windows(2).filter(|w| w == &["0", kind]).count();
            assert_eq!((count("ARC"), count("CIRCLE")), (2, 1), "r12 {r12}");
            assert_eq!(count("LINE"), 3 + 2, "r12 {r12}");
            let polyline_kind = if r12 { "POLYLINE" } else { "LWPOLYLINE" };
            assert_eq!(count(polyline_kind), 1, "only the open curve is a polyline");
            let read = read(&bytes, "t").unwrap();
            assert_eq!((read.r12, read.lines), (r12, 2));
            let layers: Vec<(&str, bool)> = read
                .polylines
                .iter()
                .map(|p| (p.layer.as_str(), p.closed))
                .collect();
            assert_eq!(
                layers,
                [("OUTLINE", true), ("BORE", true), ("PITCH", false)]
            );
            assert_same(&read.polylines[0].polyline, &keyhole());
            assert_same(
                &read.polylines[1].polyline,
                &BulgePolyline::circle([5.0, 3.0], 1.0),
            );
            assert_same(&read.polylines[2].polyline, &pitch);
            // The outline's arc bulges past x = 10 (bulge 0.4 on a 6 mm chord)
            // and the pitch curve below y = -1.
            let (lo, hi) = read.extents;
            let bulge_out = 0.4 * 6.0 / 2.0;
            assert!(
                (hi[0] - (10.0 + bulge_out)).abs() < 1e-9,
                "{:?}",
                read.extents
            );
            assert!(
                (lo[1] - (-1.0 - 0.2 * 10.0 / 2.0)).abs() < 1e-9,
                "{:?}",
                read.extents
            );
            assert!(read.limits.0[0] < lo[0] && read.limits.1[1] > hi[1]);
            assert_eq!(read.text_size, 2.5);
        }
    }

    #[test]
    fn shuffled_lines_and_arcs_and_old_bulged_polylines_are_read() {
        // LINE and ARC entities in any order and direction chain into one
        // closed contour of the same area.
        let poly = keyhole();
        let n = poly.points.len();
        let mut drawing = Drawing::new();
        drawing.header.version = AcadVersion::R2000;
        for i in [3, 0, 4, 2, 1] {
            let (p, q, b) = (poly.points[i], poly.points[(i + 1) % n], poly.bulges[i]);
            let specific = match arc_centre(p, q, b) {
                Some((c, r)) => {
                    let (s, e) = arc_angles(p, q, b, c);
                    EntityType::Arc(Arc::new(Point::new(c[0], c[1], 0.0), r, s, e))
                }
                None if i == 4 => EntityType::Line(Line::new(
                    Point::new(q[0], q[1], 0.0),
                    Point::new(p[0], p[1], 0.0),
                )),
                None => EntityType::Line(Line::new(
                    Point::new(p[0], p[1], 0.0),
                    Point::new(q[0], q[1], 0.0),
                )),
            };
            drawing.add_entity(Entity::new(specific));
        }
        let mut lw = LwPolyline::default();
        lw.set_is_closed(true);
        for (p, b) in poly.points.iter().zip(&poly.bulges) {
            lw.vertices.push(LwPolylineVertex {
                x: p[0] + 20.0,
                y: p[1],
                bulge: *b,
                ..Default::default()
            });
        }
        drawing.add_entity(Entity::new(EntityType::LwPolyline(lw)));
        let mut bytes = Vec::new();
        drawing.save(&mut bytes).unwrap();
        let read = read(&bytes, "t").unwrap();
        assert_eq!(read.polylines.len(), 2, "{:?}", read.polylines);
        assert!(read.polylines.iter().all(|p| p.closed));
        for p in &read.polylines {
            let area = p.polyline.signed_area().abs();
            assert!((area - poly.signed_area()).abs() < 1e-9, "{area}");
        }
        assert_eq!(read.lines, 0);
    }
}

/// What a DXF file holds, as far as our checks need: contours chained
/// from LINE and ARC entities, CIRCLEs, LWPOLYLINEs and R12 POLYLINEs
/// alike.
#[derive(Debug, Clone, PartialEq)]
pub struct DxfContents {
    /// Whether the header says R2000.
    pub r2000: bool,
    /// Whether the header says R12.
    pub r12: bool,
    /// Whether $INSUNITS is millimetres.
    pub millimetres: bool,
    /// $EXTMIN and $EXTMAX (x, y), mm.
    pub extents: ([f64; 2], [f64; 2]),
    /// $LIMMIN and $LIMMAX (x, y), mm.
    pub limits: ([f64; 2], [f64; 2]),
    /// $TEXTSIZE, mm.
    pub text_size: f64,
    /// Every contour and curve, in the order of its first entity: closed
    /// chains of LINE and ARC entities, CIRCLEs (two counter-clockwise
    /// semicircles), polylines, and open chains that hold an ARC.
    pub polylines: Vec<ReadPolyline>,
    /// Number of LINE entities in no contour (marks such as centre crosses).
    pub lines: usize,
}

/// A LINE or ARC entity read back: from `a` to `b` with `bulge`.
#[derive(Debug, Clone, Copy)]
pub(super) struct Piece {
    a: [f64; 2],
    b: [f64; 2],
    bulge: f64,
    is_line: bool,
}

impl Piece {
    fn reversed(self) -> Piece {
        Piece {
            a: self.b,
            b: self.a,
            bulge: -self.bulge,
            ..self
        }
    }
}

fn near(p: [f64; 2], q: [f64; 2]) -> bool {
    (p[0] - q[0]).hypot(p[1] - q[1]) <= CHAIN_TOLERANCE
}

/// End points of the pieces of one layer by grid cell, to find the piece
/// that continues a chain without a scan.
struct EndIndex(std::collections::HashMap<(i64, i64), Vec<usize>>);

impl EndIndex {
    fn cell(p: [f64; 2]) -> (i64, i64) {
        let size = 1e3 * CHAIN_TOLERANCE;
        ((p[0] / size).floor() as i64, (p[1] / size).floor() as i64)
    }

    fn new(pieces: &[Piece]) -> Self {
        let mut map: std::collections::HashMap<(i64, i64), Vec<usize>> = Default::default();
        for (i, piece) in pieces.iter().enumerate() {
            for p in [piece.a, piece.b] {
                map.entry(Self::cell(p)).or_default().push(i);
            }
        }
        EndIndex(map)
    }

    /// The first unused piece (lowest index) with an end at `p`.
    fn unused_at(&self, p: [f64; 2], pieces: &[Piece], used: &[bool]) -> Option<usize> {
        let (cx, cy) = Self::cell(p);
        let mut best: Option<usize> = None;
        for dx in -1..=1 {
            for dy in -1..=1 {
                for &i in self.0.get(&(cx + dx, cy + dy)).into_iter().flatten() {
                    if !used[i] && (near(pieces[i].a, p) || near(pieces[i].b, p)) {
                        best = Some(best.map_or(i, |b| b.min(i)));
                    }
                }
            }
        }
        best
    }
}

/// Chain the pieces of one layer (in file order) into contours: each chain
/// starts at the first unused piece, turned so that the piece after it in
/// the file continues from its end when that one touches it, and follows
/// shared end points (the next piece in the file first). Returns each
/// chain's first piece index, whether it closed, and its pieces in order.
fn chain(pieces: &[Piece]) -> Vec<(usize, bool, Vec<Piece>)> {
    let index = EndIndex::new(pieces);
    let mut used = vec![false; pieces.len()];
    let mut chains = Vec::new();
    for first in 0..pieces.len() {
        if used[first] {
            continue;
        }
        used[first] = true;
        let mut head = pieces[first];
        if let Some(next) = pieces.get(first + 1).filter(|_| !used[first + 1]) {
            let touches = |p: [f64; 2]| near(next.a, p) || near(next.b, p);
            if touches(head.a) && !touches(head.b) {
                head = head.reversed();
            }
        }
        let mut run = vec![head];
        let mut last = first;
        let closed = loop {
            let end = run[run.len() - 1].b;
            if run.len() > 1 && near(end, run[0].a) {
                break true;
            }
            let follows = |i: usize| !used[i] && (near(pieces[i].a, end) || near(pieces[i].b, end));
            let next = if last + 1 < pieces.len() && follows(last + 1) {
                Some(last + 1)
            } else {
                index.unused_at(end, pieces, &used)
            };
            let Some(k) = next else { break false };
            used[k] = true;
            last = k;
            let piece = pieces[k];
            run.push(if near(piece.a, end) {
                piece
            } else {
                piece.reversed()
            });
        };
        chains.push((first, closed, run));
    }
    chains
}

/// The bulge polyline of a chain: each vertex from the LINE that ends
/// there when one does (exact), else the mean of the two arc ends.
fn chained_polyline(run: &[Piece], closed: bool) -> BulgePolyline {
    let n = run.len();
    let mut points: Vec<[f64; 2]> = (0..n)
        .map(|i| {
            let here = run[i];
            let before = (i > 0 || closed).then(|| run[(i + n - 1) % n]);
            match before {
                _ if here.is_line => here.a,
                Some(b) if b.is_line => b.b,
                Some(b) => [0.5 * (b.b[0] + here.a[0]), 0.5 * (b.b[1] + here.a[1])],
                None => here.a,
            }
        })
        .collect();
    let mut bulges: Vec<f64> = run.iter().map(|p| p.bulge).collect();
    if !closed {
        points.push(run[n - 1].b);
        bulges.push(0.0);
    }
    BulgePolyline { points, bulges }
}

/// The largest coordinate or radius magnitude read from a DXF file, mm.
pub const COORDINATE_LIMIT_MM: f64 = 1e6;

/// Refuse an entity with a coordinate, radius, bulge or angle that is not
/// finite or beyond [`COORDINATE_LIMIT_MM`], naming the file, the entity
/// and its layer.
fn check_numbers(name: &str, order: usize, layer: &str, entity: &EntityType) -> Result<()> {
    let (kind, values): (&str, Vec<f64>) = match entity {
        EntityType::LwPolyline(lw) => (
            "LWPOLYLINE",
            lw.vertices
                .iter()
                .flat_map(|v| [v.x, v.y, v.bulge])
                .collect(),
        ),
        EntityType::Polyline(pl) => (
            "POLYLINE",
            pl.vertices()
                .flat_map(|v| [v.location.x, v.location.y, v.bulge])
                .collect(),
        ),
        EntityType::Circle(c) => ("CIRCLE", vec![c.center.x, c.center.y, c.radius]),
        EntityType::Line(l) => ("LINE", vec![l.p1.x, l.p1.y, l.p2.x, l.p2.y]),
        EntityType::Arc(a) => (
            "ARC",
            vec![a.center.x, a.center.y, a.radius, a.start_angle, a.end_angle],
        ),
        _ => return Ok(()),
    };
    match values
        .iter()
        .find(|v| !v.is_finite() || v.abs() > COORDINATE_LIMIT_MM)
    {
        None => Ok(()),
        Some(bad) => Err(Error::input(
            name,
            (0, 0),
            &format!(
                "entity {} ({kind}) on layer {}",
                order + 1,
                crate::error::excerpt(layer)
            ),
            if bad.is_finite() {
                format!("{bad:e}")
            } else {
                bad.to_string()
            },
            format!("finite coordinates, radii and angles within ±{COORDINATE_LIMIT_MM:e} mm"),
        )),
    }
}

/// What one entity contributes: a whole contour, a LINE/ARC piece to be
/// chained with its layer's others, or nothing.
pub(super) enum EntityGeometry {
    Contour {
        closed: bool,
        polyline: BulgePolyline,
    },
    Piece(Piece),
    Nothing,
}

/// The geometry of one entity's data.
fn entity_geometry(specific: &EntityType) -> EntityGeometry {
    let contour = |closed, polyline| EntityGeometry::Contour { closed, polyline };
    match specific {
        EntityType::LwPolyline(lw) => contour(
            lw.is_closed(),
            BulgePolyline {
                points: lw.vertices.iter().map(|v| [v.x, v.y]).collect(),
                bulges: lw.vertices.iter().map(|v| v.bulge).collect(),
            },
        ),
        EntityType::Polyline(pl) => {
            let vertices: Vec<&Vertex> = pl.vertices().collect();
            contour(
                pl.is_closed(),
                BulgePolyline {
                    points: vertices
                        .iter()
                        .map(|v| [v.location.x, v.location.y])
                        .collect(),
                    bulges: vertices.iter().map(|v| v.bulge).collect(),
                },
            )
        }
        EntityType::Circle(c) => contour(
            true,
            BulgePolyline::circle([c.center.x, c.center.y], c.radius),
        ),
        EntityType::Line(l) => line_piece([l.p1.x, l.p1.y], [l.p2.x, l.p2.y]),
        EntityType::Arc(arc) => arc_geometry(
            [arc.center.x, arc.center.y],
            arc.radius,
            arc.start_angle,
            arc.end_angle,
        ),
        _ => EntityGeometry::Nothing,
    }
}

/// A LINE from `p` to `q` as a piece.
pub(super) fn line_piece(p: [f64; 2], q: [f64; 2]) -> EntityGeometry {
    EntityGeometry::Piece(Piece {
        a: p,
        b: q,
        bulge: 0.0,
        is_line: true,
    })
}

/// An ARC about `c` of radius `r` from `start` to `end` (degrees): a
/// piece, or a full circle when the two angles are one.
pub(super) fn arc_geometry(c: [f64; 2], r: f64, start: f64, end: f64) -> EntityGeometry {
    let sweep = (end - start).rem_euclid(360.0);
    let at = |deg: f64| {
        let t = deg.to_radians();
        [c[0] + r * t.cos(), c[1] + r * t.sin()]
    };
    if sweep == 0.0 {
        EntityGeometry::Contour {
            closed: true,
            polyline: BulgePolyline::circle(c, r),
        }
    } else {
        EntityGeometry::Piece(Piece {
            a: at(start),
            b: at(end),
            bulge: (sweep.to_radians() / 4.0).tan(),
            is_line: false,
        })
    }
}

/// Chain each layer's LINE/ARC pieces (with their entity order) into
/// contours, added to `found` at their first piece's order; returns the
/// number of pieces left as open runs of lines only (not a contour).
fn chain_layers(
    layers: Vec<(String, Vec<(usize, Piece)>)>,
    found: &mut Vec<(usize, ReadPolyline)>,
) -> usize {
    let mut lines = 0;
    for (layer, list) in layers {
        let pieces: Vec<Piece> = list.iter().map(|(_, p)| *p).collect();
        for (first, closed, run) in chain(&pieces) {
            if !closed && run.iter().all(|p| p.is_line) {
                lines += run.len();
                continue;
            }
            found.push((
                list[first].0,
                ReadPolyline {
                    layer: layer.clone(),
                    closed,
                    polyline: chained_polyline(&run, closed),
                },
            ));
        }
    }
    lines
}

/// Read a DXF file back (an independent parse of what was written).
pub fn read(bytes: &[u8], name: &str) -> Result<DxfContents> {
    let drawing = load(bytes, name)?;
    // (order, contour) and, per layer, the LINE/ARC pieces with their order.
    let mut found: Vec<(usize, ReadPolyline)> = Vec::new();
    let mut layers: Vec<(String, Vec<(usize, Piece)>)> = Vec::new();
    for (order, entity) in drawing.entities().enumerate() {
        let layer = &entity.common.layer;
        check_numbers(name, order, layer, &entity.specific)?;
        match entity_geometry(&entity.specific) {
            EntityGeometry::Contour { closed, polyline } => found.push((
                order,
                ReadPolyline {
                    layer: layer.clone(),
                    closed,
                    polyline,
                },
            )),
            EntityGeometry::Piece(piece) => match layers.iter_mut().find(|(l, _)| l == layer) {
                Some((_, list)) => list.push((order, piece)),
                None => layers.push((layer.clone(), vec![(order, piece)])),
            },
            EntityGeometry::Nothing => {}
        }
    }
    Ok(assemble(&drawing, found, layers))
}

/// The `dxf` crate's parse of `bytes` (file `name`).
pub(super) fn load(bytes: &[u8], name: &str) -> Result<Drawing> {
    Drawing::load(&mut std::io::Cursor::new(bytes)).map_err(|e| Error::io(name, e))
}

/// The contents of a file read as `drawing` (its header) whose entities
/// gave the contours `found` ((order, contour)) and, per layer, the
/// LINE/ARC pieces `layers` (with their order).
pub(super) fn assemble(
    drawing: &Drawing,
    mut found: Vec<(usize, ReadPolyline)>,
    layers: Vec<(String, Vec<(usize, Piece)>)>,
) -> DxfContents {
    let lines = chain_layers(layers, &mut found);
    found.sort_by_key(|(order, _)| *order);
    let xy = |p: &Point| [p.x, p.y];
    let h = &drawing.header;
    DxfContents {
        r2000: h.version == AcadVersion::R2000,
        r12: h.version == AcadVersion::R12,
        millimetres: h.default_drawing_units == Units::Millimeters,
        extents: (
            xy(&h.minimum_drawing_extents),
            xy(&h.maximum_drawing_extents),
        ),
        limits: (xy(&h.minimum_drawing_limits), xy(&h.maximum_drawing_limits)),
        text_size: h.default_text_height,
        polylines: found.into_iter().map(|(_, p)| p).collect(),
        lines,
    }
}
