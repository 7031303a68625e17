//! `hevis sweep stack`: the active actuator's mirrored magnet-coil stacks
//! ([`hevis_magnetics::stack`]), inputs in millimetres and outputs with units in their names.

use crate::sweep::engine::Observer;
use crate::sweep::{Domain, Input, InputKind, Model, Output, Status};
use hevis_magnetics::quadrature::{GaussLegendre, MAX_ORDER};
use hevis_magnetics::stack::{StackGeometry, StackMaterials, StackPair};

const MM: f64 = 1e-3;

const FILL: Domain = Domain {
    min: 0.0,
    min_inclusive: false,
    max: hevis_magnetics::winding::MAX_FILL_FACTOR,
    max_inclusive: true,
    integer: false,
};

/// The inputs, in column order (the first six are the design card's).
pub const INPUTS: &[Input] = &[
    Input {
        name: "b_over_a",
        help: "magnet share b/a of the radial room a = c - d, in (0, 1)",
        default: "lin:0.05:0.95:19",
        kind: InputKind::Number(Domain::OPEN_UNIT),
    },
    Input {
        name: "d_over_c",
        help: "bore ratio d/c, in (0, 1)",
        default: "lin:0.05:0.9:18",
        kind: InputKind::Number(Domain::OPEN_UNIT),
    },
    Input {
        name: "e_mm",
        help: "stack height e (mm)",
        default: "lin:3:27:9",
        kind: InputKind::Number(Domain::POSITIVE),
    },
    Input {
        name: "f_over_e",
        help: "iron share f/e of the magnet height (configuration 2 needs --model fem; 0 here)",
        default: "0",
        kind: InputKind::Number(Domain::half_open(0.0, 1.0)),
    },
    Input {
        name: "gap_mm",
        help: "air gap between the stacks' facing surfaces (mm)",
        default: "4",
        kind: InputKind::Number(Domain::POSITIVE),
    },
    Input {
        name: "current_A",
        help: "coil current for force_N (A); positive raises the repulsion",
        default: "0",
        kind: InputKind::Number(Domain::ANY),
    },
    Input {
        name: "c_mm",
        help: "stack outer radius c (mm)",
        default: "60",
        kind: InputKind::Number(Domain::POSITIVE),
    },
    Input {
        name: "brem_T",
        help: "magnet remanence B_rem (T)",
        default: "1.3",
        kind: InputKind::Number(Domain::POSITIVE),
    },
    Input {
        name: "awg",
        help: "coil wire gauge (AWG, 0-40)",
        default: "28",
        kind: InputKind::Number(Domain::closed(0.0, 40.0)),
    },
    Input {
        name: "fill_factor",
        help: "copper fill factor of the coil window",
        default: "0.6",
        kind: InputKind::Number(FILL),
    },
    Input {
        name: "imax_A",
        help: "maximum coil current for the force variation and copper loss (A)",
        default: "2",
        kind: InputKind::Number(Domain::POSITIVE),
    },
    Input {
        name: "conductivity_S_per_m",
        help: "wire conductivity (S/m)",
        default: "5.96e7",
        kind: InputKind::Number(Domain::POSITIVE),
    },
    Input {
        name: "load_N",
        help: "static load the magnetic spring carries at zero current (N)",
        default: "600",
        kind: InputKind::Number(Domain::POSITIVE),
    },
    Input {
        name: "gap_min_mm",
        help: "smallest gap searched for the equilibrium (mm)",
        default: "0.1",
        kind: InputKind::Number(Domain::POSITIVE),
    },
    Input {
        name: "gap_max_mm",
        help: "largest gap searched for the equilibrium (mm)",
        default: "50",
        kind: InputKind::Number(Domain::POSITIVE),
    },
    Input {
        name: "magnet_density_kg_per_m3",
        help: "magnet density (kg/m3)",
        default: "7500",
        kind: InputKind::Number(Domain::POSITIVE),
    },
    Input {
        name: "copper_density_kg_per_m3",
        help: "copper density (kg/m3)",
        default: "8960",
        kind: InputKind::Number(Domain::POSITIVE),
    },
    Input {
        name: "coil_order",
        help: "Gauss-Legendre order of the coils' radial integrals",
        default: "8",
        kind: InputKind::Number(Domain::closed(1.0, MAX_ORDER as f64).integers()),
    },
];

/// The outputs, in column order.
pub const OUTPUTS: &[Output] = &[
    Output {
        name: "force_N",
        help: "force on the top stack at current_A, repulsion positive",
    },
    Output {
        name: "force0_N",
        help: "zero-current force F0",
    },
    Output {
        name: "k1_N_per_A",
        help: "linear current coefficient of F = F0 + k1 I + k2 I^2",
    },
    Output {
        name: "k2_N_per_A2",
        help: "quadratic current coefficient",
    },
    Output {
        name: "force_variation_N",
        help: "F(+imax) - F(-imax)",
    },
    Output {
        name: "equilibrium_gap_mm",
        help: "gap where F0 carries load_N (empty: no equilibrium in the search range)",
    },
    Output {
        name: "stiffness_N_per_m",
        help: "magnetic-spring stiffness -dF0/dz at the equilibrium",
    },
    Output {
        name: "natural_freq_hz",
        help: "natural frequency of the load mass on that stiffness",
    },
    Output {
        name: "turns",
        help: "turns of one coil",
    },
    Output {
        name: "coil_resistance_ohm",
        help: "resistance of one coil",
    },
    Output {
        name: "coil_inductance_H",
        help: "air-core self-inductance of one coil",
    },
    Output {
        name: "time_constant_s",
        help: "L/R of one coil",
    },
    Output {
        name: "copper_loss_W",
        help: "copper loss of both coils at imax",
    },
    Output {
        name: "magnet_mass_kg",
        help: "magnet mass of both stacks",
    },
    Output {
        name: "copper_mass_kg",
        help: "copper mass of both stacks",
    },
    Output {
        name: "mass_kg",
        help: "active mass of both stacks",
    },
    Output {
        name: "force_variation_per_kg_N_per_kg",
        help: "force variation per kilogram of active mass",
    },
];

/// The stack model with its quadrature rules built once.
pub struct StackModel {
    rules: Vec<GaussLegendre>,
}

impl Default for StackModel {
    fn default() -> Self {
        StackModel::new()
    }
}

impl StackModel {
    /// The model, with Gauss-Legendre rules of every order precomputed.
    pub fn new() -> StackModel {
        let rules = (1..=MAX_ORDER)
            .map(|n| GaussLegendre::new(n).expect("orders 1..=MAX_ORDER are valid"))
            .collect();
        StackModel { rules }
    }

    fn parts(v: &[f64]) -> (StackGeometry, StackMaterials) {
        let geometry = StackGeometry {
            outer_radius: v[6] * MM,
            bore_ratio: v[1],
            magnet_ratio: v[0],
            height: v[2] * MM,
            iron_ratio: v[3],
        };
        let materials = StackMaterials {
            remanence: v[7],
            awg: v[8],
            fill_factor: v[9],
            conductivity: v[11],
            max_current: v[10],
            magnet_density: v[15],
            copper_density: v[16],
            static_load: v[12],
            search: (v[13] * MM, v[14] * MM),
            gravity: 9.80665,
        };
        (geometry, materials)
    }
}

impl Model for StackModel {
    fn name(&self) -> &'static str {
        "stack"
    }

    fn inputs(&self) -> &[Input] {
        INPUTS
    }

    fn outputs(&self) -> &[Output] {
        OUTPUTS
    }

    fn check(&self, v: &[f64]) -> Result<(), String> {
        if v[3] > 0.0 {
            return Err(format!(
                "--f-over-e {}: configuration 2 (iron in the magnet) needs the finite-element model (--model fem), which this build does not have; use --f-over-e 0",
                v[3]
            ));
        }
        if v[13] >= v[14] {
            return Err(format!(
                "--gap-min-mm {} must be below --gap-max-mm {}",
                v[13], v[14]
            ));
        }
        let (geometry, materials) = StackModel::parts(v);
        let rule = &self.rules[v[17] as usize - 1];
        StackPair::new(geometry, materials, rule)
            .map(|_| ())
            .map_err(|e| {
                format!(
                    "b_over_a={} d_over_c={} e_mm={} c_mm={}: {e}",
                    v[0], v[1], v[2], v[6]
                )
            })
    }

    fn summary(&self) -> Option<Box<dyn Observer>> {
        Some(Box::new(BestDesigns::default()))
    }

    fn evaluate(&self, v: &[f64], out: &mut [f64]) -> Status {
        let (geometry, materials) = StackModel::parts(v);
        let rule = &self.rules[v[17] as usize - 1];
        let pair = match StackPair::new(geometry, materials, rule) {
            Ok(pair) => pair,
            Err(e) => return Status::Failed(e.to_string()),
        };
        let r = pair.report(v[4] * MM, v[5]);
        let c = r.coefficients;
        out[0] = r.force;
        out[1] = c.f0;
        out[2] = c.k1;
        out[3] = c.k2;
        out[4] = r.force_variation;
        if let Some(eq) = r.equilibrium {
            out[5] = eq.gap / MM;
            out[6] = eq.stiffness;
            out[7] = eq.natural_frequency;
        }
        out[8] = r.turns;
        out[9] = r.coil_resistance;
        out[10] = r.coil_inductance;
        out[11] = r.time_constant;
        out[12] = r.copper_loss;
        out[13] = r.magnet_mass;
        out[14] = r.copper_mass;
        out[15] = r.mass;
        out[16] = r.force_variation_per_kg;
        if r.equilibrium.is_some() {
            Status::Ok
        } else {
            Status::Note("no_equilibrium")
        }
    }
}

/// The five best designs by force variation among those whose zero-current force at the design
/// gap carries the static load (thesis section 5.1.1: reach the nominal load, maximize the
/// force variation).
#[derive(Default)]
pub struct BestDesigns {
    best: Vec<(f64, u64, Vec<f64>)>,
    carried: u64,
    seen: u64,
}

impl Observer for BestDesigns {
    fn report(&self) -> String {
        BestDesigns::report(self)
    }

    fn observe(&mut self, index: u64, inputs: &[f64], outputs: &[f64], _status: &Status) {
        self.seen += 1;
        if !(outputs[1] >= inputs[12]) {
            return;
        }
        self.carried += 1;
        let variation = outputs[4];
        if self.best.len() < 5 || variation > self.best[self.best.len() - 1].0 {
            let mut row = inputs.to_vec();
            row.extend_from_slice(outputs);
            self.best.push((variation, index, row));
            self.best
                .sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
            self.best.truncate(5);
        }
    }
}

impl BestDesigns {
    /// The summary printed on stderr.
    pub fn report(&self) -> String {
        let mut text = format!(
            "{} of {} designs carry the static load at the design gap; best by force variation:\n",
            self.carried, self.seen
        );
        text.push_str("  b_over_a  d_over_c  e_mm    gap_mm  force0_N   force_variation_N  mass_kg  force_variation_per_kg_N_per_kg\n");
        let n = INPUTS.len();
        for (_, _, row) in &self.best {
            text.push_str(&format!(
                "  {:<8.4} {:<9.4} {:<7.3} {:<7.3} {:<10.1} {:<18.2} {:<8.3} {:.2}\n",
                row[0],
                row[1],
                row[2],
                row[4],
                row[n + 1],
                row[n + 4],
                row[n + 15],
                row[n + 16]
            ));
        }
        if self.best.is_empty() {
            text.push_str("  (none)\n");
        }
        text
    }
}
