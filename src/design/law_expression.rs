//! A transmission law written as an expression psi(theta): parsed once,
//! where it is read (a design file's `law` or the command line's `--law`),
//! and carried parsed with its text for the reports.

use crate::gears::transmission::{ExpressionLaw, Transmission};
use crate::math::expr::parse_law;
use crate::math::jet::variable;
use std::f64::consts::TAU;

/// How far psi(2 pi) - psi(0) of a closing law may be from 2 pi, rad.
const TURN_TOLERANCE: f64 = 1e-9;

/// A parsed law expression and the text it was parsed from.
#[derive(Debug, Clone, PartialEq)]
pub struct LawExpression {
    /// The text as written (how the reports name the law).
    pub text: String,
    /// The parsed law.
    pub law: ExpressionLaw,
}

/// Why a text is not an acceptable law: what was found and what is
/// allowed, for the caller to place at its file and field or option.
#[derive(Debug, Clone, PartialEq)]
pub struct LawError {
    /// What the text is.
    pub found: String,
    /// What would be accepted.
    pub allowed: &'static str,
}

impl LawExpression {
    /// Parse `text` as an expression psi(theta) in radians that is finite,
    /// with its derivatives, over the drive angles `range` (rad).
    pub fn parse(text: &str, range: (f64, f64)) -> Result<Self, LawError> {
        let expr = parse_law(text, range).map_err(|found| LawError {
            found,
            allowed: "an expression psi(theta) in radians (theta, phi or t), finite over its range",
        })?;
        Ok(LawExpression {
            text: text.to_string(),
            law: ExpressionLaw(expr),
        })
    }

    /// Parse `text` as the law of a closed pair: it must also turn the
    /// driven gear exactly once per drive turn, psi(theta + 2 pi) =
    /// psi(theta) + 2 pi (checked over the turn from 0).
    pub fn closing(text: &str) -> Result<Self, LawError> {
        let parsed = Self::parse(text, (0.0, TAU))?;
        let turn = parsed.law.psi(variable(TAU)).re - parsed.law.psi(variable(0.0)).re;
        if (turn - TAU).abs() > TURN_TOLERANCE || !turn.is_finite() {
            return Err(LawError {
                found: format!(
                    "{} turns the driven gear {turn:.6} rad per drive turn",
                    crate::error::excerpt(text)
                ),
                allowed: "a law with psi(theta + 2 pi) = psi(theta) + 2 pi",
            });
        }
        Ok(parsed)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_closing_law_parses_and_keeps_its_text() {
        let law = LawExpression::closing("phi - 0.08*sin(2*phi)").unwrap();
        assert_eq!(law.text, "phi - 0.08*sin(2*phi)");
        // psi(pi/4) = pi/4 - 0.08 sin(pi/2), by hand.
        let psi = law.law.psi(variable(TAU / 8.0)).re;
        assert!((psi - (TAU / 8.0 - 0.08)).abs() < 1e-15, "{psi}");
    }

    #[test]
    fn a_law_that_does_not_close_or_parse_is_refused_with_its_reason() {
        let open = LawExpression::closing("1.01*phi").unwrap_err();
        assert!(open.found.contains("6.346017 rad"), "{}", open.found);
        assert!(open.allowed.contains("psi(theta + 2 pi)"));
        // The same text is a law, just not a closed pair's.
        assert!(LawExpression::parse("1.01*phi", (0.0, TAU)).is_ok());
        let broken = LawExpression::parse("sin(theta", (0.0, TAU)).unwrap_err();
        assert!(
            broken.found.starts_with("\"sin(theta\": "),
            "{}",
            broken.found
        );
        assert!(broken.allowed.starts_with("an expression"));
    }
}
