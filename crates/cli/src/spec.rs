//! Body specs on the command line, in millimetres, converted to SI at the edge.
//!
//! ```text
//! magnet:ri_mm=0,ro_mm=10,h_mm=10,z_mm=0,j_T=1.3
//! coil:ri_mm=12,ro_mm=20,h_mm=10,z_mm=0,turns=300,current_A=2
//! ```
//!
//! `z_mm` is the body's centre height; `ri_mm` and `z_mm` default to 0. Every other key is
//! required, no key may repeat, and unknown keys are errors: a spec either means exactly one
//! body or is rejected with a message naming the bad part.

use crate::UsageError;
use hevis_magnetics::fem::{BhCurve, IronLaw, Material, Rect, Region};
use hevis_magnetics::{Body, Coil, Magnet};
use std::path::Path;
use std::sync::Arc;

const MM: f64 = 1e-3;

/// The `key=value` entries of a spec after its `KIND:`: numbers, and the one file-name key
/// `bh` (an iron's B-H table).
struct KeyValues<'s> {
    numbers: Vec<(&'s str, f64)>,
    file: Option<&'s str>,
}

/// Splits `rest` into entries, each key in `allowed` and given once, each number finite.
fn key_values<'s>(
    rest: &'s str,
    kind: &str,
    allowed: &[&str],
    bad: &dyn Fn(String) -> UsageError,
) -> Result<KeyValues<'s>, UsageError> {
    let mut numbers: Vec<(&str, f64)> = Vec::new();
    let mut file: Option<&str> = None;
    for part in rest.split(',') {
        let part = part.trim();
        if part.is_empty() {
            return Err(bad("empty key=value entry".into()));
        }
        let (key, value) = part
            .split_once('=')
            .ok_or_else(|| bad(format!("'{part}' is not key=value")))?;
        let (key, value) = (key.trim(), value.trim());
        if !allowed.contains(&key) {
            return Err(bad(format!(
                "unknown key '{key}' for a {kind} (allowed: {})",
                allowed.join(", ")
            )));
        }
        if numbers.iter().any(|(k, _)| *k == key) || (key == "bh" && file.is_some()) {
            return Err(bad(format!("key '{key}' given twice")));
        }
        if key == "bh" {
            file = Some(value);
            continue;
        }
        let number: f64 = value
            .parse()
            .map_err(|_| bad(format!("{key}='{value}' is not a number")))?;
        if !number.is_finite() {
            return Err(bad(format!("{key}={value} is not finite")));
        }
        numbers.push((key, number));
    }
    Ok(KeyValues { numbers, file })
}

/// Parses a coil spec for a command that ignores current (`current_A` may be left out, 0).
pub fn parse_coil(flag: &str, spec: &str) -> Result<Coil, UsageError> {
    let bad = |what: &str| UsageError(format!("{flag} '{spec}': {what}"));
    if !spec.starts_with("coil:") {
        return Err(bad("expected coil:key=value,..."));
    }
    match parse_body_inner(flag, spec, Some(0.0))? {
        Body::Coil(c) => Ok(c),
        Body::Magnet(_) => Err(bad("expected a coil")),
    }
}

/// Parses a body spec (see the [module docs](self)); `flag` names the option it came from.
pub fn parse_body(flag: &str, spec: &str) -> Result<Body, UsageError> {
    parse_body_inner(flag, spec, None)
}

/// [`parse_body`] with a default for a coil's `current_A` (`None`: required).
fn parse_body_inner(
    flag: &str,
    spec: &str,
    default_current: Option<f64>,
) -> Result<Body, UsageError> {
    let bad = |what: String| UsageError(format!("{flag} '{spec}': {what}"));
    let (kind, rest) = spec
        .split_once(':')
        .ok_or_else(|| bad("expected KIND:key=value,... with KIND magnet or coil".into()))?;
    let allowed: &[&str] = match kind {
        "magnet" => &["ri_mm", "ro_mm", "h_mm", "z_mm", "j_T"],
        "coil" => &["ri_mm", "ro_mm", "h_mm", "z_mm", "turns", "current_A"],
        other => {
            return Err(bad(format!(
                "unknown body kind '{other}' (expected magnet or coil)"
            )))
        }
    };
    let values = key_values(rest, kind, allowed, &bad)?.numbers;
    let get = |key: &str| values.iter().find(|(k, _)| *k == key).map(|&(_, v)| v);
    let need = |key: &str| get(key).ok_or_else(|| bad(format!("missing {key}")));
    let positive = |key: &str, v: f64| {
        if v > 0.0 {
            Ok(v)
        } else {
            Err(bad(format!("{key}={v} must be positive")))
        }
    };
    let ri = get("ri_mm").unwrap_or(0.0);
    if ri < 0.0 {
        return Err(bad(format!("ri_mm={ri} must not be negative")));
    }
    let ro = positive("ro_mm", need("ro_mm")?)?;
    let h = positive("h_mm", need("h_mm")?)?;
    let z = get("z_mm").unwrap_or(0.0);
    let body = match kind {
        "magnet" => {
            if ri >= ro {
                return Err(bad(format!("ri_mm={ri} must be below ro_mm={ro}")));
            }
            Body::Magnet(Magnet {
                r_inner: ri * MM,
                r_outer: ro * MM,
                height: h * MM,
                z_center: z * MM,
                polarization: need("j_T")?,
            })
        }
        _ => {
            if ri > ro {
                return Err(bad(format!("ri_mm={ri} must not exceed ro_mm={ro}")));
            }
            Body::Coil(Coil {
                r_inner: ri * MM,
                r_outer: ro * MM,
                height: h * MM,
                z_center: z * MM,
                turns: positive("turns", need("turns")?)?,
                current: match default_current {
                    Some(current) => get("current_A").unwrap_or(current),
                    None => need("current_A")?,
                },
            })
        }
    };
    body.validate().map_err(|e| bad(e.to_string()))?;
    Ok(body)
}

/// Parses a body spec for the finite-element model: the specs of [`parse_body`] (a magnet may
/// add `mu_rec=..`, its relative recoil permeability, default 1) and
///
/// ```text
/// iron:ri_mm=0,ro_mm=30,h_mm=1,z_mm=-0.5,js_T=2.0,mu_i=1000   (the atan law)
/// iron:ro_mm=30,h_mm=1,mu_r=1000                              (linear)
/// iron:ro_mm=30,h_mm=1,bh=steel.csv                           (a two-column H, B table)
/// ```
///
/// `label` names the region in later messages.
pub fn parse_region(flag: &str, spec: &str, label: &str) -> Result<Region, UsageError> {
    let bad = |what: String| UsageError(format!("{flag} '{spec}': {what}"));
    let (kind, rest) = spec
        .split_once(':')
        .ok_or_else(|| bad("expected KIND:key=value,... with KIND magnet, coil or iron".into()))?;
    let allowed: &[&str] = match kind {
        "magnet" => &["ri_mm", "ro_mm", "h_mm", "z_mm", "j_T", "mu_rec"],
        "coil" => &["ri_mm", "ro_mm", "h_mm", "z_mm", "turns", "current_A"],
        "iron" => &[
            "ri_mm", "ro_mm", "h_mm", "z_mm", "js_T", "mu_i", "mu_r", "bh",
        ],
        other => {
            return Err(bad(format!(
                "unknown body kind '{other}' (expected magnet, coil or iron)"
            )))
        }
    };
    let KeyValues {
        numbers,
        file: table,
    } = key_values(rest, kind, allowed, &bad)?;
    let get = |key: &str| numbers.iter().find(|(k, _)| *k == key).map(|&(_, v)| v);
    let need = |key: &str| get(key).ok_or_else(|| bad(format!("missing {key}")));
    let ri = get("ri_mm").unwrap_or(0.0);
    if ri < 0.0 {
        return Err(bad(format!("ri_mm={ri} must not be negative")));
    }
    let ro = need("ro_mm")?;
    let h = need("h_mm")?;
    if ro <= ri {
        return Err(bad(format!("ro_mm={ro} must exceed ri_mm={ri}")));
    }
    if h <= 0.0 {
        return Err(bad(format!("h_mm={h} must be positive")));
    }
    let z = get("z_mm").unwrap_or(0.0);
    let rect = Rect::ring(ri * MM, ro * MM, h * MM, z * MM);
    let material = match kind {
        "magnet" => {
            let mu_rec = get("mu_rec").unwrap_or(1.0);
            if mu_rec <= 0.0 {
                return Err(bad(format!("mu_rec={mu_rec} must be positive")));
            }
            Material::Magnet {
                polarization: need("j_T")?,
                recoil_permeability: mu_rec,
            }
        }
        "coil" => {
            let turns = need("turns")?;
            if turns <= 0.0 {
                return Err(bad(format!("turns={turns} must be positive")));
            }
            Material::Coil {
                turns,
                current: need("current_A")?,
            }
        }
        _ => {
            let law = match (table, get("mu_r"), get("js_T"), get("mu_i")) {
                (Some(path), None, None, None) => {
                    IronLaw::Table(Arc::new(read_bh_table(flag, Path::new(path))?))
                }
                (None, Some(mu_r), None, None) => IronLaw::linear(mu_r),
                (None, None, Some(js), Some(mu_i)) => IronLaw::atan(mu_i, js),
                _ => {
                    return Err(bad(
                        "give the iron exactly one law: js_T=..,mu_i=.. (atan), mu_r=.. (linear) or bh=FILE"
                            .into(),
                    ))
                }
            };
            law.validate().map_err(|e| bad(e.to_string()))?;
            Material::Iron(law)
        }
    };
    Ok(Region::new(label, rect, material))
}

/// Reads a B-H curve: two numeric columns, `H` (A/m) and `B` (T), separated by a comma,
/// semicolon, tab or spaces; a first line that is not numeric is a header; `#` starts a comment.
pub fn read_bh_table(flag: &str, path: &Path) -> Result<BhCurve, UsageError> {
    let shown = path.display();
    let text = std::fs::read_to_string(path)
        .map_err(|e| UsageError(format!("{flag}: bh={shown}: cannot read: {e}")))?;
    parse_bh_table(flag, &shown.to_string(), &text)
}

/// The B-H curve of a table's text (the format of [`read_bh_table`]), named `shown` in messages.
pub fn parse_bh_table(flag: &str, shown: &str, text: &str) -> Result<BhCurve, UsageError> {
    let (mut h, mut b) = (Vec::new(), Vec::new());
    for (k, raw) in text.lines().enumerate() {
        let line = raw.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let fields: Vec<&str> = line
            .split(|c: char| c == ',' || c == ';' || c.is_whitespace())
            .filter(|f| !f.is_empty())
            .collect();
        let parsed: Vec<Option<f64>> = fields.iter().map(|f| f.parse::<f64>().ok()).collect();
        if h.is_empty() && parsed.iter().all(|p| p.is_none()) {
            continue; // a header
        }
        match parsed.as_slice() {
            [Some(x), Some(y)] if x.is_finite() && y.is_finite() => {
                h.push(*x);
                b.push(*y);
            }
            _ => {
                return Err(UsageError(format!(
                "{flag}: bh={shown}: line {}: expected two numbers H (A/m) and B (T), got '{line}'",
                k + 1
            )))
            }
        }
    }
    BhCurve::from_table(&h, &b).map_err(|e| UsageError(format!("{flag}: bh={shown}: {e}")))
}

/// The region of an analytic body spec (magnets with recoil permeability 1).
pub fn region_of_body(body: &Body, label: &str) -> Region {
    match *body {
        Body::Magnet(m) => Region::new(
            label,
            Rect::ring(m.r_inner, m.r_outer, m.height, m.z_center),
            Material::Magnet {
                polarization: m.polarization,
                recoil_permeability: 1.0,
            },
        ),
        Body::Coil(c) => Region::new(
            label,
            Rect::ring(c.r_inner, c.r_outer, c.height, c.z_center),
            Material::Coil {
                turns: c.turns,
                current: c.current,
            },
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_both_kinds() {
        let m = parse_body("--lower", "magnet:ro_mm=10,h_mm=10,j_T=1.3").expect("valid");
        assert_eq!(
            m,
            Body::Magnet(Magnet {
                r_inner: 0.0,
                r_outer: 0.01,
                height: 0.01,
                z_center: 0.0,
                polarization: 1.3
            })
        );
        let c = parse_body(
            "--upper",
            "coil:ri_mm=12,ro_mm=20,h_mm=10,z_mm=5,turns=300,current_A=2",
        )
        .expect("valid");
        assert!(matches!(c, Body::Coil(Coil { turns, .. }) if turns == 300.0));
    }

    #[test]
    fn rejects_bad_specs_naming_the_part() {
        for (spec, needle) in [
            ("magnet", "KIND:key=value"),
            ("rod:ro_mm=1", "unknown body kind 'rod'"),
            ("magnet:ro_mm=10,h_mm=10", "missing j_T"),
            ("magnet:ro_mm=-1,h_mm=10,j_T=1", "ro_mm=-1 must be positive"),
            ("magnet:ro_mm=10,h_mm=10,j_T=x", "j_T='x' is not a number"),
            (
                "magnet:ro_mm=10,h_mm=10,j_T=1,colour=3",
                "unknown key 'colour'",
            ),
            ("magnet:ro_mm=10,ro_mm=11,h_mm=10,j_T=1", "given twice"),
            ("magnet:ri_mm=10,ro_mm=10,h_mm=10,j_T=1", "must be below"),
            (
                "coil:ro_mm=10,h_mm=10,turns=0,current_A=1",
                "turns=0 must be positive",
            ),
            ("magnet:ro_mm=10,h_mm=10,j_T=NaN", "not finite"),
        ] {
            let err = parse_body("--source", spec).expect_err(spec).to_string();
            assert!(err.contains(needle), "{spec}: {err}");
            assert!(err.starts_with("--source"), "{err}");
        }
    }

    #[test]
    fn parses_fem_regions_and_rejects_bad_ones() {
        let iron = parse_region(
            "--body",
            "iron:ro_mm=30,h_mm=1,z_mm=-0.5,js_T=2,mu_i=1000",
            "plate",
        )
        .expect("valid");
        assert!(matches!(iron.material, Material::Iron(IronLaw::Atan(_))));
        assert!((iron.rect.z_min + 0.001).abs() < 1e-15);
        let magnet = parse_region("--body", "magnet:ro_mm=10,h_mm=10,j_T=1.3,mu_rec=1.05", "m")
            .expect("valid");
        assert!(matches!(
            magnet.material,
            Material::Magnet { recoil_permeability, .. } if recoil_permeability == 1.05
        ));
        for (spec, needle) in [
            ("iron:ro_mm=30,h_mm=1", "exactly one law"),
            (
                "iron:ro_mm=30,h_mm=1,mu_r=100,js_T=2,mu_i=10",
                "exactly one law",
            ),
            ("iron:ro_mm=30,h_mm=1,js_T=2,mu_i=1", "above 1"),
            ("iron:ro_mm=30,h_mm=1,bh=/nonexistent.csv", "cannot read"),
            ("plate:ro_mm=30,h_mm=1", "unknown body kind 'plate'"),
            ("magnet:ro_mm=10,h_mm=10,j_T=1,js_T=2", "unknown key 'js_T'"),
        ] {
            let err = parse_region("--body", spec, "x")
                .expect_err(spec)
                .to_string();
            assert!(err.contains(needle), "{spec}: {err}");
            assert!(err.starts_with("--body"), "{err}");
        }
    }
}
