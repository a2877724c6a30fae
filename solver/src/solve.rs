//! Entry point: check the input, scale, initialise, run, unscale.

use std::time::Instant;

use crate::core::{Core, Ctx, Iterate, Obj};
use crate::driver;
use crate::evaluator::Evaluator;
use crate::ipm::Outcome;
use crate::kkt::Backend;
use crate::layout::Layout;
use crate::multipliers::ls_multipliers;
use crate::nlp::{Nlp, NlpRef};
use crate::options::Options;
use crate::solution::{Solution, Stats, Status, WarmStart};

/// Solve `nlp`, optionally from a primal-dual `warm` start. Never panics on a
/// user's problem: every failure is a [`Status`].
pub fn solve<N: Nlp + ?Sized>(nlp: &N, options: &Options, warm: Option<&WarmStart>) -> Solution {
    let nlp = NlpRef(nlp);
    solve_dyn(&nlp, options, warm)
}

fn failed(nlp: &dyn Nlp, x: Vec<f64>, status: Status, stats: Stats) -> Solution {
    let (n, m) = (nlp.n_vars(), nlp.n_cons());
    Solution {
        status,
        x,
        objective: f64::NAN,
        g: vec![f64::NAN; m],
        lambda: vec![0.0; m],
        z_l: vec![0.0; n],
        z_u: vec![0.0; n],
        stats,
        log: Vec::new(),
    }
}

/// Dimension and bound checks.
fn check_input(nlp: &dyn Nlp, warm: Option<&WarmStart>) -> Result<(), String> {
    let (n, m) = (nlp.n_vars(), nlp.n_cons());
    let (xl, xu) = nlp.var_bounds();
    let (gl, gu) = nlp.con_bounds();
    if xl.len() != n || xu.len() != n {
        return Err(format!(
            "variable bounds have lengths {}, {}; expected {n}",
            xl.len(),
            xu.len()
        ));
    }
    if gl.len() != m || gu.len() != m {
        return Err(format!(
            "constraint bounds have lengths {}, {}; expected {m}",
            gl.len(),
            gu.len()
        ));
    }
    for (what, l, u) in [("variable", &xl, &xu), ("constraint", &gl, &gu)] {
        if let Some(i) = (0..l.len()).find(|&i| l[i].is_nan() || u[i].is_nan() || l[i] > u[i]) {
            return Err(format!("{what} {i} has bounds [{}, {}]", l[i], u[i]));
        }
        if let Some(i) = (0..l.len()).find(|&i| l[i] == f64::INFINITY || u[i] == f64::NEG_INFINITY)
        {
            return Err(format!("{what} {i} has an infeasible infinite bound"));
        }
    }
    let x0 = warm.map_or_else(|| nlp.initial_point(), |w| w.x.clone());
    if x0.len() != n || x0.iter().any(|v| !v.is_finite()) {
        return Err(format!("start point must have {n} finite entries"));
    }
    if let Some(w) = warm
        && (w.lambda.len() != m || w.z_l.len() != n || w.z_u.len() != n)
    {
        return Err("warm start multipliers have wrong lengths".into());
    }
    Ok(())
}

fn solve_dyn(nlp: &dyn Nlp, opt: &Options, warm: Option<&WarmStart>) -> Solution {
    let start = Instant::now();
    let x_init = nlp.initial_point();
    if let Err(e) = opt.validate() {
        return failed(
            nlp,
            x_init,
            Status::InvalidInput(e.to_string()),
            Stats::default(),
        );
    }
    if let Err(e) = check_input(nlp, warm) {
        return failed(nlp, x_init, Status::InvalidInput(e), Stats::default());
    }
    let (n, m) = (nlp.n_vars(), nlp.n_cons());
    let (xl, xu) = nlp.var_bounds();
    let (gl, gu) = nlp.con_bounds();
    let keep: Vec<bool> = (0..m)
        .map(|i| gl[i].is_finite() || gu[i].is_finite())
        .collect();
    let mut ev = match Evaluator::new(nlp, &keep) {
        Ok(ev) => ev,
        Err(e) => return failed(nlp, x_init, Status::InvalidInput(e), Stats::default()),
    };
    let rows = ev.rows.clone();
    // Start point strictly inside the (relaxed) variable bounds.
    let mut x0 = warm.map_or_else(|| x_init.clone(), |w| w.x.clone());
    let (k1, k2) = match warm {
        Some(_) => (opt.warm_start_bound_push, opt.warm_start_bound_push),
        None => (opt.bound_push, opt.bound_frac),
    };
    let x_lay = Layout::new(&xl, &xu, &[], &[], opt.bound_relax_factor);
    Core::new(x_lay, Obj::Original).push_inside(&mut x0, k1, k2);
    ev.compute_scaling(&x0, opt.scaling_max_gradient);
    let rs = ev.row_scale.clone();
    let gls: Vec<f64> = rows
        .iter()
        .enumerate()
        .map(|(k, &i)| gl[i] * rs[k])
        .collect();
    let gus: Vec<f64> = rows
        .iter()
        .enumerate()
        .map(|(k, &i)| gu[i] * rs[k])
        .collect();
    let lay = Layout::new(&xl, &xu, &gls, &gus, opt.bound_relax_factor);
    let core = Core::new(lay, Obj::Original);
    let backend = Backend::new(opt, n, rows.len(), ev.hess_pattern(), ev.jac_pattern());
    let mut ctx = Ctx {
        ev,
        opt,
        start,
        iter: 0,
        log: Vec::new(),
        in_restoration: false,
        backend,
    };
    let mut g0 = vec![0.0; rows.len()];
    if ctx.ev.g(&x0, &mut g0).is_err() {
        let stats = ctx.ev.stats.clone();
        return failed(nlp, x0, Status::EvaluationError, stats);
    }
    let mut w = x0.clone();
    for &row in &core.lay.e_row {
        w.push(g0[row]);
    }
    core.push_inside(&mut w, k1, k2);
    let nw = w.len();
    let mut it = Iterate {
        lam: vec![0.0; rows.len()],
        zl: (0..nw)
            .map(|j| if core.has_l[j] { 1.0 } else { 0.0 })
            .collect(),
        zu: (0..nw)
            .map(|j| if core.has_u[j] { 1.0 } else { 0.0 })
            .collect(),
        w,
    };
    let os = ctx.ev.obj_scale;
    if let Some(ws) = warm {
        for (k, &i) in rows.iter().enumerate() {
            it.lam[k] = ws.lambda[i] * os / rs[k];
        }
        let (sl, su) = core.slacks(&it.w);
        let mu0 = opt.mu_init;
        for j in 0..nw {
            let (gl, gu) = if j < n {
                (ws.z_l[j] * os, ws.z_u[j] * os)
            } else {
                let l = it.lam[core.lay.e_row[j - n]];
                ((-l).max(0.0), l.max(0.0))
            };
            if core.has_l[j] {
                it.zl[j] = gl.max((mu0 / sl[j]).min(1.0));
            }
            if core.has_u[j] {
                it.zu[j] = gu.max((mu0 / su[j]).min(1.0));
            }
        }
    } else if let Some(d) = core.eval_derivs(&mut ctx, &it.w) {
        it.lam = ls_multipliers(&mut ctx, &core, &it, &d);
    }
    let res = driver::optimise(&mut ctx, &core, &mut it, opt.mu_init);
    let status = match res.outcome {
        Outcome::Done(s) => s,
        Outcome::Restored | Outcome::NeedsRestoration => Status::RestorationFailed,
    };
    let mut sol = finish(
        nlp,
        ctx,
        &core,
        &it,
        status,
        res.point.as_ref().map(|p| &p.r),
    );
    sol.stats.dual_infeasibility = res.dual_inf;
    sol
}

fn finish(
    nlp: &dyn Nlp,
    mut ctx: Ctx,
    core: &Core,
    it: &Iterate,
    status: Status,
    r: Option<&Vec<f64>>,
) -> Solution {
    let n = core.n();
    let m = nlp.n_cons();
    let os = ctx.ev.obj_scale;
    // The iterate lives in the bounds relaxed by `bound_relax_factor`; report
    // the point projected back onto the original bounds (IPOPT's
    // `honor_original_bounds`), with f and g evaluated there. Without it a
    // linear objective over many active bounds (hs095: five x_j = -1e-8)
    // ends up to ~1e-6 absolute below the true optimum.
    // The projection is kept only when it does not increase the violation of
    // the original constraint bounds (hs109: moving x5 = 252 + 2.5e-6 back to
    // 252 would break an equality by 2e-4).
    let w = &it.w[..n];
    let (xl, xu) = nlp.var_bounds();
    let (gl, gu) = nlp.con_bounds();
    let theta = |g: &[f64]| {
        (0..m)
            .map(|i| (gl[i] - g[i]).max(g[i] - gu[i]).max(0.0))
            .fold(0.0, f64::max)
    };
    let x = w.to_vec();
    let objective = ctx.ev.f_unscaled(&x).unwrap_or(f64::NAN);
    let g = ctx.ev.g_unscaled(&x).unwrap_or_else(|_| vec![f64::NAN; m]);
    let projected: Vec<f64> = (0..n).map(|j| w[j].max(xl[j]).min(xu[j])).collect();
    let (x, objective, g) = match (ctx.ev.f_unscaled(&projected), ctx.ev.g_unscaled(&projected)) {
        (Ok(fp), Ok(gp)) if fp.is_finite() && theta(&gp) <= theta(&g) => (projected, fp, gp),
        _ => (x, objective, g),
    };
    let mut lambda = vec![0.0; m];
    for (k, &i) in ctx.ev.rows.iter().enumerate() {
        lambda[i] = it.lam[k] * ctx.ev.row_scale[k] / os;
    }
    let z_l: Vec<f64> = it.zl[..n].iter().map(|z| z / os).collect();
    let z_u: Vec<f64> = it.zu[..n].iter().map(|z| z / os).collect();
    let mut stats = std::mem::take(&mut ctx.ev.stats);
    stats.iterations = ctx.iter;
    stats.sparse_kkt = ctx.backend.is_sparse();
    stats.total_time = ctx.start.elapsed();
    if let Some(r) = r {
        stats.primal_infeasibility = r
            .iter()
            .zip(&ctx.ev.row_scale)
            .fold(0.0f64, |a, (r, s)| a.max(r.abs() / s));
    }
    let (sl, su) = core.slacks(&it.w);
    stats.complementarity = (0..it.w.len())
        .map(|j| {
            let a = if core.has_l[j] { sl[j] * it.zl[j] } else { 0.0 };
            let b = if core.has_u[j] { su[j] * it.zu[j] } else { 0.0 };
            a.max(b) / os
        })
        .fold(0.0, f64::max);
    Solution {
        status,
        x,
        objective,
        g,
        lambda,
        z_l,
        z_u,
        stats,
        log: ctx.log,
    }
}
