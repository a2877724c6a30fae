//! The stick figure derived from the shipped models' declarations.

use crate::Interpreted;
use crate::runtime::{Limb, Model};

fn model(file: &str) -> Interpreted {
    let path = format!("{}/../models/{file}", env!("CARGO_MANIFEST_DIR"));
    Interpreted::from_file(&path).unwrap_or_else(|e| panic!("{e}"))
}

fn close(a: [f64; 2], b: [f64; 2]) -> bool {
    (a[0] - b[0]).abs() < 1e-12 && (a[1] - b[1]).abs() < 1e-12
}

/// The segments as (from, to) node names.
fn links(m: &Interpreted) -> Vec<(String, String)> {
    let l = m.figure_layout();
    l.segments
        .iter()
        .map(|s| (l.nodes[s.from].clone(), l.nodes[s.to].clone()))
        .collect()
}

#[test]
fn biped2_hip_and_swing_foot() {
    let m = model("biped2.model");
    let q = [0.23, 2.6];
    let f = m.stick_figure(&q).unwrap();
    let hip = f.position("hip").unwrap();
    assert!(close(hip, [q[0].sin(), q[0].cos()]), "{hip:?}");
    assert!(close(f.contact().unwrap(), m.swing_foot(&q)));
    assert_eq!(
        links(&m),
        [
            ("origin".into(), "hip".into()),
            ("hip".into(), "swing_foot".into())
        ]
    );
    // Both legs' centres of mass are the hip: two mass dots there, no other node.
    assert_eq!(f.masses(), vec![hip, hip]);
    assert_eq!(f.layout.nodes.len(), 3);
    assert_eq!(f.layout.limbs(), [Limb::Stance, Limb::Swing]);
    // The point's segment carries no body (biped2's legs are declared at the hip).
    assert!(f.layout.segments.iter().all(|s| s.body.is_none()));
}

#[test]
fn kneed_biped_chain_and_torso() {
    let m = model("kneed_biped.model");
    let q = [-0.1, 0.3, 0.2, 3.4, -0.5];
    let f = m.stick_figure(&q).unwrap();
    let names: Vec<(&str, &str)> = vec![
        ("origin", "knee"),
        ("knee", "hip"),
        ("hip", "swing_knee"),
        ("swing_knee", "swing_foot"),
        ("hip", "torso.end"),
    ];
    let got = links(&m);
    let got: Vec<(&str, &str)> = got.iter().map(|(a, b)| (a.as_str(), b.as_str())).collect();
    assert_eq!(got, names);
    // Each link is its body: shank, thigh, thigh, shank, torso.
    let bodies: Vec<Option<&str>> = f
        .layout
        .segments
        .iter()
        .map(|s| s.body.as_deref())
        .collect();
    assert_eq!(
        bodies,
        [
            Some("stance_shank"),
            Some("stance_thigh"),
            Some("swing_thigh"),
            Some("swing_shank"),
            Some("torso")
        ]
    );
    // The torso ends at hip + lt (sin a3, cos a3), a3 = q1 + q2 + q3, lt = 0.625.
    let hip = f.position("hip").unwrap();
    let a3 = q[0] + q[1] + q[2];
    let end = f.position("torso.end").unwrap();
    assert!(close(
        end,
        [hip[0] + 0.625 * a3.sin(), hip[1] + 0.625 * a3.cos()]
    ));
    // The knee at ls (sin q1, cos q1), ls = 0.4; the contact is the swing foot.
    assert!(close(
        f.position("knee").unwrap(),
        [0.4 * q[0].sin(), 0.4 * q[0].cos()]
    ));
    assert!(close(f.contact().unwrap(), m.swing_foot(&q)));
    use Limb::*;
    assert_eq!(f.layout.limbs(), [Stance, Stance, Swing, Swing, Other]);
}

#[test]
fn compass_masses_sit_on_the_legs() {
    let m = model("compass.model");
    let q = [0.2, 2.7];
    let f = m.stick_figure(&q).unwrap();
    // Point masses on the legs add dots and no segments.
    assert_eq!(f.layout.segments.len(), 2);
    let masses = f.masses();
    assert_eq!(masses.len(), 3);
    let hip = f.position("hip").unwrap();
    assert!(close(masses[0], hip));
    // The stance leg's mass at a = 0.5 from the foot, the swing leg's b = 0.5 below the hip.
    assert!(close(masses[1], [0.5 * q[0].sin(), 0.5 * q[0].cos()]));
    let a2 = q[0] + q[1];
    assert!(close(
        masses[2],
        [hip[0] + 0.5 * a2.sin(), hip[1] + 0.5 * a2.cos()]
    ));
}

#[test]
fn rod_far_end_and_collinear_links() {
    // A rigid link off the chain gets the uniform-rod end; one along a point's link is
    // that link; a point mass off every link hangs from its base.
    let src = "model t\ncoordinates q1, q2\nparam l = 1\nparam c = 0.3\ngravity 1\n\
               point hip = l*[sin(q1), cos(q1)]\n\
               point foot = hip + l*[sin(q1 + q2), cos(q1 + q2)]\n\
               body leg1 { mass = 1, com = 0.25*hip, inertia = 0.1, angle = q1 }\n\
               body leg2 { mass = 1, com = hip + c*[sin(q1 + q2), cos(q1 + q2)], inertia = 0.1, angle = q1 + q2 }\n\
               body arm { mass = 1, com = hip + c*[cos(q2), sin(q2)], inertia = 0.1, angle = q2 }\n\
               body weight { mass = 2, com = hip + [0, c] }\n\
               input u on q2\ncontact foot\nrelabel q1 = q1 + q2 - pi, q2 = 2*pi - q2\n";
    let m = Interpreted::from_source("t.model", src).unwrap();
    let got = links(&m);
    let got: Vec<(&str, &str)> = got.iter().map(|(a, b)| (a.as_str(), b.as_str())).collect();
    assert_eq!(
        got,
        [
            ("origin", "hip"),
            ("hip", "foot"),
            ("hip", "arm.end"),
            ("hip", "weight.com")
        ]
    );
    let q = [0.3, 2.2];
    let f = m.stick_figure(&q).unwrap();
    let hip = f.position("hip").unwrap();
    let end = f.position("arm.end").unwrap();
    assert!(close(
        end,
        [hip[0] + 0.6 * q[1].cos(), hip[1] + 0.6 * q[1].sin()]
    ));
    assert_eq!(f.masses(), vec![[hip[0], hip[1] + 0.3]]);
    // A parameter change moves the nodes (the programs are re-lowered).
    let mut m = m;
    m.set_parameter("c", 0.5).unwrap();
    let end = m.stick_figure(&q).unwrap().position("arm.end").unwrap();
    assert!(close(end, [hip[0] + q[1].cos(), hip[1] + q[1].sin()]));
}

#[test]
fn wrong_length_is_an_error() {
    let m = model("biped2.model");
    let e = m.stick_figure(&[0.1]).unwrap_err().to_string();
    assert!(e.contains("expected 2 values for q, got 1"), "{e}");
}
