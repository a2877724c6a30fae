//! Running a sweep: the needed points of the [`Schedule`] on a rayon pool,
//! each started as soon as its predecessor's seed exists, completed points
//! skipped, and a stop flag (Ctrl-C) honoured between points.

use crate::error::SweepError;
use crate::order::{Schedule, Shard};
use crate::output::Manifest;
use crate::point::{self, Seed};
use crate::row::Row;
use crate::spec::Spec;
use crate::stability;
use crate::store::{self, PointFile, Saved};
use model_dsl::runtime::Model;
use std::path::Path;
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// How to run.
#[derive(Clone, Debug, Default)]
pub struct RunOptions {
    /// Worker threads (`None`: rayon's default, all cores).
    pub jobs: Option<usize>,
    /// Run only this slice.
    pub shard: Option<Shard>,
    /// Write the report-style figures of every point's stages too.
    pub figures: bool,
    /// Recorded in `sweep.json`.
    pub provenance: crate::output::Provenance,
    /// Where the model came from: with it, every point's `stageK.json` holds
    /// its gait record (schema 2), readable by `flatwalk stability`.
    pub model_ref: Option<planner::ModelRef>,
}

/// Told about progress (the CLI draws a bar).
pub trait Observer: Sync {
    /// `todo` points will run; `skipped` were complete already.
    fn begin(&self, todo: usize, skipped: usize);
    /// A point finished (`describe`: its values).
    fn point(&self, row: &Row, describe: &str);
    /// Stopping early: points still running will finish.
    fn stopping(&self);
    /// All done.
    fn end(&self);
}

/// An observer that says nothing.
pub struct Quiet;

impl Observer for Quiet {
    fn begin(&self, _: usize, _: usize) {}
    fn point(&self, _: &Row, _: &str) {}
    fn stopping(&self) {}
    fn end(&self) {}
}

/// What a run did.
#[derive(Clone, Debug)]
pub struct Summary {
    /// Rows of the owned points that are complete, in point order.
    pub rows: Vec<Row>,
    /// Points this run owns (all, or its shard's).
    pub owned: usize,
    /// Points planned by this run (ancestors of other shards included).
    pub planned: usize,
    /// Points found complete and skipped.
    pub skipped: usize,
    /// Every owned point is complete.
    pub complete: bool,
    /// Wall time.
    pub wall: Duration,
}

struct Ctx<'a, M> {
    spec: &'a Spec,
    model: &'a M,
    out: &'a Path,
    id: String,
    children: Vec<Vec<usize>>,
    needed: Vec<bool>,
    stored: Vec<Option<PointFile>>,
    rows: Mutex<Vec<Option<Row>>>,
    errors: Mutex<Vec<SweepError>>,
    planned: Mutex<usize>,
    stop: &'a AtomicBool,
    abort: AtomicBool,
    obs: &'a dyn Observer,
    figures: bool,
    model_ref: Option<planner::ModelRef>,
}

impl<M: Model + Clone + Send> Ctx<'_, M> {
    /// Plan one point by the spec's transcription.
    fn plan(
        &self,
        model: &M,
        settings: &planner::PlanSettings,
        seed: Option<&Seed>,
    ) -> Result<point::PointResult, String> {
        match &self.spec.collocation {
            Some(c) if model_dsl::runtime::flat_class::is_vector(model) => {
                point::run_point_flat_vector(model, c, seed).map_err(|e| e.to_string())
            }
            Some(c) => point::run_point_collocation(model, c, seed).map_err(|e| e.to_string()),
            None => {
                let flat = point::run_point(model, settings, seed).map_err(|e| e.to_string());
                match &self.spec.retry {
                    Some(retry) => point::retry_by_collocation(model, settings, retry, seed, flat),
                    None => flat,
                }
            }
        }
    }

    /// The flat settings in `model`'s units, as the planner reads them
    /// ([`planner::PlanSettings::for_model`]); unchanged for collocation or
    /// a model that is not flat (whose plan then fails with its reason).
    fn in_model_units(&self, model: &M, settings: planner::PlanSettings) -> planner::PlanSettings {
        if self.spec.collocation.is_some() {
            return settings;
        }
        settings.for_model(model).unwrap_or(settings)
    }

    /// The gait record of every kept stage (none without a model reference).
    fn records(
        &self,
        model: &M,
        settings: &planner::PlanSettings,
        r: &point::PointResult,
    ) -> Vec<(String, planner::GaitRecord)> {
        let Some(base) = &self.model_ref else {
            return Vec::new();
        };
        let mref = planner::ModelRef {
            parameters: model.parameters().into_iter().collect(),
            ..base.clone()
        };
        let flat = r.stages.iter().map(|s| {
            (
                s.stage.index().to_string(),
                planner::GaitRecord::from_flat(mref.clone(), settings, s),
            )
        });
        let colloc = r.collocation.iter().map(|s| {
            (
                s.label().to_string(),
                planner::GaitRecord::from_collocation(mref.clone(), s),
            )
        });
        flat.chain(colloc).collect()
    }

    /// Plan (or load) point `k` from `seed`; returns the seed it hands on.
    fn visit(&self, k: usize, seed: Option<&Seed>) -> Option<Option<Seed>> {
        if let Some(p) = &self.stored[k] {
            return Some(p.seed.clone());
        }
        if self.stop.load(Ordering::SeqCst) || self.abort.load(Ordering::SeqCst) {
            return None;
        }
        let grid = &self.spec.grid;
        let (values, dir) = (grid.values(k), grid.dir_name(k));
        let (row, result, settings, seed_out) = match self.spec.point(self.model, k) {
            Err(e) => (
                Row::error(k, values, dir, &e.to_string()),
                None,
                None,
                seed.cloned(),
            ),
            // The flat settings in this point's model units, as the planner reads
            // them (a model that is not flat fails in the plan with its reason).
            Ok((model, settings)) => {
                let settings = self.in_model_units(&model, settings);
                match self.plan(&model, &settings, seed) {
                    Ok(mut r) => {
                        let t0 = Instant::now();
                        let stab = stability::of_point(&model, &settings, &r);
                        r.time += t0.elapsed();
                        let row = Row::new(k, values, dir, &r, stab.row_figures());
                        let s = r.seed_out(k, seed);
                        let records = self.records(&model, &settings, &r);
                        let saved = Saved {
                            result: r,
                            stability: stab,
                            parameters: model.parameters(),
                            names: (model.coordinates(), model.inputs()),
                            records,
                        };
                        (row, Some(saved), Some(settings), s)
                    }
                    Err(e) => (
                        Row::error(k, values, dir, &e.to_string()),
                        None,
                        Some(settings),
                        seed.cloned(),
                    ),
                }
            }
        };
        let file = PointFile {
            spec_id: self.id.clone(),
            row: row.clone(),
            seed: seed_out.clone(),
        };
        let settings = settings.unwrap_or_else(|| self.spec.settings.clone());
        if let Err(e) = store::save(self.out, &settings, result.as_ref(), &file, self.figures) {
            self.abort.store(true, Ordering::SeqCst);
            self.errors
                .lock()
                .unwrap_or_else(|p| p.into_inner())
                .push(e);
            return None;
        }
        *self.planned.lock().unwrap_or_else(|p| p.into_inner()) += 1;
        self.obs.point(&row, &self.spec.describe(k));
        self.rows.lock().unwrap_or_else(|p| p.into_inner())[k] = Some(row);
        Some(seed_out)
    }
}

fn task<'s, M: Model + Clone + Send>(
    scope: &rayon::Scope<'s>,
    ctx: &'s Ctx<'s, M>,
    k: usize,
    seed: Option<Seed>,
) {
    let Some(out) = ctx.visit(k, seed.as_ref()) else {
        return;
    };
    for &c in &ctx.children[k] {
        if ctx.needed[c] {
            let s = out.clone();
            scope.spawn(move |sc| task(sc, ctx, c, s));
        }
    }
}

/// Run `spec` on `model` into `out` (resuming what is there) and write
/// `sweep.csv`, `sweep.json` and the maps; `stop` set (by Ctrl-C) means:
/// start no new point (what is done is kept and written).
pub fn run<M: Model + Clone + Send>(
    spec: &Spec,
    model: &M,
    out: &Path,
    opts: &RunOptions,
    stop: &AtomicBool,
    obs: &dyn Observer,
) -> Result<Summary, SweepError> {
    let t0 = Instant::now();
    let id = spec.id();
    crate::output::check_folder(out, spec)?;
    std::fs::create_dir_all(store::points_dir(out)).map_err(SweepError::io(out))?;
    // One run per folder at a time (an OS advisory lock, released at exit).
    let lock_path = out.join(".sweep.lock");
    let lock = std::fs::File::options()
        .create(true)
        .truncate(false)
        .write(true)
        .open(&lock_path)
        .map_err(SweepError::io(&lock_path))?;
    lock.try_lock().map_err(|e| match e {
        std::fs::TryLockError::WouldBlock => SweepError::Mismatch {
            dir: out.to_path_buf(),
            reason:
                "another flatwalk sweep is writing this folder; wait for it or choose another --out"
                    .into(),
        },
        std::fs::TryLockError::Error(source) => SweepError::Io {
            path: lock_path.clone(),
            source,
        },
    })?;
    store::clean_temps(out);
    let mut manifest = Manifest::new(spec, opts.shard, 0, &[]);
    manifest.provenance = opts.provenance.clone();
    let sched = Schedule::new(&spec.grid, spec.chain(), spec.base_of_chain(model));
    let owned = sched.owned(opts.shard);
    manifest.points_owned = owned.len();
    manifest.complete = false;
    manifest.write(out)?;
    let need_list = sched.needed(&owned);
    let mut needed = vec![false; sched.len()];
    let mut stored: Vec<Option<PointFile>> = vec![None; sched.len()];
    for &k in &need_list {
        needed[k] = true;
        stored[k] = store::load(out, &spec.grid, &id, k);
    }
    let skipped = need_list.iter().filter(|&&k| stored[k].is_some()).count();
    let mut rows: Vec<Option<Row>> = vec![None; sched.len()];
    for &k in &need_list {
        rows[k] = stored[k].as_ref().map(|p| p.row.clone());
    }
    obs.begin(need_list.len() - skipped, skipped);
    let ctx = Ctx {
        spec,
        model,
        out,
        id,
        children: sched.children(),
        needed,
        stored,
        rows: Mutex::new(rows),
        errors: Mutex::new(Vec::new()),
        planned: Mutex::new(0),
        stop,
        abort: AtomicBool::new(false),
        obs,
        figures: opts.figures,
        model_ref: opts.model_ref.clone(),
    };
    let mut pool = rayon::ThreadPoolBuilder::new();
    if let Some(j) = opts.jobs {
        pool = pool.num_threads(j.max(1));
    }
    let pool = pool
        .build()
        .map_err(|e| SweepError::Output(format!("thread pool: {e}")))?;
    pool.scope(|s| {
        for &k in &need_list {
            if sched.pred[k].is_none() {
                let ctx = &ctx;
                s.spawn(move |sc| task(sc, ctx, k, None));
            }
        }
    });
    if stop.load(Ordering::SeqCst) {
        obs.stopping();
    }
    obs.end();
    if let Some(e) = ctx
        .errors
        .into_inner()
        .unwrap_or_default()
        .into_iter()
        .next()
    {
        return Err(e);
    }
    let rows = ctx.rows.into_inner().unwrap_or_default();
    let kept: Vec<Row> = owned.iter().filter_map(|&k| rows[k].clone()).collect();
    manifest.wall_s = t0.elapsed().as_secs_f64();
    crate::output::write_results(out, &mut manifest, &kept)?;
    Ok(Summary {
        complete: kept.len() == owned.len(),
        owned: owned.len(),
        planned: ctx.planned.into_inner().unwrap_or_default(),
        skipped,
        rows: kept,
        wall: t0.elapsed(),
    })
}
