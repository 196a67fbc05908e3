//! A small expression language for transmission laws, evaluated on
//! third-order dual numbers so that psi', psi'', psi''' are exact.
//!
//! Grammar: numbers, the variable (`theta`, `phi` or `t`, radians), `pi`,
//! `+ - * / ^` (right-associative power with a constant exponent), unary
//! minus, parentheses, and the functions sin, cos, tan, atan, exp, ln, sqrt.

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

struct Parser<'a> {
    text: &'a [u8],
    at: usize,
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
        format!("{what} at character {}", self.at + 1)
    }
    fn sum(&mut self) -> Result<Expr, String> {
        let mut left = self.product()?;
        while let Some(op @ (b'+' | b'-')) = self.peek() {
            self.at += 1;
            left = Expr::Binary(op as char, Box::new(left), Box::new(self.product()?));
        }
        Ok(left)
    }
    fn product(&mut self) -> Result<Expr, String> {
        let mut left = self.unary()?;
        while let Some(op @ (b'*' | b'/')) = self.peek() {
            self.at += 1;
            left = Expr::Binary(op as char, Box::new(left), Box::new(self.unary()?));
        }
        Ok(left)
    }
    /// Unary minus binds looser than power: -2^2 = -4.
    fn unary(&mut self) -> Result<Expr, String> {
        if self.peek() == Some(b'-') {
            self.at += 1;
            return Ok(Expr::Negate(Box::new(self.unary()?)));
        }
        self.power()
    }
    fn power(&mut self) -> Result<Expr, String> {
        let base = self.atom()?;
        if self.peek() == Some(b'^') {
            self.at += 1;
            return Ok(Expr::Binary('^', Box::new(base), Box::new(self.unary()?)));
        }
        Ok(base)
    }
    fn atom(&mut self) -> Result<Expr, String> {
        match self.peek() {
            Some(b'(') => {
                self.at += 1;
                let e = self.sum()?;
                if self.peek() != Some(b')') {
                    return Err(self.error("expected ')'"));
                }
                self.at += 1;
                Ok(e)
            }
            Some(c) if c.is_ascii_digit() || c == b'.' => {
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
                    .map_err(|_| self.error(&format!("bad number {s:?}")))
            }
            Some(c) if c.is_ascii_alphabetic() => {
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
                        "unknown name {other:?} (use theta, pi, {})",
                        FUNCTIONS.join(", ")
                    ))),
                }
            }
            Some(c) => Err(self.error(&format!("unexpected {:?}", c as char))),
            None => Err(self.error("unexpected end")),
        }
    }
}

impl Expr {
    /// Parse text.
    pub fn parse(text: &str) -> Result<Expr, String> {
        let mut p = Parser {
            text: text.as_bytes(),
            at: 0,
        };
        let e = p.sum()?;
        if p.peek().is_some() {
            return Err(p.error("unexpected text"));
        }
        Ok(e)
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
}
