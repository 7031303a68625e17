//! The finite-element options that every `--model fem` adapter shares (mesh density, element
//! order, error estimate, Newton limit): one definition of the flags, one mapping onto
//! [`StudyOptions`], so that the stack and the damper read them alike.

use crate::sweep::{Domain, Input, InputKind};
use hevis_magnetics::fem::{ElementOrder, MeshOptions, SolverOptions, StudyOptions};

/// `--mesh-density`: cells per direction relative to the default mesh.
pub const MESH_DENSITY: Input = Input {
    name: "mesh_density",
    help: "finite-element mesh density, cells per direction relative to the default (fem)",
    default: "1",
    kind: InputKind::Number(Domain::closed(0.25, 8.0)),
};

/// `--fem-order`: second-order triangles (default) or first order.
pub const ORDER: Input = Input {
    name: "fem_order",
    help: "finite-element order (fem): p2 (second-order triangles) or p1 (first order, fast)",
    default: "p2",
    kind: InputKind::Choice(&["p2", "p1"]),
};

/// `--error-estimate`: whether the coarse mesh is solved for the `*_err_N` columns.
pub const ERROR_ESTIMATE: Input = Input {
    name: "error_estimate",
    help: "solve the coarse mesh too for the *_err_N columns (fem; about +30% time)",
    default: "on",
    kind: InputKind::Choice(&["on", "off"]),
};

/// `--newton-max`: the Newton iteration's limit, beyond which a point is reported failed.
pub const NEWTON_MAX: Input = Input {
    name: "newton_max",
    help: "largest number of Newton steps of a field solution (fem); a point that needs more is reported failed",
    default: "40",
    kind: InputKind::Number(Domain::closed(1.0, 200.0).integers()),
};

/// The study options of the four inputs' values, in the order above (choices as indices).
pub fn study_options(density: f64, order: f64, estimate: f64, newton_max: f64) -> StudyOptions {
    StudyOptions {
        mesh: MeshOptions {
            density,
            order: if order == 1.0 {
                ElementOrder::Linear
            } else {
                ElementOrder::Quadratic
            },
            ..MeshOptions::default()
        },
        estimate: estimate == 0.0,
        solver: SolverOptions {
            max_iterations: newton_max as usize,
            ..SolverOptions::default()
        },
    }
}
