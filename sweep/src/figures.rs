//! The sweep's maps: for a 2-D grid, heatmaps of the verified region, the
//! cost of transport, the period `T` and the largest |Floquet multiplier|
//! open loop and under flat tracking (all but the first on verified points
//! only); for a 1-D grid, the same as line plots. Higher dimensions get none.

use crate::grid::Grid;
use crate::row::Row;
use viz::{ColorScale, Figure, Heatmap, Plot, Series};

/// A figure to write: heatmap or line plots.
pub enum Map {
    /// 2-D.
    Heat(Heatmap),
    /// 1-D.
    Lines(Figure),
}

impl Map {
    /// Write `dir/stem.{svg,png}` (atomically, through the `output` crate).
    pub fn write(&self, dir: &std::path::Path, stem: &str) -> Result<(), ::output::OutputError> {
        match self {
            Map::Heat(h) => ::output::write_figure(dir, stem, h),
            Map::Lines(f) => ::output::write_figure(dir, stem, f),
        }
        .map(|_| ())
    }
}

/// Axes of a 2-D map: cell centres and labels (by default the grid's own).
#[derive(Clone, Debug)]
pub struct MapAxes {
    /// Centres along x (first axis).
    pub x: Vec<f64>,
    /// Centres along y (second axis).
    pub y: Vec<f64>,
    /// Label of x.
    pub x_label: String,
    /// Label of y.
    pub y_label: String,
}

impl MapAxes {
    /// The grid's own axes (2-D grids only).
    pub fn of(grid: &Grid) -> Option<Self> {
        (grid.dim() == 2).then(|| Self {
            x: grid.axes[0].values(),
            y: grid.axes[1].values(),
            x_label: grid.axes[0].name.clone(),
            y_label: grid.axes[1].name.clone(),
        })
    }
}

/// Per point: the value `f(row)` (NaN where the row is missing).
fn column(grid: &Grid, rows: &[Row], f: impl Fn(&Row) -> f64) -> Vec<f64> {
    let mut v = vec![f64::NAN; grid.len()];
    for r in rows {
        if r.index < v.len() {
            v[r.index] = f(r);
        }
    }
    v
}

fn on_verified(f: fn(&Row) -> f64) -> impl Fn(&Row) -> f64 {
    move |r: &Row| if r.verified { f(r) } else { f64::NAN }
}

/// Verified region, cost of transport and `T` as heatmaps over `axes`,
/// with `marks`.
pub fn heatmaps(
    grid: &Grid,
    rows: &[Row],
    axes: &MapAxes,
    marks: &[(f64, f64, String)],
) -> Vec<(String, Map)> {
    let heat = |title: &str, values: Vec<f64>, scale: ColorScale| {
        Map::Heat(Heatmap {
            title: title.to_string(),
            x_label: axes.x_label.clone(),
            y_label: axes.y_label.clone(),
            x: axes.x.clone(),
            y: axes.y.clone(),
            values,
            scale,
            marks: marks.to_vec(),
        })
    };
    let n = rows.len();
    let nv = rows.iter().filter(|r| r.verified).count();
    vec![
        (
            "map_verified".into(),
            heat(
                &format!("final stage verified: {nv} of {n} points"),
                column(grid, rows, |r| f64::from(u8::from(r.verified))),
                ColorScale::Categories(vec![
                    ("not verified".into(), [205, 80, 70]),
                    ("verified".into(), [60, 150, 90]),
                ]),
            ),
        ),
        (
            "map_cost_of_transport".into(),
            heat(
                "cost of transport (verified points)",
                column(grid, rows, on_verified(|r| r.cost_of_transport)),
                ColorScale::Continuous {
                    label: "int u^2 dt / L".into(),
                    log: true,
                },
            ),
        ),
        (
            "map_period".into(),
            heat(
                "step period T (verified points)",
                column(grid, rows, on_verified(|r| r.period)),
                ColorScale::Continuous {
                    label: "T".into(),
                    log: false,
                },
            ),
        ),
        (
            "map_open_loop_rho".into(),
            heat(
                "open loop: largest |Floquet multiplier| (verified points)",
                column(grid, rows, |r| r.open_loop_rho),
                ColorScale::Continuous {
                    label: "rho (> 1: unstable)".into(),
                    log: true,
                },
            ),
        ),
        (
            "map_tracking_rho".into(),
            heat(
                "flat tracking (poles -4): largest |Floquet multiplier|",
                column(grid, rows, |r| r.tracking_rho),
                ColorScale::Continuous {
                    label: "rho (< 1: stable)".into(),
                    log: true,
                },
            ),
        ),
    ]
}

/// The maps of a sweep (2-D: heatmaps, 1-D: line plots, else none).
pub fn maps(grid: &Grid, rows: &[Row], marks: &[(f64, f64, String)]) -> Vec<(String, Map)> {
    if let Some(axes) = MapAxes::of(grid) {
        return heatmaps(grid, rows, &axes, marks);
    }
    if grid.dim() != 1 {
        return Vec::new();
    }
    let name = &grid.axes[0].name;
    let x = grid.axes[0].values();
    let line = |title: &str, y: &str, v: Vec<f64>| {
        Plot::new(title, name.as_str(), y).with_series(Series::new(y, x.clone(), v))
    };
    let fig = Figure::new(
        format!("sweep over {name}"),
        vec![
            line(
                "final stage verified (1) or not (0)",
                "verified",
                column(grid, rows, |r| f64::from(u8::from(r.verified))),
            ),
            line(
                "cost of transport (verified points)",
                "int u^2 dt / L",
                column(grid, rows, on_verified(|r| r.cost_of_transport)),
            ),
            line(
                "step period T (verified points)",
                "T",
                column(grid, rows, on_verified(|r| r.period)),
            ),
            line(
                "open loop: largest |Floquet multiplier|",
                "rho",
                column(grid, rows, |r| r.open_loop_rho),
            ),
            line(
                "flat tracking (poles -4): largest |Floquet multiplier|",
                "rho",
                column(grid, rows, |r| r.tracking_rho),
            ),
        ],
        3,
    );
    vec![("map_lines".into(), Map::Lines(fig))]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Axis;

    fn fake_rows(grid: &Grid) -> Vec<Row> {
        (0..grid.len())
            .map(|k| {
                let mut r = Row::error(k, grid.values(k), grid.dir_name(k), "x");
                if k % 2 == 1 {
                    r.verified = true;
                    r.open_loop_rho = 4.0 + k as f64;
                    r.tracking_rho = 0.1 * k as f64;
                }
                r
            })
            .collect()
    }

    #[test]
    fn stability_maps_show_each_points_largest_multiplier() {
        let grid = Grid::new(vec![
            Axis::parse("eps=0.06:0.07:2").unwrap(),
            Axis::parse("q1_minus_fixed=-0.1:-0.09:2").unwrap(),
        ])
        .unwrap();
        let rows = fake_rows(&grid);
        let all = maps(&grid, &rows, &[]);
        let get = |stem: &str| match all.iter().find(|(s, _)| s == stem) {
            Some((_, Map::Heat(h))) => h.values.clone(),
            _ => panic!("no heatmap {stem}"),
        };
        let (ol, tr) = (get("map_open_loop_rho"), get("map_tracking_rho"));
        for (k, r) in rows.iter().enumerate() {
            if r.verified {
                assert_eq!(ol[k], r.open_loop_rho);
                assert_eq!(tr[k], r.tracking_rho);
            } else {
                assert!(ol[k].is_nan() && tr[k].is_nan());
            }
        }
        // 1-D: the same as line plots beside the other three.
        let line = Grid::new(vec![Axis::parse("eps=0.06:0.09:4").unwrap()]).unwrap();
        let rows1 = fake_rows(&line);
        match &maps(&line, &rows1, &[])[..] {
            [(stem, Map::Lines(f))] => {
                assert_eq!(stem, "map_lines");
                assert_eq!(f.panels.len(), 5);
            }
            _ => panic!("one line figure expected"),
        }
    }
}
