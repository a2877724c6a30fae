//! Solving `lhs(var) = rhs` for a variable that occurs once, by inverting
//! the chain of operations that lead to it (principal branches).

use super::arena::Arena;
use super::node::{Func, Id, Node, Rational, rat_as_i64};
use num_traits::One;

/// The inverse of each invertible function, on its principal branch.
pub const INVERSES: &[(Func, Func)] = &[
    (Func::Sin, Func::Asin),
    (Func::Cos, Func::Acos),
    (Func::Tan, Func::Atan),
    (Func::Asin, Func::Sin),
    (Func::Acos, Func::Cos),
    (Func::Atan, Func::Tan),
    (Func::Exp, Func::Ln),
    (Func::Ln, Func::Exp),
];

impl Arena {
    /// Solve `lhs(var) = rhs` for `var` when `var` occurs exactly once in
    /// the canonical form of `lhs`, through invertible steps: sums and
    /// products with `var`-free parts, `x^k` for odd integer `k` and roots
    /// (`x^(1/k)` needs `rhs >= 0` when evaluated), and `sin → asin`,
    /// `cos → acos`, `tan → atan`, `exp ↔ ln`, `sqrt → ^2`, … on their
    /// principal branches. Returns the simplified solution, or `None` when
    /// `var` is absent, occurs more than once, or passes through a
    /// non-invertible step (e.g. `x^2`).
    ///
    /// ```
    /// use model_dsl::expr::{Arena, parse_expr};
    /// let mut a = Arena::new();
    /// let lhs = parse_expr("sin(q1)", &mut a).unwrap();
    /// let rhs = a.sym("yd2");
    /// let q1 = a.solve_for(lhs, "q1", rhs).unwrap();
    /// assert_eq!(a.to_text(q1), "asin(yd2)");
    /// ```
    pub fn solve_for(&mut self, lhs: Id, var: &str, rhs: Id) -> Option<Id> {
        let l = self.simplify(lhs);
        let r = self.solve_rec(l, var, rhs, 0)?;
        Some(self.simplify(r))
    }

    fn solve_rec(&mut self, e: Id, var: &str, rhs: Id, depth: usize) -> Option<Id> {
        if depth > 200 || !self.depends_on(e, var) {
            return None;
        }
        match self.node(e).clone() {
            Node::Sym(_) => Some(rhs),
            Node::Add(v) => {
                let (dep, rest): (Vec<Id>, Vec<Id>) =
                    v.iter().partition(|&&t| self.depends_on(t, var));
                let others = self.add_all(&rest);
                let r = self.sub(rhs, others);
                // c1*g + c2*g + … = r  ⇒  g = r/(c1 + c2 + …)
                let mut g = None;
                let mut coeffs = Vec::with_capacity(dep.len());
                for t in dep {
                    let (d, c) = self.split_factor(t, var);
                    if g.is_some_and(|g| g != d) {
                        return None;
                    }
                    g = Some(d);
                    coeffs.push(c);
                }
                let coeff = self.add_all(&coeffs);
                let coeff = self.simplify(coeff);
                if self.is_zero(coeff) {
                    return None;
                }
                let r = self.div(r, coeff);
                self.solve_rec(g?, var, r, depth + 1)
            }
            Node::Mul(v) => {
                let (dep, rest) = self.split_dependent(&v, var)?;
                let others = self.mul_all(&rest);
                let r = self.div(rhs, others);
                self.solve_rec(dep, var, r, depth + 1)
            }
            Node::Pow(b, k) => {
                if self.depends_on(k, var) {
                    if self.depends_on(b, var) {
                        return None;
                    }
                    // b^k = r  ⇒  k = ln(r)/ln(b)
                    let lr = self.func(Func::Ln, rhs);
                    let lb = self.func(Func::Ln, b);
                    let r = self.div(lr, lb);
                    return self.solve_rec(k, var, r, depth + 1);
                }
                let kr = self.as_rational(k)?.clone();
                let invertible = match rat_as_i64(&kr) {
                    Some(n) => n % 2 != 0,
                    // roots b^(p/q) with odd p are monotone on b >= 0
                    None => rat_as_i64(&Rational::from_integer(kr.numer().clone()))
                        .is_some_and(|p| p % 2 != 0),
                };
                if !invertible {
                    return None;
                }
                let inv = self.rat(Rational::one() / kr);
                let r = self.pow(rhs, inv);
                self.solve_rec(b, var, r, depth + 1)
            }
            Node::Func(f, x) => {
                let r = match f {
                    Func::Sqrt => self.powi(rhs, 2),
                    _ => {
                        let g = INVERSES.iter().find(|(a, _)| *a == f)?.1;
                        self.func(g, rhs)
                    }
                };
                self.solve_rec(x, var, r, depth + 1)
            }
            Node::Num(_) | Node::Float(_) => None,
        }
    }

    /// `t = c * d` with `d` the product of the factors that depend on
    /// `var` and `c` of those that do not.
    fn split_factor(&mut self, t: Id, var: &str) -> (Id, Id) {
        let v = match self.node(t) {
            Node::Mul(v) => v.clone(),
            _ => vec![t],
        };
        let (d, c): (Vec<Id>, Vec<Id>) = v.iter().partition(|&&f| self.depends_on(f, var));
        let d = if d.len() == 1 {
            d[0]
        } else {
            self.insert(Node::Mul(d))
        };
        (d, self.mul_all(&c))
    }

    /// The single child that depends on `var` and the others; `None` if
    /// not exactly one depends.
    fn split_dependent(&self, v: &[Id], var: &str) -> Option<(Id, Vec<Id>)> {
        let mut dep = None;
        let mut rest = Vec::with_capacity(v.len());
        for &c in v {
            if self.depends_on(c, var) {
                if dep.is_some() {
                    return None;
                }
                dep = Some(c);
            } else {
                rest.push(c);
            }
        }
        dep.map(|d| (d, rest))
    }
}

#[cfg(test)]
mod tests {
    use crate::expr::{Arena, parse_expr};

    fn solve(lhs: &str, var: &str, rhs: &str) -> Option<String> {
        let mut a = Arena::new();
        let l = parse_expr(lhs, &mut a).unwrap();
        let r = parse_expr(rhs, &mut a).unwrap();
        a.solve_for(l, var, r).map(|x| a.to_text(x))
    }

    #[test]
    fn inverse_sin() {
        assert_eq!(solve("sin(q1)", "q1", "yd2").as_deref(), Some("asin(yd2)"))
    }
    #[test]
    fn inverse_affine() {
        assert_eq!(
            solve("q1 + eps*q2", "q2", "y").as_deref(),
            Some("y/eps - q1/eps")
        )
    }
    #[test]
    fn inverse_cube() {
        assert_eq!(
            solve("2*x^3 + 1", "x", "z").as_deref(),
            Some("(z/2 - 1/2)^(1/3)")
        )
    }
    #[test]
    fn inverse_exp() {
        assert_eq!(solve("exp(k*t)", "t", "2").as_deref(), Some("ln(2)/k"))
    }
    #[test]
    fn inverse_sqrt() {
        assert_eq!(solve("sqrt(x)", "x", "r").as_deref(), Some("r^2"))
    }
    #[test]
    fn inverse_collects_coefficients() {
        assert_eq!(
            solve("(1 - eps)*q2 + q1", "q2", "y").as_deref(),
            Some("(y - q1)/(1 - eps)")
        )
    }
    #[test]
    fn inverse_common_function() {
        assert_eq!(
            solve("a*sin(x) + b*sin(x)", "x", "r").as_deref(),
            Some("asin(r/(a + b))")
        )
    }
    #[test]
    fn not_invertible_square() {
        assert_eq!(solve("x^2", "x", "r"), None)
    }
    #[test]
    fn occurs_twice() {
        assert_eq!(solve("x + sin(x)", "x", "r"), None)
    }
    #[test]
    fn absent() {
        assert_eq!(solve("y", "x", "r"), None)
    }
}
