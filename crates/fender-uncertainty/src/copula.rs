//! Declared correlations by a Gaussian copula: the inputs' uniform numbers are mapped to normal
//! scores, mixed by the Cholesky factor of the correlation matrix, and mapped back, so each
//! input keeps its own marginal distribution while the normal scores carry the correlation.

use super::normal;
use super::uncertainty_table::{Correlation, Input, U_MIN};
use nalgebra::DMatrix;

/// The copula of a set of inputs; the identity when nothing is correlated.
#[derive(Debug, Clone)]
pub struct Copula {
    /// Lower Cholesky factor of the correlation matrix; `None` for independent inputs.
    factor: Option<DMatrix<f64>>,
}

impl Copula {
    /// Builds the copula for `inputs` with `correlations` (keys already checked); an error
    /// message when the matrix is not positive definite.
    pub fn new(inputs: &[Input], correlations: &[Correlation]) -> Result<Copula, String> {
        if correlations.is_empty() {
            return Ok(Copula { factor: None });
        }
        let n = inputs.len();
        let index = |key: &str| {
            inputs
                .iter()
                .position(|i| i.key == key)
                .expect("correlation keys are inputs")
        };
        let mut matrix = DMatrix::<f64>::identity(n, n);
        for c in correlations {
            let (a, b) = (index(&c.keys[0]), index(&c.keys[1]));
            matrix[(a, b)] = c.rho;
            matrix[(b, a)] = c.rho;
        }
        match matrix.cholesky() {
            Some(ch) => Ok(Copula {
                factor: Some(ch.l()),
            }),
            None => Err("the declared correlations do not form a positive-definite matrix".into()),
        }
    }

    /// Correlates one point of uniform numbers in place.
    pub fn apply(&self, u: &mut [f64]) {
        let Some(l) = &self.factor else {
            return;
        };
        let z: Vec<f64> = u.iter().map(|&p| normal::quantile(p)).collect();
        for (i, ui) in u.iter_mut().enumerate() {
            let zi: f64 = (0..=i).map(|j| l[(i, j)] * z[j]).sum();
            *ui = normal::cdf(zi).clamp(U_MIN, 1.0 - U_MIN);
        }
    }
}
