//! Condition expressions used by `[stop]` and `[step] refine_when`.
//!
//! Grammar (whitespace is optional around operators):
//!
//! ```text
//! expr  := term ( "and" term )*
//! term  := ref op value | ref          -- a bare ref means "ref != 0" (Booleans: true)
//! ref   := instance "." variable       -- the instance name has no dot; the variable may
//! op    := "<" | "<=" | ">" | ">=" | "==" | "!="
//! value := a number | true | false
//! ```
//!
//! Example: `ball.h < 0.1 and ball.v > -0.5`, `gear.wow`.
#![forbid(unsafe_code)]

use std::fmt;

/// A comparison operator.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CmpOp {
    /// `<`
    Lt,
    /// `<=`
    Le,
    /// `>`
    Gt,
    /// `>=`
    Ge,
    /// `==`
    Eq,
    /// `!=`
    Ne,
}

impl CmpOp {
    /// Applies the operator.
    #[inline]
    pub fn eval(self, lhs: f64, rhs: f64) -> bool {
        match self {
            CmpOp::Lt => lhs < rhs,
            CmpOp::Le => lhs <= rhs,
            CmpOp::Gt => lhs > rhs,
            CmpOp::Ge => lhs >= rhs,
            CmpOp::Eq => lhs == rhs,
            CmpOp::Ne => lhs != rhs,
        }
    }

    fn text(self) -> &'static str {
        match self {
            CmpOp::Lt => "<",
            CmpOp::Le => "<=",
            CmpOp::Gt => ">",
            CmpOp::Ge => ">=",
            CmpOp::Eq => "==",
            CmpOp::Ne => "!=",
        }
    }
}

/// `instance.variable`.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct VarRef {
    /// Instance name (before the first dot).
    pub instance: String,
    /// Variable name (after the first dot).
    pub variable: String,
}

impl VarRef {
    /// Splits `inst.var` at the first dot.
    pub fn parse(text: &str) -> Result<VarRef, String> {
        let text = text.trim();
        match text.split_once('.') {
            Some((i, v)) if !i.is_empty() && !v.is_empty() && !i.contains(char::is_whitespace) => {
                Ok(VarRef {
                    instance: i.to_owned(),
                    variable: v.to_owned(),
                })
            }
            _ => Err(format!("\"{text}\" is not of the form instance.variable")),
        }
    }
}

impl fmt::Display for VarRef {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}.{}", self.instance, self.variable)
    }
}

/// One comparison `ref op value`.
#[derive(Debug, Clone, PartialEq)]
pub struct Term {
    /// The variable compared.
    pub var: VarRef,
    /// The operator.
    pub op: CmpOp,
    /// The constant right-hand side.
    pub value: f64,
}

/// A conjunction of comparisons.
#[derive(Debug, Clone, PartialEq)]
pub struct Condition {
    /// All must hold.
    pub terms: Vec<Term>,
}

impl fmt::Display for Condition {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, t) in self.terms.iter().enumerate() {
            if i > 0 {
                f.write_str(" and ")?;
            }
            write!(f, "{} {} {}", t.var, t.op.text(), t.value)?;
        }
        Ok(())
    }
}

#[derive(Debug, PartialEq)]
enum Tok<'a> {
    Word(&'a str),
    Op(CmpOp),
}

fn tokenize(text: &str) -> Result<Vec<(usize, Tok<'_>)>, String> {
    let bytes = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        let c = bytes[i];
        if c.is_ascii_whitespace() {
            i += 1;
        } else if b"<>=!".contains(&c) {
            let two = bytes.get(i + 1) == Some(&b'=');
            let op = match (c, two) {
                (b'<', false) => CmpOp::Lt,
                (b'<', true) => CmpOp::Le,
                (b'>', false) => CmpOp::Gt,
                (b'>', true) => CmpOp::Ge,
                (b'=', true) => CmpOp::Eq,
                (b'!', true) => CmpOp::Ne,
                _ => return Err(format!("unexpected '{}' at column {}", c as char, i + 1)),
            };
            out.push((i, Tok::Op(op)));
            i += if two { 2 } else { 1 };
        } else {
            let start = i;
            while i < bytes.len() && !bytes[i].is_ascii_whitespace() && !b"<>=!".contains(&bytes[i])
            {
                i += 1;
            }
            out.push((start, Tok::Word(&text[start..i])));
        }
    }
    Ok(out)
}

fn parse_value(word: &str) -> Option<f64> {
    match word {
        "true" => Some(1.0),
        "false" => Some(0.0),
        w => w.parse::<f64>().ok(),
    }
}

impl Condition {
    /// Parses an expression; the error names the column.
    pub fn parse(text: &str) -> Result<Condition, String> {
        let toks = tokenize(text)?;
        let mut terms = Vec::new();
        let mut i = 0;
        loop {
            let Some((pos, Tok::Word(w))) = toks.get(i) else {
                return Err(match toks.get(i) {
                    None => format!("expected instance.variable at the end of \"{text}\""),
                    Some((p, _)) => format!("expected instance.variable at column {}", p + 1),
                });
            };
            let var = VarRef::parse(w).map_err(|e| format!("column {}: {e}", pos + 1))?;
            i += 1;
            let term = match toks.get(i) {
                Some((_, Tok::Op(op))) => {
                    i += 1;
                    match toks.get(i) {
                        Some((p, Tok::Word(v))) => {
                            let value = parse_value(v).ok_or_else(|| {
                                format!("column {}: \"{v}\" is not a number, true or false", p + 1)
                            })?;
                            i += 1;
                            Term {
                                var,
                                op: *op,
                                value,
                            }
                        }
                        Some((p, _)) => return Err(format!("column {}: expected a value", p + 1)),
                        None => return Err(format!("expected a value after \"{}\"", op.text())),
                    }
                }
                _ => Term {
                    var,
                    op: CmpOp::Ne,
                    value: 0.0,
                },
            };
            terms.push(term);
            match toks.get(i) {
                None => break,
                Some((_, Tok::Word("and"))) => i += 1,
                Some((p, t)) => {
                    return Err(format!(
                        "column {}: expected \"and\" or the end, found {}",
                        p + 1,
                        match t {
                            Tok::Word(w) => format!("\"{w}\""),
                            Tok::Op(o) => format!("\"{}\"", o.text()),
                        }
                    ));
                }
            }
        }
        Ok(Condition { terms })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_comparisons_and_conjunctions() {
        let c = Condition::parse("ball.h < 0.1 and ball.v>=-2.5e-1 and gear.gear.wow").unwrap();
        assert_eq!(c.terms.len(), 3);
        assert_eq!(
            c.terms[0],
            Term {
                var: VarRef::parse("ball.h").unwrap(),
                op: CmpOp::Lt,
                value: 0.1
            }
        );
        assert_eq!(c.terms[1].op, CmpOp::Ge);
        assert_eq!(c.terms[1].value, -0.25);
        assert_eq!(c.terms[2].var.instance, "gear");
        assert_eq!(c.terms[2].var.variable, "gear.wow");
        assert_eq!((c.terms[2].op, c.terms[2].value), (CmpOp::Ne, 0.0));
        let c = Condition::parse("a.b == true and a.c != false and a.d <= 3").unwrap();
        assert_eq!(c.terms[0].value, 1.0);
        assert_eq!(c.terms[2].op, CmpOp::Le);
        assert_eq!(c.to_string(), "a.b == 1 and a.c != 0 and a.d <= 3");
    }

    #[test]
    fn evaluates_operators() {
        assert!(CmpOp::Lt.eval(1.0, 2.0) && !CmpOp::Lt.eval(2.0, 2.0));
        assert!(CmpOp::Le.eval(2.0, 2.0) && CmpOp::Ge.eval(2.0, 2.0) && CmpOp::Gt.eval(3.0, 2.0));
        assert!(CmpOp::Eq.eval(1.0, 1.0) && CmpOp::Ne.eval(1.0, 0.0));
    }

    #[test]
    fn reports_errors_with_columns() {
        assert!(
            Condition::parse("")
                .unwrap_err()
                .contains("expected instance.variable")
        );
        assert!(
            Condition::parse("h < 1")
                .unwrap_err()
                .contains("not of the form")
        );
        assert!(
            Condition::parse("a.h < x")
                .unwrap_err()
                .contains("column 7")
        );
        assert!(
            Condition::parse("a.h <")
                .unwrap_err()
                .contains("expected a value")
        );
        assert!(
            Condition::parse("a.h < 1 or a.v > 2")
                .unwrap_err()
                .contains("\"or\"")
        );
        assert!(
            Condition::parse("a.h = 1")
                .unwrap_err()
                .contains("unexpected '='")
        );
        assert!(
            Condition::parse("a.h < 1 and")
                .unwrap_err()
                .contains("at the end")
        );
    }
}
