//! The vocabulary of hevis's models: what a model's inputs and outputs are, declared once, typed.
//!
//! A model's inputs are a struct whose fields are SI values, whole numbers and enums;
//! `#[derive(Inputs)]` turns the struct into the table every other part reads: the flag and
//! column of each field, its unit and the conversion to SI, its default (a sweep range the table
//! owns, or a value the device library owns), its domain, and which of the model's methods read
//! it. Outputs likewise (`#[derive(Outputs)]`), choices as enums (`#[derive(Choice)]`). A
//! [`Study`] evaluates the typed structs; [`model`] makes it a [`Model`], the row interface that
//! the sweep engine (`hevis-sweep`), the command line and the bindings run without knowing the
//! model.
//!
//! ```
//! use hevis_model::{Domain, Inputs, Outputs, Status, Study};
//!
//! /// A spring's deflection under a load.
//! #[derive(Clone, Debug, Inputs)]
//! struct SpringInputs {
//!     /// spring stiffness
//!     #[input(unit = "N/m", name = "k", default = "lin:1000:5000:5", domain = Domain::POSITIVE)]
//!     stiffness: f64,
//!     /// static load
//!     #[input(unit = "N", default = "100")]
//!     load: f64,
//! }
//!
//! #[derive(Debug, Outputs)]
//! struct SpringOutputs {
//!     /// deflection under the load
//!     #[output(unit = "mm")]
//!     deflection: f64,
//! }
//!
//! struct Spring;
//!
//! impl Study for Spring {
//!     type Inputs = SpringInputs;
//!     type Outputs = SpringOutputs;
//!     fn name(&self) -> &'static str {
//!         "spring"
//!     }
//!     fn about(&self) -> &'static str {
//!         "a linear spring"
//!     }
//!     fn evaluate(&self, x: &SpringInputs, out: &mut SpringOutputs) -> Status {
//!         out.deflection = x.load / x.stiffness;
//!         Status::Ok
//!     }
//! }
//!
//! let names: Vec<&str> = SpringInputs::table().iter().map(|i| i.name).collect();
//! assert_eq!(names, ["k", "load_N"]);
//! let mut row = [0.0];
//! hevis_model::model(Spring).evaluate(&[2000.0, 100.0], &mut row);
//! assert_eq!(row[0], 0.05 / 1e-3); // metres in the struct, millimetres in the column
//! ```
#![deny(missing_docs)]

// The derive macros name `::hevis_model`; this lets the crate use them on itself.
extern crate self as hevis_model;

pub mod bounds;
pub mod choice;
pub mod domain;
pub mod finite;
pub mod number;
pub mod objective;
pub mod status;
pub mod study;
pub mod table;
pub mod units;

pub use choice::Choice;
pub use domain::Domain;
pub use finite::finite_or_said;
pub use number::{format_float, format_message};
pub use objective::{Objective, OptimizeDefaults, Sense};
pub use status::Status;
pub use study::{
    check_order, default_row, model, validate, InputSpecs, Inputs, Model, ModelOption, Observer,
    OptionRole, Outputs, Study, Summary, Typed, BLOCK_ROWS,
};
pub use table::{DefaultSpec, Input, InputKind, Output};
pub use units::Unit;

/// `#[derive(Inputs)]`: the table of a model's inputs from a struct (see the crate docs).
///
/// Field attributes, `#[input(...)]`:
/// - `default = "spec"`: a spec in the flag's unit (a range, a value, a choice's name), or
///   `default = EXPR`: a value the library owns, e.g. `StackGeometry::default().outer_radius`
///   (SI), or for a choice a value of its enum;
/// - `unit = "mm"`: the flag's unit; the column is the field's name plus `_mm` (`/` read as
///   `_per_`, spaces as `_`, `Hz` as `hz`) unless `name = ".."` gives it;
/// - `domain = EXPR`: a [`Domain`] in the flag's unit (default: any finite number);
/// - `methods = "fem"` or `"dynamic,fem"`: the methods that read the input (default: all);
/// - `alias = "turns"`: another spelling of the flag;
/// - `below = field`, `what = ".."`: the input must stay below `field` on every design point;
/// - `flatten`: the field is itself an `Inputs` struct whose inputs stand here, in its order
///   (with `methods = ".."`, read by those methods only).
///
/// Struct attribute `#[inputs(method = field)]`: the choice field that selects the method.
/// Field types: `f64` (SI), `usize`/`u32`/`u64` (whole-number domains), `bool` (`off`/`on`) and
/// any [`Choice`] enum.
pub use hevis_model_derive::Inputs;

/// `#[derive(Outputs)]`: the table of a model's results from a struct, and its `Default` (every
/// result empty; do not derive `Default` too). Field attributes,
/// `#[output(...)]`: `unit`, `name`, `methods` as for inputs. Field types: `f64` (NaN is
/// empty), `Option<f64>`, `usize`, `Option<usize>`. The type is the promise: a plain `f64` or
/// whole number is finite on every `ok` row of a method that gives it, an `Option` may be
/// empty, and no row that is not failed carries an infinity ([`finite_or_said`]).
pub use hevis_model_derive::Outputs;

/// `#[derive(Choice)]` on a fieldless enum: its variants are the choice's names, in order (kebab
/// case, or `#[choice(name = "..")]`), with `#[choice(describe = "..")]` for messages.
pub use hevis_model_derive::Choice;
