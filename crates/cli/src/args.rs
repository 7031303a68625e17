//! Command-line argument definitions (clap derive). Flags carry their unit in their name when it
//! is not SI (`--r-mm`); the command modules convert at the edge.

use crate::flags::{input_arg, NumberTable, Numbers};
use clap::{
    Arg, ArgMatches, Args, Command as ClapCommand, FromArgMatches, Parser, Subcommand, ValueEnum,
};
use hevis_dynamics::hybrid_damper::default_seal_friction;
use hevis_dynamics::road::table::RoadInputs;
use hevis_dynamics::table::IsolatorInputs;
use hevis_hydraulics::HarmonicOptions;
use hevis_magnetics::fem::MeshOptions;
use hevis_magnetics::stack::{StackGeometry, StackMaterials};
use hevis_model::{units, Input, Inputs};
use hevis_suspension::response::Bump;
use hevis_suspension::table::CarInputs;
use std::path::PathBuf;

/// hevis: design-space explorer for hybrid electromagnetic vibration isolation systems.
#[derive(Debug, Parser)]
#[command(
    name = "hevis",
    version,
    about,
    propagate_version = true,
    allow_negative_numbers = true
)]
pub struct Cli {
    /// The command to run.
    #[command(subcommand)]
    pub command: Command,
}

/// The top-level commands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Evaluate one special function (elliptic integrals).
    #[command(subcommand)]
    Kernel(KernelCommand),
    /// Magnetic flux density of a magnet or coil at points.
    Field(FieldArgs),
    /// Axial force between two coaxial bodies.
    Force(ForceArgs),
    /// Self and mutual inductance of coaxial coils, with their coupling coefficients.
    Inductance(InductanceArgs),
    /// Merge sweep shards (with their manifests) into the table an unsharded run writes.
    Merge(MergeArgs),
    /// Draw a table hevis wrote (CSV, Parquet or MCAP) as a line plot, heat map, scatter or front, to SVG or PNG.
    Plot(Box<PlotArgs>),
    /// Time-domain simulations.
    #[command(subcommand)]
    Simulate(SimulateCommand),
    /// Fits of reduced models to hevis's own models.
    #[command(subcommand)]
    Fit(FitCommand),
    /// The columns of every sweep model and method, as a Markdown table (docs/columns.md).
    Columns,
    /// A shell completion script for bash, zsh, fish, elvish or powershell, on stdout.
    Completions {
        /// The shell.
        #[arg(value_enum)]
        shell: clap_complete::Shell,
    },
    /// The man page (roff), on stdout: `hevis man > hevis.1`.
    Man,
}

/// `hevis simulate ...`
#[derive(Debug, Subcommand)]
pub enum SimulateCommand {
    /// The hybrid quarter car over a haversine bump (thesis section 4.3.4): prints the bump's
    /// energies and peaks; -o writes the time series.
    Bump(BumpArgs),
    /// The twin-tube hydraulic damper under a sinusoidal stroke (thesis section 2.3): prints the
    /// equivalent damping; -o writes the force loops.
    Hydraulic(HydraulicArgs),
    /// The hybrid damper F_t = F_v + F_E + F_r (eq 1.1): hydraulic, tubular machine and
    /// friction under one stroke; prints each part's damping and the range over R_ext.
    HybridDamper(HybridDamperArgs),
    /// The active isolator (eqs 1.2-1.4, section 5.4): every flag of `hevis sweep isolator`
    /// (constants); prints the settled result; -o writes the time series.
    Isolator(IsolatorArgs),
    /// The hybrid quarter car on a random road (thesis sections 4.1-4.3) under semi-active load
    /// control: every flag of `hevis sweep road` (constants), or a measured --road-file;
    /// prints the run's row; -o writes the time series.
    Road(RoadArgs),
}

/// The whole car, the four design variables of eq 4.18 included (defaults: the thesis's
/// conventional car), from the suspension model's car table.
#[derive(Clone, Copy, Debug)]
pub struct WholeCar;

impl NumberTable for WholeCar {
    fn inputs() -> Vec<&'static Input> {
        CarInputs::table().iter().collect()
    }
}

/// Arguments of `hevis simulate bump`.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct BumpArgs {
    /// Bump height (mm).
    #[arg(long, default_value_t = units::MM.from_si(Bump::default().height))]
    pub bump_height_mm: f64,
    /// Bump length (m).
    #[arg(long, default_value_t = Bump::default().length)]
    pub bump_length_m: f64,
    /// Vehicle speed (m/s; 26.8224 is 60 mph).
    #[arg(long, default_value_t = Bump::default().speed)]
    pub speed: f64,
    /// Simulated time from the bump's start (s).
    #[arg(long, default_value_t = Bump::default().duration)]
    pub duration_s: f64,
    /// Output step of the time series (s); the integration is exact whatever it is.
    #[arg(long, default_value_t = Bump::default().time_step)]
    pub time_step_s: f64,
    /// Write the time series to FILE (.csv, .parquet or .mcap, simulated time as log_time; - for CSV on
    /// standard output, the summary row then on standard error).
    #[arg(short = 'o', long = "output", value_name = "FILE")]
    pub output: Option<PathBuf>,
    /// Output format when the extension does not say (csv, mcap or parquet).
    #[arg(long)]
    pub format: Option<String>,
    /// The car.
    #[command(flatten)]
    pub car: Numbers<WholeCar>,
}

/// Arguments of `hevis merge`.
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// The merged output (.csv, .mcap or .parquet, as the shards).
    #[arg(short = 'o', long = "output")]
    pub output: PathBuf,
    /// The shard files; each needs its FILE.manifest.json beside it.
    #[arg(required = true)]
    pub shards: Vec<PathBuf>,
}

/// Arguments of `hevis plot`: the flags map one to one onto `hevis_plot::PlotSpec`.
#[derive(Debug, Args)]
#[command(
    after_help = "Examples:\n  hevis plot sweep.csv --x b_over_a --y d_over_c --color force_variation_N --where e_mm=20 --contour force0_N=600 -o map.png\n  hevis plot front.csv --x ride_comfort --y road_holding --color power_W --highlight 3 -o front.svg\n  hevis plot bode.csv --x freq_hz --y transmissibility --group controller --logx --logy -o bode.svg"
)]
pub struct PlotArgs {
    /// The table hevis wrote: CSV, Parquet (.parquet) or MCAP (.mcap), by its extension.
    pub file: PathBuf,
    /// Output picture, SVG or PNG by its extension.
    #[arg(short = 'o', long = "output")]
    pub output: PathBuf,
    /// Horizontal axis column.
    #[arg(long)]
    pub x: String,
    /// Vertical axis column (repeat for several lines).
    #[arg(long, required = true)]
    pub y: Vec<String>,
    /// Colour column: a heat map when the rows fill a grid of --x and --y, else a scatter.
    #[arg(long)]
    pub color: Option<String>,
    /// One line per value of this column.
    #[arg(long)]
    pub group: Option<String>,
    /// The view: auto (heat map, scatter, front or line from the columns), line, path (rows in
    /// file order: loops, time series), heatmap, scatter or front.
    #[arg(long, value_enum, default_value = "auto")]
    pub kind: PlotKind,
    /// Logarithmic horizontal axis.
    #[arg(long)]
    pub logx: bool,
    /// Logarithmic vertical axis.
    #[arg(long)]
    pub logy: bool,
    /// Hold a column at one value, COL=VALUE (repeatable).
    #[arg(long = "where", value_name = "COL=VALUE")]
    pub wheres: Vec<String>,
    /// A contour line on a heat map, COL=VALUE (repeatable), e.g. force0_N=600.
    #[arg(long, value_name = "COL=VALUE")]
    pub contour: Vec<String>,
    /// Rows to mark on a scatter or front (0 = the file's first data row).
    #[arg(long, value_name = "ROW", num_args = 1..)]
    pub highlight: Vec<usize>,
    /// Which heat-map cell is marked as the best: max, min or none.
    #[arg(long, value_enum, default_value = "max")]
    pub best: PlotBest,
    /// Title over the plot; by default the command line in the file's metadata (Parquet, MCAP).
    #[arg(long)]
    pub title: Option<String>,
    /// Width in pixels.
    #[arg(long, default_value_t = 800)]
    pub width: u32,
    /// Height in pixels.
    #[arg(long, default_value_t = 600)]
    pub height: u32,
    /// Dots per inch: text and lines scale with dpi/100.
    #[arg(long, default_value_t = 100.0)]
    pub dpi: f64,
}

/// `--kind` of `hevis plot`.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum PlotKind {
    /// Chosen from the columns.
    Auto,
    /// Lines of --y over --x, sorted by x.
    Line,
    /// Lines through the rows in file order (force loops, time series).
    Path,
    /// Grid cells coloured by --color.
    Heatmap,
    /// Points.
    Scatter,
    /// An optimize file's points, dominated rows faint.
    Front,
}

/// `--best` of `hevis plot`.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum PlotBest {
    /// The largest colour value.
    Max,
    /// The smallest colour value.
    Min,
    /// No mark.
    None,
}

/// `hevis fit ...`
#[derive(Debug, Subcommand)]
pub enum FitCommand {
    /// Eqs 5.21-5.23 (F = a z^2 + b z + c + (d z + e) I) fitted by least squares to hevis's
    /// stack model over a (gap, current) grid; prints the coefficients (z in mm) and the
    /// residual statistics; -o writes the residual table.
    StackForce(StackForceArgs),
}

/// The stroke and the run of a harmonic simulation.
#[derive(Debug, Clone, Args)]
pub struct StrokeArgs {
    /// Stroke frequency (Hz).
    #[arg(long)]
    pub freq_hz: f64,
    /// Stroke amplitude, zero to peak (mm).
    #[arg(long)]
    pub amp_mm: f64,
    /// Cycles simulated and discarded before recording.
    #[arg(long, default_value_t = HarmonicOptions::default().settle_cycles)]
    pub settle_cycles: usize,
    /// Cycles recorded.
    #[arg(long, default_value_t = HarmonicOptions::default().recorded_cycles)]
    pub cycles: usize,
    /// Samples per recorded cycle.
    #[arg(long, default_value_t = HarmonicOptions::default().samples_per_cycle)]
    pub samples_per_cycle: usize,
    /// Relative tolerance of the integrator.
    #[arg(long, default_value_t = HarmonicOptions::default().relative_tolerance)]
    pub rtol: f64,
    /// Integrator: bdf, tr-bdf2, esdirk34 (implicit) or tsit45 (explicit).
    #[arg(long, default_value = "bdf")]
    pub method: String,
    /// Write the loop to FILE (.csv, .mcap or .parquet).
    #[arg(short = 'o', long = "output")]
    pub output: Option<PathBuf>,
    /// Output format when the extension does not say (csv, mcap or parquet).
    #[arg(long)]
    pub format: Option<String>,
}

/// Overrides of the reference twin-tube damper's parameters (unset: the library default, which
/// gives 1300 N s/m at 10 Hz, 4 mm).
#[derive(Debug, Clone, Args)]
pub struct TwinTubeArgs {
    /// Gas charge, gauge (psi) [default: 80].
    #[arg(long)]
    pub gas_pressure_psi: Option<f64>,
    /// Gas volume at rest (cm3) [default: 35].
    #[arg(long)]
    pub gas_volume_cm3: Option<f64>,
    /// Reservoir's upper part, gas and oil (cm3) [default: 60].
    #[arg(long)]
    pub reservoir_upper_cm3: Option<f64>,
    /// Reservoir's lower part (cm3) [default: 40].
    #[arg(long)]
    pub reservoir_lower_cm3: Option<f64>,
    /// Chamber D below the piston at rest (cm3) [default: 40.54].
    #[arg(long)]
    pub compression_chamber_cm3: Option<f64>,
    /// Chamber E above the piston at rest (cm3) [default: 30.40].
    #[arg(long)]
    pub extension_chamber_cm3: Option<f64>,
    /// Piston (= bore) diameter (mm) [default: 25.4].
    #[arg(long)]
    pub piston_diameter_mm: Option<f64>,
    /// Rod diameter (mm) [default: 12.7].
    #[arg(long)]
    pub rod_diameter_mm: Option<f64>,
    /// Piston orifice area (mm2) [default: 1].
    #[arg(long)]
    pub piston_orifice_mm2: Option<f64>,
    /// External valve's fully open area (mm2) [default: 0.5].
    #[arg(long)]
    pub external_valve_area_mm2: Option<f64>,
    /// External valve opening, 0 (shut) to 1 [default: 0.5].
    #[arg(long)]
    pub external_valve_opening: Option<f64>,
    /// External valve direction: both, compression or intake [default: compression].
    #[arg(long)]
    pub external_valve_direction: Option<String>,
    /// Oil's effective bulk modulus (Pa) [default: 1.5e9].
    #[arg(long)]
    pub bulk_modulus: Option<f64>,
    /// Oil's dynamic viscosity (Pa s) [default: 0.018].
    #[arg(long)]
    pub viscosity: Option<f64>,
    /// Gas polytropic index, in [1, 5/3] [default: 1.4].
    #[arg(long)]
    pub polytropic_index: Option<f64>,
}

/// Arguments of `hevis simulate hydraulic`.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct HydraulicArgs {
    /// The stroke and the run.
    #[command(flatten)]
    pub stroke: StrokeArgs,
    /// The damper.
    #[command(flatten)]
    pub damper: TwinTubeArgs,
}

/// Arguments of `hevis simulate hybrid-damper`.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct HybridDamperArgs {
    /// The stroke and the run.
    #[command(flatten)]
    pub stroke: StrokeArgs,
    /// The hydraulic part.
    #[command(flatten)]
    pub damper: TwinTubeArgs,
    /// Load resistance per coil or per load branch (ohm; 0 = short circuit).
    #[arg(long, default_value_t = 0.0, conflicts_with = "open")]
    pub r_ext_ohm: f64,
    /// Leave the coils open (no electromagnetic force).
    #[arg(long)]
    pub open: bool,
    /// Coil connection: standard (each coil on its own load), star or delta.
    #[arg(long, default_value = "standard")]
    pub connection: String,
    /// The machine: built (245 turns, 5.3e7 S/m, as tested) or designed (275 turns).
    #[arg(long, default_value = "built")]
    pub machine: String,
    /// Radial gap-flux profile of the coil-by-coil model: square or smoothed.
    #[arg(long, default_value = "square")]
    pub profile: String,
    /// Mean armature position relative to the stator centre (mm).
    #[arg(long, default_value_t = 0.0)]
    pub armature_offset_mm: f64,
    /// Seal friction, Coulomb c_c (N).
    #[arg(long = "friction-coulomb-N", default_value_t = default_seal_friction().coulomb())]
    pub friction_coulomb_n: f64,
    /// Seal friction, viscous c_v (N s/m).
    #[arg(long = "friction-viscous-N-s-per-m", default_value_t = default_seal_friction().viscous())]
    pub friction_viscous_n_s_per_m: f64,
    /// Friction regularisation velocity v_s of tanh(v / v_s) (mm/s).
    #[arg(long, default_value_t = units::MM_PER_S.from_si(default_seal_friction().velocity_scale()))]
    pub friction_velocity_mm_per_s: f64,
}

/// Arguments of `hevis fit stack-force`.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct StackForceArgs {
    /// Magnet share b/a of the radial room, in (0, 1) [default: the thesis's optimum].
    #[arg(long, default_value_t = StackGeometry::default().magnet_ratio)]
    pub b_over_a: f64,
    /// Bore ratio d/c, in (0, 1).
    #[arg(long, default_value_t = StackGeometry::default().bore_ratio)]
    pub d_over_c: f64,
    /// Stack height e (mm).
    #[arg(long, default_value_t = units::MM.from_si(StackGeometry::default().height))]
    pub e_mm: f64,
    /// Stack outer radius c (mm).
    #[arg(long, default_value_t = units::MM.from_si(StackGeometry::default().outer_radius))]
    pub c_mm: f64,
    /// Magnet remanence B_rem (T).
    #[arg(long = "brem-T", default_value_t = StackMaterials::default().remanence)]
    pub brem_t: f64,
    /// Coil wire gauge (AWG).
    #[arg(long, default_value_t = StackMaterials::default().awg)]
    pub awg: f64,
    /// Copper fill factor of the coil window.
    #[arg(long, default_value_t = StackMaterials::default().fill_factor)]
    pub fill_factor: f64,
    /// A fixed Gauss-Legendre order of the coils' radial integrals [default: orders chosen at each
    /// gap for --coil-tolerance].
    #[arg(long)]
    pub coil_order: Option<usize>,
    /// Relative error of k1 and k2 the coils' orders are chosen for (without --coil-order).
    #[arg(long, default_value_t = hevis_magnetics::stack::DEFAULT_COIL_TOLERANCE)]
    pub coil_tolerance: f64,
    /// Smallest gap of the grid (mm).
    #[arg(long, default_value_t = 3.0)]
    pub gap_min_mm: f64,
    /// Largest gap of the grid (mm).
    #[arg(long, default_value_t = 10.5)]
    pub gap_max_mm: f64,
    /// Gaps in the grid.
    #[arg(long, default_value_t = 16)]
    pub gaps: usize,
    /// Currents run from -current_max_A to +current_max_A (A).
    #[arg(long = "current-max-A", default_value_t = 2.5)]
    pub current_max_a: f64,
    /// Currents in the grid.
    #[arg(long, default_value_t = 11)]
    pub currents: usize,
    /// Write the residual table to FILE (.csv).
    #[arg(short = 'o', long = "output")]
    pub output: Option<PathBuf>,
}

/// `hevis kernel ...`
#[derive(Debug, Subcommand)]
pub enum KernelCommand {
    /// Bulirsch's generalized complete elliptic integral cel(kc, p, c, s); prints the value.
    Cel(CelArgs),
    /// Legendre's K(m), E(m) and Pi(n|m); prints the CSV header m,n,K,E,Pi and one row.
    Ellip(EllipArgs),
}

/// Arguments of `hevis kernel cel`.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct CelArgs {
    /// Complementary modulus kc.
    #[arg(long)]
    pub kc: f64,
    /// Characteristic p (p < 0 gives the Cauchy principal value).
    #[arg(long)]
    pub p: f64,
    /// Coefficient of cos² in the numerator.
    #[arg(long)]
    pub c: f64,
    /// Coefficient of sin² in the numerator.
    #[arg(long)]
    pub s: f64,
}

/// Arguments of `hevis kernel ellip`.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct EllipArgs {
    /// Parameter m = k² (m <= 1).
    #[arg(long)]
    pub m: f64,
    /// Characteristic n of Pi(n|m); n > 1 gives the principal value. Without it, n and Pi are
    /// left empty.
    #[arg(long)]
    pub n: Option<f64>,
}

/// Which model computes a field or a force.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
pub enum FieldModel {
    /// The analytic kernels: magnets and coils in air, exact.
    #[default]
    Analytic,
    /// Axisymmetric finite elements: any coaxial arrangement of magnets, coils and iron.
    Fem,
}

/// Finite-element element order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
pub enum FemOrder {
    /// Second-order triangles (the default).
    #[default]
    P2,
    /// First-order triangles (fast mode).
    P1,
}

/// Options of the finite-element model shared by `hevis field` and `hevis force`.
#[derive(Debug, Args, Clone)]
pub struct FemArgs {
    /// analytic (magnets and coils in air) or fem (finite elements, iron allowed)
    #[arg(long, value_enum, default_value_t = FieldModel::Analytic)]
    pub model: FieldModel,
    /// More bodies for the finite-element model (repeatable): magnet:..., coil:..., or
    /// iron:ri_mm=..,ro_mm=..,h_mm=..,z_mm=..,js_T=..,mu_i=.. (atan law) | mu_r=.. (linear) |
    /// bh=FILE (a two-column H (A/m), B (T) table)
    #[arg(long = "body", value_name = "SPEC")]
    pub bodies: Vec<String>,
    /// Finite-element mesh density (cells per direction relative to the default)
    #[arg(long, default_value_t = MeshOptions::default().density)]
    pub mesh_density: f64,
    /// Finite-element order
    #[arg(long, value_enum, default_value_t = FemOrder::P2)]
    pub fem_order: FemOrder,
    /// Outer boundary of the finite-element domain, R_MAX,Z_MIN,Z_MAX in mm (A = 0 there);
    /// placed automatically far away when not given
    #[arg(long, value_name = "R,ZMIN,ZMAX")]
    pub domain_mm: Option<String>,
}

/// Arguments of `hevis field`.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct FieldArgs {
    /// The source body: magnet:ri_mm=..,ro_mm=..,h_mm=..,z_mm=..,j_T=.. or
    /// coil:ri_mm=..,ro_mm=..,h_mm=..,z_mm=..,turns=..,current_A=.. (with --model fem also
    /// iron:..., and magnets take mu_rec=..)
    #[arg(long)]
    pub source: String,
    /// Radius of the field point (mm).
    #[arg(long, requires = "z_mm", conflicts_with = "points")]
    pub r_mm: Option<f64>,
    /// Height of the field point (mm).
    #[arg(long, requires = "r_mm", conflicts_with = "points")]
    pub z_mm: Option<f64>,
    /// A CSV file with columns r_mm,z_mm: one output row per point, in order.
    #[arg(long, required_unless_present = "r_mm")]
    pub points: Option<PathBuf>,
    /// Gauss-Legendre order of a thick coil's radial integral.
    #[arg(long, default_value_t = hevis_magnetics::force::DEFAULT_COIL_ORDER)]
    pub order: usize,
    /// Finite-element options.
    #[command(flatten)]
    pub fem: FemArgs,
}

/// Arguments of `hevis inductance`.
#[derive(Debug, Args)]
#[command(
    allow_negative_numbers = true,
    after_help = "Example:\n  hevis inductance --coil coil:ri_mm=20.4,ro_mm=24.27,h_mm=8.4667,turns=245 --coil coil:ri_mm=20.4,ro_mm=24.27,h_mm=8.4667,z_mm=8.4667,turns=245"
)]
pub struct InductanceArgs {
    /// A coil spec, as for `hevis force` (`current_A` may be left out; it is ignored);
    /// repeat for every coil (at least one).
    #[arg(long, required = true)]
    pub coil: Vec<String>,
    /// Gauss-Legendre points per graded piece of the mutual inductances' radial integrals.
    #[arg(long, default_value_t = hevis_magnetics::inductance::DEFAULT_ORDER)]
    pub order: usize,
}

/// Arguments of `hevis force`.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct ForceArgs {
    /// The lower (source) body spec, as for `hevis field --source`.
    #[arg(long)]
    pub lower: String,
    /// The upper (target) body spec; the printed force is the z force on it (N).
    #[arg(long)]
    pub upper: String,
    /// Gauss-Legendre order of thick coils' radial integrals.
    #[arg(long, default_value_t = hevis_magnetics::force::DEFAULT_COIL_ORDER)]
    pub order: usize,
    /// Finite-element options.
    #[command(flatten)]
    pub fem: FemArgs,
}

/// Arguments of `hevis simulate isolator`: every input of `hevis sweep isolator` as a constant
/// (the flags come from the model's table), and the series options.
#[derive(Debug, Clone, Default)]
pub struct IsolatorArgs {
    /// The values given on the command line, by input name.
    pub values: Vec<(&'static str, String)>,
    /// Series output file.
    pub output: Option<PathBuf>,
    /// Series output format.
    pub format: Option<String>,
    /// Keep one controller sample in `every`.
    pub every: usize,
    /// Time at which the controller is switched on (s).
    pub controller_start: f64,
}

impl FromArgMatches for IsolatorArgs {
    fn from_arg_matches(m: &ArgMatches) -> Result<Self, clap::Error> {
        let values = IsolatorInputs::table()
            .iter()
            .filter_map(|i| m.get_one::<String>(i.name).map(|v| (i.name, v.clone())))
            .collect();
        Ok(Self {
            values,
            output: m.get_one::<PathBuf>("output").cloned(),
            format: m.get_one::<String>("format").cloned(),
            every: m.get_one::<usize>("every").copied().unwrap_or(1),
            controller_start: m
                .get_one::<f64>("controller_start_s")
                .copied()
                .unwrap_or(0.0),
        })
    }

    fn update_from_arg_matches(&mut self, m: &ArgMatches) -> Result<(), clap::Error> {
        *self = Self::from_arg_matches(m)?;
        Ok(())
    }
}

impl Args for IsolatorArgs {
    fn augment_args(mut cmd: ClapCommand) -> ClapCommand {
        for input in IsolatorInputs::table() {
            cmd = cmd.arg(input_arg(input, "VALUE"));
        }
        cmd.next_help_heading("Output")
            .arg(
                Arg::new("output")
                    .short('o')
                    .long("output")
                    .value_name("FILE")
                    .value_parser(clap::value_parser!(PathBuf))
                    .help("write the time series to FILE (.csv, .mcap or .parquet; - for CSV on stdout, the summary then on stderr)"),
            )
            .arg(
                Arg::new("format")
                    .long("format")
                    .value_name("csv|mcap|parquet")
                    .help("series format when the extension does not say"),
            )
            .arg(
                Arg::new("every")
                    .long("every")
                    .value_name("N")
                    .value_parser(clap::value_parser!(usize))
                    .help("keep one controller sample in N [default: 1]"),
            )
            .arg(
                Arg::new("controller_start_s")
                    .long("controller-start-s")
                    .value_name("T")
                    .allow_hyphen_values(true)
                    .value_parser(clap::value_parser!(f64))
                    .help("switch the controller on at T seconds, as in thesis figures 6.6a and 6.9a [default: 0]"),
            )
    }

    fn augment_args_for_update(cmd: ClapCommand) -> ClapCommand {
        Self::augment_args(cmd)
    }
}

/// Arguments of `hevis simulate road`: every input of `hevis sweep road` as a constant (the
/// flags come from the model's table), a measured road, and the series options.
#[derive(Debug, Clone, Default)]
pub struct RoadArgs {
    /// The values given on the command line, by input name.
    pub values: Vec<(&'static str, String)>,
    /// A measured profile, CSV `distance_m,height_m` (replaces the synthesised road).
    pub road_file: Option<PathBuf>,
    /// Series output file.
    pub output: Option<PathBuf>,
    /// Series output format.
    pub format: Option<String>,
    /// Keep one integration step in `every`.
    pub every: usize,
}

impl FromArgMatches for RoadArgs {
    fn from_arg_matches(m: &ArgMatches) -> Result<Self, clap::Error> {
        let values = RoadInputs::table()
            .iter()
            .filter_map(|i| m.get_one::<String>(i.name).map(|v| (i.name, v.clone())))
            .collect();
        Ok(Self {
            values,
            road_file: m.get_one::<PathBuf>("road_file").cloned(),
            output: m.get_one::<PathBuf>("output").cloned(),
            format: m.get_one::<String>("format").cloned(),
            every: m.get_one::<usize>("every").copied().unwrap_or(10),
        })
    }

    fn update_from_arg_matches(&mut self, m: &ArgMatches) -> Result<(), clap::Error> {
        *self = Self::from_arg_matches(m)?;
        Ok(())
    }
}

impl Args for RoadArgs {
    fn augment_args(mut cmd: ClapCommand) -> ClapCommand {
        for input in RoadInputs::table() {
            cmd = cmd.arg(input_arg(input, "VALUE"));
        }
        cmd.next_help_heading("Road and output")
            .arg(
                Arg::new("road_file")
                    .long("road-file")
                    .value_name("CSV")
                    .value_parser(clap::value_parser!(PathBuf))
                    .help("a measured profile: CSV with a header and rows distance_m,height_m (distances increasing), resampled on --road-step-m; replaces the synthesised road"),
            )
            .arg(
                Arg::new("output")
                    .short('o')
                    .long("output")
                    .value_name("FILE")
                    .value_parser(clap::value_parser!(PathBuf))
                    .help("write the time series to FILE (.csv, .mcap or .parquet; - for CSV on stdout, the summary then on stderr)"),
            )
            .arg(
                Arg::new("format")
                    .long("format")
                    .value_name("csv|mcap|parquet")
                    .help("series format when the extension does not say"),
            )
            .arg(
                Arg::new("every")
                    .long("every")
                    .value_name("N")
                    .value_parser(clap::value_parser!(usize))
                    .help("keep one integration step in N [default: 10]"),
            )
    }

    fn augment_args_for_update(cmd: ClapCommand) -> ClapCommand {
        Self::augment_args(cmd)
    }
}
