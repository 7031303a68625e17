//! `hevis simulate road`: one run of the `road` model (the hybrid quarter car on a random road
//! under semi-active load control, `hevis_dynamics::road`), its row on stdout and, with `-o`, the
//! time series `time_s,road_height_m,body_accel_m_s2,tyre_load_ratio,travel_m,rl_ohm,current_A,
//! power_W` (MCAP: channel `/hevis/simulate/road`, the simulated time as log_time; the seed
//! and the command line in the metadata). `--road-file` replaces the synthesised road by a
//! measured one.

use super::output::{command_line, on_stdout, series_target};
use crate::args::RoadArgs;
use crate::UsageError;
use anyhow::Result;
use hevis_dynamics::road::profile::Profile;
use hevis_dynamics::road::quarter_car::simulate;
use hevis_dynamics::road::table::{RoadInputs, RoadOutputs};
use hevis_model::{format_float, Inputs, Outputs};
use hevis_sweep::param::ParamSpec;
use hevis_sweep::sink::series::{write_series, Field, Table};
use std::collections::BTreeMap;
use std::io::Write;
use std::path::Path;

/// Columns of the time series.
pub const SERIES_COLUMNS: [&str; 8] = [
    "time_s",
    "road_height_m",
    "body_accel_m_s2",
    "tyre_load_ratio",
    "travel_m",
    "rl_ohm",
    "current_A",
    "power_W",
];

fn road_row(a: &RoadArgs) -> Result<Vec<f64>, UsageError> {
    let mut row = Vec::with_capacity(RoadInputs::LEN);
    for input in RoadInputs::table() {
        let text = a
            .values
            .iter()
            .find(|(n, _)| *n == input.name)
            .map(|(_, v)| v.clone())
            .unwrap_or_else(|| input.default_text());
        let spec = ParamSpec::parse(input, &text).map_err(|e| UsageError(e.to_string()))?;
        if !matches!(spec, ParamSpec::Constant(_)) {
            return Err(UsageError(format!(
                "{} '{text}': simulate takes one value (sweep ranges with hevis sweep road)",
                input.flag()
            )));
        }
        row.push(spec.value(0));
    }
    Ok(row)
}

/// Reads `distance_m,height_m` rows (one header line) and resamples them on `step`.
fn read_profile(path: &Path, step: f64) -> Result<Profile, UsageError> {
    let text = std::fs::read_to_string(path).map_err(|e| {
        UsageError(format!(
            "--road-file {}: cannot read it: {e}",
            path.display()
        ))
    })?;
    let mut samples = Vec::new();
    for (k, line) in text.lines().enumerate().skip(1) {
        if line.trim().is_empty() {
            continue;
        }
        let mut cells = line.split(',').map(str::trim);
        let mut number = |what: &str| -> Result<f64, UsageError> {
            let cell = cells.next().unwrap_or("");
            cell.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    UsageError(format!(
                        "--road-file {} line {}: {what} '{cell}' is not a finite number",
                        path.display(),
                        k + 1
                    ))
                })
        };
        let x = number("distance_m")?;
        let y = number("height_m")?;
        samples.push((x, y));
    }
    Profile::from_samples(&samples, step)
        .map_err(|e| UsageError(format!("--road-file {}: {e}", path.display())))
}

/// Runs `hevis simulate road`.
pub fn road(a: &RoadArgs, out: &mut impl Write, err: &mut impl Write) -> Result<()> {
    if a.output.is_none() && a.format.is_some() {
        return Err(UsageError::new("--format needs -o FILE (the time series file)").into());
    }
    if a.every == 0 {
        return Err(UsageError::new("--every 0: keep at least one step in N").into());
    }
    let row = road_row(a)?;
    let x = RoadInputs::from_row(&row);
    x.validate().map_err(UsageError)?;
    let profile = match &a.road_file {
        Some(path) => {
            let p = read_profile(path, x.road_step)?;
            if p.length() < x.speed * x.duration {
                return Err(UsageError(format!(
                    "--road-file {}: {} m long, but --duration-s {} at --speed {} needs {} m",
                    path.display(),
                    p.length(),
                    x.duration,
                    x.speed,
                    x.speed * x.duration
                ))
                .into());
            }
            p
        }
        None => x.profile().map_err(|e| UsageError(e.to_string()))?,
    };
    let rc = x.road_car().map_err(|e| UsageError(e.to_string()))?;
    let every = if a.output.is_some() { a.every } else { 0 };
    let result = simulate(&rc, &profile, x.controller().as_ref(), &x.options(every))
        .map_err(|e| anyhow::anyhow!("simulation: {e}"))?;
    if let Some(path) = &a.output {
        let rows: Vec<Vec<f64>> = result
            .samples
            .iter()
            .map(|s| {
                vec![
                    s.time,
                    s.road_height,
                    s.body_acceleration,
                    s.tyre_load_ratio,
                    s.travel,
                    s.load_resistance,
                    s.current,
                    s.power,
                ]
            })
            .collect();
        let mut info = BTreeMap::new();
        info.insert("command_line".to_string(), command_line());
        let seed = match &a.road_file {
            Some(p) => format!("none (road file {})", p.display()),
            None => format!("{}", x.seed),
        };
        info.insert("seed".to_string(), seed);
        info.insert(
            "energy_imbalance".to_string(),
            format_float(result.ledger.relative_imbalance()),
        );
        write_series(
            series_target(path),
            a.format.as_deref(),
            "/hevis/simulate/road",
            &SERIES_COLUMNS,
            &rows,
            &info,
        )?;
    }
    let mut outputs = RoadOutputs::default();
    outputs.fill(&result);
    let mut header: Vec<&str> = vec!["controller", "hydraulic", "road_class"];
    header.extend(RoadOutputs::TABLE.iter().map(|o| o.name));
    let summary: &mut dyn Write = if on_stdout(&a.output) { err } else { out };
    let mut table = Table::new(summary, &header)?;
    let flags = RoadInputs::flags(&row);
    let mut cells = vec![
        Field::Text(flags.controller.to_string()),
        Field::Text(flags.hydraulic.to_string()),
        Field::Text(flags.road_class.to_string()),
    ];
    let mut values = vec![f64::NAN; RoadOutputs::TABLE.len()];
    outputs.write_row(&mut values);
    cells.extend(values.into_iter().map(Field::Number));
    table.row(&cells)?;
    table.finish()?;
    Ok(())
}
