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
use hevis_magnetics::{Body, Coil, Magnet};

const MM: f64 = 1e-3;

/// Parses a body spec (see the [module docs](self)); `flag` names the option it came from.
pub fn parse_body(flag: &str, spec: &str) -> Result<Body, UsageError> {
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
    let mut values: Vec<(&str, f64)> = Vec::new();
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
        if values.iter().any(|(k, _)| *k == key) {
            return Err(bad(format!("key '{key}' given twice")));
        }
        let number: f64 = value
            .parse()
            .map_err(|_| bad(format!("{key}='{value}' is not a number")))?;
        if !number.is_finite() {
            return Err(bad(format!("{key}={value} is not finite")));
        }
        values.push((key, number));
    }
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
                current: need("current_A")?,
            })
        }
    };
    body.validate().map_err(|e| bad(e.to_string()))?;
    Ok(body)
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
}
