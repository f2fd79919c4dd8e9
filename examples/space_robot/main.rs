//! Space robot: a free-floating satellite with two prescribed-motion arms.
//!
//! The satellite (a box `L x L/5 x L/5`, mass `M`) carries one arm rotating
//! about the body z axis by `theta_z(t) = -10° (1 - cos 0.8 t)` and one
//! rotating about the y axis by `theta_y(t) = 20° sin 1.5 t` (each arm of
//! length `L`, mass `M/4`). The arms' motion is prescribed, so with no external
//! forces the total linear momentum and the angular momentum about the system
//! centre of mass are constant: the run reports how well the integrator keeps
//! them.
//!
//! ```text
//! cargo run --release --example space_robot -- [OPTIONS]
//! ```
//!
//! Options (defaults in brackets):
//!
//! * `--method rk45|rk4`  integrator: adaptive Dormand-Prince 5(4) or fixed-step RK4 [rk45]
//! * `--rtol X`           relative tolerance of rk45 [1e-8]
//! * `--atol X`           absolute tolerance of rk45 [1e-10]
//! * `--dt X`             step of rk4, s [0.01]
//! * `--t-end X`          simulated time, s [300]
//! * `--output-dt X`      spacing of the output rows, s [0.5]
//! * `--out DIR`          output directory [space_robot_out]
//! * `--no-plots`         write the CSV and JSON only, no PNG plots
//! * `--help`, `-h`       print the help and exit
//!
//! Values may also be given as `--option=value`.
//!
//! Output, in `DIR`:
//!
//! * `trajectory.csv`: one row per output time from 0 to `t_end` inclusive,
//!   columns `t,x,y,z,qw,qx,qy,qz,phi,theta,psi,vx,vy,vz,wx,wy,wz,theta_y,theta_z,px,py,pz,hx,hy,hz,ke`
//!   (satellite centre of mass position and velocity in inertial components,
//!   body-to-inertial quaternion, body-fixed 1-2-3 Euler angles, body angular
//!   velocity in body components, arm angles, total linear momentum, angular
//!   momentum about the system centre of mass in inertial components, kinetic
//!   energy; SI units, radians), every value with 17 significant digits;
//! * `summary.json`: options, integrator statistics, maximal relative momentum
//!   drifts and the kinetic energy range (also printed on stdout);
//! * PNG plots (unless `--no-plots`): `position.png`, `velocity.png`,
//!   `euler_angles.png`, `angular_velocity.png`, `arm_angles.png`,
//!   `angular_momentum.png` and `momentum_drift.png`.
//!
//! Exit status: 0 on success, 1 if the simulation or writing the output fails,
//! 2 for invalid options.

mod output;
mod plots;
mod sim;

use std::ffi::OsString;
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::{Duration, Instant};

use sim::{Method, SimOptions};

/// Name used in messages.
const PROGRAM: &str = "space_robot";

/// Default output directory (listed in `.gitignore`).
const DEFAULT_OUT: &str = "space_robot_out";

/// Refuse runs that would produce more output rows than this.
const MAX_ROWS: f64 = 1e7;

/// Runs that take longer than this show a progress indication on stderr.
const PROGRESS_AFTER: Duration = Duration::from_secs(1);

/// The help text printed by `--help`.
const HELP: &str = "\
space_robot: free-floating satellite with two prescribed-motion arms (Kane's method)

USAGE:
    cargo run --release --example space_robot -- [OPTIONS]

OPTIONS:
    --method <rk45|rk4>  integrator: adaptive Dormand-Prince 5(4) or fixed-step RK4 [default: rk45]
    --rtol <X>           relative tolerance (rk45) [default: 1e-8]
    --atol <X>           absolute tolerance (rk45) [default: 1e-10]
    --dt <X>             fixed step (rk4), s [default: 0.01]
    --t-end <X>          simulated time, s [default: 300]
    --output-dt <X>      spacing of the output rows, s [default: 0.5]
    --out <DIR>          output directory [default: space_robot_out]
    --no-plots           write trajectory.csv and summary.json only
    -h, --help           print this help

Values may also be written as --option=value.

OUTPUT (in DIR):
    trajectory.csv       t,x,y,z,qw,qx,qy,qz,phi,theta,psi,vx,vy,vz,wx,wy,wz,
                         theta_y,theta_z,px,py,pz,hx,hy,hz,ke  (SI units, radians)
    summary.json         options, integrator statistics, momentum drifts, energy range
    *.png                position, velocity, euler_angles, angular_velocity,
                         arm_angles, angular_momentum, momentum_drift
";

/// What the command line asks for.
enum Command {
    /// Print the help.
    Help,
    /// Run the simulation.
    Run(Config),
}

/// A validated run configuration.
struct Config {
    /// Options handed to the simulation.
    sim: SimOptions,
    /// Output directory.
    out: PathBuf,
    /// Whether to draw the PNG plots.
    plots: bool,
}

/// The default configuration.
fn default_config() -> Config {
    Config {
        sim: SimOptions {
            method: Method::Rk45,
            rtol: 1e-8,
            atol: 1e-10,
            dt: 0.01,
            t_end: 300.0,
            output_dt: 0.5,
        },
        out: PathBuf::from(DEFAULT_OUT),
        plots: true,
    }
}

fn main() -> ExitCode {
    let command = match parse_args(std::env::args_os().skip(1)) {
        Ok(command) => command,
        Err(message) => {
            eprintln!("{PROGRAM}: {message} (try --help)");
            return ExitCode::from(2);
        }
    };
    match command {
        Command::Help => {
            print!("{HELP}");
            ExitCode::SUCCESS
        }
        Command::Run(config) => match run(&config) {
            Ok(()) => ExitCode::SUCCESS,
            Err(message) => {
                eprintln!("{PROGRAM}: {message}");
                ExitCode::FAILURE
            }
        },
    }
}

/// Parses the command line (without the program name).
fn parse_args(args: impl IntoIterator<Item = OsString>) -> Result<Command, String> {
    let mut config = default_config();
    let mut args = args.into_iter();
    while let Some(arg) = args.next() {
        let arg = arg
            .into_string()
            .map_err(|bad| format!("argument '{}' is not valid UTF-8", bad.to_string_lossy()))?;
        let (name, inline) = match arg.split_once('=') {
            Some((name, value)) if name.starts_with("--") => {
                (name.to_string(), Some(value.to_string()))
            }
            _ => (arg.clone(), None),
        };
        match name.as_str() {
            "-h" | "--help" | "--no-plots" => {
                if inline.is_some() {
                    return Err(format!("option {name} takes no value (got '{arg}')"));
                }
                if name == "--no-plots" {
                    config.plots = false;
                } else {
                    return Ok(Command::Help);
                }
            }
            "--method" | "--rtol" | "--atol" | "--dt" | "--t-end" | "--output-dt" | "--out" => {
                let value = match inline {
                    Some(value) => value,
                    None => next_value(&name, &mut args)?,
                };
                apply_option(&mut config, &name, &value)?;
            }
            _ if name.starts_with('-') => return Err(format!("unknown option '{arg}'")),
            _ => return Err(format!("unexpected argument '{arg}'")),
        }
    }
    check_row_count(&config.sim)?;
    Ok(Command::Run(config))
}

/// Takes the value that follows option `name`.
fn next_value(name: &str, args: &mut impl Iterator<Item = OsString>) -> Result<String, String> {
    let value = args
        .next()
        .ok_or_else(|| format!("option {name} needs a value"))?
        .into_string()
        .map_err(|bad| {
            format!(
                "value '{}' for {name} is not valid UTF-8",
                bad.to_string_lossy()
            )
        })?;
    if value.starts_with("--") {
        return Err(format!(
            "option {name} needs a value (got option '{value}')"
        ));
    }
    Ok(value)
}

/// Stores the value of one option taking a value.
fn apply_option(config: &mut Config, name: &str, value: &str) -> Result<(), String> {
    let sim = &mut config.sim;
    match name {
        "--method" => sim.method = parse_method(value)?,
        "--rtol" => sim.rtol = parse_positive(name, value)?,
        "--atol" => sim.atol = parse_positive(name, value)?,
        "--dt" => sim.dt = parse_positive(name, value)?,
        "--t-end" => sim.t_end = parse_positive(name, value)?,
        "--output-dt" => sim.output_dt = parse_positive(name, value)?,
        "--out" => {
            if value.is_empty() {
                return Err("invalid value '' for --out: the directory name is empty".to_string());
            }
            config.out = PathBuf::from(value);
        }
        _ => return Err(format!("unknown option '{name}'")),
    }
    Ok(())
}

/// Parses `--method`.
fn parse_method(value: &str) -> Result<Method, String> {
    match value.to_ascii_lowercase().as_str() {
        "rk45" => Ok(Method::Rk45),
        "rk4" => Ok(Method::Rk4),
        _ => Err(format!(
            "invalid value '{value}' for --method: expected 'rk45' or 'rk4'"
        )),
    }
}

/// Parses a positive finite number given to option `name`.
fn parse_positive(name: &str, value: &str) -> Result<f64, String> {
    let number: f64 = value
        .trim()
        .parse()
        .map_err(|_| format!("invalid value '{value}' for {name}: not a number"))?;
    if !(number.is_finite() && number > 0.0) {
        return Err(format!(
            "invalid value '{value}' for {name}: must be a positive finite number"
        ));
    }
    Ok(number)
}

/// Rejects an output spacing so fine that the rows would not fit in memory.
fn check_row_count(sim: &SimOptions) -> Result<(), String> {
    let rows = sim.t_end / sim.output_dt;
    if rows > MAX_ROWS {
        return Err(format!(
            "--output-dt {} with --t-end {} gives {rows:.1e} output rows (at most {MAX_ROWS:e}); increase --output-dt",
            output::num(sim.output_dt),
            output::num(sim.t_end)
        ));
    }
    Ok(())
}

/// Runs the simulation and writes every output.
fn run(config: &Config) -> Result<(), String> {
    std::fs::create_dir_all(&config.out).map_err(|e| {
        format!(
            "cannot create output directory '{}': {e}",
            config.out.display()
        )
    })?;
    let (rows, info) = simulate(&config.sim)?;
    if rows.is_empty() {
        return Err("the simulation returned no output rows".to_string());
    }
    let summary = output::Summary::new(&config.sim, &info, &rows);
    let csv = config.out.join("trajectory.csv");
    output::write_csv(&csv, &rows).map_err(|e| write_error(&csv, &e))?;
    let json = config.out.join("summary.json");
    output::write_json(&json, &summary).map_err(|e| write_error(&json, &e))?;
    let pngs = if config.plots {
        plots::write_all(&config.out, &rows)?
    } else {
        Vec::new()
    };
    print!("{}", summary.to_text());
    print_written(&config.out, &pngs);
    Ok(())
}

/// Message for a failed write of `path`.
fn write_error(path: &Path, error: &std::io::Error) -> String {
    format!("cannot write '{}': {error}", path.display())
}

/// Prints the list of files written.
fn print_written(out: &Path, pngs: &[String]) {
    println!("wrote {}/trajectory.csv", out.display());
    println!("wrote {}/summary.json", out.display());
    if !pngs.is_empty() {
        println!(
            "wrote {} plots in {}: {}",
            pngs.len(),
            out.display(),
            pngs.join(", ")
        );
    }
}

/// Runs the simulation, showing progress on stderr once it takes a while.
fn simulate(opts: &SimOptions) -> Result<(Vec<sim::Row>, sim::RunInfo), String> {
    let mut progress = Progress::new();
    let result = sim::run(opts, &mut |fraction| progress.update(fraction));
    progress.finish();
    result.map_err(|e| format!("simulation failed: {e}"))
}

/// Progress indication on stderr, shown only after [`PROGRESS_AFTER`]: a line
/// redrawn in place on a terminal, otherwise (a log file, CI) a new line now
/// and then.
struct Progress {
    /// When the run started.
    start: Instant,
    /// When the indication was last drawn, if ever.
    last: Option<Instant>,
    /// Whether stderr is a terminal.
    terminal: bool,
}

impl Progress {
    /// Starts the clock.
    fn new() -> Self {
        let terminal = std::io::stderr().is_terminal();
        Self {
            start: Instant::now(),
            last: None,
            terminal,
        }
    }

    /// Time between two redraws.
    fn interval(&self) -> Duration {
        if self.terminal {
            Duration::from_millis(200)
        } else {
            Duration::from_secs(5)
        }
    }

    /// Draws the indication if it is due.
    fn update(&mut self, fraction: f64) {
        let now = Instant::now();
        let elapsed = now.duration_since(self.start);
        if elapsed < PROGRESS_AFTER {
            return;
        }
        if self
            .last
            .is_some_and(|last| now.duration_since(last) < self.interval())
        {
            return;
        }
        self.last = Some(now);
        let percent = (fraction.clamp(0.0, 1.0) * 100.0).floor();
        let line = format!(
            "simulating: {percent:3.0}% ({:.0} s)",
            elapsed.as_secs_f64()
        );
        if self.terminal {
            eprint!("\r{line}");
            // Progress is best effort: a failed flush of stderr is not an error.
            let _ = std::io::stderr().flush();
        } else {
            eprintln!("{line}");
        }
    }

    /// Ends the indication, if one was drawn.
    fn finish(&self) {
        if self.last.is_some() {
            let line = format!(
                "simulating: done in {:.1} s",
                self.start.elapsed().as_secs_f64()
            );
            if self.terminal {
                eprintln!("\r{line}      ");
            } else {
                eprintln!("{line}");
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(args: &[&str]) -> Result<Command, String> {
        parse_args(args.iter().map(OsString::from))
    }

    fn config(args: &[&str]) -> Config {
        match parse(args) {
            Ok(Command::Run(config)) => config,
            Ok(Command::Help) => panic!("unexpected help for {args:?}"),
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
    fn help() {
        assert!(matches!(parse(&["--help"]), Ok(Command::Help)));
        assert!(matches!(parse(&["--rtol", "1", "-h"]), Ok(Command::Help)));
    }

    #[test]
    fn errors_name_option_and_value() {
        let cases: &[(&[&str], &[&str])] = &[
            (&["--bogus"], &["--bogus"]),
            (&["stray"], &["stray"]),
            (&["--rtol"], &["--rtol", "needs a value"]),
            (&["--rtol", "--atol", "1"], &["--rtol", "--atol"]),
            (&["--rtol", "abc"], &["--rtol", "'abc'", "not a number"]),
            (&["--atol=-1"], &["--atol", "'-1'", "positive"]),
            (&["--dt", "0"], &["--dt", "'0'"]),
            (&["--t-end", "inf"], &["--t-end", "'inf'"]),
            (&["--output-dt", "NaN"], &["--output-dt", "'NaN'"]),
            (&["--method", "euler"], &["--method", "'euler'"]),
            (&["--no-plots=yes"], &["--no-plots"]),
            (&["--out", ""], &["--out"]),
            (&["--output-dt", "1e-9"], &["--output-dt", "rows"]),
        ];
        for (args, needles) in cases {
            let message = match parse(args) {
                Err(message) => message,
                Ok(_) => panic!("{args:?} should fail"),
            };
            for needle in *needles {
                assert!(
                    message.contains(needle),
                    "{args:?}: '{message}' lacks '{needle}'"
                );
            }
        }
    }
}
