//! `rotordyn`: nonlinear rotor-bearing dynamics and fault diagnosis.

use clap::{Parser, Subcommand};
use rotordyn_cli::commands;
use rotordyn_cli::error::CliResult;
use rotordyn_cli::flags;
use std::path::PathBuf;

#[derive(Parser)]
#[command(name = "rotordyn", version, about = "Nonlinear rotor-bearing dynamics and fault diagnosis", long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// List the built-in models, or print one as an editable TOML model file.
    Preset {
        /// Preset name (e.g. `paper`); omit to list them.
        name: Option<String>,
    },
    /// Export M, K, C, G (.npy and JSON) with the DOF table.
    Matrices {
        /// Model file or preset name.
        model: String,
        /// Output folder.
        #[arg(long)]
        out: PathBuf,
        /// Speed (rpm) at which speed-dependent bearings are evaluated.
        #[arg(long, allow_negative_numbers = true, value_parser = flags::speed_rpm)]
        speed: Option<f64>,
    },
    /// Damped natural frequencies, damping, whirl and mode shapes at one speed;
    /// with --out, the mode-shape figure too.
    Modal {
        /// Model file or preset name.
        model: String,
        /// Spin speed (rpm); default: the model's operating speed.
        #[arg(long, allow_negative_numbers = true, value_parser = flags::speed_rpm)]
        speed: Option<f64>,
        /// Output folder for the mode-shape figure (mode_shapes.svg/.png);
        /// none by default.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Number of modes drawn in the figure, lowest first (>= 1).
        #[arg(long, default_value_t = 4, value_parser = flags::count)]
        shapes: usize,
        /// Print the result as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Campbell diagram: modes tracked across speed by shape (MAC) and
    /// frequency continuity; tracks that cannot be continued are warned about
    /// on stderr.
    Campbell {
        /// Model file or preset name.
        model: String,
        /// Speeds in rpm: a:b:step, a:b:N:lin or a list.
        #[arg(long, default_value = "0:10000:100")]
        speeds: String,
        /// Number of modes to track (>= 1).
        #[arg(long, default_value_t = 8, value_parser = flags::count)]
        modes: usize,
        /// Output folder (CSV + SVG/PNG).
        #[arg(long, default_value = "campbell")]
        out: PathBuf,
        /// Print the result as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Forward and backward critical speeds (1X crossings), damped and undamped.
    Critical {
        /// Model file or preset name.
        model: String,
        /// Upper end of the speed range searched (rpm), 0 < max <= 1e6;
        /// default: 1.25 × 60·f of the highest tracked mode at rest (f in
        /// Hz), so that every tracked mode's 1X crossing lies in range.
        #[arg(long, allow_negative_numbers = true, value_parser = flags::max_rpm)]
        max_rpm: Option<f64>,
        /// Print the result as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Steady unbalance response (amplitude, phase lag, orbit axes) over speed.
    Unbalance {
        /// Model file or preset name.
        model: String,
        /// Speeds in rpm: a:b:step, a:b:N:lin or a list.
        #[arg(long, default_value = "0:8000:10")]
        speeds: String,
        /// Node numbers (comma-separated); default: all.
        #[arg(long, value_delimiter = ',')]
        nodes: Vec<usize>,
        /// Output folder (CSV + Bode plot).
        #[arg(long, default_value = "unbalance")]
        out: PathBuf,
        /// Print the result as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Gravity deflection and bearing reactions.
    Static {
        /// Model file or preset name.
        model: String,
        /// Print the result as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Nonlinear transient run (faults active): probes, Poincaré section, summary, figure.
    Run {
        /// Model file or preset name.
        model: String,
        /// Spin speed (rpm); default: the model's operating speed.
        #[arg(long, allow_negative_numbers = true, value_parser = flags::speed_rpm)]
        speed: Option<f64>,
        /// Revolutions simulated in total (default: the model's `integrator.revs`).
        #[arg(long)]
        revs: Option<usize>,
        /// Revolutions discarded as transient (default: the model's `integrator.discard_revs`).
        #[arg(long)]
        discard: Option<usize>,
        /// Time steps per revolution (default: the model's `integrator.steps_per_rev`).
        #[arg(long)]
        steps_per_rev: Option<usize>,
        /// Output folder.
        #[arg(long, default_value = "run")]
        out: PathBuf,
        /// Also write the probes as CSV.
        #[arg(long)]
        csv: bool,
        /// Record the probes every N-th step of the kept window (N divides the
        /// steps per revolution): files N× smaller; the Poincaré section, the
        /// energy balance and the summary still see every step.
        #[arg(long, default_value_t = 1, value_name = "N")]
        decimate: usize,
        /// Print the summary as JSON.
        #[arg(long)]
        json: bool,
        /// Observe, classify and draw the 4-panel figure at this node or DOF (e.g. node4,
        /// node6.y); default: the first `.y` probe, the figure drawn there.
        #[arg(long)]
        figure: Option<String>,
        /// Draw no 4-panel figure (`figure-nodeN.svg/png`); the classification is kept.
        #[arg(long)]
        no_figure: bool,
        /// Re-run at Δt/2 and certify the motion verdict on the two steps
        /// (the same as --certify dt).
        #[arg(long)]
        verify_dt: bool,
        /// The verdict's certificate: `none`, `dt` (convergence at Δt and
        /// Δt/2: one more run at twice the steps) or `full` (Δt, Δt/2, Δt/4,
        /// persistence over a second kept window, and the reference
        /// integrator: about eight runs' worth). Outcome: certified,
        /// artefact, transient or unresolved, with its numbers in the summary.
        #[arg(long, value_enum, value_name = "none|dt|full")]
        certify: Option<rotordyn_cli::certify::CertifyArg>,
        /// Estimate the largest Lyapunov exponent (two trajectories from the
        /// run's start, separation 1e-6 of the fault length scale,
        /// renormalised every revolution, averaged over the kept
        /// revolutions) and give it to the motion classifier: chaos then
        /// needs λ > 0.01 per revolution besides the 0-1 test, and
        /// quasi-periodic motion λ ≤ 0.01. Costs two more runs.
        #[arg(long)]
        lyapunov: bool,
        /// Craig–Bampton modal reduction: keep the nonlinear elements' DOFs
        /// and the bearing dampers' DOFs physically plus the N lowest
        /// fixed-interface modes (boundary clamped, from K and M at the run's
        /// speed); default: the full model. Probes and states stay physical.
        /// Checked on the paper preset with 32 shaft elements (133 DOF) at
        /// 4500 rpm: N = 20 (29 coordinates) keeps the orbits within 4e-4 of
        /// their amplitude, the pedestal within 7e-3 (below the Δt/2 change).
        #[arg(long, value_name = "N")]
        modes: Option<usize>,
        /// Linear propagator: `auto` (default: modal where it applies —
        /// average acceleration, no --modes, a well-conditioned eigenvector
        /// matrix — else physical), `modal` (an error where it does not
        /// apply) or `physical` (the step operator on q, q̇, q̈ with the event
        /// lattice). Both solve the same Newmark equations; the summary says
        /// which one ran.
        #[arg(
            long,
            value_parser = commands::run::parse_propagator,
            value_name = "auto|modal|physical"
        )]
        propagator: Option<rotordyn_transient::Propagator>,
        /// Time integrator: `newmark` (default: the model's Newmark-β /
        /// HHT-α with event location) or `reference` (adaptive
        /// Dormand–Prince 5(4) with event location, error-controlled to
        /// --rtol: the independent check of Newmark's results; explicit, so
        /// slow on stiff models; no --lyapunov). With `reference`, the
        /// certificate's levels are rtol/100 and rtol/10⁴ instead of Δt/2
        /// and Δt/4, and its independent check is Newmark.
        #[arg(long, value_name = "newmark|reference", default_value = "newmark")]
        integrator: String,
        /// Relative tolerance of the reference integrator's local error, in
        /// [1e-13, 1e-3] (default 1e-10).
        #[arg(long, value_name = "RTOL")]
        rtol: Option<f64>,
        /// Switch every fault off (each rub `enabled = false`, each looseness
        /// support `enabled = false`: pedestal on its foundation, kf3): the
        /// linear rotor-bearing-pedestal system's response.
        #[arg(long)]
        no_faults: bool,
    },
    /// Spectrum, orbit, Poincaré section and motion type of a measured signal (CSV with a header).
    Analyze {
        /// Signal file: CSV with a header row, Parquet (`.parquet`) or `.npy` (columns `0`, `1`, …).
        signal: PathBuf,
        /// Sampling rate (Hz); needed without a time column. Overrides the time column's rate.
        #[arg(long)]
        fs: Option<f64>,
        /// Time column (default: the first header `time` or `t`, alone or with a
        /// unit: `t [s]`, `Time (s)`, `time [ms]`, `time_s`); seconds unless its
        /// header names a unit. Never taken as a signal.
        #[arg(long, value_name = "COL")]
        time: Option<String>,
        /// Running speed (rpm); needed without a key-phasor column.
        #[arg(long)]
        rpm: Option<f64>,
        /// x column (default: `x`, else the first numeric column that is not time).
        #[arg(long)]
        x: Option<String>,
        /// y column (default: `y`, else the second numeric column).
        #[arg(long)]
        y: Option<String>,
        /// Tachometer / key-phasor column (one pulse per revolution).
        #[arg(long)]
        tach: Option<String>,
        /// Period-test tolerance as a fraction of the attractor span (measured data: noise, interpolation).
        #[arg(long, default_value_t = 1e-2)]
        tol: f64,
        /// Keep only this band before the analysis, in orders of the running
        /// speed, `LO:HI` (e.g. `0:10`: a 10X low-pass; zero-phase).
        #[arg(long, value_name = "LO:HI")]
        band: Option<String>,
        /// Measurement noise (standard deviation, in the signal's units) that the
        /// period test ignores: `auto` estimates it from the record's upper band,
        /// `off` ignores none, or a number.
        #[arg(
            long,
            default_value = "auto",
            value_name = "auto|off|SIGMA",
            allow_negative_numbers = true
        )]
        noise: String,
        /// Fill runs of up to N missing samples (empty or NaN cells of the x and
        /// y columns) by linear interpolation; 0 refuses any (the default).
        #[arg(long, default_value_t = 0, value_name = "N")]
        fill_gaps: usize,
        /// Print the result as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Wavelet-packet band energies of a signal (paper §3.4: db44, 4 levels, 1024 Hz).
    Bands {
        /// Signal file (CSV with a header, Parquet `.parquet`, `.npy`), or a `rotordyn run` output folder.
        signal: PathBuf,
        /// Sampling rate of the signal (Hz); needed for CSV files without a time column.
        #[arg(long)]
        fs: Option<f64>,
        /// Analysis rate after resampling (Hz); 0 keeps the input rate.
        #[arg(long, default_value_t = 1024.0, allow_negative_numbers = true, value_parser = flags::nonneg)]
        resample: f64,
        /// Wavelet: db1..db45 (MATLAB/PyWavelets convention) or haar.
        #[arg(long, default_value = "db44")]
        wavelet: String,
        /// Decomposition level (2^level bands).
        #[arg(long, default_value_t = 4)]
        level: usize,
        /// Extension mode: symmetric (MATLAB sym), periodization, zero.
        #[arg(long, default_value = "symmetric")]
        mode: String,
        /// Band order: freq (frequency order, paper Table 1) or natural (MATLAB wenergy).
        #[arg(long, default_value = "freq")]
        order: String,
        /// Column (CSV; default: the first numeric column that is not time) or probe
        /// (run folder; default: the DOF the run observed, `summary.json`'s `observe.dof`).
        #[arg(long)]
        column: Option<String>,
        /// Running speed (rpm): flags the band holding 2X.
        #[arg(long)]
        rpm: Option<f64>,
        /// Folder for bands.csv and the bar chart.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Print the result as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Parameter sweep (speed, fault parameters…): bifurcation data, motion maps; resumable, shardable.
    Sweep(commands::sweep::SweepArgs),
    /// The seed paper's whole study on the built-in model, as a report (index.html + report.md).
    Paper(commands::paper::PaperArgs),
    /// Merge sweep shards into the file an unsharded run writes.
    Merge(commands::sweep::MergeArgs),
    /// Convert a ROSS 2.x rotor file (`Rotor.save`) into a model file; what
    /// cannot be converted is an error naming the element and field,
    /// approximations are warnings (docs/ross.md).
    ImportRoss {
        /// ROSS rotor file (.toml).
        file: PathBuf,
        /// Model file to write.
        #[arg(long)]
        out: PathBuf,
        /// Operating speed written to the model (rpm; ROSS rotors have none), default 0.
        #[arg(long, allow_negative_numbers = true, value_parser = flags::speed_rpm)]
        speed: Option<f64>,
    },
    /// Write a model (file or preset) as a ROSS 2.x rotor file for
    /// `Rotor.load`: the exact subset only (docs/ross.md).
    ExportRoss {
        /// Model file or preset name.
        model: String,
        /// ROSS rotor file to write (.toml).
        #[arg(long)]
        out: PathBuf,
    },
    /// Periodic branch in a parameter by shooting and pseudo-arclength continuation: stability, folds, period doublings.
    Continue(commands::continue_cmd::ContinueArgs),
}

fn run(cli: Cli) -> CliResult<()> {
    match cli.command {
        Command::Preset { name } => commands::preset::run(name.as_deref()),
        Command::Matrices { model, out, speed } => commands::matrices::run(&model, &out, speed),
        Command::Modal {
            model,
            speed,
            out,
            shapes,
            json,
        } => commands::linear::modal(&model, speed, out.as_deref(), shapes, json),
        Command::Campbell {
            model,
            speeds,
            modes,
            out,
            json,
        } => commands::linear::campbell(&model, &speeds, modes, &out, json),
        Command::Critical {
            model,
            max_rpm,
            json,
        } => commands::linear::critical(&model, max_rpm, json),
        Command::Unbalance {
            model,
            speeds,
            nodes,
            out,
            json,
        } => commands::linear::unbalance(&model, &speeds, &nodes, &out, json),
        Command::Static { model, json } => commands::linear::statics(&model, json),
        Command::Run {
            model,
            speed,
            revs,
            discard,
            steps_per_rev,
            out,
            csv,
            decimate,
            json,
            figure,
            no_figure,
            verify_dt,
            certify,
            lyapunov,
            modes,
            propagator,
            integrator,
            rtol,
            no_faults,
        } => {
            let certify = rotordyn_cli::flags::certify_level(verify_dt, certify)?;
            let integrator = commands::run::parse_integrator(&integrator, rtol, lyapunov)?;
            let o = commands::run::RunOptions {
                no_faults,
                speed_rpm: speed,
                revs,
                discard,
                steps_per_rev,
                csv,
                decimate,
                json,
                figure,
                no_figure,
                certify,
                lyapunov,
                modes,
                propagator,
                integrator,
            };
            commands::run::run(&model, &out, &o)
        }
        Command::Analyze {
            signal,
            fs,
            time,
            rpm,
            x,
            y,
            tach,
            tol,
            band,
            noise,
            fill_gaps,
            json,
        } => {
            let a = commands::analyze::AnalyzeArgs {
                fs_hz: fs,
                time,
                rpm,
                x,
                y,
                tach,
                tol,
                band,
                noise,
                fill_gaps,
                json,
            };
            commands::analyze::run(&signal, &a)
        }
        Command::Bands {
            signal,
            fs,
            resample,
            wavelet,
            level,
            mode,
            order,
            column,
            rpm,
            out,
            json,
        } => {
            let o = commands::bands::BandsOptions {
                fs_hz: fs,
                resample_hz: resample,
                wavelet,
                level,
                mode,
                order,
                column,
                rpm,
                out,
                json,
            };
            commands::bands::run(&signal, &o)
        }
        Command::Paper(args) => commands::paper::run(&args),
        Command::Sweep(args) => commands::sweep::run(&args),
        Command::Merge(args) => commands::sweep::merge(&args),
        Command::ImportRoss { file, out, speed } => commands::ross::import(&file, &out, speed),
        Command::ExportRoss { model, out } => commands::ross::export(&model, &out),
        Command::Continue(args) => commands::continue_cmd::run(&args),
    }
}

fn main() {
    // A failed write to stdout is exit code 1 with a message; only a reader
    // that goes away (`rotordyn preset paper | head`) ends quietly.
    rotordyn_cli::stdout::install_panic_hook();
    let cli = Cli::parse();
    let result = run(cli);
    rotordyn_cli::stdout::finish();
    if let Err(e) = result {
        // the first line is `error: <message>`; a model-file error with a
        // position adds the offending source line below it
        eprint!("{}", e.report(rotordyn_cli::diagnostic::color_for_stderr()));
        std::process::exit(e.exit_code());
    }
}
