//! `duet plan`: the dry run. Checks the script, plans it (Levels I and II),
//! and prints the phase table, or the whole plan as JSON; nothing moves.

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::PathBuf;

use duet::plan::{Chain, Plan};
use duet::program::Program;
use duet::report::schema::{Output, Versioned};
use duet::report::{self, Finding, SourceFile};
use duet::robot::{ArmSide, LinkId, LinkIndex, Links, Robot};

use super::outdir::{Access, OutDir};
use super::{Context, ExitStatus, Format, output, script};

#[derive(Debug, clap::Args)]
pub struct PlanArgs {
    /// The script to plan; `-` reads standard input.
    pub file: PathBuf,
    /// How to print the plan: a table for people, or everything (phases,
    /// sampled joint references, torques, Δ_i) as JSON on standard output.
    #[arg(long, value_enum, default_value_t = Format::Human)]
    pub format: Format,
    /// Write plan.html (the replay of the planned motion) and the workspace,
    /// joint, torque and squeeze plots as .svg into this folder.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Read robot files only from inside this folder (default: the
    /// script's folder).
    #[arg(long, value_name = "DIR")]
    pub root: Option<PathBuf>,
}

pub fn run(ctx: &Context, args: &PlanArgs) -> ExitStatus {
    let script = match script::load_in(ctx, &args.file, args.format, args.root.as_deref()) {
        Ok(s) => s,
        Err(status) => return status,
    };
    let mut diagnostics = script.findings();
    let program = match script.program_or_report(ctx, args.format, &diagnostics) {
        Ok(p) => p,
        Err(status) => return status,
    };
    // The folder is found writable and taken before planning.
    let out = match args
        .out
        .as_deref()
        .map(|dir| OutDir::open(dir, Access::Alone, &["plan.html"]))
    {
        Some(Err(e)) => return e.report(),
        Some(Ok(out)) => Some(out),
        None => None,
    };
    let planned = report::finding::planned(program, &script.robot, &mut diagnostics);
    let written = out.as_ref().map(|out| {
        let page = report::html::PlanPage {
            file: &script.file,
            program,
            robot: &script.robot,
            plan: &planned.plan,
            findings: &diagnostics,
        };
        out.write_page("plan.html", &report::html::plan_page(&page))
            .map_err(|e| (out.path(), e))
    });
    let status = print(
        ctx,
        args,
        &script.file,
        program,
        &script.robot,
        &planned.plan,
        &diagnostics,
    );
    match written {
        Some(Err((dir, e))) => {
            eprintln!("error: cannot write into `{}`: {e}", dir.display());
            // The plan's own errors are the news; else the file is.
            if status == ExitStatus::Success {
                ExitStatus::Error
            } else {
                status
            }
        }
        _ => status,
    }
}

/// Prints the plan as `--format` asks, with its findings.
fn print(
    ctx: &Context,
    args: &PlanArgs,
    file: &SourceFile,
    program: &duet::program::Program,
    robot: &Robot,
    plan: &Plan,
    diagnostics: &[Finding],
) -> ExitStatus {
    match args.format {
        Format::Human => {
            let status = output::emit(ctx, Format::Human, file, diagnostics);
            if status == ExitStatus::Success {
                let table = table(file, program, plan, robot);
                let _ = std::io::stdout().lock().write_all(table.as_bytes());
            }
            status
        }
        Format::Json => {
            let mut out = std::io::BufWriter::new(std::io::stdout().lock());
            let _ = write_json(&mut out, file, program, robot, plan, diagnostics);
            let _ = writeln!(out);
            ExitStatus::of(diagnostics)
        }
    }
}

/// The peak torque of an arm over a phase, the joint it is at (the one
/// closest to its limit) and the margin left to that limit.
fn torque_cell(peaks: &[f64; 3], limits: &[f64; 3]) -> String {
    let (j, ratio) = duet::plan::closest_to_limit(peaks, limits);
    format!(
        "{:>5.1} j{j} {:>3.0} %",
        peaks[j],
        (100.0 * (1.0 - ratio)).max(-999.0)
    )
}

/// The smallest and largest grip force of a phase, N.
fn squeeze_range(phase: &duet::plan::Phase) -> (f64, f64) {
    let f = &phase.squeeze;
    (f.start.min(f.end), f.start.max(f.end))
}

/// The phase table of `duet plan`.
pub fn table(file: &SourceFile, program: &Program, plan: &Plan, robot: &Robot) -> String {
    let limits = ArmSide::BOTH.map(|s| robot.arm(s).links.map(|l| l.torque_limit));
    let mut out = String::new();
    let _ = writeln!(
        out,
        "plan of `{}`: {} phases, {:.3} s, sampled every {} ms",
        file.name,
        plan.phases.len(),
        plan.duration(),
        plan.samples.dt * 1000.0
    );
    #[allow(clippy::write_literal)] // the header's words line up with the rows' format
    let _ = writeln!(
        out,
        "{:>3}  {:<10} {:>4}  {:>7} {:>7}  {:<5}  {:<6} {:>7}  {:<16}  {:<16}  {:<30}  {:<30}  {}",
        "#",
        "phase",
        "line",
        "start",
        "end",
        "arms",
        "chain",
        "θ̇ max",
        "τ left (margin)",
        "τ right (margin)",
        "Δ/Δu left 1-3 (rad/s²)",
        "Δ/Δu right 1-3 (rad/s²)",
        "squeeze (N)"
    );
    for (i, phase) in plan.phases.iter().enumerate() {
        let stats = &plan.stats[i];
        let delta = &plan.delta[i];
        let unmeasured = plan
            .unmeasured
            .get(i)
            .copied()
            .unwrap_or(Links::splat(f64::NAN));
        let arms = match phase.arms {
            [true, true] => "both",
            [true, false] => "left",
            [false, true] => "right",
            [false, false] => "-",
        };
        let chain = match phase.chain {
            Chain::Open => "open",
            Chain::Closed => "closed",
        };
        let (lo, hi) = squeeze_range(phase);
        let squeeze = if lo == hi {
            format!("{lo:.1}")
        } else {
            format!("{lo:.1}-{hi:.1}")
        };
        let d = |side: ArmSide| {
            let cell = |i: LinkIndex| {
                let l = LinkId::new(side, i);
                format!("{:>5.0}/{:<4.0}", delta[l], unmeasured[l])
            };
            let [a, b, c] = LinkIndex::ALL.map(cell);
            format!("{a} {b} {c}")
        };
        let _ = writeln!(
            out,
            "{:>3}  {:<10} {:>4}  {:>7.3} {:>7.3}  {:<5}  {:<6} {:>7.2}  {:<16}  {:<16}  {:<30}  {:<30}  {}",
            i + 1,
            phase.kind.name(),
            file.line(phase.span.start as usize),
            phase.start,
            phase.end,
            arms,
            chain,
            stats.peak_rate[ArmSide::Left].max(stats.peak_rate[ArmSide::Right]),
            torque_cell(stats.peak_torque.arm(ArmSide::Left), &limits[ArmSide::Left]),
            torque_cell(
                stats.peak_torque.arm(ArmSide::Right),
                &limits[ArmSide::Right]
            ),
            d(ArmSide::Left),
            d(ArmSide::Right),
            squeeze
        );
    }
    let _ = writeln!(out, "{}", certification(file, program, plan, robot));
    out
}

/// What the plan certifies: the set of plants over which the reaching
/// condition holds at every sample within the torque limits, and the
/// layers sized for it.
fn certification(file: &SourceFile, program: &Program, plan: &Plan, robot: &Robot) -> String {
    let declared = report::uncertainty::uncertainty(file, program);
    let set = report::uncertainty::certified(file, program, robot, plan.certified);
    let whose = if program.uncertainty.is_default() {
        "the default set"
    } else {
        "the declared set"
    };
    let kappa = |side: ArmSide| {
        let [a, b, c] = *plan.layers.arm(side);
        format!("{a:.2} {b:.2} {c:.2}")
    };
    let over = if plan.certified >= 1.0 {
        format!("{whose}, {}", report::uncertainty::words(&set, program))
    } else {
        format!(
            "{:.0} % of the widths of {whose}, {} (declared {})",
            100.0 * plan.certified,
            report::uncertainty::words(&set, program),
            report::uncertainty::words(&declared, program)
        )
    };
    format!(
        "certified: the reaching condition holds at every sample within the torque limits over {over}; layer κ left {} right {}",
        kappa(ArmSide::Left),
        kappa(ArmSide::Right)
    )
}

/// The plan as JSON, serialized straight from the plan's own arrays (no
/// intermediate tree: a long plan's samples run to hundreds of megabytes).
#[derive(serde::Serialize, schemars::JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct PlanJson<'a> {
    file: &'a str,
    feasible: bool,
    duration: f64,
    reference_model: ReferenceJson,
    delta_margin: f64,
    /// The set over which the reaching condition holds at every sample
    /// within the torque limits, and the share of the declared set's
    /// widths it is.
    certified: CertifiedJson,
    /// κ_i of each link's boundary layer for the run.
    layers: Links<f64>,
    phases: Vec<PhaseJson<'a>>,
    samples: SamplesJson<'a>,
    diagnostics: Vec<report::JsonDiagnostic>,
    errors: usize,
    warnings: usize,
}

impl Output for PlanJson<'_> {
    const NAME: &'static str = "plan";
    const SCHEMA_VERSION: u32 = 1;
}

#[derive(serde::Serialize, schemars::JsonSchema)]
#[schemars(deny_unknown_fields)]
struct CertifiedJson {
    share: f64,
    #[serde(flatten)]
    set: report::uncertainty::UncertaintyJson,
}

#[derive(serde::Serialize, schemars::JsonSchema)]
#[schemars(deny_unknown_fields)]
struct ReferenceJson {
    omega: f64,
    zeta: f64,
}

#[derive(serde::Serialize, schemars::JsonSchema)]
#[schemars(deny_unknown_fields)]
struct PhaseJson<'a> {
    index: usize,
    name: &'a str,
    line: usize,
    start: f64,
    end: f64,
    arms: Vec<&'static str>,
    chain: Chain,
    primitive: Option<duet::program::Primitive>,
    peak_rate: [f64; 2],
    peak_speed: [f64; 2],
    peak_torque: ArmsJson<[f64; 3]>,
    delta: Links<f64>,
    /// Δ_iu: what interaction compensation leaves out, rad/s².
    unmeasured_bound: Links<f64>,
    switching_gain: Links<f64>,
    squeeze: [f64; 2],
}

#[derive(serde::Serialize, schemars::JsonSchema)]
#[schemars(deny_unknown_fields)]
struct ArmsJson<T> {
    left: T,
    right: T,
}

#[derive(serde::Serialize, schemars::JsonSchema)]
#[schemars(deny_unknown_fields)]
struct SamplesJson<'a> {
    dt: f64,
    time: &'a [f64],
    phase: &'a [u32],
    squeeze: &'a [f64],
    left: TrackJson<'a>,
    right: TrackJson<'a>,
    objects: Vec<ObjectTrackJson<'a>>,
}

#[derive(serde::Serialize, schemars::JsonSchema)]
#[schemars(deny_unknown_fields)]
struct ObjectTrackJson<'a> {
    name: &'a str,
    pose: &'a [[f64; 3]],
}

#[derive(serde::Serialize, schemars::JsonSchema)]
#[schemars(deny_unknown_fields)]
struct TrackJson<'a> {
    tip: &'a [[f64; 3]],
    tip_velocity: &'a [[f64; 3]],
    tip_acceleration: &'a [[f64; 3]],
    theta: &'a [[f64; 3]],
    omega: &'a [[f64; 3]],
    alpha: &'a [[f64; 3]],
    torque: &'a [[f64; 3]],
    reference: &'a [[f64; 3]],
    interaction: &'a [[f64; 3]],
    contact_force: &'a [[f64; 2]],
    coupling: &'a [[f64; 3]],
}

impl<'a> TrackJson<'a> {
    fn of(t: &'a duet::plan::ArmTrack, u: &'a duet::plan::Unkept) -> TrackJson<'a> {
        TrackJson {
            tip: &t.tip,
            tip_velocity: &u.tip_velocity,
            tip_acceleration: &u.tip_acceleration,
            theta: &t.theta,
            omega: &t.omega,
            alpha: &t.alpha,
            torque: &t.torque,
            reference: &t.reference,
            interaction: &u.interaction,
            contact_force: &t.contact,
            coupling: &t.coupling,
        }
    }
}

fn write_json(
    out: &mut impl std::io::Write,
    file: &SourceFile,
    program: &duet::program::Program,
    robot: &Robot,
    plan: &Plan,
    diagnostics: &[Finding],
) -> serde_json::Result<()> {
    let report = report::to_json(file, diagnostics);
    let phases = plan
        .phases
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let stats = &plan.stats[i];
            PhaseJson {
                index: i,
                name: p.kind.name(),
                line: file.line(p.span.start as usize),
                start: p.start,
                end: p.end,
                arms: ArmSide::BOTH
                    .iter()
                    .filter(|&&s| p.arms[s])
                    .map(|s| s.name())
                    .collect(),
                chain: p.chain,
                primitive: p.primitive,
                peak_rate: stats.peak_rate,
                peak_speed: stats.peak_speed,
                peak_torque: ArmsJson {
                    left: *stats.peak_torque.arm(ArmSide::Left),
                    right: *stats.peak_torque.arm(ArmSide::Right),
                },
                delta: plan.delta[i],
                unmeasured_bound: plan
                    .unmeasured
                    .get(i)
                    .copied()
                    .unwrap_or(Links::splat(f64::NAN)),
                switching_gain: plan.switching_gain[i],
                squeeze: {
                    let (lo, hi) = squeeze_range(p);
                    [lo, hi]
                },
            }
        })
        .collect();
    let s = &plan.samples;
    let unkept = ArmSide::BOTH.map(|side| plan.unkept(robot, side));
    let json = PlanJson {
        file: &file.name,
        feasible: report.errors == 0,
        duration: plan.duration(),
        reference_model: ReferenceJson {
            omega: plan.reference.omega,
            zeta: plan.reference.zeta,
        },
        delta_margin: plan.margin,
        certified: CertifiedJson {
            share: plan.certified,
            set: report::uncertainty::certified(file, program, robot, plan.certified),
        },
        layers: plan.layers,
        phases,
        samples: SamplesJson {
            dt: s.dt,
            time: &s.time,
            phase: &s.phase,
            squeeze: &s.squeeze,
            left: TrackJson::of(&s.arms[ArmSide::Left], &unkept[ArmSide::Left]),
            right: TrackJson::of(&s.arms[ArmSide::Right], &unkept[ArmSide::Right]),
            objects: program
                .objects
                .iter()
                .zip(&s.objects)
                .map(|(o, pose)| ObjectTrackJson {
                    name: &o.name,
                    pose,
                })
                .collect(),
        },
        diagnostics: report.diagnostics,
        errors: report.errors,
        warnings: report.warnings,
    };
    serde_json::to_writer(out, &Versioned(&json))
}
