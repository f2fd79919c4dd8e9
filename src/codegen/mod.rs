//! Code generation: a model's equations of motion as straight-line Rust and
//! C99, with common subexpressions eliminated and constants folded.
//!
//! [`generate`] runs the equations once on a tracing scalar that records
//! every operation in a hash-consed expression graph (so every repeated
//! subexpression is one node), folding operations on constants and the
//! exact identities of finite arithmetic as it goes: the zero entries of
//! inertias, axes and placements vanish, unit factors disappear. Nothing
//! else is rounded: a placement's rotation is the model's to the last bit
//! (a quarter turn read from a URDF keeps its 6e-17 entries). The graph
//! is then printed as one assignment per operation:
//! - [`GeneratedCode::rust`]: a module with a zero-sized type whose
//!   associated functions `udot(t, &q, &u, &mut udot)` and
//!   `qdot(&q, &u, &mut qdot)` take fixed-size arrays and implement
//!   [`GeneratedEquations`], through which the checked entry points
//!   ([`GeneratedEquations::udot`], ...) and an ODE system
//!   ([`GeneratedSystem`]) come: no allocation, no `unsafe`, no dependency
//!   beyond this crate's trait. Where du/dt has terms that depend on `t`
//!   alone (prescribed motions: their sines and cosines and what the mass
//!   matrix takes from them), `udot` is split into `time_terms(t, &mut tt)`
//!   and `udot_with_time_terms(&tt, &q, &u, &mut udot)`, the same operations
//!   in two functions, and [`GeneratedSystem`] reuses the terms of the last
//!   time it saw at that time (an explicit Runge–Kutta step evaluates its
//!   last two stages at its end time): on the space robot's seed run a sixth
//!   of the evaluations, with bit-identical results;
//! - [`GeneratedCode::c_source`] and [`GeneratedCode::c_header`]: the same
//!   as a self-contained C99 file needing only `math.h`.
//!
//! Sines and cosines are this crate's [`sin`], [`cos`] and [`sin_cos`]
//! (within 1 ulp, inlined; the printed Rust calls them, one `sin_cos` where
//! both of one argument are needed, in listings of up to 1,000 operations)
//! and, in C, the same operations printed into the source as `static
//! inline` functions `kane_sin`, `kane_cos`: the Rust code, the C code and
//! [`GeneratedCode::interpret`] agree bit for bit, and take the same sines
//! as the generic core's revolute rotations, planar joints and sinusoidal
//! motions. The C file's agreement needs `double` evaluated
//! in `double` (`FLT_EVAL_METHOD` 0; the file refuses an x87 build with
//! `#error`), no fused multiply-adds (clang is told so by the file; with
//! GCC compile with `-std=c99` or `-ffp-contract=off`: its GNU modes
//! contract) and the default rounding mode.
//!
//! # The equations
//! They are the generic core's: the kinematics pass, Kane's equations over
//! the tree (`M du/dt = F − C` with `M_sr = S_s · I^c S_r`) and the
//! tree-sparse `LᵀDL` factorization of `M` with the same pivot test
//! (`d_k > 10⁻¹³ M_kk`, else the generated `udot` returns the speed's index
//! and its pivot). The kernel's module docs give the two changes of
//! coordinates that keep the code short (components in the free root's
//! frame, the root's body-frame speeds); the results agree with
//! [`Model::udot`] to round-off. The tests check, at 1,000 random states
//! each on the space robot, the bicycle, a URDF Panda, a 12-link chain, a
//! prescribed chain and a floating tree: a backward error of at most 1e-14
//! (the generated du/dt solves the core's `M du/dt = F − C` to 1e-14
//! relative), and a largest difference from the core's du/dt over those
//! states within 4 times the largest difference over the same states
//! between the core's own two formulations (mass matrix and articulated
//! body), or 1e-14 relative if that is larger. Where M is ill-conditioned no
//! two formulations agree to 1e-14 (the core's own two differ by up to
//! 7e-13 on the floating tree), so the difference is held to theirs (worst
//! case against worst case: at a single state the ratio can be larger).
//!
//! Which one is nearer the truth is measured against the same equations
//! evaluated in double-double arithmetic (about 32 digits) at 1,000 random
//! states: the generated du/dt's largest error is 2.4e-15 on the bicycle and
//! 3.0e-15 on the space robot and on the prescribed chain, within
//! 1e-14 of the exact du/dt where the core's own paths are up to 2.0e-14
//! from it; on the 12-link chain and the floating tree it is 2.7e-13 and
//! 7.8e-13 against the core's 2.0e-13 to 2.8e-13 and 1.2e-12 to 1.3e-12.
//! There the difference from [`Model::udot`] is the core's round-off as
//! much as the generated code's. On the Panda (damping and gravity) it is
//! 2.1e-14 against the core's 2.6e-14 and 2.8e-14.
//!
//! # What can be generated
//! Every joint kind, placements, prescribed motions with a closed form
//! ([`MotionForm`](crate::motion::MotionForm): the library's `Sinusoid`,
//! `OneMinusCos`, `Constant`, `Polynomial` and `Sum`s of them), and the force
//! elements with one ([`ForceForm`](crate::ForceForm): [`UniformGravity`](crate::UniformGravity),
//! [`SpringDamper`](crate::SpringDamper)). A user closure (`FnMotion`,
//! `JointForce`, `BodyLoad`), contact and central gravity are refused by
//! name ([`CodegenError`]). The model's parameters are folded into the code:
//! a generated module is the equations of that one model; regenerate it when
//! the model changes.
//!
//! ```
//! use kane::codegen;
//! use kane::models::space_robot::SpaceRobot;
//! let robot = SpaceRobot::new(&Default::default())?;
//! let code = codegen::generate(robot.model(), "space_robot")?;
//! let rust = code.rust("kane");
//! assert!(rust.contains("pub struct SpaceRobotEquations;"));
//! assert!(code.c_source().contains("int space_robot_udot(double t"));
//! // The recorded equations, read as a program, are the model's.
//! let (q, u) = (robot.model().neutral_q(), vec![0.1, 0.0, 0.0, 0.2, 0.3, 0.4]);
//! let (mut a, mut b) = (vec![0.0; 6], vec![0.0; 6]);
//! code.interpret(0.5, &q, &u, &mut a)?;
//! let mut ws = kane::Workspace::new(robot.model());
//! robot.model().udot(&mut ws, 0.5, &q, &u, &mut b)?;
//! for (x, y) in a.iter().zip(&b) {
//!     assert!((x - y).abs() <= 1e-14 * (1.0 + y.abs()));
//! }
//! # Ok::<(), kane::Error>(())
//! ```

mod c;
mod c_trig;
mod equations;
mod error;
#[cfg(test)]
mod exact;
mod expr;
mod kernel;
mod ltdl;
mod plan;
mod printer;
mod real;
mod rust;

pub use crate::math::trig::{cos, sin, sin_cos};
pub use equations::{GeneratedEquations, GeneratedSystem};
pub use error::CodegenError;
pub use printer::OperationCount;

use crate::Model;
use crate::model::EvalError;
use expr::{Graph, Sym};
use plan::Plan;
use printer::{Lang, Listing};

/// The recorded equations of one model, ready to print.
#[derive(Debug)]
pub struct GeneratedCode {
    name: String,
    graph: Graph,
    nq: usize,
    nu: usize,
    /// Output nodes: du/dt, dq/dt, and per speed the pivot and its bound.
    udot: Vec<u32>,
    qdot: Vec<u32>,
    pivots: Vec<(u32, u32)>,
    quaternion_offsets: Vec<usize>,
    quaternion_joints: Vec<String>,
    speed_names: Vec<String>,
    speed_bodies: Vec<String>,
    speed_joints: Vec<String>,
}

/// Records the equations of `model` for code named `name` (a snake_case
/// identifier: the C functions are `{name}_udot` and `{name}_qdot`, the Rust
/// type is `name` in CamelCase followed by `Equations`).
///
/// Errors: [`CodegenError::UnsupportedMotion`],
/// [`CodegenError::UnsupportedForceElement`] naming the item without a
/// closed form; [`CodegenError::InvalidName`].
pub fn generate(model: &Model, name: &str) -> Result<GeneratedCode, CodegenError> {
    check_name(name)?;
    let plan = Plan::new(model)?;
    let (out, graph) = expr::trace(|| {
        let q: Vec<Sym> = (0..plan.nq).map(Sym::q).collect();
        let u: Vec<Sym> = (0..plan.nu).map(Sym::u).collect();
        let out = kernel::evaluate(&plan, Sym::time(), &q, &u);
        let rtol = Sym::constant(plan.pivot_rtol);
        let pivots: Vec<(u32, u32)> = out
            .pivots
            .iter()
            .map(|(d, a)| (d.0, (rtol * *a).0))
            .collect();
        (out, pivots)
    });
    let (out, pivots) = out;
    let speed_body = &model.speed_body;
    Ok(GeneratedCode {
        name: name.to_owned(),
        graph,
        nq: plan.nq,
        nu: plan.nu,
        udot: out.udot.iter().map(|s| s.0).collect(),
        qdot: out.qdot.iter().map(|s| s.0).collect(),
        pivots,
        quaternion_offsets: model.quaternion_offsets.iter().map(|&(at, _)| at).collect(),
        quaternion_joints: (model.quaternion_offsets.iter())
            .map(|&(_, k)| model.joints[k].joint.name.clone())
            .collect(),
        speed_names: plan.speed_names.clone(),
        speed_bodies: speed_body
            .iter()
            .map(|&k| model.bodies[k].name().to_owned())
            .collect(),
        speed_joints: speed_body
            .iter()
            .map(|&k| model.joints[k].joint.name.clone())
            .collect(),
    })
}

const KEYWORDS: &[&str] = &[
    "as", "break", "const", "continue", "crate", "else", "enum", "extern", "false", "fn", "for",
    "if", "impl", "in", "let", "loop", "match", "mod", "move", "mut", "pub", "ref", "return",
    "self", "static", "struct", "super", "trait", "true", "type", "unsafe", "use", "where",
    "while", "async", "await", "dyn", "abstract", "become", "box", "do", "final", "macro",
    "override", "priv", "typeof", "unsized", "virtual", "yield", "try", "auto", "case", "char",
    "default", "double", "float", "goto", "int", "long", "register", "short", "signed", "sizeof",
    "switch", "typedef", "union", "unsigned", "void", "volatile", "inline", "restrict",
];

fn check_name(name: &str) -> Result<(), CodegenError> {
    let bad = |reason| {
        Err(CodegenError::InvalidName {
            name: name.to_owned(),
            reason,
        })
    };
    if name.is_empty() {
        return bad("it is empty");
    }
    if !name
        .chars()
        .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_')
    {
        return bad("use lowercase ASCII letters, digits and `_` (snake_case)");
    }
    if name.starts_with(|c: char| c.is_ascii_digit()) || name.starts_with('_') {
        return bad("it must start with a letter");
    }
    if KEYWORDS.contains(&name) {
        return bad("it is a Rust or C keyword");
    }
    Ok(())
}

impl GeneratedCode {
    /// The name the code was generated for.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Number of coordinates `q` and of speeds `u`.
    pub fn dimensions(&self) -> (usize, usize) {
        (self.nq, self.nu)
    }

    /// The Rust type's name: `name` in CamelCase + `Equations`.
    pub fn type_name(&self) -> String {
        let mut s = String::new();
        for part in self.name.split('_').filter(|p| !p.is_empty()) {
            let mut cs = part.chars();
            if let Some(c) = cs.next() {
                s.push(c.to_ascii_uppercase());
                s.extend(cs);
            }
        }
        s + "Equations"
    }

    /// The operations of du/dt (pivot tests included) and of dq/dt.
    pub fn operations(&self) -> (OperationCount, OperationCount) {
        (
            OperationCount::of(&self.udot_listing(Lang::Rust)),
            OperationCount::of(&self.qdot_listing(Lang::Rust)),
        )
    }

    /// Evaluates the recorded du/dt at `(t, q, u)` by reading the graph as a
    /// program (no compiler involved): the reference the printed code is
    /// checked against. Errors: wrong lengths, and a pivot that fails the
    /// test as [`EvalError::MassMatrixNotPositiveDefinite`]. No other input
    /// check (see [`GeneratedEquations::udot`] for the checked entry point).
    pub fn interpret(
        &self,
        t: f64,
        q: &[f64],
        u: &[f64],
        udot: &mut [f64],
    ) -> Result<(), EvalError> {
        crate::model::check_len("q", self.nq, q.len())?;
        crate::model::check_len("u", self.nu, u.len())?;
        crate::model::check_len("du/dt", self.nu, udot.len())?;
        let v = printer::interpret(&self.graph, t, q, u);
        for k in (0..self.nu).rev() {
            let (d, bound) = (v[self.pivots[k].0 as usize], v[self.pivots[k].1 as usize]);
            // Not `d <= bound`: a NaN pivot fails too.
            if d.partial_cmp(&bound) != Some(std::cmp::Ordering::Greater) {
                return Err(self.pivot_error(k, d));
            }
        }
        for (o, &i) in udot.iter_mut().zip(&self.udot) {
            *o = v[i as usize];
        }
        Ok(())
    }

    /// Evaluates the recorded dq/dt at `(q, u)` (see [`interpret`](Self::interpret)).
    pub fn interpret_qdot(&self, q: &[f64], u: &[f64], qdot: &mut [f64]) -> Result<(), EvalError> {
        crate::model::check_len("q", self.nq, q.len())?;
        crate::model::check_len("u", self.nu, u.len())?;
        crate::model::check_len("dq/dt", self.nq, qdot.len())?;
        let v = printer::interpret(&self.graph, 0.0, q, u);
        for (o, &i) in qdot.iter_mut().zip(&self.qdot) {
            *o = v[i as usize];
        }
        Ok(())
    }

    fn pivot_error(&self, index: usize, pivot: f64) -> EvalError {
        EvalError::MassMatrixNotPositiveDefinite {
            index,
            speed: self.speed_names[index].clone(),
            body: self.speed_bodies[index].clone(),
            joint: self.speed_joints[index].clone(),
            pivot,
        }
    }

    fn udot_roots(&self) -> Vec<u32> {
        let mut roots = self.udot.clone();
        roots.extend(self.pivots.iter().flat_map(|&(a, b)| [a, b]));
        roots
    }

    fn udot_listing(&self, lang: Lang) -> Listing<'_> {
        Listing::new(&self.graph, &self.udot_roots(), lang)
    }

    fn qdot_listing(&self, lang: Lang) -> Listing<'_> {
        Listing::new(&self.graph, &self.qdot, lang)
    }

    /// The generated Rust module; `kane_path` is how the module names this
    /// crate (`"kane"` in a user's crate, `"crate"` inside this one).
    pub fn rust(&self, kane_path: &str) -> String {
        rust::module(self, kane_path)
    }

    /// The generated C99 source file (it includes `{name}.h`).
    pub fn c_source(&self) -> String {
        c::source(self)
    }

    /// The generated C99 header `{name}.h`.
    pub fn c_header(&self) -> String {
        c::header(self)
    }
}
