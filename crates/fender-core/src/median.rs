//! `median`: the one median of the workspace.

/// The median of the finite values of `values`: the middle one of the sorted finite values, and
/// for an even count the upper of the two middle ones (an order statistic: always one of the
/// values). NaN and infinite values are left out; `None` when no value is finite.
///
/// ```
/// use fender_core::median;
/// assert_eq!(median(&[3.0, 1.0, 2.0]), Some(2.0));
/// assert_eq!(median(&[4.0, 1.0, 3.0, 2.0]), Some(3.0));
/// assert_eq!(median(&[f64::NAN, 5.0, f64::INFINITY]), Some(5.0));
/// assert_eq!(median(&[f64::NAN]), None);
/// assert_eq!(median(&[]), None);
/// ```
pub fn median(values: &[f64]) -> Option<f64> {
    let mut v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    Some(v[v.len() / 2])
}
