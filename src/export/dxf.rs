//! DXF R2000 writing and reading of bulge polylines (millimetres).
//!
//! The `dxf` crate defaults to R12 (which drops LWPOLYLINE) and stamps the
//! current time and random GUIDs into the header; both are fixed here so the
//! files are cuttable and byte-identical for the same design.

use crate::error::{Error, Result};
use crate::geometry::arcfit::BulgePolyline;
use chrono::TimeZone;
use dxf::entities::{Entity, EntityType, Line, LwPolyline, Polyline, Text, Vertex};
use dxf::enums::{AcadVersion, DrawingUnits, Units};
use dxf::tables::Layer;
use dxf::{Drawing, LwPolylineVertex, Point};

/// A DXF drawing being assembled.
pub struct DxfDocument {
    drawing: Drawing,
    r12: bool,
}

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
        DxfDocument {
            drawing,
            r12: false,
        }
    }

    /// An R12 drawing for old CAM: contours become POLYLINE/VERTEX entities
    /// with bulges (R12 has no LWPOLYLINE and no $INSUNITS).
    pub fn r12() -> Self {
        let mut doc = Self::new();
        doc.drawing.header.version = AcadVersion::R12;
        doc.r12 = true;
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

    /// Add a polyline with bulges on `layer`.
    pub fn polyline(&mut self, layer: &str, poly: &BulgePolyline, closed: bool) {
        self.layer(layer);
        if self.r12 {
            let mut pl = Polyline::default();
            pl.set_is_closed(closed);
            for (p, b) in poly.points.iter().zip(&poly.bulges) {
                let vertex = Vertex {
                    location: Point::new(p[0], p[1], 0.0),
                    bulge: *b,
                    ..Default::default()
                };
                pl.add_vertex(&mut self.drawing, vertex);
            }
            let mut entity = Entity::new(EntityType::Polyline(pl));
            entity.common.layer = layer.to_string();
            self.drawing.add_entity(entity);
            return;
        }
        let mut lw = LwPolyline::default();
        lw.set_is_closed(closed);
        for (p, b) in poly.points.iter().zip(&poly.bulges) {
            lw.vertices.push(LwPolylineVertex {
                x: p[0],
                y: p[1],
                bulge: *b,
                ..Default::default()
            });
        }
        let mut entity = Entity::new(EntityType::LwPolyline(lw));
        entity.common.layer = layer.to_string();
        self.drawing.add_entity(entity);
    }

    /// A single-line text of height `height` at `at`.
    pub fn text(&mut self, layer: &str, at: [f64; 2], height: f64, value: &str) {
        self.layer(layer);
        let text = Text {
            location: Point::new(at[0], at[1], 0.0),
            text_height: height,
            value: value.to_string(),
            ..Default::default()
        };
        let mut entity = Entity::new(EntityType::Text(text));
        entity.common.layer = layer.to_string();
        self.drawing.add_entity(entity);
    }

    /// A centre mark: two crossing lines of half-length `size` at `at`.
    pub fn centre_mark(&mut self, layer: &str, at: [f64; 2], size: f64) {
        self.layer(layer);
        for (dx, dy) in [(size, 0.0), (0.0, size)] {
            let line = Line::new(
                Point::new(at[0] - dx, at[1] - dy, 0.0),
                Point::new(at[0] + dx, at[1] + dy, 0.0),
            );
            let mut entity = Entity::new(EntityType::Line(line));
            entity.common.layer = layer.to_string();
            self.drawing.add_entity(entity);
        }
    }

    /// The file's bytes.
    pub fn to_bytes(&self) -> Result<Vec<u8>> {
        let mut out = Vec::new();
        self.drawing
            .save(&mut out)
            .map_err(|e| Error::io("(dxf in memory)", e))?;
        Ok(with_table_handles(&out))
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
}

/// What a DXF file holds, as far as our checks need (LWPOLYLINE and R12
/// POLYLINE contours alike).
#[derive(Debug, Clone, PartialEq)]
pub struct DxfContents {
    /// Whether the header says R2000.
    pub r2000: bool,
    /// Whether the header says R12.
    pub r12: bool,
    /// Whether $INSUNITS is millimetres.
    pub millimetres: bool,
    /// Every LWPOLYLINE.
    pub polylines: Vec<ReadPolyline>,
    /// Number of LINE entities.
    pub lines: usize,
}

/// Read a DXF file back (an independent parse of what was written).
pub fn read(bytes: &[u8], name: &str) -> Result<DxfContents> {
    let drawing =
        Drawing::load(&mut std::io::Cursor::new(bytes)).map_err(|e| Error::io(name, e))?;
    let mut polylines = Vec::new();
    let mut lines = 0;
    for entity in drawing.entities() {
        match &entity.specific {
            EntityType::LwPolyline(lw) => {
                let polyline = BulgePolyline {
                    points: lw.vertices.iter().map(|v| [v.x, v.y]).collect(),
                    bulges: lw.vertices.iter().map(|v| v.bulge).collect(),
                };
                polylines.push(ReadPolyline {
                    layer: entity.common.layer.clone(),
                    closed: lw.is_closed(),
                    polyline,
                });
            }
            EntityType::Polyline(pl) => {
                let vertices: Vec<&Vertex> = pl.vertices().collect();
                polylines.push(ReadPolyline {
                    layer: entity.common.layer.clone(),
                    closed: pl.is_closed(),
                    polyline: BulgePolyline {
                        points: vertices
                            .iter()
                            .map(|v| [v.location.x, v.location.y])
                            .collect(),
                        bulges: vertices.iter().map(|v| v.bulge).collect(),
                    },
                });
            }
            EntityType::Line(_) => lines += 1,
            _ => {}
        }
    }
    Ok(DxfContents {
        r2000: drawing.header.version == AcadVersion::R2000,
        r12: drawing.header.version == AcadVersion::R12,
        millimetres: drawing.header.default_drawing_units == Units::Millimeters,
        polylines,
        lines,
    })
}
