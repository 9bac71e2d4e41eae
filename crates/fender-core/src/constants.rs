//! Physical constants shared by every model, reader and report.

/// Standard gravity, m/s²: the g of accelerometer channels, of accelerations reported in g, of
/// vehicle weights and of the vehicles' world in 3-D.
pub const STANDARD_GRAVITY_MPS2: f64 = 9.80665;
