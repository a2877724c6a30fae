//! A structural total order on expressions, independent of insertion
//! history, so canonical forms print the same in every arena.

use crate::expr::node::{Id, Node};
use crate::expr::nodes::Nodes;
use std::cmp::Ordering;

fn rank(n: &Node) -> u8 {
    match n {
        Node::Num(_) => 0,
        Node::Float(_) => 1,
        Node::Sym(_) => 2,
        Node::Func(..) => 3,
        Node::Pow(..) => 4,
        Node::Mul(_) => 5,
        Node::Add(_) => 6,
    }
}

/// Compare names naturally: `q2 < q10`, then alphabetically; the constant
/// `pi` after every other symbol (`q1 + q2 - pi`).
fn natural(a: &str, b: &str) -> Ordering {
    let pi = (a == "pi").cmp(&(b == "pi"));
    if pi != Ordering::Equal {
        return pi;
    }
    let split = |s: &str| {
        let i = s.trim_end_matches(|c: char| c.is_ascii_digit()).len();
        let (base, digits) = s.split_at(i);
        (base.to_string(), digits.parse::<u64>().ok())
    };
    let (ba, da) = split(a);
    let (bb, db) = split(b);
    ba.cmp(&bb).then(da.cmp(&db)).then(a.cmp(b))
}

/// Structural order of two expressions.
pub(crate) fn cmp(a: &Nodes, x: Id, y: Id) -> Ordering {
    if x == y {
        return Ordering::Equal;
    }
    let (nx, ny) = (a.node(x), a.node(y));
    match (nx, ny) {
        (Node::Num(p), Node::Num(q)) => p.cmp(q),
        (Node::Float(p), Node::Float(q)) => p.cmp(q),
        (Node::Sym(p), Node::Sym(q)) => natural(p, q),
        (Node::Func(f, p), Node::Func(g, q)) => f.cmp(g).then_with(|| cmp(a, *p, *q)),
        (Node::Pow(b, e), Node::Pow(c, f)) => cmp(a, *b, *c).then_with(|| cmp(a, *e, *f)),
        (Node::Mul(p), Node::Mul(q)) | (Node::Add(p), Node::Add(q)) => {
            for (u, v) in p.iter().zip(q) {
                let o = cmp(a, *u, *v);
                if o != Ordering::Equal {
                    return o;
                }
            }
            p.len().cmp(&q.len())
        }
        _ => rank(nx).cmp(&rank(ny)),
    }
}
