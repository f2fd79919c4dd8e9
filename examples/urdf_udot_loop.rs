//! A timing harness for du/dt of any URDF robot, as `benches/robots.rs`
//! times the vendored ones: zero gravity, zero joint forces, joint damping
//! ignored, mimic joints independent (Pinocchio's rigid-body model), the
//! automatic choice of forward dynamics. After 0.2 s of calls (the core
//! ramps up its clock) it times REPS repetitions of CALLS calls and prints
//! one line: `robot base nu median_ns min_ns`. Used by
//! `scripts/pinocchio/urdf_all_ratio.py` beside Pinocchio's timing of the
//! same files.
//!
//! ```text
//! cargo run --release --example urdf_udot_loop -- ROBOT.urdf fixed|floating CALLS [REPS]
//! ```

use kane::urdf::{self, Base, JointDynamics, MimicJoints, UrdfOptions};
use kane::{Model, Workspace};

fn usage() -> ! {
    eprintln!("usage: urdf_udot_loop ROBOT.urdf fixed|floating CALLS [REPS]");
    std::process::exit(2)
}

/// The state of `benches/robots.rs`: joint values and speeds spread over
/// (−1, 1), the free joint's quaternion away from the identity.
fn state(model: &Model) -> (Vec<f64>, Vec<f64>) {
    let mut q: Vec<f64> = (0..model.nq()).map(|i| ((i as f64) * 0.7).sin()).collect();
    // The root joint of a fixed base is fixed (no coordinates): only a free
    // one (7 coordinates, the quaternion last) is set.
    let root = model
        .joint_id(urdf::ROOT_JOINT)
        .and_then(|j| model.q_range(j).ok());
    if let Some(r) = root.filter(|r| r.len() == 7) {
        let quat = [0.5, -0.3, 0.7, 0.4];
        let n = quat.iter().map(|x| x * x).sum::<f64>().sqrt();
        for k in 0..4 {
            q[r.start + 3 + k] = quat[k] / n;
        }
    }
    let u = (0..model.nu())
        .map(|i| ((i as f64) * 1.3 + 0.2).cos())
        .collect();
    (q, u)
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let (Some(path), Some(base), Some(Ok(calls))) = (
        args.get(1),
        args.get(2),
        args.get(3).map(|a| a.parse::<usize>()),
    ) else {
        usage()
    };
    if calls == 0 {
        usage()
    }
    let reps = match args.get(4).map(|a| a.parse::<usize>()) {
        None => 5,
        Some(Ok(r)) if r > 0 => r,
        _ => usage(),
    };
    let base = match base.as_str() {
        "fixed" => Base::Fixed,
        "floating" => Base::Floating,
        _ => usage(),
    };
    let options = UrdfOptions::default()
        .with_base(base)
        .with_mimic(MimicJoints::Independent)
        .with_joint_dynamics(JointDynamics::Ignore);
    let model = match urdf::load_file(path, &options).and_then(|r| r.build()) {
        Ok(m) => m,
        Err(e) => {
            eprintln!("{path}: {e}");
            std::process::exit(1)
        }
    };
    let (q, u) = state(&model);
    let mut ws = Workspace::new(&model);
    let mut udot = vec![0.0; model.nu()];
    let mut call = |ws: &mut Workspace| {
        model
            .udot(
                ws,
                0.0,
                std::hint::black_box(&q),
                std::hint::black_box(&u),
                &mut udot,
            )
            .map(|()| udot.first().copied().unwrap_or(0.0))
    };
    let warm = std::time::Instant::now();
    while warm.elapsed().as_secs_f64() < 0.2 {
        if let Err(e) = call(&mut ws) {
            eprintln!("{path}: {e}");
            std::process::exit(1)
        }
    }
    let mut ns = Vec::with_capacity(reps);
    let mut checksum = 0.0;
    for _ in 0..reps {
        let t0 = std::time::Instant::now();
        for _ in 0..calls {
            checksum += call(&mut ws).unwrap_or(f64::NAN);
        }
        ns.push(t0.elapsed().as_nanos() as f64 / calls.max(1) as f64);
    }
    ns.sort_by(f64::total_cmp);
    let name = std::path::Path::new(path)
        .file_stem()
        .map_or_else(|| path.clone(), |s| s.to_string_lossy().into_owned());
    let label = args[2].as_str();
    println!(
        "{name} {label} {} {:.1} {:.1}",
        model.nu(),
        ns[ns.len() / 2],
        ns[0]
    );
    if !checksum.is_finite() {
        eprintln!("{path}: a call failed during timing");
        std::process::exit(1)
    }
}
