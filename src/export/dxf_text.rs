//! The ENTITIES section of a DXF drawing as ASCII text, for the entity kinds
//! the drawings hold (LINE, ARC, CIRCLE, LWPOLYLINE, TEXT and R12
//! POLYLINE/VERTEX/SEQEND), formatted group by group the way the `dxf`
//! crate's writer formats them: group codes right-aligned in three
//! columns, reals to 12 decimals with trailing zeros dropped, 16-bit
//! integers in six columns and 32-bit ones in nine, strings with control
//! characters as `^X` and non-ASCII characters as `\U+XXXX`, every line
//! ended by CR LF, and the groups a default-valued field leaves out left
//! out. The crate still writes the header and the tables; the section is
//! formatted as entities are added, without an entity model per element.

use crate::geometry::arcfit::BulgePolyline;
use std::fmt::Write;

/// The text of an ENTITIES section being assembled.
#[derive(Debug, Clone)]
pub struct EntityText {
    text: String,
    r12: bool,
    handles: bool,
}

impl EntityText {
    /// An empty section for an R2000 drawing (`r12` false) or an R12 one;
    /// `handles` says whether entity handles (group 5) are written.
    pub fn new(r12: bool, handles: bool) -> Self {
        EntityText {
            text: String::new(),
            r12,
            handles,
        }
    }

    /// The section's text so far (the entities, without SECTION/ENDSEC).
    pub fn as_str(&self) -> &str {
        &self.text
    }

    fn code(&mut self, code: u16) {
        let pad = match code {
            0..=9 => "  ",
            10..=99 => " ",
            _ => "",
        };
        self.text.push_str(pad);
        let _ = write!(self.text, "{code}\r\n");
    }

    fn string(&mut self, code: u16, value: &str) {
        self.code(code);
        for c in value.chars() {
            let u = u32::from(c);
            if u <= 0x1F {
                self.text.push('^');
                self.text.push(char::from(0x40 + u as u8));
            } else if c == '^' {
                self.text.push_str("^ ");
            } else if u >= 128 {
                let _ = write!(self.text, "\\U+{u:04X}");
            } else {
                self.text.push(c);
            }
        }
        self.text.push_str("\r\n");
    }

    fn real(&mut self, code: u16, value: f64) {
        self.code(code);
        let _ = write!(self.text, "{value:.12}");
        while self.text.ends_with('0') {
            self.text.pop();
        }
        if self.text.ends_with('.') {
            self.text.push('0');
        }
        self.text.push_str("\r\n");
    }

    fn short(&mut self, code: u16, value: i16) {
        self.code(code);
        let _ = write!(self.text, "{value: >6}\r\n");
    }

    fn int(&mut self, code: u16, value: i32) {
        self.code(code);
        let _ = write!(self.text, "{value: >9}\r\n");
    }

    fn handle(&mut self, handle: u64) {
        if self.handles {
            self.code(5);
            let _ = write!(self.text, "{handle:X}\r\n");
        }
    }

    fn point(&mut self, code: u16, p: [f64; 2]) {
        self.real(code, p[0]);
        self.real(code + 10, p[1]);
        self.real(code + 20, 0.0);
    }

    /// The groups every entity starts with: type, handle, layer (and the
    /// R2000 subclass marker and line weight).
    fn head(&mut self, kind: &str, handle: u64, layer: &str) {
        self.string(0, kind);
        self.handle(handle);
        if !self.r12 {
            self.string(100, "AcDbEntity");
        }
        self.string(8, layer);
        if !self.r12 {
            self.short(370, 0);
        }
    }

    /// A LINE from `p` to `q`.
    pub fn line(&mut self, handle: u64, layer: &str, p: [f64; 2], q: [f64; 2]) {
        self.head("LINE", handle, layer);
        if !self.r12 {
            self.string(100, "AcDbLine");
        }
        self.point(10, p);
        self.point(11, q);
    }

    /// An ARC about `c` of radius `r` from `start` to `end` (degrees).
    pub fn arc(&mut self, handle: u64, layer: &str, c: [f64; 2], r: f64, start: f64, end: f64) {
        self.head("ARC", handle, layer);
        self.string(100, "AcDbCircle");
        self.point(10, c);
        self.real(40, r);
        self.string(100, "AcDbArc");
        self.real(50, start);
        self.real(51, end);
    }

    /// A CIRCLE about `c` of radius `r`.
    pub fn circle(&mut self, handle: u64, layer: &str, c: [f64; 2], r: f64) {
        self.head("CIRCLE", handle, layer);
        if !self.r12 {
            self.string(100, "AcDbCircle");
        }
        self.point(10, c);
        self.real(40, r);
    }

    /// An LWPOLYLINE through `poly`'s vertices with its bulges (R2000).
    pub fn lw_polyline(&mut self, handle: u64, layer: &str, poly: &BulgePolyline, closed: bool) {
        self.head("LWPOLYLINE", handle, layer);
        self.string(100, "AcDbPolyline");
        self.int(90, poly.points.len() as i32);
        self.short(70, i16::from(closed));
        for (p, b) in poly.points.iter().zip(&poly.bulges) {
            self.real(10, p[0]);
            self.real(20, p[1]);
            if *b != 0.0 {
                self.real(42, *b);
            }
        }
    }

    /// An R12 POLYLINE through `poly`'s vertices with its bulges (R12
    /// sections only): the POLYLINE (handle `handle`), one VERTEX per point
    /// (handles from `first_vertex` on, layer 0 as the crate writes them)
    /// and the SEQEND (handle `seqend`).
    pub fn polyline(
        &mut self,
        (handle, first_vertex, seqend): (u64, u64, u64),
        layer: &str,
        poly: &BulgePolyline,
        closed: bool,
    ) {
        debug_assert!(self.r12, "POLYLINE is written for R12 only");
        self.head("POLYLINE", handle, layer);
        self.short(66, 1);
        self.point(10, [0.0, 0.0]);
        if closed {
            self.short(70, 1);
        }
        for (k, (p, b)) in poly.points.iter().zip(&poly.bulges).enumerate() {
            self.head("VERTEX", first_vertex + k as u64, "0");
            self.string(100, "AcDbVertex");
            self.point(10, *p);
            if *b != 0.0 {
                self.real(42, *b);
            }
            self.short(70, 0);
            self.real(50, 0.0);
        }
        self.string(0, "SEQEND");
        self.handle(seqend);
    }

    /// A single-line TEXT of height `height` at `at` in the default style.
    pub fn text(&mut self, handle: u64, layer: &str, at: [f64; 2], height: f64, value: &str) {
        self.head("TEXT", handle, layer);
        if !self.r12 {
            self.string(100, "AcDbText");
        }
        self.point(10, at);
        self.real(40, height);
        self.string(1, value);
        if !self.r12 {
            self.string(100, "AcDbText");
        }
    }
}
