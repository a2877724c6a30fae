//! End-to-end checks of the three outputs: SVG structure, PNG decoding, GIF frame counts.

use viz::{
    AnimationOptions, Camera, Figure, Part, Plot, Series, StickFrame, StickSegment, VizError,
    animate_gif,
};

fn figure() -> Figure {
    let t: Vec<f64> = (0..=100).map(|i| i as f64 * 0.007).collect();
    let mut q2 = Series::from_fn("q2 <&>", &t, |t| -0.7 + 2.0 * t);
    q2.y[40] = f64::NAN;
    q2.y[41] = f64::NAN;
    let p1 = Plot::new("Joint angles", "t", "q")
        .with_series(Series::from_fn("q1", &t, |t| 0.35 - t))
        .with_series(q2);
    let p2 = Plot::new("Heel height", "t", "h")
        .with_series(Series::from_fn("h", &t, |t| 0.05 * (t * 4.5).sin() - 1e-3))
        .with_hline(0.0, "h = 0")
        .with_vline(0.35, "switch");
    Figure::new("stage 3 \"verified\"", vec![p1, p2], 2)
}

/// A minimal XML well-formedness check: balanced tags, quoted attributes, known entities.
fn check_xml(doc: &str) -> Vec<String> {
    let mut stack: Vec<String> = Vec::new();
    let mut names = Vec::new();
    let mut rest = doc;
    while let Some(lt) = rest.find('<') {
        check_text(&rest[..lt]);
        let gt = rest[lt..].find('>').expect("unterminated tag") + lt;
        let tag = &rest[lt + 1..gt];
        rest = &rest[gt + 1..];
        if let Some(name) = tag.strip_prefix('/') {
            assert_eq!(stack.pop().as_deref(), Some(name), "mismatched </{name}>");
            continue;
        }
        let self_closing = tag.ends_with('/');
        let body = tag.trim_end_matches('/');
        let name = body
            .split_whitespace()
            .next()
            .expect("empty tag")
            .to_string();
        assert!(
            name.chars().all(|c| c.is_ascii_alphanumeric()),
            "bad tag name {name}"
        );
        // Attributes: name="value" pairs, values without raw '<' or '"'.
        let mut attrs = body[name.len()..].trim();
        while !attrs.is_empty() {
            let eq = attrs
                .find("=\"")
                .unwrap_or_else(|| panic!("bad attribute in <{tag}>"));
            let key = &attrs[..eq];
            assert!(
                key.chars()
                    .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == ':'),
                "key {key}"
            );
            let end = attrs[eq + 2..].find('"').expect("unterminated value") + eq + 2;
            check_text(&attrs[eq + 2..end]);
            attrs = attrs[end + 1..].trim_start();
        }
        names.push(name.clone());
        if !self_closing {
            stack.push(name);
        }
    }
    check_text(rest);
    assert!(stack.is_empty(), "unclosed tags {stack:?}");
    names
}

fn check_text(s: &str) {
    assert!(
        !s.contains('<') && !s.contains('>'),
        "raw angle bracket in {s:?}"
    );
    let mut r = s;
    while let Some(i) = r.find('&') {
        let ent = &r[i..r[i..].find(';').expect("bare &") + i + 1];
        assert!(
            ["&amp;", "&lt;", "&gt;", "&quot;", "&apos;"].contains(&ent),
            "entity {ent}"
        );
        r = &r[i + 1..];
    }
    assert!(
        !s.contains("NaN") && !s.contains("inf"),
        "non-finite number in {s:?}"
    );
}

#[test]
fn svg_is_well_formed_and_breaks_lines_at_nan() {
    let fig = figure();
    let svg = fig.to_svg();
    let names = check_xml(&svg);
    assert_eq!(names[0], "svg");
    assert!(svg.contains("q2 &lt;&amp;&gt;") && svg.contains("&quot;verified&quot;"));
    // q2 (second colour) is drawn as two runs around its NaN gap, plus its legend swatch.
    let q2_color = "stroke=\"#e67814\"";
    let q2_lines = svg
        .lines()
        .filter(|l| l.starts_with("<polyline") && l.contains(q2_color))
        .count();
    assert_eq!(q2_lines, 2 + 1, "two runs of q2 and its legend swatch");
    assert_eq!(svg.matches("stroke-dasharray").count(), 2);
    for text in [
        "Joint angles",
        "Heel height",
        "h = 0",
        "switch",
        ">t<",
        ">q1<",
    ] {
        assert!(svg.contains(text), "missing {text}");
    }
}

#[test]
fn png_has_requested_size_and_content() {
    let fig = figure();
    for (w, h) in [(640, 300), (1200, 800)] {
        let png = fig.to_png(w, h).unwrap();
        let pm = tiny_skia::Pixmap::decode_png(&png).unwrap();
        assert_eq!((pm.width(), pm.height()), (w, h));
        let px = pm.pixels();
        let ink = px
            .iter()
            .filter(|p| p.red() < 200 || p.green() < 200 || p.blue() < 200)
            .count();
        assert!(
            ink > px.len() / 100,
            "too little drawn: {ink} of {}",
            px.len()
        );
        // The first series colour (blue) appears.
        let blue = px
            .iter()
            .filter(|p| p.blue() > 150 && p.red() < 80 && p.green() < 120)
            .count();
        assert!(blue > 50, "q1 not visible ({blue} px)");
        assert!(ink < px.len() / 2, "mostly ink: {ink}");
    }
}

#[test]
fn bad_figures_are_errors() {
    let mut fig = figure();
    assert!(matches!(fig.to_png(8, 300), Err(VizError::Invalid(_))));
    fig.panels[0].series[0].y.pop();
    let err = fig.to_png(300, 300).unwrap_err().to_string();
    assert!(err.contains("q1"), "{err}");
    // Empty figures and empty panels still render.
    let empty = Figure::new("", vec![Plot::new("nothing", "", "")], 0);
    check_xml(&empty.to_svg());
    assert!(empty.to_png(100, 100).is_ok());
    assert!(Figure::default().to_png(64, 64).is_ok());
    // Extreme magnitudes render without panicking.
    for (a, b) in [
        (-1e300, 1e300),
        (1e-300, 2e-300),
        (1e15, 1e15 + 0.5),
        (f64::MAX, f64::MIN),
    ] {
        let p = Plot::new("x", "t", "y").with_series(Series::new("s", vec![0.0, 1.0], vec![a, b]));
        let fig = Figure::new("", vec![p], 1);
        check_xml(&fig.to_svg());
        assert!(fig.to_png(200, 150).is_ok());
    }
}

#[test]
fn png_size_is_as_asked_and_svg_is_a_document() {
    let pm = tiny_skia::Pixmap::decode_png(&figure().to_png(1600, 700).unwrap()).unwrap();
    assert_eq!((pm.width(), pm.height()), (1600, 700));
    assert!(figure().to_svg().starts_with("<svg"));
}

fn walk(steps: usize, per_step: usize, period: f64) -> Vec<StickFrame> {
    let mut v = Vec::new();
    for k in 0..steps {
        let foot = k as f64 * 0.6;
        for i in 0..per_step {
            let s = i as f64 / per_step as f64;
            let th = 0.3 - 0.6 * s;
            let hip = [foot - th.sin(), th.cos()];
            v.push(StickFrame::biped(
                (k as f64 + s) * period,
                [foot, 0.0],
                hip,
                [hip[0] + th.sin(), hip[1] - th.cos() + 0.05],
            ));
        }
    }
    v
}

fn decode(bytes: &[u8]) -> (u16, u16, Vec<u16>) {
    let mut opts = gif::DecodeOptions::new();
    opts.set_color_output(gif::ColorOutput::Indexed);
    let mut d = opts.read_info(bytes).unwrap();
    let (w, h) = (d.width(), d.height());
    let mut delays = Vec::new();
    while let Some(f) = d.read_next_frame().unwrap() {
        assert_eq!((f.width, f.height), (w, h));
        assert!(f.buffer.iter().any(|&i| i != f.buffer[0]), "blank frame");
        delays.push(f.delay);
    }
    (w, h, delays)
}

#[test]
fn gif_frame_counts() {
    let frames = walk(2, 20, 0.5); // t from 0 to 0.975 s
    let opts = AnimationOptions {
        width: 200,
        height: 120,
        fps: 20,
        ..AnimationOptions::default()
    };
    let (w, h, delays) = decode(&animate_gif(&frames, &opts).unwrap());
    assert_eq!((w, h), (200, 120));
    assert_eq!(
        delays.len(),
        20,
        "0.975 s at 20 fps -> frames at 0, 0.05, .., 0.95"
    );
    assert!(delays.iter().all(|&d| d == 5));
    let slow = AnimationOptions {
        speed: 0.5,
        ..opts.clone()
    };
    assert_eq!(
        decode(&animate_gif(&frames, &slow).unwrap()).2.len(),
        40,
        "0.975 s / 0.025 s + 1"
    );
    let each = AnimationOptions {
        resample: false,
        camera: Camera::FitAll,
        ..opts.clone()
    };
    assert_eq!(decode(&animate_gif(&frames, &each).unwrap()).2.len(), 40);
    let one = animate_gif(&frames[..1], &opts).unwrap();
    assert_eq!(decode(&one).2.len(), 1);
}

#[test]
fn bad_animations_are_errors() {
    let frames = walk(1, 10, 0.5);
    let opts = AnimationOptions::default();
    assert!(animate_gif(&[], &opts).is_err());
    let mut bad = frames.clone();
    bad[3].segments[1].to[1] = f64::NAN;
    assert!(
        animate_gif(&bad, &opts)
            .unwrap_err()
            .to_string()
            .contains("frame 3")
    );
    let mut back = frames.clone();
    back[5].t = -1.0;
    assert!(animate_gif(&back, &opts).is_err());
    for o in [
        AnimationOptions {
            fps: 0,
            ..opts.clone()
        },
        AnimationOptions {
            width: 5,
            ..opts.clone()
        },
        AnimationOptions {
            speed: 0.0,
            ..opts.clone()
        },
        AnimationOptions {
            camera: Camera::FollowHip { width: f64::NAN },
            ..opts.clone()
        },
        AnimationOptions {
            max_frames: 3,
            ..opts.clone()
        },
    ] {
        assert!(
            matches!(animate_gif(&frames, &o), Err(VizError::Invalid(_))),
            "{o:?}"
        );
    }
}

/// A chain of `n` links from the stance foot, folding as it goes, with a dot at each
/// joint and the swing foot at the chain's end.
fn chain(n: usize, frames: usize) -> Vec<StickFrame> {
    (0..frames)
        .map(|i| {
            let s = i as f64 / frames as f64;
            let mut at = [0.2 * s, 0.0];
            let mut segments = Vec::new();
            let mut joints = Vec::new();
            for k in 0..n {
                let a = 0.3 - 0.6 * s + 2.8 * k as f64 / n as f64;
                let to = [at[0] + 0.4 * a.sin(), at[1] + 0.4 * a.cos()];
                let part = if 2 * k < n { Part::Stance } else { Part::Swing };
                segments.push(StickSegment { from: at, to, part });
                joints.push(to);
                at = to;
            }
            let focus = joints[n / 2];
            StickFrame {
                t: 0.04 * i as f64,
                segments,
                masses: joints,
                feet: vec![[0.2 * s, 0.0], at],
                focus,
            }
        })
        .collect()
}

#[test]
fn gifs_of_any_number_of_segments() {
    for n in [1, 3, 6] {
        let frames = chain(n, 25); // t from 0 to 0.96 s
        for camera in [Camera::FitAll, Camera::FollowHip { width: 0.0 }] {
            let opts = AnimationOptions {
                width: 160,
                height: 100,
                fps: 25,
                camera,
                ..AnimationOptions::default()
            };
            let (w, h, delays) = decode(&animate_gif(&frames, &opts).unwrap());
            assert_eq!((w, h), (160, 100));
            assert_eq!(delays.len(), 25, "{n} segments: 0.96 s at 25 fps");
        }
    }
    // A non-finite mass dot is an error naming the frame.
    let mut bad = chain(3, 5);
    bad[2].masses[1][0] = f64::INFINITY;
    let e = animate_gif(&bad, &AnimationOptions::default()).unwrap_err();
    assert!(e.to_string().contains("frame 2"), "{e}");
}
