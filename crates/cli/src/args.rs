//! Command-line argument definitions (clap derive). Flags carry their unit in their name when it
//! is not SI (`--r-mm`); the command modules convert at the edge.

use clap::{Args, Parser, Subcommand, ValueEnum};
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
    /// Merge sweep shards (with their manifests) into the table an unsharded run writes.
    Merge(MergeArgs),
}

/// Arguments of `hevis merge`.
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// The merged output (.csv or .mcap, as the shards).
    #[arg(short = 'o', long = "output")]
    pub output: PathBuf,
    /// The shard files; each needs its FILE.manifest.json beside it.
    #[arg(required = true)]
    pub shards: Vec<PathBuf>,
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
    #[arg(long, default_value_t = 1.0)]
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
