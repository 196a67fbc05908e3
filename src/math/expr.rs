//! A small expression language for transmission laws, evaluated on
//! third-order dual numbers so that psi', psi'', psi''' are exact.
//!
//! Grammar: numbers, the variable (`theta`, `phi` or `t`, radians), `pi`,
//! `+ - * / ^` (right-associative power with a constant exponent), unary
//! minus, parentheses, and the functions sin, cos, tan, atan, exp, ln, sqrt.
//!
//! Limits keep parsing and evaluation bounded: at most [`MAX_CHARS`]
//! characters, [`MAX_NESTING`] levels of nesting (parentheses, unary minus,
//! powers, function calls) and [`MAX_NODES`] numbers, variables and
//! operations. Beyond them parsing fails with the position of the excess.

use crate::math::jet::Jet;
use num_dual::DualNum;

/// A parsed expression.
#[derive(Debug, Clone, PartialEq)]
pub enum Expr {
    /// A constant.
    Number(f64),
    /// The variable.
    Variable,
    /// -e.
    Negate(Box<Expr>),
    /// Binary operation.
    Binary(char, Box<Expr>, Box<Expr>),
    /// Function call.
    Call(String, Box<Expr>),
}

const FUNCTIONS: [&str; 7] = ["sin", "cos", "tan", "atan", "exp", "ln", "sqrt"];

/// Longest expression text accepted, characters.
pub const MAX_CHARS: usize = 4096;
/// Deepest nesting of parentheses, unary minus, powers and calls accepted.
pub const MAX_NESTING: usize = 64;
/// Most numbers, variables and operations in one expression.
pub const MAX_NODES: usize = 1000;

struct Parser<'a> {
    text: &'a [u8],
    at: usize,
    depth: usize,
    nodes: usize,
}

impl Parser<'_> {
    fn skip(&mut self) {
        while self.at < self.text.len() && self.text[self.at].is_ascii_whitespace() {
            self.at += 1;
        }
    }
    fn peek(&mut self) -> Option<u8> {
        self.skip();
        self.text.get(self.at).copied()
    }
    fn error(&self, what: &str) -> String {
        let character = String::from_utf8_lossy(&self.text[..self.at.min(self.text.len())])
            .chars()
            .count();
        format!("{what} at character {}", character + 1)
    }
    /// One level deeper; an error beyond [`MAX_NESTING`].
    fn enter(&mut self) -> Result<(), String> {
        self.depth += 1;
        if self.depth > MAX_NESTING {
            return Err(self.error(&format!(
                "nesting deeper than {MAX_NESTING} levels (parentheses, unary minus, powers, calls)"
            )));
        }
        Ok(())
    }
    /// One more node; an error beyond [`MAX_NODES`].
    fn node(&mut self) -> Result<(), String> {
        self.nodes += 1;
        if self.nodes > MAX_NODES {
            return Err(self.error(&format!(
                "more than {MAX_NODES} numbers, variables and operations"
            )));
        }
        Ok(())
    }
    fn sum(&mut self) -> Result<Expr, String> {
        let mut left = self.product()?;
        while let Some(op @ (b'+' | b'-')) = self.peek() {
            self.at += 1;
            self.node()?;
            left = Expr::Binary(op as char, Box::new(left), Box::new(self.product()?));
        }
        Ok(left)
    }
    fn product(&mut self) -> Result<Expr, String> {
        let mut left = self.unary()?;
        while let Some(op @ (b'*' | b'/')) = self.peek() {
            self.at += 1;
            self.node()?;
            left = Expr::Binary(op as char, Box::new(left), Box::new(self.unary()?));
        }
        Ok(left)
    }
    /// Unary minus binds looser than power: -2^2 = -4.
    fn unary(&mut self) -> Result<Expr, String> {
        if self.peek() == Some(b'-') {
            self.node()?;
            self.enter()?;
            self.at += 1;
            let e = Expr::Negate(Box::new(self.unary()?));
            self.depth -= 1;
            return Ok(e);
        }
        self.power()
    }
    fn power(&mut self) -> Result<Expr, String> {
        let base = self.atom()?;
        if self.peek() == Some(b'^') {
            self.node()?;
            self.enter()?;
            self.at += 1;
            let e = Expr::Binary('^', Box::new(base), Box::new(self.unary()?));
            self.depth -= 1;
            return Ok(e);
        }
        Ok(base)
    }
    fn atom(&mut self) -> Result<Expr, String> {
        match self.peek() {
            Some(b'(') => {
                self.enter()?;
                self.at += 1;
                let e = self.sum()?;
                if self.peek() != Some(b')') {
                    return Err(self.error("expected ')'"));
                }
                self.at += 1;
                self.depth -= 1;
                Ok(e)
            }
            Some(c) if c.is_ascii_digit() || c == b'.' => {
                self.node()?;
                let start = self.at;
                while self.at < self.text.len()
                    && (self.text[self.at].is_ascii_digit()
                        || self.text[self.at] == b'.'
                        || self.text[self.at] == b'e'
                        || ((self.text[self.at] == b'-' || self.text[self.at] == b'+')
                            && self.text[self.at - 1] == b'e'))
                {
                    self.at += 1;
                }
                let s = std::str::from_utf8(&self.text[start..self.at]).unwrap_or("");
                s.parse()
                    .map(Expr::Number)
                    .map_err(|_| self.error(&format!("bad number {}", crate::error::excerpt(s))))
            }
            Some(c) if c.is_ascii_alphabetic() => {
                self.node()?;
                let start = self.at;
                while self.at < self.text.len() && self.text[self.at].is_ascii_alphanumeric() {
                    self.at += 1;
                }
                let name = std::str::from_utf8(&self.text[start..self.at])
                    .unwrap_or("")
                    .to_string();
                match name.as_str() {
                    "theta" | "phi" | "t" => Ok(Expr::Variable),
                    "pi" => Ok(Expr::Number(std::f64::consts::PI)),
                    f if FUNCTIONS.contains(&f) => {
                        if self.peek() != Some(b'(') {
                            return Err(self.error(&format!("expected '(' after {f}")));
                        }
                        Ok(Expr::Call(name, Box::new(self.atom()?)))
                    }
                    other => Err(self.error(&format!(
                        "unknown name {} (use theta, pi, {})",
                        crate::error::excerpt(other),
                        FUNCTIONS.join(", ")
                    ))),
                }
            }
            Some(_) => {
                let rest = String::from_utf8_lossy(&self.text[self.at..]);
                let c = rest.chars().next().unwrap_or('?');
                Err(self.error(&format!("unexpected {c:?}")))
            }
            None => Err(self.error("unexpected end")),
        }
    }
}

/// Samples at which [`parse_law`] checks a law for finite values.
pub const LAW_SAMPLES: usize = 2001;

/// Parse a transmission law psi(theta) and check that it and its first
/// three derivatives are finite at [`LAW_SAMPLES`] points of `range`
/// (radians); the error quotes an excerpt of `text` and says where.
pub fn parse_law(text: &str, range: (f64, f64)) -> Result<Expr, String> {
    let e = Expr::parse(text).map_err(|m| format!("{}: {m}", crate::error::excerpt(text)))?;
    if let Some(x) = e.first_non_finite(range.0, range.1, LAW_SAMPLES) {
        return Err(format!(
            "{}, which is not finite (value or a derivative) at theta = {:.4} deg",
            crate::error::excerpt(text),
            x.to_degrees()
        ));
    }
    Ok(e)
}

impl Expr {
    /// Parse text (within [`MAX_CHARS`], [`MAX_NESTING`], [`MAX_NODES`]).
    pub fn parse(text: &str) -> Result<Expr, String> {
        let chars = text.chars().count();
        if chars > MAX_CHARS {
            return Err(format!(
                "an expression of {chars} characters, longer than {MAX_CHARS}"
            ));
        }
        let mut p = Parser {
            text: text.as_bytes(),
            at: 0,
            depth: 0,
            nodes: 0,
        };
        let e = p.sum()?;
        if p.peek().is_some() {
            return Err(p.error("unexpected text"));
        }
        Ok(e)
    }

    /// The first of `samples` evenly spaced points of `[lo, hi]` where the
    /// value or one of its three derivatives is not finite, if any.
    pub fn first_non_finite(&self, lo: f64, hi: f64, samples: usize) -> Option<f64> {
        let n = samples.max(2);
        (0..n)
            .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
            .find(|&x| {
                let j = self.eval(crate::math::jet::variable(x));
                ![j.re, j.v1, j.v2, j.v3].iter().all(|v| v.is_finite())
            })
    }

    /// Evaluate with derivatives.
    pub fn eval(&self, x: Jet) -> Jet {
        match self {
            Expr::Number(v) => Jet::from_re(*v),
            Expr::Variable => x,
            Expr::Negate(e) => -e.eval(x),
            Expr::Binary(op, a, b) => {
                let (a, b) = (a.eval(x), b.eval(x));
                match op {
                    '+' => a + b,
                    '-' => a - b,
                    '*' => a * b,
                    '/' => a / b,
                    _ => {
                        // Integer exponents stay exact for negative bases.
                        if b.re.fract() == 0.0 && b.re.abs() < 64.0 {
                            a.powi(b.re as i32)
                        } else {
                            (a.ln() * b).exp()
                        }
                    }
                }
            }
            Expr::Call(f, e) => {
                let v = e.eval(x);
                match f.as_str() {
                    "sin" => v.sin(),
                    "cos" => v.cos(),
                    "tan" => v.tan(),
                    "atan" => v.atan(),
                    "exp" => v.exp(),
                    "ln" => v.ln(),
                    _ => v.sqrt(),
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::jet::variable;

    #[test]
    fn the_two_lobe_law_and_its_derivatives() {
        let e = Expr::parse("phi - 0.08*sin(2*phi)").unwrap();
        let x = 0.7;
        let j = e.eval(variable(x));
        assert!((j.re - (x - 0.08 * (2.0 * x).sin())).abs() < 1e-15);
        assert!((j.v1 - (1.0 - 0.16 * (2.0 * x).cos())).abs() < 1e-15);
        assert!((j.v2 - 0.32 * (2.0 * x).sin()).abs() < 1e-15);
        let p = Expr::parse("-2^2 + 3*theta^2/ (1 + pi)").unwrap();
        let j = p.eval(variable(1.5));
        assert!((j.re - (-4.0 + 3.0 * 2.25 / (1.0 + std::f64::consts::PI))).abs() < 1e-12);
        assert!(Expr::parse("sin(").is_err());
        assert!(Expr::parse("foo(theta)").is_err());
        assert!(Expr::parse("theta theta").is_err());
    }

    #[test]
    fn limits_bound_nesting_length_and_size() {
        let deep = format!("{}phi{}", "(".repeat(3000), ")".repeat(3000));
        assert!(Expr::parse(&deep).unwrap_err().contains("longer than"));
        let nested = format!("{}phi{}", "(".repeat(65), ")".repeat(65));
        let m = Expr::parse(&nested).unwrap_err();
        assert!(
            m.contains("nesting deeper than 64") && m.contains("character 65"),
            "{m}"
        );
        let ok = format!("{}phi{}", "(".repeat(64), ")".repeat(64));
        assert_eq!(Expr::parse(&ok).unwrap(), Expr::Variable);
        let minus = format!("{}phi", "-".repeat(65));
        assert!(Expr::parse(&minus).unwrap_err().contains("nesting"));
        let terms = format!("phi{}", "+0".repeat(600));
        assert!(Expr::parse(&terms).unwrap_err().contains("more than 1000"));
        let fine = format!("phi{}", "+0".repeat(400));
        assert_eq!(Expr::parse(&fine).unwrap().eval(variable(2.0)).re, 2.0);
    }

    #[test]
    fn non_finite_laws_are_found_and_positions_count_characters() {
        assert!(parse_law("phi/0", (0.0, 1.0))
            .unwrap_err()
            .contains("not finite"));
        assert!(parse_law("sqrt(phi)", (0.0, 1.0)).is_err());
        assert!(parse_law("sqrt(phi + 1)", (0.0, 1.0)).is_ok());
        let m = Expr::parse("φ + 1").unwrap_err();
        assert!(m.contains("'φ'") && m.contains("character 1"), "{m}");
        let m = Expr::parse("1 + φ").unwrap_err();
        assert!(m.contains("character 5"), "{m}");
    }
}
