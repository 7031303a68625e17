//! `hevis simulate hydraulic | hybrid-damper | isolator`: one device run in the time domain,
//! its summary as a one-row table on stdout, and with `-o` its time series (CSV, or MCAP with
//! the simulated time as `log_time`).

use super::output::{command_line, on_stdout, series_target};
use crate::args::{HybridDamperArgs, HydraulicArgs, IsolatorArgs, StrokeArgs, TwinTubeArgs};
use crate::UsageError;
use anyhow::Result;
use hevis_dynamics::electromagnetic::Load;
use hevis_dynamics::friction::Friction;
use hevis_dynamics::hybrid_damper::{HybridDamper, HybridDamperParams};
use hevis_dynamics::table::{IsolatorInputs, IsolatorOutputs, IsolatorStudy};
use hevis_hydraulics::harmonic::{HarmonicResponse, Method};
use hevis_hydraulics::twin_tube::{ValveDirection, PSI};
use hevis_hydraulics::{
    Harmonic, HarmonicOptions, HydraulicsError, TwinTubeDamper, TwinTubeParams,
};
use hevis_magnetics::tubular::{Connection, FluxProfile, TubularDamper};
use hevis_model::{Inputs, Outputs, Status, Study};
use hevis_sweep::param::ParamSpec;
use hevis_sweep::sink::series::{write_series, Field, Table};
use hevis_sweep::sink::Format;
use std::collections::BTreeMap;
use std::io::Write;

const MM: f64 = 1e-3;

fn harmonic_options(s: &StrokeArgs) -> Result<HarmonicOptions, UsageError> {
    let method = match s.method.as_str() {
        "bdf" => Method::Bdf,
        "tr-bdf2" => Method::TrBdf2,
        "esdirk34" => Method::Esdirk34,
        "tsit45" => Method::Tsit45,
        other => {
            return Err(UsageError(format!(
                "--method {other}: expected bdf, tr-bdf2, esdirk34 or tsit45"
            )))
        }
    };
    if s.cycles == 0 {
        return Err(UsageError::new("--cycles 0: record at least one cycle"));
    }
    if s.samples_per_cycle < 4 {
        return Err(UsageError(format!(
            "--samples-per-cycle {}: at least 4",
            s.samples_per_cycle
        )));
    }
    if !(s.rtol.is_finite() && s.rtol > 0.0) {
        return Err(UsageError(format!("--rtol {}: must be positive", s.rtol)));
    }
    Ok(HarmonicOptions {
        settle_cycles: s.settle_cycles,
        recorded_cycles: s.cycles,
        samples_per_cycle: s.samples_per_cycle,
        relative_tolerance: s.rtol,
        method,
        ..HarmonicOptions::default()
    })
}

fn stroke(s: &StrokeArgs) -> Result<Harmonic, UsageError> {
    if !(s.freq_hz.is_finite() && s.freq_hz > 0.0) {
        return Err(UsageError(format!(
            "--freq-hz {}: must be positive",
            s.freq_hz
        )));
    }
    if !(s.amp_mm.is_finite() && s.amp_mm > 0.0) {
        return Err(UsageError(format!(
            "--amp-mm {}: must be positive",
            s.amp_mm
        )));
    }
    Harmonic::new(s.amp_mm * MM, s.freq_hz).map_err(|e| UsageError(e.to_string()))
}

/// `(library parameter name, flag)` of every overridable twin-tube parameter.
const TWIN_TUBE_FLAGS: &[(&str, &str)] = &[
    ("gas_pressure", "--gas-pressure-psi"),
    ("gas_volume", "--gas-volume-cm3"),
    ("reservoir_upper_volume", "--reservoir-upper-cm3"),
    ("reservoir_lower_volume", "--reservoir-lower-cm3"),
    ("compression_chamber_volume", "--compression-chamber-cm3"),
    ("extension_chamber_volume", "--extension-chamber-cm3"),
    ("piston_diameter", "--piston-diameter-mm"),
    ("rod_diameter", "--rod-diameter-mm"),
    ("piston_orifice.area", "--piston-orifice-mm2"),
    ("external_valve.max_area", "--external-valve-area-mm2"),
    ("external_valve.opening", "--external-valve-opening"),
    ("oil.bulk_modulus", "--bulk-modulus"),
    ("oil.dynamic_viscosity", "--viscosity"),
    ("polytropic_index", "--polytropic-index"),
];

/// A hydraulics error as a usage error naming the flag it came from.
fn hydraulic_error(e: &HydraulicsError, given: &[(&str, f64)]) -> UsageError {
    let name = match e {
        HydraulicsError::BadParameter { name, .. }
        | HydraulicsError::BelowAtmospheric { name, .. } => Some(*name),
        _ => None,
    };
    if let Some(flag) = name.and_then(|n| TWIN_TUBE_FLAGS.iter().find(|(p, _)| *p == n)) {
        let value = given
            .iter()
            .find(|(f, _)| *f == flag.1)
            .map(|(_, v)| format!(" {v}"))
            .unwrap_or_default();
        return UsageError(format!("{}{value}: {e}", flag.1));
    }
    UsageError(format!("hydraulic damper: {e}"))
}

/// The `(flag, value)` pairs a user gave.
type GivenFlags = Vec<(&'static str, f64)>;

/// The reference damper with the user's overrides; also the given `(flag, value)` pairs.
fn twin_tube(a: &TwinTubeArgs) -> Result<(TwinTubeParams, GivenFlags), UsageError> {
    let mut p = TwinTubeParams::default();
    let mut given = Vec::new();
    let mut set = |flag: &'static str, value: Option<f64>, scale: f64, target: &mut f64| {
        if let Some(v) = value {
            given.push((flag, v));
            *target = v * scale;
        }
    };
    set(
        "--gas-volume-cm3",
        a.gas_volume_cm3,
        1e-6,
        &mut p.gas_volume,
    );
    set(
        "--reservoir-upper-cm3",
        a.reservoir_upper_cm3,
        1e-6,
        &mut p.reservoir_upper_volume,
    );
    set(
        "--reservoir-lower-cm3",
        a.reservoir_lower_cm3,
        1e-6,
        &mut p.reservoir_lower_volume,
    );
    set(
        "--compression-chamber-cm3",
        a.compression_chamber_cm3,
        1e-6,
        &mut p.compression_chamber_volume,
    );
    set(
        "--extension-chamber-cm3",
        a.extension_chamber_cm3,
        1e-6,
        &mut p.extension_chamber_volume,
    );
    set(
        "--piston-diameter-mm",
        a.piston_diameter_mm,
        MM,
        &mut p.piston_diameter,
    );
    set(
        "--rod-diameter-mm",
        a.rod_diameter_mm,
        MM,
        &mut p.rod_diameter,
    );
    set(
        "--piston-orifice-mm2",
        a.piston_orifice_mm2,
        1e-6,
        &mut p.piston_orifice.area,
    );
    set(
        "--external-valve-area-mm2",
        a.external_valve_area_mm2,
        1e-6,
        &mut p.external_valve.max_area,
    );
    set(
        "--external-valve-opening",
        a.external_valve_opening,
        1.0,
        &mut p.external_valve.opening,
    );
    set(
        "--bulk-modulus",
        a.bulk_modulus,
        1.0,
        &mut p.oil.bulk_modulus,
    );
    set(
        "--viscosity",
        a.viscosity,
        1.0,
        &mut p.oil.dynamic_viscosity,
    );
    set(
        "--polytropic-index",
        a.polytropic_index,
        1.0,
        &mut p.polytropic_index,
    );
    if let Some(psi) = a.gas_pressure_psi {
        if psi < 0.0 {
            return Err(UsageError(format!(
                "--gas-pressure-psi {psi}: a gauge pressure below 0 charges the gas below atmospheric pressure"
            )));
        }
        given.push(("--gas-pressure-psi", psi));
        p.gas_pressure = p.atmospheric_pressure + psi * PSI;
    }
    if let Some(d) = &a.external_valve_direction {
        p.external_valve.direction = match d.as_str() {
            "both" => ValveDirection::Both,
            "compression" => ValveDirection::CompressionOnly,
            "intake" => ValveDirection::IntakeOnly,
            other => {
                return Err(UsageError(format!(
                    "--external-valve-direction {other}: expected both, compression or intake"
                )))
            }
        };
    }
    p.validate().map_err(|e| hydraulic_error(&e, &given))?;
    Ok((p, given))
}

fn info() -> BTreeMap<String, String> {
    let mut info = BTreeMap::new();
    info.insert("command_line".to_string(), command_line());
    info
}

fn check_mcap_start(s: &StrokeArgs, response: &HarmonicResponse) -> Result<(), UsageError> {
    let mcap = matches!(
        Format::resolve(s.format.as_deref(), s.output.as_deref()),
        Ok(Format::Mcap)
    );
    if mcap && response.samples.first().is_some_and(|x| x.time <= 0.0) {
        return Err(UsageError::new(
            "--settle-cycles 0 with MCAP: the first sample would have log_time 0 (MCAP times must be positive); settle at least one cycle",
        ));
    }
    Ok(())
}

/// `hevis simulate hydraulic`.
pub fn hydraulic(a: &HydraulicArgs, out: &mut impl Write, err: &mut impl Write) -> Result<()> {
    let excitation = stroke(&a.stroke)?;
    let options = harmonic_options(&a.stroke)?;
    let (params, given) = twin_tube(&a.damper)?;
    let damper = TwinTubeDamper::new(params).map_err(|e| hydraulic_error(&e, &given))?;
    let response = damper
        .simulate_harmonic(excitation, &options)
        .map_err(|e| match e {
            HydraulicsError::Inconsistent(_) => {
                UsageError(format!("--amp-mm {}: {e}", a.stroke.amp_mm)).into()
            }
            other => anyhow::anyhow!("simulation: {other}"),
        })?;
    if let Some(path) = &a.stroke.output {
        check_mcap_start(&a.stroke, &response)?;
        let rows: Vec<Vec<f64>> = response
            .samples
            .iter()
            .zip(response.sample_states())
            .map(|(s, p)| {
                vec![
                    s.time,
                    s.displacement / MM,
                    s.velocity,
                    s.force,
                    p[0],
                    p[1],
                    p[2],
                    p[3],
                ]
            })
            .collect();
        write_series(
            series_target(path),
            a.stroke.format.as_deref(),
            "/hevis/simulate/hydraulic",
            &[
                "time_s",
                "displacement_mm",
                "velocity_m_per_s",
                "force_N",
                "pressure_b_Pa",
                "pressure_c_Pa",
                "pressure_d_Pa",
                "pressure_e_Pa",
            ],
            &rows,
            &info(),
        )?;
    }
    let (max, min) = response
        .samples
        .iter()
        .fold((f64::NEG_INFINITY, f64::INFINITY), |(hi, lo), s| {
            (hi.max(s.force), lo.min(s.force))
        });
    let summary: &mut dyn Write = if on_stdout(&a.stroke.output) {
        err
    } else {
        out
    };
    let mut table = Table::new(
        summary,
        &[
            "freq_hz",
            "amp_mm",
            "equivalent_damping_N_s_per_m",
            "energy_per_cycle_J",
            "mean_force_N",
            "force_max_N",
            "force_min_N",
            "steps",
        ],
    )?;
    table.row(&[
        Field::Number(a.stroke.freq_hz),
        Field::Number(a.stroke.amp_mm),
        Field::Number(response.equivalent_damping()),
        Field::Number(response.dissipated_energy_per_cycle()),
        Field::Number(response.mean_force()),
        Field::Number(max),
        Field::Number(min),
        Field::Number(response.stats.steps as f64),
    ])?;
    table.finish()?;
    Ok(())
}

/// `hevis simulate hybrid-damper`.
pub fn hybrid_damper(
    a: &HybridDamperArgs,
    out: &mut impl Write,
    err: &mut impl Write,
) -> Result<()> {
    let excitation = stroke(&a.stroke)?;
    let options = harmonic_options(&a.stroke)?;
    let (hydraulic, given) = twin_tube(&a.damper)?;
    let connection: Connection = a.connection.parse().map_err(|_| {
        UsageError(format!(
            "--connection {}: expected standard, star or delta",
            a.connection
        ))
    })?;
    let mut machine = match a.machine.as_str() {
        "built" => TubularDamper::built_prototype(),
        "designed" => TubularDamper::default(),
        other => {
            return Err(UsageError(format!("--machine {other}: expected built or designed")).into())
        }
    };
    machine.flux_profile = match a.profile.as_str() {
        "square" => FluxProfile::Square,
        // The damper README's smoothing width: the magnetic gap r_c - r_w.
        "smoothed" => FluxProfile::Smoothed {
            half_width: machine.tube_inner_radius - machine.magnet_radius,
        },
        other => {
            return Err(
                UsageError(format!("--profile {other}: expected square or smoothed")).into(),
            )
        }
    };
    if !a.armature_offset_mm.is_finite() {
        return Err(UsageError(format!(
            "--armature-offset-mm {}: must be finite",
            a.armature_offset_mm
        ))
        .into());
    }
    machine.armature_offset = a.armature_offset_mm * MM;
    let load = if a.open {
        Load::Open
    } else {
        Load::resistance(a.r_ext_ohm)
            .map_err(|e| UsageError(format!("--r-ext-ohm {}: {e}", a.r_ext_ohm)))?
    };
    let friction = Friction::new(
        a.friction_viscous_n_s_per_m,
        a.friction_coulomb_n,
        a.friction_velocity_mm_per_s * MM,
    )
    .map_err(|e| {
        UsageError(format!(
            "--friction-viscous-N-s-per-m {} --friction-coulomb-N {} --friction-velocity-mm-per-s {}: {e}",
            a.friction_viscous_n_s_per_m, a.friction_coulomb_n, a.friction_velocity_mm_per_s
        ))
    })?;
    let params = HybridDamperParams {
        hydraulic,
        electromagnetic: machine,
        connection,
        load,
        friction,
    };
    let damper = HybridDamper::new(&params).map_err(|e| match e {
        hevis_dynamics::DynamicsError::Hydraulics(h) => hydraulic_error(&h, &given),
        other => UsageError(format!("hybrid damper: {other}")),
    })?;
    let response = damper
        .simulate_harmonic(excitation, &options)
        .map_err(|e| match e {
            hevis_dynamics::DynamicsError::Hydraulics(HydraulicsError::Inconsistent(_)) => {
                UsageError(format!("--amp-mm {}: {e}", a.stroke.amp_mm)).into()
            }
            other => anyhow::anyhow!("simulation: {other}"),
        })?;
    let range = damper
        .damping_range(excitation, &options)
        .map_err(|e| anyhow::anyhow!("simulation: {e}"))?;
    if let Some(path) = &a.stroke.output {
        check_mcap_start(&a.stroke, &response.total)?;
        let rows: Vec<Vec<f64>> = response
            .total
            .samples
            .iter()
            .zip(&response.parts)
            .map(|(s, p)| {
                vec![
                    s.time,
                    s.displacement / MM,
                    s.velocity,
                    s.force,
                    p.hydraulic,
                    p.electromagnetic,
                    p.friction,
                ]
            })
            .collect();
        write_series(
            series_target(path),
            a.stroke.format.as_deref(),
            "/hevis/simulate/hybrid-damper",
            &[
                "time_s",
                "displacement_mm",
                "velocity_m_per_s",
                "force_N",
                "hydraulic_force_N",
                "electromagnetic_force_N",
                "friction_force_N",
            ],
            &rows,
            &info(),
        )?;
    }
    let parts = response.damping_parts();
    let summary: &mut dyn Write = if on_stdout(&a.stroke.output) {
        err
    } else {
        out
    };
    let mut table = Table::new(
        summary,
        &[
            "freq_hz",
            "amp_mm",
            "r_ext_ohm",
            "equivalent_damping_N_s_per_m",
            "hydraulic_damping_N_s_per_m",
            "electromagnetic_damping_N_s_per_m",
            "friction_damping_N_s_per_m",
            "load_power_W",
            "damping_open_circuit_N_s_per_m",
            "damping_short_circuit_N_s_per_m",
        ],
    )?;
    table.row(&[
        Field::Number(a.stroke.freq_hz),
        Field::Number(a.stroke.amp_mm),
        if a.open {
            Field::Number(f64::INFINITY)
        } else {
            Field::Number(a.r_ext_ohm)
        },
        Field::Number(response.equivalent_damping()),
        Field::Number(parts.hydraulic),
        Field::Number(parts.electromagnetic),
        Field::Number(parts.friction),
        Field::Number(response.load_power),
        Field::Number(range.open_circuit),
        Field::Number(range.short_circuit),
    ])?;
    table.finish()?;
    Ok(())
}

/// The row of a `simulate isolator` run (flags' units, choices as indices), each value a
/// constant in its domain.
fn isolator_row(a: &IsolatorArgs) -> Result<Vec<f64>, UsageError> {
    let mut row = Vec::with_capacity(IsolatorInputs::LEN);
    for input in IsolatorInputs::table() {
        let text = a
            .values
            .iter()
            .find(|(n, _)| *n == input.name)
            .map(|(_, v)| v.clone())
            .unwrap_or_else(|| input.default_text());
        let spec = ParamSpec::parse(input, &text).map_err(|e| UsageError(e.to_string()))?;
        if !matches!(spec, ParamSpec::Constant(_)) {
            return Err(UsageError(format!(
                "{} '{text}': simulate takes one value (sweep ranges with hevis sweep isolator)",
                input.flag()
            )));
        }
        row.push(spec.value(0));
    }
    Ok(row)
}

/// `hevis simulate isolator`.
pub fn isolator(a: &IsolatorArgs, out: &mut impl Write, err: &mut impl Write) -> Result<()> {
    let row = isolator_row(a)?;
    let x = IsolatorInputs::from_row(&row);
    let flags = IsolatorInputs::flags(&row);
    let point = x.point(&flags).map_err(UsageError)?;
    let iso = point.build(&flags).map_err(UsageError)?;
    if !(a.controller_start.is_finite() && a.controller_start >= 0.0) {
        return Err(UsageError(format!(
            "--controller-start-s {}: must be 0 or more",
            a.controller_start
        ))
        .into());
    }
    if a.every == 0 {
        return Err(UsageError::new("--every 0: keep at least one sample in N").into());
    }
    let mut results = IsolatorOutputs::default();
    let status = IsolatorStudy.evaluate(&x, &mut results);
    if let Status::Failed(message) = &status {
        return Err(anyhow::anyhow!("simulation: {message}"));
    }
    if let Some(path) = &a.output {
        let series = point
            .time_series(&iso, a.every, a.controller_start)
            .map_err(|e| anyhow::anyhow!("simulation: {e}"))?;
        let rows: Vec<Vec<f64>> = series
            .iter()
            .filter(|s| s.time > 0.0)
            .map(|s| {
                let m = &s.measurement;
                vec![
                    s.time,
                    s.base_displacement / MM,
                    s.base_acceleration,
                    m.mass_displacement / MM,
                    m.mass_acceleration,
                    m.relative_displacement / MM,
                    m.top_gap / MM,
                    m.dynamic_force(),
                    s.signal,
                    s.command,
                    s.current,
                    s.coil_temperature,
                    s.housing_temperature,
                    s.coil_resistance,
                ]
            })
            .collect();
        let mut info = info();
        info.insert("seed".to_string(), format!("{}", flags.random_seed));
        write_series(
            series_target(path),
            a.format.as_deref(),
            "/hevis/simulate/isolator",
            &[
                "time_s",
                "base_displacement_mm",
                "base_acceleration_m_per_s2",
                "mass_displacement_mm",
                "mass_acceleration_m_per_s2",
                "relative_displacement_mm",
                "top_gap_mm",
                "dynamic_force_N",
                "control_signal_V",
                "current_command_A",
                "current_A",
                "coil_temperature_C",
                "housing_temperature_C",
                "coil_resistance_ohm",
            ],
            &rows,
            &info,
        )?;
    }
    let mut header: Vec<&str> = vec!["case", "controller", "excitation", "freq_hz"];
    header.extend(IsolatorOutputs::TABLE.iter().map(|o| o.name));
    header.push("status");
    let summary: &mut dyn Write = if on_stdout(&a.output) { err } else { out };
    let mut table = Table::new(summary, &header)?;
    let mut row = vec![
        Field::Text(flags.case.to_string()),
        Field::Text(flags.controller.to_string()),
        Field::Text(flags.excitation.to_string()),
        Field::Number(flags.freq_hz),
    ];
    let mut values = vec![f64::NAN; IsolatorOutputs::TABLE.len()];
    results.write_row(&mut values);
    row.extend(values.iter().map(|&v| {
        if v.is_nan() {
            Field::Empty
        } else {
            Field::Number(v)
        }
    }));
    row.push(Field::Text(status.as_text().to_string()));
    table.row(&row)?;
    table.finish()?;
    Ok(())
}
