//! The generated C: compiled by the system C compiler under
//! `-std=c99 -Wall -Werror`, loaded as a shared library and called through
//! FFI, it gives bit for bit the recorded graph's du/dt (hence the generated
//! Rust's) at 1,000 random states per model. Where no C compiler exists the
//! test says so and skips.

use std::ffi::c_int;
use std::path::{Path, PathBuf};
use std::process::Command;

use crate::agreement::{random_state, rel_err};
use crate::common::Rng;
use crate::regenerate::{self, Target};
use kane::Workspace;
use kane::codegen;

type UdotFn = unsafe extern "C" fn(f64, *const f64, *const f64, *mut f64) -> c_int;
type QdotFn = unsafe extern "C" fn(*const f64, *const f64, *mut f64);

fn compiler() -> Option<String> {
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".to_owned());
    let ok = Command::new(&cc)
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    ok.then_some(cc)
}

/// Compiles `dir/{name}.c` into `dir/lib{name}.so`.
fn compile(cc: &str, dir: &Path, name: &str) -> PathBuf {
    let lib = dir.join(format!("lib{name}.so"));
    let out = Command::new(cc)
        .args([
            "-std=c99", "-Wall", "-Werror", "-O2", "-shared", "-fPIC", "-o",
        ])
        .arg(&lib)
        .arg(dir.join(format!("{name}.c")))
        .arg("-lm")
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{name}.c does not compile under -std=c99 -Wall -Werror:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    lib
}

fn check(cc: &str, target: &Target) {
    let model = (target.model)();
    let code = codegen::generate(&model, target.name).unwrap();
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("codegen_c_{}", target.name));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join(format!("{}.c", target.name)), code.c_source()).unwrap();
    std::fs::write(dir.join(format!("{}.h", target.name)), code.c_header()).unwrap();
    let lib_path = compile(cc, &dir, target.name);
    // SAFETY: the library is the one just compiled from the generated C,
    // whose functions have exactly these signatures (see its header); the
    // arrays passed have the lengths the header declares.
    unsafe {
        let lib = libloading::Library::new(&lib_path).unwrap();
        let udot: libloading::Symbol<UdotFn> =
            lib.get(format!("{}_udot", target.name).as_bytes()).unwrap();
        let qdot: libloading::Symbol<QdotFn> =
            lib.get(format!("{}_qdot", target.name).as_bytes()).unwrap();
        let (nq, nu) = (model.nq(), model.nu());
        let mut ws = Workspace::new(&model);
        let mut rng = Rng(23);
        let (mut a, mut b, mut c) = (vec![0.0; nu], vec![0.0; nu], vec![0.0; nu]);
        let (mut qa, mut qb) = (vec![0.0; nq], vec![0.0; nq]);
        let mut worst = 0.0f64;
        for _ in 0..1000 {
            let (t, q, u) = random_state(&model, &mut rng);
            assert_eq!(udot(t, q.as_ptr(), u.as_ptr(), a.as_mut_ptr()), -1);
            code.interpret(t, &q, &u, &mut c).unwrap();
            assert!(
                a.iter().zip(&c).all(|(x, y)| x.to_bits() == y.to_bits()),
                "{}: C {a:?} != interpreted {c:?}",
                target.name
            );
            model.udot(&mut ws, t, &q, &u, &mut b).unwrap();
            worst = worst.max(rel_err(&a, &b));
            qdot(q.as_ptr(), u.as_ptr(), qa.as_mut_ptr());
            model.qdot(&q, &u, &mut qb).unwrap();
            assert!(rel_err(&qa, &qb) <= 1e-15, "{}: dq/dt", target.name);
        }
        println!(
            "{} (C): worst du/dt error against the generic core {worst:.2e}",
            target.name
        );
    }
}

#[test]
fn generated_c_compiles_strictly_and_agrees_through_ffi() {
    let Some(cc) = compiler() else {
        eprintln!(
            "SKIPPED: no C compiler (`cc`, or $CC) on this machine: the generated C is not compiled"
        );
        return;
    };
    for target in regenerate::targets() {
        check(&cc, &target);
    }
}

#[test]
fn the_committed_space_robot_c_compiles_strictly() {
    let Some(cc) = compiler() else {
        eprintln!("SKIPPED: no C compiler (`cc`, or $CC) on this machine");
        return;
    };
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("src/models/space_robot/c");
    let scratch = Path::new(env!("CARGO_TARGET_TMPDIR")).join("codegen_c_committed");
    std::fs::create_dir_all(&scratch).unwrap();
    for f in ["space_robot.c", "space_robot.h"] {
        std::fs::copy(dir.join(f), scratch.join(f)).unwrap();
    }
    compile(&cc, &scratch, "space_robot");
}
