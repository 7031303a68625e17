//! The bodies of the fuzz targets: one function per reader of user input, taking arbitrary
//! bytes. Each must return (an error is a fine answer) and never panic, and where an input is
//! accepted it checks what the documentation promises of the result. The libFuzzer targets in
//! `fuzz/` (outside the workspace, `cargo +nightly fuzz run NAME`) call these, and so does the
//! stable property test `tests/fuzz_props.rs`, on random bytes and on the seed inputs kept in
//! `fuzz/corpus/NAME/` (crashes once found stay there as regression inputs).
//!
//! A panic here is a bug: either the reader's (a panic on bad input) or a broken promise.

use crate::commands::field::parse_points;
use crate::spec::{parse_bh_table, parse_body, parse_region};
use hevis_model::{InputKind, Model};
use hevis_sweep::optimize::{OptimizePlan, OptimizeRequest};
use hevis_sweep::shard::{self, Manifest};
use hevis_sweep::{Plan, Request};
use std::path::Path;

/// The names of the targets, as `fuzz/fuzz_targets/NAME.rs` and [`run`] know them.
pub const TARGETS: &[&str] = &[
    "sweep_spec",
    "body_spec",
    "constraint",
    "bh_table",
    "points",
    "design",
    "manifest",
    "merge_csv",
    "merge_mcap",
    "kernels",
];

/// Runs target `name` on `data`; false for an unknown name.
pub fn run(name: &str, data: &[u8]) -> bool {
    match name {
        "sweep_spec" => sweep_spec(data),
        "body_spec" => body_spec(data),
        "constraint" => constraint(data),
        "bh_table" => bh_table(data),
        "points" => points(data),
        "design" => design(data),
        "manifest" => manifest(data),
        "merge_csv" => merge_shard(data, "csv"),
        "merge_mcap" => merge_shard(data, "mcap"),
        "kernels" => kernels(data),
        _ => return false,
    }
    true
}

/// The model picked by the first byte, and the rest as text.
fn model_and_text(data: &[u8]) -> Option<(Box<dyn Model>, String)> {
    let (&first, rest) = data.split_first()?;
    let mut models = crate::models::all();
    let model = models.swap_remove(first as usize % models.len());
    Some((model, String::from_utf8_lossy(rest).into_owned()))
}

/// `key=value` lines.
fn pairs(text: &str) -> impl Iterator<Item = (&str, &str)> {
    text.lines().filter_map(|l| l.split_once('='))
}

/// The sweep spec parser: `name=spec` lines (and `sample=`, `samples=`, `seed=`, `columns=`,
/// `option:NAME=`) for a model picked by the first byte. An accepted plan's first and last design
/// points lie in every input's domain.
pub fn sweep_spec(data: &[u8]) {
    let Some((model, text)) = model_and_text(data) else {
        return;
    };
    let mut request = Request::default();
    for (key, value) in pairs(&text) {
        match key {
            "sample" => request.sample = Some(value.to_string()),
            "samples" => request.samples = value.parse().ok(),
            "seed" => request.seed = value.parse().ok(),
            "columns" => request.columns = Some(value.to_string()),
            _ => match key.strip_prefix("option:") {
                Some(option) => {
                    request
                        .options
                        .insert(option.to_string(), value.to_string());
                }
                None => {
                    request.specs.insert(key.to_string(), value.to_string());
                }
            },
        }
    }
    let Ok(plan) = Plan::new(model, &request) else {
        return;
    };
    let n = plan.design.len();
    if n == 0 {
        return;
    }
    let inputs = plan.model.inputs();
    let mut values = vec![0.0; inputs.len()];
    for index in [0, n / 2, n - 1] {
        plan.design.point(index, &mut values);
        for (input, &v) in inputs.iter().zip(&values) {
            if let InputKind::Number(domain) = input.kind {
                assert!(
                    domain.contains(v),
                    "design point {index} of an accepted plan has {} = {v}, outside {}",
                    input.name,
                    domain.describe()
                );
            }
        }
    }
}

/// `--body` and `--region` specs: one line each, the first byte picking which.
pub fn body_spec(data: &[u8]) {
    let Some((&first, rest)) = data.split_first() else {
        return;
    };
    let text = String::from_utf8_lossy(rest);
    if first % 2 == 0 {
        let _ = parse_body("--body", &text);
    } else {
        // Not a file name: a B-H table path would read the disk.
        if !text.contains("bh=") {
            let _ = parse_region("--region", &text, "fuzz");
        }
    }
}

/// `--constraint`, `--minimize`, `--maximize` and `--hv-reference` texts of `hevis optimize`
/// for a model picked by the first byte (lines `constraint=`, `minimize=`, `maximize=`, `hv=`
/// and `name=spec`).
pub fn constraint(data: &[u8]) {
    let Some((model, text)) = model_and_text(data) else {
        return;
    };
    let mut request = OptimizeRequest {
        population: 4,
        generations: 0,
        ..OptimizeRequest::default()
    };
    for (key, value) in pairs(&text) {
        match key {
            "constraint" => request.constraints.push(value.to_string()),
            "minimize" => request.minimize.push(value.to_string()),
            "maximize" => request.maximize.push(value.to_string()),
            "hv" => request.hypervolume_reference = Some(value.to_string()),
            _ => {
                request.specs.insert(key.to_string(), value.to_string());
            }
        }
    }
    if let Ok(plan) = OptimizePlan::new(model, &request) {
        for c in &plan.constraints {
            let _ = c.text();
        }
    }
}

/// A B-H table: an accepted one gives a finite, odd, non-decreasing `H(B)` at finite flux
/// densities of ordinary size.
pub fn bh_table(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    let Ok(curve) = parse_bh_table("--region", "fuzz.csv", &text) else {
        return;
    };
    let mut last = f64::NEG_INFINITY;
    for k in -40..=40 {
        let b = f64::from(k) * 0.25;
        let (h, slope) = curve.h_of_b(b);
        assert!(
            h.is_finite() && slope.is_finite(),
            "H({b}) = {h}, dH/dB = {slope}"
        );
        assert!(h >= last, "H(B) decreases at B = {b}");
        let (minus, _) = curve.h_of_b(-b);
        assert_eq!(minus, -h, "H(B) is odd");
        last = h;
    }
}

/// A points file of `hevis field --points`: an accepted one holds finite numbers only.
pub fn points(data: &[u8]) {
    if let Ok(points) = parse_points("fuzz.csv", data) {
        assert!(points.iter().all(|(r, z)| r.is_finite() && z.is_finite()));
    }
}

/// A design file of `--design FILE`: the first byte picks the model, the second whether the
/// rest is a CSV or a Parquet file. An accepted table is rectangular, and every value lies in
/// its input's domain (a choice's index among its names).
pub fn design(data: &[u8]) {
    use std::sync::OnceLock;
    static DIR: OnceLock<Option<tempfile::TempDir>> = OnceLock::new();
    let Some(dir) = DIR.get_or_init(|| tempfile::tempdir().ok()).as_ref() else {
        return;
    };
    let Some((&first, rest)) = data.split_first() else {
        return;
    };
    let Some((&format, contents)) = rest.split_first() else {
        return;
    };
    let mut models = crate::models::all();
    let model = models.swap_remove(first as usize % models.len());
    let ext = if format % 2 == 0 { "csv" } else { "parquet" };
    let path = dir.path().join(format!("design.{ext}"));
    if std::fs::write(&path, contents).is_err() {
        return;
    }
    let inputs = model.inputs();
    let Ok(table) = hevis_sweep::design_file::read(&path, model.name(), inputs) else {
        return;
    };
    let width = table.columns.len();
    assert!(
        width > 0 && table.rows > 0,
        "an accepted design has no points"
    );
    assert_eq!(
        table.values.len(),
        table.rows * width,
        "a ragged design table"
    );
    for (k, &v) in table.values.iter().enumerate() {
        let input = &inputs[table.columns[k % width]];
        match input.kind {
            InputKind::Number(domain) => assert!(
                domain.contains(v),
                "row {} of an accepted design has {} = {v}, outside {}",
                k / width + 1,
                input.name,
                domain.describe()
            ),
            InputKind::Choice(names) => assert!(
                v >= 0.0 && (v as usize) < names.len() && v.fract() == 0.0,
                "row {} of an accepted design has choice {} = {v}",
                k / width + 1,
                input.name
            ),
        }
    }
}

/// A six-point two-shard sweep of `stack` (the README's `--out-dir` layout), written once into
/// a temporary directory: its shard files and their manifests' texts.
struct Fixture {
    dir: tempfile::TempDir,
    shards: Vec<(std::path::PathBuf, String)>,
}

fn fixture(format: &str) -> Option<&'static Fixture> {
    use std::sync::OnceLock;
    static CSV: OnceLock<Option<Fixture>> = OnceLock::new();
    static MCAP: OnceLock<Option<Fixture>> = OnceLock::new();
    let cell = if format == "csv" { &CSV } else { &MCAP };
    cell.get_or_init(|| build_fixture(format)).as_ref()
}

fn build_fixture(format: &str) -> Option<Fixture> {
    let dir = tempfile::tempdir().ok()?;
    let model = crate::models::find("stack")?;
    let mut request = Request::default();
    for (name, spec) in [
        ("b_over_a", "0.5"),
        ("d_over_c", "0.5"),
        ("e_mm", "10"),
        ("gap_mm", "lin:2:6:6"),
    ] {
        request.specs.insert(name.to_string(), spec.to_string());
    }
    let plan = Plan::new(model, &request).ok()?;
    let options = hevis_sweep::RunOptions {
        destination: hevis_sweep::Destination::OutDir(dir.path().to_path_buf()),
        format: Some(format.to_string()),
        shard: None,
        shards: Some(2),
        threads: Some(1),
        progress: false,
        quiet: true,
        cancel: None,
    };
    hevis_sweep::run(&plan, &options, &|_| None, &mut std::io::sink()).ok()?;
    let mut shards = Vec::new();
    for index in 0..2 {
        let data = dir
            .path()
            .join(format!("shard-{index:04}-of-0002.{format}"));
        let manifest = std::fs::read_to_string(shard::manifest_path(&data)).ok()?;
        shards.push((data, manifest));
    }
    Some(Fixture { dir, shards })
}

/// A private copy of the fixture's shards in a new directory, for one input to damage.
fn copy_fixture(fixture: &Fixture) -> Option<(tempfile::TempDir, Vec<std::path::PathBuf>)> {
    let dir = tempfile::tempdir_in(fixture.dir.path()).ok()?;
    let mut paths = Vec::new();
    for (data, manifest) in &fixture.shards {
        let to = dir.path().join(data.file_name()?);
        std::fs::copy(data, &to).ok()?;
        std::fs::write(shard::manifest_path(&to), manifest).ok()?;
        paths.push(to);
    }
    Some((dir, paths))
}

fn merge_into(dir: &Path, paths: &[std::path::PathBuf], ext: &str) {
    let out = dir.join(format!("merged.{ext}"));
    if hevis_sweep::merge::merge(&out, paths).is_err() {
        assert!(!out.exists(), "a failed merge left {}", out.display());
    }
}

/// A shard manifest: the bytes replace the first shard's manifest of a valid two-shard sweep,
/// then the shards are verified and merged.
pub fn manifest(data: &[u8]) {
    let Some(fixture) = fixture("csv") else {
        return;
    };
    let Some((dir, paths)) = copy_fixture(fixture) else {
        return;
    };
    if std::fs::write(shard::manifest_path(&paths[0]), data).is_err() {
        return;
    }
    let _ = shard::read_verified(&paths[0]);
    merge_into(dir.path(), &paths, "csv");
}

/// The CSV or MCAP reader of `merge`: the bytes replace the first shard's data, with a manifest
/// that vouches for them (their digest and size), so that the reader itself meets them.
pub fn merge_shard(data: &[u8], format: &str) {
    let Some(fixture) = fixture(format) else {
        return;
    };
    let Some((dir, paths)) = copy_fixture(fixture) else {
        return;
    };
    let Ok(text) = std::fs::read_to_string(shard::manifest_path(&paths[0])) else {
        return;
    };
    let Ok(mut manifest) = serde_json::from_str::<Manifest>(&text) else {
        return;
    };
    if std::fs::write(&paths[0], data).is_err() {
        return;
    }
    let Ok((sha, bytes)) = shard::file_digest(&paths[0]) else {
        return;
    };
    manifest.sha256 = sha;
    manifest.bytes = bytes;
    if shard::write_manifest(&paths[0], &manifest).is_err() {
        return;
    }
    merge_into(dir.path(), &paths, format);
}

/// Eight little-endian f64 from the bytes (zero-padded).
fn numbers(data: &[u8]) -> [f64; 8] {
    let mut out = [0.0; 8];
    for (k, chunk) in data.chunks(8).take(8).enumerate() {
        let mut bytes = [0u8; 8];
        bytes[..chunk.len()].copy_from_slice(chunk);
        out[k] = f64::from_le_bytes(bytes);
    }
    out
}

/// Whether `x` is finite with magnitude in `[lo, hi]`.
fn sized(x: f64, lo: f64, hi: f64) -> bool {
    x.is_finite() && (lo..=hi).contains(&x.abs())
}

/// Whether `x` is in `[lo, hi]` (a positive size).
fn positive(x: f64, lo: f64, hi: f64) -> bool {
    (lo..=hi).contains(&x)
}

/// The kernels on arbitrary f64: `cel`, the cylinder's field and the coaxial force. No input
/// panics; inside the documented domain the values are numbers:
/// - `cel(kc, p, c, s)` is finite for `kc != 0` and `p != 0` (here of magnitude 1e-100..1e100,
///   `c` and `s` up to 1e10), and NaN only for a NaN or an infinite `c` or `s`;
/// - the field of a cylinder with positive radius and height (1e-6..1e3 m), finite polarization
///   (up to 10 T) at a finite point (up to 1e4 m) has a finite `B_z`, and a finite `B_r` away
///   from the edge circles;
/// - the force between two such cylinders at a finite offset is a number (not NaN).
pub fn kernels(data: &[u8]) {
    use hevis_magnetics::elliptic::cel;
    use hevis_magnetics::field::cylinder_field;
    use hevis_magnetics::force::coaxial_cylinders_force;
    let [a, b, c, d, e, f, g, _] = numbers(data);
    let v = cel(a, b, c, d);
    // cel(0, 0, 0, 0) was NaN until libFuzzer found it (the empty input, kept in
    // fuzz/corpus/kernels/empty): the zero integrand's value is 0.
    let nan_given = [a, b, c, d].iter().any(|x| x.is_nan()) || c.is_infinite() || d.is_infinite();
    assert_eq!(
        v.is_nan(),
        nan_given,
        "cel({a:e}, {b:e}, {c:e}, {d:e}) = {v}"
    );
    if sized(a, 1e-100, 1e100)
        && sized(b, 1e-100, 1e100)
        && c.is_finite()
        && c.abs() <= 1e10
        && d.is_finite()
        && d.abs() <= 1e10
    {
        assert!(v.is_finite(), "cel({a:e}, {b:e}, {c:e}, {d:e}) = {v}");
    }
    let (br, bz) = cylinder_field(a, b, c, d, e);
    if positive(a, 1e-6, 1e3)
        && positive(b, 1e-6, 1e3)
        && c.is_finite()
        && c.abs() <= 10.0
        && d.is_finite()
        && d.abs() <= 1e4
        && e.is_finite()
        && e.abs() <= 1e4
    {
        assert!(
            bz.is_finite(),
            "B_z of cylinder({a:e}, {b:e}, {c:e}) at ({d:e}, {e:e}) = {bz}"
        );
        let on_edge = d.abs() == a && (e.abs() - b / 2.0).abs() <= f64::EPSILON * b;
        if !on_edge {
            assert!(
                br.is_finite(),
                "B_r of cylinder({a:e}, {b:e}, {c:e}) at ({d:e}, {e:e}) = {br}"
            );
        }
    }
    let force = coaxial_cylinders_force(a, b, 1.0, d, e, 1.0, f + g);
    if positive(a, 1e-6, 1e3)
        && positive(b, 1e-6, 1e3)
        && positive(d, 1e-6, 1e3)
        && positive(e, 1e-6, 1e3)
        && (f + g).is_finite()
        && (f + g).abs() <= 1e4
    {
        assert!(
            !force.is_nan(),
            "force of cylinders ({a:e}, {b:e}) and ({d:e}, {e:e}) at {:e} is NaN",
            f + g
        );
    }
}
