//! The command line of the space robot example, parsed by `clap`, and the
//! checks that refuse, before any integration, a run the example cannot do.

use std::ffi::OsString;
use std::path::PathBuf;

use clap::error::ErrorKind;
use clap::parser::ValueSource;
use clap::{ArgMatches, CommandFactory, FromArgMatches, Parser};

use crate::sim::{Method, SimOptions};
use crate::support::num;

/// Name used in messages.
pub const PROGRAM: &str = "space_robot";

/// Default output directory (listed in `.gitignore`).
pub const DEFAULT_OUT: &str = "space_robot_out";

/// Refuse runs that would produce more output rows than this.
pub const MAX_ROWS: f64 = 1e7;

/// The step limit of `SpaceRobot::simulate` (`Integrator::max_steps`): an
/// RK4 run needing more steps is refused before it starts rather than
/// failing after 10^7 steps.
pub const MAX_STEPS: f64 = 1e7;

/// Text after the option list of `--help`.
const AFTER_HELP: &str = "\
Values may also be written as --option=value.

Output (in DIR):
  trajectory.csv  t,x,y,z,qw,qx,qy,qz,phi,theta,psi,vx,vy,vz,wx,wy,wz,
                  theta_y,theta_z,px,py,pz,hx,hy,hz,ke,
                  tau_yellow_hinge,tau_green_hinge  (SI units, radians, N m)
  summary.json    options, integrator statistics, momentum drifts, energy
                  range, largest drive torques
  *.png           position, velocity, euler_angles, angular_velocity,
                  arm_angles, drive_torques, angular_momentum, momentum_drift
  with --animate: animation.gif (first 60 s at 2x), animation.png (t = 3 s),
                  viewer.html (interactive 3D viewer: open it in a browser)";

/// The options as `clap` parses them; [`parse_args`] checks them together.
#[derive(Parser, Debug)]
#[command(
    name = PROGRAM,
    about = "space_robot: free-floating satellite with two prescribed-motion arms (Kane's method)",
    override_usage = "cargo run --release --example space_robot -- [OPTIONS]",
    after_help = AFTER_HELP
)]
struct Cli {
    /// integrator: adaptive Dormand-Prince 5(4) or 8(5,3), implicit Radau IIA (stiff), or fixed-step RK4
    #[arg(
        long,
        value_enum,
        ignore_case = true,
        default_value = "rk45",
        value_name = "rk45|dop853|radau|rk4",
        hide_possible_values = true
    )]
    method: Method,
    /// relative tolerance (rk45, dop853, radau)
    #[arg(long, value_name = "X", default_value = "1e-8", value_parser = positive, allow_negative_numbers = true)]
    rtol: f64,
    /// absolute tolerance (rk45, dop853, radau)
    #[arg(long, value_name = "X", default_value = "1e-10", value_parser = positive, allow_negative_numbers = true)]
    atol: f64,
    /// fixed step (rk4), s
    #[arg(long, value_name = "X", default_value = "0.01", value_parser = positive, allow_negative_numbers = true)]
    dt: f64,
    /// simulated time, s
    #[arg(long, value_name = "X", default_value = "300", value_parser = positive, allow_negative_numbers = true)]
    t_end: f64,
    /// spacing of the output rows, s
    #[arg(long, value_name = "X", default_value = "0.5", value_parser = positive, allow_negative_numbers = true)]
    output_dt: f64,
    /// output directory
    #[arg(long, value_name = "DIR", default_value = DEFAULT_OUT, value_parser = out_dir)]
    out: PathBuf,
    /// write trajectory.csv and summary.json only
    #[arg(long)]
    no_plots: bool,
    /// also write animation.gif, animation.png and viewer.html (independent of --no-plots)
    #[arg(long)]
    animate: bool,
    /// du/dt from the generic core instead of the generated code (to compare)
    #[arg(long)]
    generic: bool,
}

/// A validated run configuration.
pub struct Config {
    /// Options handed to the simulation.
    pub sim: SimOptions,
    /// Output directory.
    pub out: PathBuf,
    /// Whether to draw the PNG plots.
    pub plots: bool,
    /// Whether to write the animation and the viewer.
    pub animate: bool,
    /// Options given that the chosen method ignores, one message each (for
    /// stderr, without the program name).
    pub warnings: Vec<String>,
}

/// Parses the command line (without the program name). `--help` comes back
/// as an error of kind [`ErrorKind::DisplayHelp`], which
/// [`clap::Error::exit`] prints on stdout with exit status 0; every other
/// error exits with status 2.
pub fn parse_args<T: Into<OsString> + Clone>(
    args: impl IntoIterator<Item = T>,
) -> Result<Config, clap::Error> {
    let mut command = Cli::command();
    let args = std::iter::once(OsString::from(PROGRAM)).chain(args.into_iter().map(Into::into));
    let matches = command.try_get_matches_from_mut(args)?;
    let cli = Cli::from_arg_matches(&matches)?;
    let sim = SimOptions {
        method: cli.method,
        rtol: cli.rtol,
        atol: cli.atol,
        dt: cli.dt,
        t_end: cli.t_end,
        output_dt: cli.output_dt,
        generic: cli.generic,
    };
    check_row_count(&sim).map_err(|m| command.error(ErrorKind::ValueValidation, m))?;
    check_step_count(&sim).map_err(|m| command.error(ErrorKind::ValueValidation, m))?;
    Ok(Config {
        warnings: ignored_options(&matches, sim.method),
        sim,
        out: cli.out,
        plots: !cli.no_plots,
        animate: cli.animate,
    })
}

/// A positive finite number.
fn positive(value: &str) -> Result<f64, String> {
    let number: f64 = value
        .trim()
        .parse()
        .map_err(|_| "not a number".to_string())?;
    if !(number.is_finite() && number > 0.0) {
        return Err("must be a positive finite number".to_string());
    }
    Ok(number)
}

/// A non-empty directory name.
fn out_dir(value: &str) -> Result<PathBuf, String> {
    if value.is_empty() {
        return Err("the directory name is empty".to_string());
    }
    Ok(PathBuf::from(value))
}

/// Rejects an output spacing so fine that the rows would not fit in memory.
fn check_row_count(sim: &SimOptions) -> Result<(), String> {
    let rows = sim.t_end / sim.output_dt;
    if rows > MAX_ROWS {
        return Err(format!(
            "--output-dt {} with --t-end {} gives {rows:.1e} output rows (at most {MAX_ROWS:e}); increase --output-dt",
            num(sim.output_dt),
            num(sim.t_end)
        ));
    }
    Ok(())
}

/// The number of RK4 steps for step `dt` over `[0, t_end]`: `Rk4Step::Size`'s
/// rule, `⌈t_end/dt⌉`, or the nearest integer if `t_end/dt` is within a
/// relative 1e-9 of it.
pub fn rk4_steps(t_end: f64, dt: f64) -> f64 {
    let q = t_end / dt;
    let n = if (q - q.round()).abs() <= 1e-9 * q.max(1.0) {
        q.round()
    } else {
        q.ceil()
    };
    n.max(1.0)
}

/// Rejects an RK4 step so small that the run would hit the step limit.
fn check_step_count(sim: &SimOptions) -> Result<(), String> {
    if sim.method != Method::Rk4 {
        return Ok(());
    }
    let steps = rk4_steps(sim.t_end, sim.dt);
    if steps > MAX_STEPS {
        return Err(format!(
            "--dt {} with --t-end {} needs {steps:.1e} RK4 steps (at most {MAX_STEPS:e}, the integrator's step limit); increase --dt",
            num(sim.dt),
            num(sim.t_end)
        ));
    }
    Ok(())
}

/// The options given on the command line that `method` does not use.
fn ignored_options(matches: &ArgMatches, method: Method) -> Vec<String> {
    let (ignored, other, hint): (&[&str], _, _) = match method {
        Method::Rk45 | Method::Dop853 | Method::Radau => {
            (&["dt"], "rk4", "; add --method rk4 to use it")
        }
        Method::Rk4 => (&["rtol", "atol"], "rk45, dop853 or radau", ""),
    };
    let this = method.name();
    ignored
        .iter()
        .filter(|id| matches.value_source(id) == Some(ValueSource::CommandLine))
        .map(|id| {
            format!("warning: --{id} applies to --method {other} only and is ignored with --method {this}{hint}")
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(args: &[&str]) -> Result<Config, clap::Error> {
        parse_args(args)
    }

    fn config(args: &[&str]) -> Config {
        match parse(args) {
            Ok(config) => config,
            Err(e) => panic!("unexpected error for {args:?}: {e}"),
        }
    }

    #[test]
    fn defaults() {
        let c = config(&[]);
        assert!(matches!(c.sim.method, Method::Rk45));
        assert_eq!((c.sim.rtol, c.sim.atol, c.sim.dt), (1e-8, 1e-10, 0.01));
        assert_eq!((c.sim.t_end, c.sim.output_dt), (300.0, 0.5));
        assert_eq!(c.out, PathBuf::from("space_robot_out"));
        assert!(c.plots);
        assert!(c.warnings.is_empty());
    }

    #[test]
    fn all_options() {
        let c = config(&[
            "--method",
            "RK4",
            "--rtol=1e-6",
            "--atol",
            "1e-9",
            "--dt",
            "0.001",
            "--t-end",
            "10",
            "--output-dt=0.1",
            "--out",
            "x/y",
            "--no-plots",
        ]);
        assert!(matches!(c.sim.method, Method::Rk4));
        assert_eq!((c.sim.rtol, c.sim.atol, c.sim.dt), (1e-6, 1e-9, 0.001));
        assert_eq!((c.sim.t_end, c.sim.output_dt), (10.0, 0.1));
        assert_eq!(c.out, PathBuf::from("x/y"));
        assert!(!c.plots);
    }

    #[test]
    fn animate_is_independent_of_no_plots() {
        assert!(!config(&[]).animate);
        let c = config(&["--animate", "--no-plots"]);
        assert!(c.animate && !c.plots);
        let c = config(&["--animate"]);
        assert!(c.animate && c.plots);
        assert!(parse(&["--animate=yes"]).is_err());
    }

    #[test]
    fn help() {
        // clap reports --help as an "error" that prints the help on stdout
        // and exits with status 0.
        for args in [&["--help"][..], &["--rtol", "1", "-h"]] {
            let e = parse(args).err().expect("help");
            assert_eq!(e.kind(), ErrorKind::DisplayHelp, "{args:?}");
            assert_eq!(e.exit_code(), 0);
            let text = e.render().to_string();
            for needle in [
                "--method <rk45|dop853|radau|rk4>",
                "[default: 1e-8]",
                "trajectory.csv",
                "--no-plots",
            ] {
                assert!(text.contains(needle), "help lacks '{needle}':\n{text}");
            }
        }
    }

    #[test]
    fn errors_name_option_and_value() {
        // The needles are the old hand-written parser's, except where clap's
        // wording differs: "a value is required" for "needs a value", and a
        // missing value followed by another option names only the first.
        let cases: &[(&[&str], &[&str])] = &[
            (&["--bogus"], &["--bogus"]),
            (&["stray"], &["stray"]),
            (&["--rtol"], &["--rtol", "a value is required"]),
            (
                &["--rtol", "--atol", "1"],
                &["--rtol", "a value is required"],
            ),
            (&["--rtol", "abc"], &["--rtol", "'abc'", "not a number"]),
            (&["--atol=-1"], &["--atol", "'-1'", "positive"]),
            (&["--atol", "-1"], &["--atol", "'-1'", "positive"]),
            (&["--dt", "0"], &["--dt", "'0'"]),
            (&["--t-end", "inf"], &["--t-end", "'inf'"]),
            (&["--output-dt", "NaN"], &["--output-dt", "'NaN'"]),
            (
                &["--method", "euler"],
                &["--method", "'euler'", "rk45", "dop853", "radau", "rk4"],
            ),
            (&["--no-plots=yes"], &["--no-plots"]),
            (&["--out", ""], &["--out", "empty"]),
            (&["--output-dt", "1e-9"], &["--output-dt", "rows"]),
        ];
        for (args, needles) in cases {
            let e = match parse(args) {
                Err(e) => e,
                Ok(_) => panic!("{args:?} should fail"),
            };
            assert_eq!(e.exit_code(), 2, "{args:?}");
            let message = e.to_string();
            for needle in *needles {
                assert!(
                    message.contains(needle),
                    "{args:?}: '{message}' lacks '{needle}'"
                );
            }
        }
    }

    #[test]
    fn rk4_steps_follow_the_stepper_rule() {
        assert_eq!(rk4_steps(1.0, 0.1), 10.0);
        assert_eq!(rk4_steps(300.0, 0.01), 30_000.0);
        assert_eq!(rk4_steps(1.0, 0.3), 4.0);
        assert_eq!(rk4_steps(0.5, 1.0), 1.0);
    }

    #[test]
    fn dt_beyond_the_step_limit_is_refused() {
        // 300 / 3e-5 = 1e7 steps: at the limit, accepted.
        let c = config(&["--method", "rk4", "--dt", "3e-5"]);
        assert_eq!(rk4_steps(c.sim.t_end, c.sim.dt), MAX_STEPS);
        // One step more than the limit.
        let dt = 300.0 / (MAX_STEPS + 1.0);
        let e = parse(&["--method", "rk4", "--dt", &dt.to_string()])
            .err()
            .expect("refused");
        assert_eq!(e.exit_code(), 2);
        let message = e.to_string();
        for needle in [
            "--dt",
            "--t-end 300",
            "1.0e7 RK4 steps",
            "step limit",
            "increase --dt",
        ] {
            assert!(message.contains(needle), "'{message}' lacks '{needle}'");
        }
        // The limit depends on the span.
        assert!(parse(&["--method", "rk4", "--dt", "1e-6", "--t-end", "10"]).is_ok());
        assert!(parse(&["--method", "rk4", "--dt", "1e-6", "--t-end", "11"]).is_err());
        // rk45 does not use --dt: no refusal (a warning instead).
        let c = config(&["--dt", "1e-9"]);
        assert_eq!(c.warnings.len(), 1);
    }

    #[test]
    fn options_of_the_other_method_are_warned_about() {
        let c = config(&["--dt", "0.1"]);
        assert_eq!(
            c.warnings,
            [
                "warning: --dt applies to --method rk4 only and is ignored with --method rk45; add --method rk4 to use it"
            ]
        );
        let c = config(&["--method", "rk4", "--rtol", "1e-6", "--atol=1e-8"]);
        assert_eq!(
            c.warnings,
            [
                "warning: --rtol applies to --method rk45, dop853 or radau only and is ignored with --method rk4",
                "warning: --atol applies to --method rk45, dop853 or radau only and is ignored with --method rk4"
            ]
        );
        // Options of the chosen method, and defaults, give no warning.
        assert!(
            config(&["--method", "rk4", "--dt", "0.1"])
                .warnings
                .is_empty()
        );
        assert!(
            config(&["--rtol", "1e-6", "--atol", "1e-9"])
                .warnings
                .is_empty()
        );
        assert!(config(&["--method", "rk4"]).warnings.is_empty());
        // dop853 uses the tolerances and not the step.
        assert!(
            config(&["--method", "dop853", "--rtol", "1e-6", "--atol", "1e-9"])
                .warnings
                .is_empty()
        );
        assert_eq!(
            config(&["--method", "dop853", "--dt", "0.1"]).warnings,
            [
                "warning: --dt applies to --method rk4 only and is ignored with --method dop853; add --method rk4 to use it"
            ]
        );
    }

    #[test]
    fn dop853_with_its_tolerances() {
        for name in ["dop853", "DOP853"] {
            let c = config(&["--method", name, "--rtol=1e-12", "--atol", "1e-14"]);
            assert_eq!(c.sim.method, Method::Dop853, "{name}");
            assert_eq!((c.sim.rtol, c.sim.atol), (1e-12, 1e-14));
            assert_eq!(
                c.sim.library_method(),
                kane::models::space_robot::Method::Dop853 {
                    rtol: 1e-12,
                    atol: 1e-14
                }
            );
        }
        // The step limit is RK4's alone: a tiny --dt does not refuse dop853.
        assert!(parse(&["--method", "dop853", "--dt", "1e-9"]).is_ok());
        // Its tolerances are checked as rk45's.
        let e = parse(&["--method", "dop853", "--rtol", "0"]).err().unwrap();
        assert!(e.to_string().contains("--rtol"), "{e}");
    }

    #[test]
    fn radau_with_its_tolerances() {
        for name in ["radau", "RADAU"] {
            let c = config(&["--method", name, "--rtol=1e-6", "--atol", "1e-9"]);
            assert_eq!(c.sim.method, Method::Radau, "{name}");
            assert_eq!((c.sim.rtol, c.sim.atol), (1e-6, 1e-9));
            assert_eq!(
                c.sim.library_method(),
                kane::models::space_robot::Method::Radau {
                    rtol: 1e-6,
                    atol: 1e-9
                }
            );
            assert!(c.warnings.is_empty(), "{:?}", c.warnings);
        }
        assert_eq!(
            config(&["--method", "radau", "--dt", "0.1"]).warnings,
            [
                "warning: --dt applies to --method rk4 only and is ignored with --method radau; add --method rk4 to use it"
            ]
        );
        assert!(parse(&["--method", "radau", "--dt", "1e-9"]).is_ok());
        let e = parse(&["--method", "radau", "--atol", "-1"]).err().unwrap();
        assert!(e.to_string().contains("--atol"), "{e}");
    }
}
