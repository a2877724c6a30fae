//! Full trigonometric expansion, for deciding identities that the
//! canonical form keeps folded (`sin(2*x) - 2*sin(x)*cos(x)`).

use super::Simplifier;
use crate::expr::node::{Func, Id, Node, rat_as_i64};
use crate::expr::nodes::Nodes;

/// Integer multiples up to this are expanded (`sin(3*x)`).
const MAX_MULTIPLE: i64 = 8;

impl Simplifier<'_> {
    /// `e` with every `sin`/`cos` of a sum or of a small integer multiple
    /// expanded by the angle-addition formulas down to single terms
    /// (`sin(q1 + q2) → sin(q1)*cos(q2) + cos(q1)*sin(q2)`). The result is
    /// built with the plain builders; `simplify` would contract it again.
    pub fn expand_trig(&mut self, e: Id) -> Id {
        let e = self.simplify(e);
        self.rebuild(e, &mut |arena, node| match *node {
            Node::Func(f @ (Func::Sin | Func::Cos), x) => Some(arena.expand_angle(f, x, 0)),
            _ => None,
        })
    }

    /// Whether `e` is identically zero after trigonometric expansion (a
    /// stronger, slower test than `is_zero(simplify(e))`).
    pub fn is_identically_zero(&mut self, e: Id) -> bool {
        let x = self.expand_trig(e);
        self.rf(x).num.is_zero()
    }
}

/// Angle-sum expansion needs only the builders.
impl Nodes {
    /// `f(x)` with `x` split into its terms.
    fn expand_angle(&mut self, f: Func, x: Id, depth: usize) -> Id {
        let terms: Vec<Id> = match self.node(x) {
            Node::Add(v) => v.clone(),
            _ => vec![x],
        };
        if depth > 64 {
            return self.func(f, x);
        }
        let (first, rest) = if terms.len() >= 2 {
            let rest = self.add_all(&terms[1..]);
            (terms[0], rest)
        } else {
            // c*m with a small integer c: f(m + (c - 1)*m)
            let Some((c, m)) = self.integer_multiple(x) else {
                return self.func(f, x);
            };
            let cm1 = self.int(c - 1);
            let rest = self.mul(cm1, m);
            (m, rest)
        };
        let (sa, ca) = (
            self.expand_angle(Func::Sin, first, depth + 1),
            self.expand_angle(Func::Cos, first, depth + 1),
        );
        let (sb, cb) = (
            self.expand_angle(Func::Sin, rest, depth + 1),
            self.expand_angle(Func::Cos, rest, depth + 1),
        );
        match f {
            Func::Sin => {
                let p = self.mul(sa, cb);
                let q = self.mul(ca, sb);
                self.add(p, q)
            }
            _ => {
                let p = self.mul(ca, cb);
                let q = self.mul(sa, sb);
                self.sub(p, q)
            }
        }
    }

    /// `x = c*m` with an integer `2 <= |c| <= MAX_MULTIPLE`.
    fn integer_multiple(&mut self, x: Id) -> Option<(i64, Id)> {
        let Node::Mul(v) = self.node(x).clone() else {
            return None;
        };
        let c = rat_as_i64(self.as_rational(v[0])?)?;
        if !(2..=MAX_MULTIPLE).contains(&c.abs()) {
            return None;
        }
        let m = self.mul_all(&v[1..]);
        Some((c, m))
    }
}

#[cfg(test)]
mod tests {
    use crate::expr::{Arena, parse_expr};

    fn zero(src: &str) -> bool {
        let mut a = Arena::new();
        let e = parse_expr(src, &mut a).unwrap();
        a.is_identically_zero(e)
    }

    #[test]
    fn double_angle() {
        assert!(zero("sin(2*x) - 2*sin(x)*cos(x)"))
    }
    #[test]
    fn triple_angle() {
        assert!(zero("cos(3*x) - 4*cos(x)^3 + 3*cos(x)"))
    }
    #[test]
    fn sum_of_three() {
        assert!(zero(
            "cos(a + b + c) - cos(a)*cos(b + c) + sin(a)*sin(b + c)"
        ))
    }
    #[test]
    fn not_zero() {
        assert!(!zero("sin(2*x) - sin(x)*cos(x)"))
    }
}
