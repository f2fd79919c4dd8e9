//! Dormand–Prince 8(5,3) (Hairer's DOP853) with FSAL, PI step-size control
//! and its seventh-order continuous extension: the tableau, the combined
//! fifth/third-order error estimate and the dense output; the adaptive loop
//! is shared with the other embedded pairs (`erk.rs`).
//!
//! Coefficients: Hairer, Nørsett & Wanner, *Solving ODEs I*, §II.10 and the
//! code `dop853.f` (Dormand & Prince 1981 with Hairer's error estimator and
//! dense output); the values are the ones SciPy's `DOP853` uses, to the last
//! bit. Row 13 of [`A`] is the FSAL stage f(t + h, y_new), and stages 14–16
//! ([`A_EXTRA`], [`C_EXTRA`]) are evaluated only for dense output. The order
//! conditions are checked in `tests/ode_tableau.rs`.

// Published constants are quoted with all their digits, as printed.
#![allow(clippy::excessive_precision, clippy::unreadable_literal)]
// The stage loops index several buffers with one component index; zipped
// iterators would hide the tableau structure.
#![allow(clippy::needless_range_loop)]

use super::buffer::{eval_checked, zeros};
use super::control::{Landing, PiController, Tolerances};
use super::erk::{CoreOptions, ErkCore, ErkMethod};
use super::interpolant::{Interpolant, InterpolantKind, eval_into};
use super::tableau::{Tableau, pad_rows};
use super::{OdeError, OdeSystem, Stats, Stepper};

/// Nodes c_i of the 12 stages and the FSAL stage (c_12 = c_13 = 1).
pub const C: [f64; 13] = [
    0.0,
    0.05260015195876773,
    0.0789002279381516,
    0.1183503419072274,
    0.2816496580927726,
    0.3333333333333333,
    0.25,
    0.3076923076923077,
    0.6512820512820513,
    0.6,
    0.8571428571428571,
    1.0,
    1.0,
];
/// Runge–Kutta matrix a_ij (row i = stage, j < i); row 13 equals [`B`] (FSAL).
pub const A: [[f64; 12]; 13] = [
    [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [
        0.05260015195876773,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        0.0197250569845379,
        0.0591751709536137,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        0.02958758547680685,
        0.0,
        0.08876275643042054,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        0.2413651341592667,
        0.0,
        -0.8845494793282861,
        0.924834003261792,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        0.037037037037037035,
        0.0,
        0.0,
        0.17082860872947386,
        0.12546768756682242,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        0.037109375,
        0.0,
        0.0,
        0.17025221101954405,
        0.06021653898045596,
        -0.017578125,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        0.03709200011850479,
        0.0,
        0.0,
        0.17038392571223998,
        0.10726203044637328,
        -0.015319437748624402,
        0.008273789163814023,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        0.6241109587160757,
        0.0,
        0.0,
        -3.3608926294469414,
        -0.868219346841726,
        27.59209969944671,
        20.154067550477894,
        -43.48988418106996,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        0.47766253643826434,
        0.0,
        0.0,
        -2.4881146199716677,
        -0.590290826836843,
        21.230051448181193,
        15.279233632882423,
        -33.28821096898486,
        -0.020331201708508627,
        0.0,
        0.0,
        0.0,
    ],
    [
        -0.9371424300859873,
        0.0,
        0.0,
        5.186372428844064,
        1.0914373489967295,
        -8.149787010746927,
        -18.52006565999696,
        22.739487099350505,
        2.4936055526796523,
        -3.0467644718982196,
        0.0,
        0.0,
    ],
    [
        2.273310147516538,
        0.0,
        0.0,
        -10.53449546673725,
        -2.0008720582248625,
        -17.9589318631188,
        27.94888452941996,
        -2.8589982771350235,
        -8.87285693353063,
        12.360567175794303,
        0.6433927460157636,
        0.0,
    ],
    [
        0.054293734116568765,
        0.0,
        0.0,
        0.0,
        0.0,
        4.450312892752409,
        1.8915178993145003,
        -5.801203960010585,
        0.3111643669578199,
        -0.1521609496625161,
        0.20136540080403034,
        0.04471061572777259,
    ],
];
/// Weights b_i of the eighth-order solution (b_13 = 0).
pub const B: [f64; 13] = [
    0.054293734116568765,
    0.0,
    0.0,
    0.0,
    0.0,
    4.450312892752409,
    1.8915178993145003,
    -5.801203960010585,
    0.3111643669578199,
    -0.1521609496625161,
    0.20136540080403034,
    0.04471061572777259,
    0.0,
];
/// Error weights of the fifth-order embedded solution, e5 = b − b̂₅.
pub const E5: [f64; 13] = [
    0.01312004499419488,
    0.0,
    0.0,
    0.0,
    0.0,
    -1.2251564463762044,
    -0.4957589496572502,
    1.6643771824549864,
    -0.35032884874997366,
    0.3341791187130175,
    0.08192320648511571,
    -0.022355307863886294,
    0.0,
];
/// Error weights of the third-order embedded solution, e3 = b − b̂₃.
pub const E3: [f64; 13] = [
    -0.18980075407240762,
    0.0,
    0.0,
    0.0,
    0.0,
    4.450312892752409,
    1.8915178993145003,
    -5.801203960010585,
    -0.4226823213237919,
    -0.1521609496625161,
    0.20136540080403034,
    0.02265179219836082,
    0.0,
];
/// Nodes of the three extra dense-output stages 14–16.
pub const C_EXTRA: [f64; 3] = [0.1, 0.2, 0.7777777777777778];
/// Coefficients a_ij of the extra dense-output stages (row = stage 14–16, j < i).
pub const A_EXTRA: [[f64; 16]; 3] = [
    [
        0.056167502283047954,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.25350021021662483,
        -0.2462390374708025,
        -0.12419142326381637,
        0.15329179827876568,
        0.00820105229563469,
        0.007567897660545699,
        -0.008298,
        0.0,
        0.0,
        0.0,
    ],
    [
        0.03183464816350214,
        0.0,
        0.0,
        0.0,
        0.0,
        0.028300909672366776,
        0.053541988307438566,
        -0.05492374857139099,
        0.0,
        0.0,
        -0.00010834732869724932,
        0.0003825710908356584,
        -0.00034046500868740456,
        0.1413124436746325,
        0.0,
        0.0,
    ],
    [
        -0.42889630158379194,
        0.0,
        0.0,
        0.0,
        0.0,
        -4.697621415361164,
        7.683421196062599,
        4.06898981839711,
        0.3567271874552811,
        0.0,
        0.0,
        0.0,
        -0.0013990241651590145,
        2.9475147891527724,
        -9.15095847217987,
        0.0,
    ],
];
/// Dense-output weights d_ij (row j = the polynomial's coefficient 4–7, column i = stage).
pub const D_DENSE: [[f64; 16]; 4] = [
    [
        -8.428938276109013,
        0.0,
        0.0,
        0.0,
        0.0,
        0.5667149535193777,
        -3.0689499459498917,
        2.38466765651207,
        2.117034582445028,
        -0.871391583777973,
        2.2404374302607883,
        0.6315787787694688,
        -0.08899033645133331,
        18.148505520854727,
        -9.194632392478356,
        -4.436036387594894,
    ],
    [
        10.427508642579134,
        0.0,
        0.0,
        0.0,
        0.0,
        242.28349177525817,
        165.20045171727028,
        -374.5467547226902,
        -22.113666853125306,
        7.733432668472264,
        -30.674084731089398,
        -9.332130526430229,
        15.697238121770845,
        -31.139403219565178,
        -9.35292435884448,
        35.81684148639408,
    ],
    [
        19.985053242002433,
        0.0,
        0.0,
        0.0,
        0.0,
        -387.0373087493518,
        -189.17813819516758,
        527.8081592054236,
        -11.57390253995963,
        6.8812326946963,
        -1.0006050966910838,
        0.7777137798053443,
        -2.778205752353508,
        -60.19669523126412,
        84.32040550667716,
        11.99229113618279,
    ],
    [
        -25.69393346270375,
        0.0,
        0.0,
        0.0,
        0.0,
        -154.18974869023643,
        -231.5293791760455,
        357.6391179106141,
        93.40532418362432,
        -37.45832313645163,
        104.0996495089623,
        29.8402934266605,
        -43.53345659001114,
        96.32455395918828,
        -39.17726167561544,
        -149.72683625798564,
    ],
];

/// The dense-output part of the DOP853 tableau: the three extra stages and
/// the weights of the interpolant's coefficients 4–7, plus the third-order
/// error weights of the combined estimator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dop853Dense {
    /// Third-order error weights e3 = b − b̂₃.
    pub e3: [f64; 13],
    /// Nodes of stages 14–16.
    pub c_extra: [f64; 3],
    /// Coefficients of stages 14–16 on stages 1–16 (j < i).
    pub a_extra: [[f64; 16]; 3],
    /// Weights of the interpolant's coefficient vectors 4–7 on stages 1–16.
    pub d: [[f64; 16]; 4],
}

const fn sub(b: [f64; 13], e: [f64; 13]) -> [f64; 13] {
    let mut out = [0.0; 13];
    let mut i = 0;
    while i < 13 {
        out[i] = b[i] - e[i];
        i += 1;
    }
    out
}

/// The DOP853 tableau (12 stages plus the FSAL stage): `b` of order 8,
/// `b_hat` = b − [`E5`] of order 5, `e` = [`E5`]; the third-order weights and
/// the dense-output stages are in `dense`.
pub const TABLEAU: Tableau<13, Dop853Dense> = Tableau {
    c: C,
    a: pad_rows(A),
    b: B,
    b_hat: sub(B, E5),
    e: E5,
    order: 8,
    embedded_order: 5,
    fsal: true,
    dense: Dop853Dense {
        e3: E3,
        c_extra: C_EXTRA,
        a_extra: A_EXTRA,
        d: D_DENSE,
    },
};

/// Step-size exponent 1/8 of the seventh-order error estimate (Hairer's
/// `expo1` with β = 0; SciPy's `error_estimator_order = 7`).
const ERROR_EXPONENT: f64 = 1.0 / 8.0;

/// Weight of β in the controller's α = 1/8 − 0.2 β (Hairer's DOP853).
const BETA_WEIGHT: f64 = 0.2;

/// Options of [`Dop853`]: the fields of [`Dopri5Options`](super::Dopri5Options).
///
/// Defaults: tolerances of [`Tolerances::default`] (rtol 1e-3, atol 1e-6),
/// Hairer's initial step (exponent 1/8), `h_min = 0`, `h_max = ∞`, and the
/// controller of Hairer's `dop853.f`: safety 0.9, fac_min 1/3, fac_max 6,
/// β = 0. SciPy's `DOP853` uses fac_min 0.2 and fac_max 10 with β = 0
/// ([`Dop853Options::scipy`]); with those its steps are SciPy's.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Dop853Options {
    /// Error tolerances.
    pub tol: Tolerances,
    /// First step size (positive; its sign follows the direction of
    /// integration). `None` chooses it automatically.
    pub h_init: Option<f64>,
    /// Smallest step size the controller may ask for (≥ 0).
    pub h_min: f64,
    /// Largest step size (> 0, may be infinite).
    #[cfg_attr(feature = "serde", serde(with = "crate::control::serde_unbounded"))]
    pub h_max: f64,
    /// Step-size controller.
    pub controller: PiController,
    /// How the last step lands on `t_end` (default
    /// [`Landing::StretchOrSplit`]).
    pub landing: Landing,
}

impl Default for Dop853Options {
    fn default() -> Self {
        Self {
            tol: Tolerances::default(),
            h_init: None,
            h_min: 0.0,
            h_max: f64::INFINITY,
            controller: PiController {
                safety: 0.9,
                fac_min: 1.0 / 3.0,
                fac_max: 6.0,
                beta: 0.0,
            },
            landing: Landing::StretchOrSplit,
        }
    }
}

impl Dop853Options {
    /// SciPy's `DOP853` settings (safety 0.9, fac_min 0.2, fac_max 10, β = 0,
    /// the last step clipped at `t_end`: [`Landing::Clip`]) with the
    /// tolerances `tol`.
    pub fn scipy(tol: Tolerances) -> Self {
        Self {
            tol,
            controller: PiController {
                safety: 0.9,
                fac_min: 0.2,
                fac_max: 10.0,
                beta: 0.0,
            },
            landing: Landing::Clip,
            ..Self::default()
        }
    }
}

/// Dormand–Prince 8(5,3): Hairer's DOP853, also SciPy's `DOP853`.
///
/// Each step evaluates f 12 times (the 13th stage is the next step's first:
/// FSAL). The eighth-order solution is propagated. The error estimate
/// combines the fifth-order (e5) and third-order (e3) embedded differences,
/// as Hairer's code does:
///
/// ‖err‖ = |h| · ‖e5‖² / sqrt( n (‖e5‖² + 0.01 ‖e3‖²) ),
///
/// with the sums scaled component by component by atol_i + rtol·max(|y_i|,
/// |y_new,i|) ([`Tolerances`]); it behaves like an estimate of order 7,
/// hence the controller exponent 1/8. Step sizes follow the
/// [`PiController`]; non-finite stages, the initial step and the landing on
/// `t_end` are handled as in [`Dopri5`](super::Dopri5).
///
/// Dense output is the seventh-order continuous extension, which costs three
/// more evaluations per step it is formed for. A stepper used directly forms
/// it on every accepted step ([`Stepper::set_dense_output`] switches that
/// off). The [`Integrator`](super::Integrator) defers it
/// ([`Stepper::defer_dense_output`]) and forms it only on the steps whose
/// dense output it uses (those containing an output time, every step with
/// events, refined output or a kept dense output), as SciPy's `solve_ivp`
/// does. Buffers (16 stages, 8 interpolant vectors, 5 states) are
/// allocated once in [`Dop853::new`]; steps do not allocate.
#[derive(Debug, Clone)]
pub struct Dop853 {
    core: ErkCore<13>,
    /// Stages 14–16 of the dense output.
    k_extra: Vec<f64>,
    y_extra: Vec<f64>,
    /// Interpolant vectors r_0..r_7, contiguous.
    cont: Vec<f64>,
    t_old: f64,
    h_last: f64,
    dense: bool,
    /// Dense output formed on request only ([`Stepper::prepare_dense_output`]).
    deferred: bool,
    /// The last accepted step's dense output is not formed yet (deferred).
    pending: bool,
    /// Start state and first stage of the last accepted step, kept for a
    /// deferred dense output (the FSAL shift overwrites the first stage).
    y_prev: Vec<f64>,
    k0_prev: Vec<f64>,
}

impl ErkMethod<13> for Dop853 {
    type Dense = Dop853Dense;
    const TABLEAU: Tableau<13, Dop853Dense> = TABLEAU;
}

impl Dop853 {
    /// Creates a stepper for states of `dim` components, validating the
    /// options.
    ///
    /// # Errors
    /// As [`Dopri5::new`](super::Dopri5::new).
    pub fn new(dim: usize, options: Dop853Options) -> Result<Self, OdeError> {
        let Dop853Options {
            tol,
            h_init,
            h_min,
            h_max,
            controller,
            landing,
        } = options;
        let core = ErkCore::new(
            "Dop853",
            dim,
            CoreOptions {
                tol,
                h_init,
                h_min,
                h_max,
                controller,
                landing,
            },
            ERROR_EXPONENT,
            BETA_WEIGHT,
        )?;
        Ok(Self {
            core,
            k_extra: zeros("Dop853", dim, 3)?,
            y_extra: zeros("Dop853", dim, 1)?,
            cont: zeros("Dop853", dim, 8)?,
            t_old: 0.0,
            h_last: 0.0,
            dense: true,
            deferred: false,
            pending: false,
            y_prev: zeros("Dop853", dim, 1)?,
            k0_prev: zeros("Dop853", dim, 1)?,
        })
    }

    /// State dimension the stepper was created for.
    pub fn dim(&self) -> usize {
        self.core.dim
    }

    /// The relative tolerance in force (the one given, or 100·eps if it was
    /// smaller).
    pub fn rtol(&self) -> f64 {
        self.core.weights.rtol
    }

    /// Signed size of the next step attempt (0 before [`Stepper::init`]).
    pub fn next_step_size(&self) -> f64 {
        self.core.h
    }

    /// Start time and signed size of the last accepted step (size 0 before
    /// the first one).
    pub fn last_step(&self) -> (f64, f64) {
        (self.t_old, self.h_last)
    }
}

/// Hairer's combined error norm of the trial in `core`.
#[inline(always)]
fn error_norm(core: &ErkCore<13>, y: &[f64], h: f64) -> f64 {
    let n = core.dim;
    if n == 0 {
        return 0.0;
    }
    let k = &core.k;
    let (mut n5, mut n3) = (0.0, 0.0);
    for i in 0..n {
        let (mut e5, mut e3) = (0.0, 0.0);
        for j in 0..13 {
            e5 += E5[j] * k[j * n + i];
            e3 += E3[j] * k[j * n + i];
        }
        let sc = core.weights.scale(i, y[i], core.y_new[i]);
        let (r5, r3) = (e5 / sc, e3 / sc);
        n5 += r5 * r5;
        n3 += r3 * r3;
    }
    if n5 == 0.0 && n3 == 0.0 {
        return 0.0;
    }
    h.abs() * n5 / ((n5 + 0.01 * n3) * n as f64).sqrt()
}

/// The three extra stages and the interpolant of the accepted step from
/// (t, y) with size h and first stage `k0`; stages 2–13 are those in `core`
/// (its first stage may already be the next step's, after the FSAL shift)
/// and `core.y_new` is the step's end state.
#[allow(clippy::too_many_arguments)]
fn form_dense(
    sys: &mut dyn OdeSystem,
    core: &ErkCore<13>,
    k0: &[f64],
    k_extra: &mut [f64],
    y_extra: &mut [f64],
    cont: &mut [f64],
    t: f64,
    y: &[f64],
    h: f64,
) -> Result<(), OdeError> {
    let n = core.dim;
    let k = &core.k;
    // Stage s (13, 14, 15 zero-based) uses stages 0..s: the 13 of the step,
    // then the extra ones already computed.
    for e in 0..3 {
        let a = &A_EXTRA[e];
        for i in 0..n {
            let mut acc = a[0] * k0[i];
            for j in 1..13 {
                acc += a[j] * k[j * n + i];
            }
            for j in 0..e {
                acc += a[13 + j] * k_extra[j * n + i];
            }
            y_extra[i] = y[i] + h * acc;
        }
        let ts = t + C_EXTRA[e] * h;
        let (_, out) = k_extra.split_at_mut(e * n);
        if let Some((index, value)) = eval_checked(sys, ts, y_extra, &mut out[..n])? {
            return Err(OdeError::NonFiniteDerivative {
                t: ts,
                index,
                value,
            });
        }
    }
    let (r0, rest) = cont.split_at_mut(n);
    let (r1, rest) = rest.split_at_mut(n);
    let (r2, rest) = rest.split_at_mut(n);
    let (r3, r47) = rest.split_at_mut(n);
    let y_new = &core.y_new;
    for i in 0..n {
        let dy = y_new[i] - y[i];
        let hf0 = h * k0[i];
        r0[i] = y[i];
        r1[i] = dy;
        r2[i] = hf0 - dy;
        r3[i] = 2.0 * dy - (h * k[12 * n + i] + hf0);
        for (m, d) in D_DENSE.iter().enumerate() {
            let mut acc = d[0] * k0[i];
            for j in 1..13 {
                acc += d[j] * k[j * n + i];
            }
            for j in 0..3 {
                acc += d[13 + j] * k_extra[j * n + i];
            }
            r47[m * n + i] = h * acc;
        }
    }
    Ok(())
}

impl Stepper for Dop853 {
    fn init(
        &mut self,
        sys: &mut dyn OdeSystem,
        t0: f64,
        y0: &[f64],
        t_end: f64,
    ) -> Result<(), OdeError> {
        self.core.init(sys, t0, y0, t_end)?;
        // Before the first step, dense output returns y0.
        self.cont[..self.core.dim].copy_from_slice(y0);
        self.t_old = t0;
        self.h_last = 0.0;
        Ok(())
    }

    fn step(
        &mut self,
        sys: &mut dyn OdeSystem,
        t: f64,
        y: &mut [f64],
        t_end: f64,
        stats: &mut Stats,
    ) -> Result<f64, OdeError> {
        self.core.check_len("y", y.len())?;
        if !self.core.initialized {
            self.init(sys, t, y, t_end)?;
        }
        let (dense, deferred) = (self.dense, self.deferred);
        let (k_extra, y_extra, cont) = (&mut self.k_extra, &mut self.y_extra, &mut self.cont);
        let (y_prev, k0_prev) = (&mut self.y_prev, &mut self.k0_prev);
        let (t_old, h_last, pending) = (&mut self.t_old, &mut self.h_last, &mut self.pending);
        // Whatever happens, the previous step's dense output is gone.
        *pending = false;
        self.core
            .step::<Self>(sys, t, y, t_end, stats, error_norm, |sys, core, t, y, h| {
                *t_old = t;
                *h_last = h;
                if dense && deferred {
                    // Two copies instead of three evaluations: the stages
                    // are formed only if asked for (prepare_dense_output).
                    y_prev.copy_from_slice(y);
                    k0_prev.copy_from_slice(&core.k[..core.dim]);
                    *pending = true;
                } else if dense {
                    let k0 = &core.k[..core.dim];
                    form_dense(sys, core, k0, k_extra, y_extra, cont, t, y, h)?;
                }
                Ok(())
            })
    }

    fn dense_output(&self, t: f64, out: &mut [f64]) -> Result<(), OdeError> {
        self.core.check_len("dense output", out.len())?;
        if !self.dense {
            return Err(OdeError::DenseOutputUnavailable);
        }
        if self.pending {
            // Deferred and not prepared: refuse rather than give the
            // previous step's polynomial.
            return Err(OdeError::DenseOutputUnavailable);
        }
        let n = self.core.dim;
        if self.h_last == 0.0 {
            out.copy_from_slice(&self.cont[..n]);
            return Ok(());
        }
        eval_into(
            InterpolantKind::Dop853,
            self.t_old,
            self.h_last,
            &self.cont,
            t,
            out,
        );
        Ok(())
    }

    fn interpolant(&self) -> Option<Interpolant<'_>> {
        (self.dense && !self.pending && self.h_last != 0.0).then_some(Interpolant {
            t_start: self.t_old,
            h: self.h_last,
            kind: InterpolantKind::Dop853,
            coefficients: &self.cont,
        })
    }

    fn set_dense_output(&mut self, needed: bool) {
        self.dense = needed;
    }

    fn defer_dense_output(&mut self) -> bool {
        self.deferred = true;
        true
    }

    fn prepare_dense_output(&mut self, sys: &mut dyn OdeSystem) -> Result<(), OdeError> {
        if !self.pending {
            return Ok(());
        }
        form_dense(
            sys,
            &self.core,
            &self.k0_prev,
            &mut self.k_extra,
            &mut self.y_extra,
            &mut self.cont,
            self.t_old,
            &self.y_prev,
            self.h_last,
        )?;
        self.pending = false;
        Ok(())
    }

    fn state_modified(
        &mut self,
        sys: &mut dyn OdeSystem,
        t: f64,
        y: &[f64],
    ) -> Result<(), OdeError> {
        self.core.state_modified(sys, t, y)
    }
}
