//! The committed generated code is what the generator prints today: each
//! file is regenerated and compared byte for byte, so that it cannot drift
//! from the models or the generator. `KANE_REGENERATE=1 cargo test --release
//! --test codegen regenerate` rewrites them.

use kane::Model;
use kane::codegen;

pub struct Target {
    pub name: &'static str,
    pub model: fn() -> Model,
    /// Paths relative to the crate root: the Rust module, and optionally the
    /// C source (the header is beside it, `.h`).
    pub rust: &'static str,
    pub kane_path: &'static str,
    pub c: Option<&'static str>,
}

pub fn space_robot() -> Model {
    let robot = kane::models::space_robot::SpaceRobot::new(&Default::default()).unwrap();
    robot.model().clone()
}

pub fn chain12() -> Model {
    kane::models::chain::chain(12).unwrap()
}

pub fn bicycle() -> Model {
    let b = kane::models::bicycle::WhippleBicycle::new(&Default::default()).unwrap();
    b.model().clone()
}

#[cfg(feature = "urdf")]
pub fn panda() -> Model {
    let path = format!(
        "{}/tests/data/urdf/panda/panda.urdf",
        env!("CARGO_MANIFEST_DIR")
    );
    let options = kane::urdf::UrdfOptions::default()
        .with_joint_dynamics(kane::urdf::JointDynamics::ViscousDamping)
        .with_mimic(kane::urdf::MimicJoints::Independent);
    kane::urdf::load_file(path, &options)
        .unwrap()
        .into_builder()
        .unwrap()
        .build()
        .unwrap()
}

pub fn targets() -> Vec<Target> {
    // Mutable for the URDF targets, pushed only with that feature.
    #[cfg_attr(not(feature = "urdf"), allow(unused_mut))]
    let mut t = vec![
        Target {
            name: "space_robot",
            model: space_robot,
            rust: "src/models/space_robot/generated.rs",
            kane_path: "crate",
            c: Some("src/models/space_robot/c/space_robot.c"),
        },
        Target {
            name: "chain12",
            model: chain12,
            rust: "tests/codegen/generated/chain12.rs",
            kane_path: "kane",
            c: None,
        },
        Target {
            name: "bicycle",
            model: bicycle,
            rust: "tests/codegen/generated/bicycle.rs",
            kane_path: "kane",
            c: None,
        },
    ];
    #[cfg(feature = "urdf")]
    t.push(Target {
        name: "panda",
        model: panda,
        rust: "tests/codegen/generated/panda.rs",
        kane_path: "kane",
        c: None,
    });
    t
}

fn check_file(path: &str, text: &str) {
    let full = format!("{}/{path}", env!("CARGO_MANIFEST_DIR"));
    if std::env::var_os("KANE_REGENERATE").is_some() {
        if let Some(dir) = std::path::Path::new(&full).parent() {
            std::fs::create_dir_all(dir).unwrap();
        }
        std::fs::write(&full, text).unwrap();
        return;
    }
    let committed = std::fs::read_to_string(&full).unwrap_or_default();
    assert!(
        committed == text,
        "{path} differs from what the generator prints now: regenerate it with \
         `KANE_REGENERATE=1 cargo test --release --all-features --test codegen regenerate` and commit it"
    );
}

#[test]
fn committed_generated_code_is_current() {
    for target in targets() {
        let code = codegen::generate(&(target.model)(), target.name).unwrap();
        check_file(target.rust, &code.rust(target.kane_path));
        if let Some(c) = target.c {
            check_file(c, &code.c_source());
            check_file(&c.replace(".c", ".h"), &code.c_header());
        }
    }
}
