//! Writes a two-panel figure (SVG + PNG) and a walking GIF to a temporary directory:
//! `cargo run -p viz --example demo [OUT_DIR]`.

use std::f64::consts::PI;

use viz::{AnimationOptions, Figure, Plot, Series, StickFrame};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = std::env::args_os()
        .nth(1)
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|| std::env::temp_dir().join("viz-demo"));
    let t: Vec<f64> = (0..=200).map(|i| 0.7 * i as f64 / 200.0).collect();
    let q1 = Series::from_fn("q1", &t, |t| 0.35 - t);
    let q2 = Series::from_fn("q2", &t, |t| -2.0 * (0.35 - t) + 0.2 * (PI * t / 0.7).sin());
    let mut h = Series::from_fn("h", &t, |t| 0.06 * (PI * t / 0.7).sin() - 1e-3);
    h.y[110..120].fill(f64::NAN); // a gap in the data breaks the line
    let angles = Plot::new("joint angles", "t [s]", "angle [rad]")
        .with_series(q1)
        .with_series(q2);
    let heel = Plot::new("heel height", "t [s]", "h [m]")
        .with_series(h)
        .with_hline(0.0, "h >= 0")
        .with_vline(0.35, "mid-step");
    let fig = Figure::new("demo stage", vec![angles, heel], 2);
    std::fs::create_dir_all(&dir)?;
    std::fs::write(dir.join("demo.svg"), fig.to_svg())?;
    let (w, h) = fig.default_size();
    std::fs::write(dir.join("demo.png"), fig.to_png(w, h)?)?;

    // A compass gait: legs of length 1 swinging through, three steps of 0.7 s.
    let (leg, half) = (1.0, 0.3f64);
    let mut frames = Vec::new();
    for step in 0..3 {
        let foot = step as f64 * 2.0 * leg * half.sin();
        for i in 0..=70 {
            let s = i as f64 / 70.0;
            let th = half - 2.0 * half * s; // stance angle from vertical
            let hip = [foot - leg * th.sin(), leg * th.cos()];
            let sw = [
                hip[0] + leg * (-th).sin(),
                hip[1] - leg * th.cos() + 0.05 * (PI * s).sin(),
            ];
            frames.push(StickFrame::biped(
                step as f64 * 0.7 + s * 0.7,
                [foot, 0.0],
                hip,
                sw,
            ));
        }
    }
    let opts = AnimationOptions {
        title: "compass gait".into(),
        ..AnimationOptions::default()
    };
    std::fs::write(dir.join("demo.gif"), viz::animate_gif(&frames, &opts)?)?;
    println!(
        "wrote {0}/demo.svg, {0}/demo.png, {0}/demo.gif",
        dir.display()
    );
    Ok(())
}
