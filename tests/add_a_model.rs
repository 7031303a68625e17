//! The recipe of docs/architecture.md, "Adding a model", as a test: a small model of two coaxial
//! magnets made of exactly the three pieces a new model needs (a device module, one table, one
//! registration line), run through the sweep engine as `hevis sweep` runs it.

use hevis::magnetics::force::coaxial_cylinders_force;
use hevis::model::{model, Domain, Inputs, Model, Outputs, Status, Study};
use hevis::sweep::{run, Destination, Plan, Request, RunOptions};

// 1. The device module: the physics, in SI, knowing nothing of flags or rows.
mod magnet_pair {
    use hevis::magnetics::force::coaxial_cylinders_force;

    /// Two equal coaxial cylindrical magnets, opposed, a gap apart.
    #[derive(Clone, Copy, Debug, PartialEq)]
    pub struct MagnetPair {
        /// Radius (m).
        pub radius: f64,
        /// Height of each magnet (m).
        pub height: f64,
        /// Polarization (T).
        pub polarization: f64,
    }

    impl MagnetPair {
        /// The repulsion at `gap` (m) between the facing surfaces (N).
        pub fn force(&self, gap: f64) -> f64 {
            let (r, h, j) = (self.radius, self.height, self.polarization);
            // lower magnet centred at -h/2, upper at gap + h/2, polarizations opposed
            coaxial_cylinders_force(r, h, j, r, h, -j, gap + h)
        }
    }
}

// 2. One table: the inputs and outputs, declared once, and the study that maps them onto the
//    device module.
/// The inputs of the magnet-pair model.
#[derive(Clone, Debug, Inputs)]
struct PairInputs {
    /// magnet radius (mm)
    #[input(unit = "mm", default = "10", domain = Domain::POSITIVE)]
    radius: f64,
    /// magnet height (mm)
    #[input(unit = "mm", default = "10", domain = Domain::POSITIVE)]
    height: f64,
    /// polarization J (T)
    #[input(unit = "T", name = "j_T", default = "1.3", domain = Domain::POSITIVE)]
    polarization: f64,
    /// gap between the facing surfaces (mm)
    #[input(unit = "mm", default = "lin:1:10:10", domain = Domain::POSITIVE)]
    gap: f64,
}

/// The results of the magnet-pair model.
#[derive(Debug, Outputs)]
struct PairOutputs {
    /// repulsion between the magnets
    #[output(unit = "N")]
    force: f64,
}

/// The magnet-pair model.
struct PairStudy;

impl Study for PairStudy {
    type Inputs = PairInputs;
    type Outputs = PairOutputs;

    fn name(&self) -> &'static str {
        "magnet-pair"
    }

    fn about(&self) -> &'static str {
        "two opposed coaxial magnets"
    }

    fn evaluate(&self, x: &PairInputs, out: &mut PairOutputs) -> Status {
        let pair = magnet_pair::MagnetPair {
            radius: x.radius,
            height: x.height,
            polarization: x.polarization,
        };
        out.force = pair.force(x.gap);
        Status::Ok
    }
}

// 3. One registration line (in hevis, in `crates/registry/src/lib.rs`, `all()`).
fn models() -> Vec<Box<dyn Model>> {
    vec![model(PairStudy)]
}

#[test]
fn a_new_model_sweeps_like_every_other() {
    let registry = models();
    let pair = registry
        .into_iter()
        .find(|m| m.name() == "magnet-pair")
        .expect("registered");
    hevis::model::validate(pair.as_ref()).expect("a consistent table");
    let flags: Vec<String> = pair.inputs().iter().map(|i| i.flag()).collect();
    assert_eq!(flags, ["--radius-mm", "--height-mm", "--j-T", "--gap-mm"]);

    let request = Request {
        specs: [("j_T".to_string(), "list:1.2,1.4".to_string())].into(),
        ..Request::default()
    };
    let plan = Plan::new(pair, &request).expect("a plan");
    assert_eq!(plan.design.len(), 20);
    let dir = std::env::temp_dir().join(format!("hevis-add-a-model-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("pair.csv");
    let options = RunOptions {
        destination: Destination::File(path.clone()),
        format: None,
        shard: None,
        shards: None,
        threads: Some(2),
        progress: false,
        quiet: true,
        cancel: None,
    };
    run(&plan, &options, &|_| None, &mut std::io::sink()).expect("the run");
    let text = std::fs::read_to_string(&path).unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("radius_mm,height_mm,j_T,gap_mm,force_N,status")
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 20);
    for row in &rows {
        let number = |k: usize| -> f64 { row[k].parse().unwrap() };
        let (j, gap) = (number(2), number(3) * 1e-3);
        // the kernel called directly, in SI: the row is the same number
        let expected = coaxial_cylinders_force(0.01, 0.01, j, 0.01, 0.01, -j, gap + 0.01);
        assert_eq!(number(4), expected, "{row:?}");
        assert_eq!(row[5], "ok");
        assert!(expected > 0.0, "opposed magnets repel");
    }
}
