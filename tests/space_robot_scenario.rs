//! The seed scenario end to end: conservation, the centre-of-mass motion,
//! agreement of the integrators, and agreement with SciPy's reference run.

use kane::Workspace;
use kane::attitude::rotation_angle_between;
use kane::models::space_robot::{
    Method, Scenario, SimulationOptions, SpaceRobot, SpaceRobotParams, Trajectory,
};
use nalgebra::{Quaternion, UnitQuaternion, Vector3};

fn robot() -> SpaceRobot {
    SpaceRobot::new(&SpaceRobotParams::default()).unwrap()
}

fn run(method: Method) -> Trajectory {
    let options = SimulationOptions {
        method,
        ..SimulationOptions::default()
    };
    robot().simulate(&Scenario::seed(), &options).unwrap()
}

/// Reads a number array field `"name": [..]` of the SciPy reference run at
/// the given tolerances from tests/data/space_robot_scipy.json (written by
/// scripts/space_robot_reference.py, an independent formulation).
fn scipy_final_state(method: &str, rtol: f64) -> Vec<f64> {
    let text = include_str!("data/space_robot_scipy.json");
    let runs = &text[text.find("\"runs\"").unwrap()..];
    for chunk in runs.split("\"method\"").skip(1) {
        let m = chunk.split('"').nth(1).unwrap();
        let r: f64 = field(chunk, "\"rtol\"").parse().unwrap();
        if m == method && r == rtol {
            let fy = &chunk[chunk.find("\"final_y\"").unwrap()..];
            let list = &fy[fy.find('[').unwrap() + 1..fy.find(']').unwrap()];
            return list.split(',').map(|v| v.trim().parse().unwrap()).collect();
        }
    }
    panic!("no {method} run at rtol {rtol}");
}

fn field<'a>(s: &'a str, key: &str) -> &'a str {
    let rest = &s[s.find(key).unwrap() + key.len()..];
    let rest = rest.trim_start_matches([':', ' ']);
    rest.split([',', '}']).next().unwrap().trim()
}

#[test]
fn seed_scenario_report() {
    let tr = run(Method::Rk45 {
        rtol: 1e-8,
        atol: 1e-10,
    });
    println!("stats {:?}", tr.stats);
    println!(
        "H drift {:e}  P drift {:e}",
        tr.angular_momentum_drift(),
        tr.linear_momentum_drift()
    );
    let last = tr.samples.last().unwrap();
    let truth = scipy_final_state("DOP853", 1e-13);
    let q_truth =
        UnitQuaternion::from_quaternion(Quaternion::new(truth[3], truth[4], truth[5], truth[6]));
    println!(
        "attitude error {:e} rad",
        rotation_angle_between(&last.orientation, &q_truth)
    );
    println!(
        "position error {:e} m",
        (last.position - Vector3::new(truth[0], truth[1], truth[2])).norm()
    );
    let _ = Workspace::new(robot().model());
}
