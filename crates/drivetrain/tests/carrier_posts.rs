//! Carrier posts (`carrier.generated.posts`, docs/theory/shells.md §9) in the
//! drive train: the description is read, the carrier is meshed with posts,
//! and a stiffer carrier tilts the planets less under the same torque.

use drivetrain::config::{LoadedConfig, PostJointConfig, PostsConfig};
use drivetrain::model::{Drivetrain, ModelKind};

/// Mean |(θx, θy)| of the planets under a unit rotor torque (rad/(N·m)).
fn planet_tilt(c: &LoadedConfig) -> f64 {
    let dt = Drivetrain::build(c).unwrap();
    let m = dt.model(ModelKind::Reduced).unwrap();
    let mut f = vec![0.0; m.n()];
    f[m.coordinate(dt.rotor_node, 5).unwrap()] = 1.0;
    let u = fe_core::linalg::static_solve(&m.k, &f).unwrap();
    let tilts: Vec<f64> = dt
        .named
        .iter()
        .filter(|n| n.gear && n.name.starts_with("planet"))
        .map(|n| {
            let x = m.coordinate(n.node, 3).unwrap();
            let y = m.coordinate(n.node, 4).unwrap();
            u[x].hypot(u[y])
        })
        .collect();
    assert_eq!(tilts.len(), 3);
    tilts.iter().sum::<f64>() / 3.0
}

#[test]
fn posts_are_read_and_tilt_the_planets_less_than_radial_webs() {
    let text = include_str!("../data/paper_1p5mw.toml").replace(
        "n_ring = 2, n_web = 4 }",
        "n_ring = 2, n_web = 4, posts = { mid_radius_m = 0.48, depth_m = 0.20, half_angle_deg = 12.0 } }",
    );
    let mut c = LoadedConfig::builtin().unwrap();
    c.model = drivetrain::config::ModelConfig::parse(&text, "posts.toml").unwrap();
    let g = c.model.stages[0]
        .carrier
        .as_ref()
        .and_then(|c| c.generated.as_ref())
        .unwrap();
    assert_eq!(
        g.posts,
        Some(PostsConfig {
            mid_radius_m: 0.48,
            depth_m: 0.20,
            half_angle_deg: 12.0,
            n_width: 2,
            joint: PostJointConfig::RigidFootprint,
        })
    );
    let webs = planet_tilt(&LoadedConfig::builtin().unwrap());
    let posts = planet_tilt(&c);
    // measured 5.8 against 1.15 mrad at the rated torque (a factor 5.0);
    // posts carry the torque in their plane, so the factor is at least 2
    assert!(posts < 0.5 * webs, "posts {posts} vs webs {webs} rad/(N·m)");
    // a post that does not fit between the holes is refused with its name
    let bad = text.replace("half_angle_deg = 12.0", "half_angle_deg = 70.0");
    let mut cb = c.clone();
    cb.model = drivetrain::config::ModelConfig::parse(&bad, "bad.toml").unwrap();
    let err = Drivetrain::build(&cb)
        .err()
        .map(|e| e.to_string())
        .unwrap_or_default();
    assert!(err.contains("posts"), "{err}");
}
