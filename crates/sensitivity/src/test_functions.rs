//! Models with known Sobol indices, for validating a sensitivity study: Ishigami's function
//! (T. Ishigami and T. Homma, "An importance quantification technique in uncertainty analysis
//! for computer models", ISUMA 1990) and Sobol's g-function (I. M. Sobol', "Global sensitivity
//! indices for nonlinear mathematical models and their Monte Carlo estimates", Mathematics and
//! Computers in Simulation 55, 2001), each with its indices in closed form.

use hevis_model::{Domain, Inputs, Outputs, Status, Study};
use std::f64::consts::PI;

/// The inputs of `ishigami`: `y = sin x1 + a sin^2 x2 + b x3^4 sin x1`.
#[derive(Clone, Debug, PartialEq, Inputs)]
pub struct IshigamiInputs {
    /// first input, uniform on [-pi, pi] in a sensitivity study
    #[input(default = "lin:-3.141592653589793:3.141592653589793:9")]
    pub x1: f64,
    /// second input
    #[input(default = "lin:-3.141592653589793:3.141592653589793:9")]
    pub x2: f64,
    /// third input
    #[input(default = "lin:-3.141592653589793:3.141592653589793:9")]
    pub x3: f64,
    /// coefficient a of sin^2 x2
    #[input(default = "7")]
    pub a: f64,
    /// coefficient b of x3^4 sin x1
    #[input(default = "0.1")]
    pub b: f64,
}

/// The output of `ishigami`.
#[derive(Debug, Outputs)]
pub struct IshigamiOutputs {
    /// Ishigami's function
    pub y: f64,
}

/// Ishigami's function as a model (`hevis sweep ishigami`, `hevis sensitivity ishigami`).
pub struct IshigamiStudy;

impl Study for IshigamiStudy {
    type Inputs = IshigamiInputs;
    type Outputs = IshigamiOutputs;

    fn name(&self) -> &'static str {
        "ishigami"
    }

    fn about(&self) -> &'static str {
        "Ishigami's function sin x1 + a sin^2 x2 + b x3^4 sin x1 (a test of sensitivity studies)"
    }

    fn evaluate(&self, x: &IshigamiInputs, out: &mut IshigamiOutputs) -> Status {
        let s = x.x2.sin();
        out.y = x.x1.sin() * (1.0 + x.b * x.x3.powi(4)) + x.a * s * s;
        Status::Ok
    }
}

/// Ishigami's first-order and total indices for inputs uniform on `[-pi, pi]`.
pub fn ishigami_indices(a: f64, b: f64) -> ([f64; 3], [f64; 3]) {
    let pi4 = PI.powi(4);
    let pi8 = pi4 * pi4;
    let v1 = 0.5 * (1.0 + b * pi4 / 5.0).powi(2);
    let v2 = a * a / 8.0;
    let v13 = b * b * pi8 * (1.0 / 18.0 - 1.0 / 50.0);
    let v = v1 + v2 + v13;
    ([v1 / v, v2 / v, 0.0], [(v1 + v13) / v, v2 / v, v13 / v])
}

/// The inputs of `g-function`: `y = prod (|4 x_i - 2| + a_i) / (1 + a_i)`, six inputs.
#[derive(Clone, Debug, PartialEq, Inputs)]
pub struct GFunctionInputs {
    /// input 1, uniform on [0, 1] in a sensitivity study
    #[input(default = "lin:0:1:3", domain = Domain::closed(0.0, 1.0))]
    pub x1: f64,
    /// input 2
    #[input(default = "lin:0:1:3", domain = Domain::closed(0.0, 1.0))]
    pub x2: f64,
    /// input 3
    #[input(default = "lin:0:1:3", domain = Domain::closed(0.0, 1.0))]
    pub x3: f64,
    /// input 4
    #[input(default = "lin:0:1:3", domain = Domain::closed(0.0, 1.0))]
    pub x4: f64,
    /// input 5
    #[input(default = "lin:0:1:3", domain = Domain::closed(0.0, 1.0))]
    pub x5: f64,
    /// input 6
    #[input(default = "lin:0:1:3", domain = Domain::closed(0.0, 1.0))]
    pub x6: f64,
    /// weight a1 (0 is the most important input)
    #[input(default = "0", domain = Domain::NON_NEGATIVE)]
    pub a1: f64,
    /// weight a2
    #[input(default = "1", domain = Domain::NON_NEGATIVE)]
    pub a2: f64,
    /// weight a3
    #[input(default = "4.5", domain = Domain::NON_NEGATIVE)]
    pub a3: f64,
    /// weight a4
    #[input(default = "9", domain = Domain::NON_NEGATIVE)]
    pub a4: f64,
    /// weight a5
    #[input(default = "99", domain = Domain::NON_NEGATIVE)]
    pub a5: f64,
    /// weight a6
    #[input(default = "99", domain = Domain::NON_NEGATIVE)]
    pub a6: f64,
}

/// The output of `g-function`.
#[derive(Debug, Outputs)]
pub struct GFunctionOutputs {
    /// Sobol's g-function
    pub y: f64,
}

/// Sobol's g-function as a model.
pub struct GFunctionStudy;

impl Study for GFunctionStudy {
    type Inputs = GFunctionInputs;
    type Outputs = GFunctionOutputs;

    fn name(&self) -> &'static str {
        "g-function"
    }

    fn about(&self) -> &'static str {
        "Sobol's g-function of six inputs (a test of sensitivity studies)"
    }

    fn evaluate(&self, x: &GFunctionInputs, out: &mut GFunctionOutputs) -> Status {
        let xs = [x.x1, x.x2, x.x3, x.x4, x.x5, x.x6];
        let a = [x.a1, x.a2, x.a3, x.a4, x.a5, x.a6];
        out.y = xs
            .iter()
            .zip(a)
            .map(|(x, a)| ((4.0 * x - 2.0).abs() + a) / (1.0 + a))
            .product();
        Status::Ok
    }
}

/// The g-function's first-order and total indices for weights `a`, inputs uniform on [0, 1].
pub fn g_function_indices(a: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let vi: Vec<f64> = a.iter().map(|a| 1.0 / (3.0 * (1.0 + a).powi(2))).collect();
    let v = vi.iter().map(|v| 1.0 + v).product::<f64>() - 1.0;
    let s1 = vi.iter().map(|v_i| v_i / v).collect();
    let st = (0..vi.len())
        .map(|i| {
            vi[i]
                * (0..vi.len())
                    .filter(|&j| j != i)
                    .map(|j| 1.0 + vi[j])
                    .product::<f64>()
                / v
        })
        .collect();
    (s1, st)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closed_forms_match_the_published_values() {
        // Saltelli et al., "Global Sensitivity Analysis: The Primer" (2008), section 4.6:
        // S1 = 0.3139, 0.4424, 0; ST = 0.5576, 0.4424, 0.2437 for a = 7, b = 0.1
        let (s1, st) = ishigami_indices(7.0, 0.1);
        for (got, want) in s1.iter().zip([0.3139, 0.4424, 0.0]) {
            assert!((got - want).abs() < 5e-5, "{got} {want}");
        }
        for (got, want) in st.iter().zip([0.5576, 0.4424, 0.2437]) {
            assert!((got - want).abs() < 5e-5, "{got} {want}");
        }
        // one input alone: V1 = 1/3 and the index is 1
        let (s1, st) = g_function_indices(&[0.0]);
        assert!((s1[0] - 1.0).abs() < 1e-15 && (st[0] - 1.0).abs() < 1e-15);
        let model = hevis_model::model(IshigamiStudy);
        hevis_model::validate(model.as_ref()).unwrap();
        hevis_model::validate(hevis_model::model(GFunctionStudy).as_ref()).unwrap();
        let mut y = [0.0];
        model.evaluate(&[PI / 2.0, PI / 2.0, 1.0, 7.0, 0.1], &mut y);
        assert!((y[0] - (1.1 + 7.0)).abs() < 1e-12);
    }
}
