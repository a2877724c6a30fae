//! The hand-derived reference biped2 and the derived `models::Biped2` agree.

use model_dsl::runtime::Model;
use planner::ReferenceBiped2;

/// A small deterministic generator (no extra dependency).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        lo + (hi - lo) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
    }
}

fn close(a: f64, b: f64, what: &str) {
    assert!(
        (a - b).abs() <= 1e-10 * (1.0 + a.abs().max(b.abs())),
        "{what}: reference {a} vs derived {b}"
    );
}

#[test]
fn agree_at_random_states() {
    let r = ReferenceBiped2::default();
    let d = models::Biped2::default();
    assert_eq!(d.parameters(), r.parameters());
    let mut g = Lcg(7);
    for _ in 0..200 {
        let q = [g.next(-0.8, 0.8), g.next(2.0, 4.2)];
        let dq = [g.next(-2.0, 2.0), g.next(-3.0, 3.0)];
        let ddq = [g.next(-2.0, 2.0), g.next(-3.0, 3.0)];
        for (a, b) in r.mass_matrix(&q).iter().zip(d.mass_matrix(&q)) {
            close(*a, b, "D");
        }
        for (a, b) in r.bias(&q, &dq).iter().zip(d.bias(&q, &dq)) {
            close(*a, b, "bias");
        }
        close(r.kinetic_energy(&q, &dq), d.kinetic_energy(&q, &dq), "T");
        let (fr, fd) = (r.swing_foot(&q), d.swing_foot(&q));
        close(fr[0], fd[0], "foot x");
        close(fr[1], fd[1], "foot z");
        let (gr, gd) = (
            r.ground_reaction(&q, &dq, &ddq),
            d.ground_reaction(&q, &dq, &ddq),
        );
        close(gr[0], gd[0], "F_T");
        close(gr[1], gd[1], "N");
        let (yr, yd) = (
            r.flat_derivatives(&q, &dq).unwrap(),
            d.flat_derivatives(&q, &dq).unwrap(),
        );
        for k in 0..4 {
            close(yr[k], yd[k], "flat derivatives");
        }
        let y = [yr[0], yr[1], yr[2], yr[3], g.next(-1.0, 1.0)];
        let (pr, pd) = (r.flat_inverse(&y).unwrap(), d.flat_inverse(&y).unwrap());
        for i in 0..2 {
            close(pr.q[i], pd.q[i], "q");
            close(pr.dq[i], pd.dq[i], "dq");
            close(pr.ddq[i], pd.ddq[i], "ddq");
        }
        close(pr.u[0], pd.u[0], "u");
        // Impact on the switching surface.
        let q1 = g.next(-0.6, -0.05);
        let qs = [q1, std::f64::consts::PI - 2.0 * q1];
        let (ir, id) = (r.impact(&qs, &dq).unwrap(), d.impact(&qs, &dq).unwrap());
        for i in 0..2 {
            close(ir.q_plus[i], id.q_plus[i], "q+");
            close(ir.dq_plus[i], id.dq_plus[i], "dq+");
            close(ir.impulse[i], id.impulse[i], "impulse");
            close(
                ir.trailing_foot_velocity[i],
                id.trailing_foot_velocity[i],
                "trailing foot",
            );
        }
    }
}
