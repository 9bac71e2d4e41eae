//! Units found in crash-test files and their conversion to SI.

use crate::constants::STANDARD_GRAVITY_MPS2;

/// An SI unit a recording channel can be converted to, with the factor from the file's unit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SiConversion {
    /// Multiply a value in the file's unit by this to get SI.
    pub factor: f64,
    /// The SI unit symbol, as the interchange channels write it.
    pub si_unit: &'static str,
}

/// The conversion to SI of a unit as written by NHTSA EV5 (`G'S`, `NWT`, `MM`, ...), ISO-MME
/// (`g`, `N`, `m/s**2`, `m / s2`, ...) or by hand. `None` for a unit fender does not know.
pub fn to_si(unit: &str) -> Option<SiConversion> {
    let key: String = unit
        .chars()
        .filter(|c| !c.is_whitespace())
        .collect::<String>()
        .to_ascii_lowercase()
        .replace("**", "^")
        .replace('²', "^2");
    let (factor, si_unit) = match key.as_str() {
        "g's" | "g" | "gs" | "g'" => (STANDARD_GRAVITY_MPS2, "m/s^2"),
        "m/s^2" | "m/s2" | "mps2" | "m/sec^2" | "m/sec2" => (1.0, "m/s^2"),
        "mm/s^2" | "mm/s2" => (1e-3, "m/s^2"),
        "ft/s^2" | "ft/s2" | "ft/sec^2" | "ft/sec2" => (0.3048, "m/s^2"),
        "nwt" | "n" => (1.0, "N"),
        "kn" | "knwt" => (1e3, "N"),
        "dan" => (10.0, "N"),
        "kgf" => (STANDARD_GRAVITY_MPS2, "N"),
        "lbf" | "lbs" => (4.448_221_615_260_5, "N"),
        "mm" => (1e-3, "m"),
        "cm" => (1e-2, "m"),
        "m" => (1.0, "m"),
        "in" | "inch" => (0.0254, "m"),
        "nwm" | "nm" | "n.m" | "n*m" => (1.0, "N*m"),
        "m/s" | "mps" | "m/sec" => (1.0, "m/s"),
        "mm/s" | "mm/sec" => (1e-3, "m/s"),
        "ft/s" | "ft/sec" => (0.3048, "m/s"),
        "km/h" | "kph" | "kmh" => (1.0 / 3.6, "m/s"),
        "mph" => (0.447_04, "m/s"),
        "sec" | "s" => (1.0, "s"),
        "ms" | "msec" => (1e-3, "s"),
        "deg" => (std::f64::consts::PI / 180.0, "rad"),
        "rad" => (1.0, "rad"),
        "dps" | "deg/s" | "deg/sec" => (std::f64::consts::PI / 180.0, "rad/s"),
        "rad/s" | "rad/sec" => (1.0, "rad/s"),
        _ => return None,
    };
    Some(SiConversion { factor, si_unit })
}

/// The SI unit the interchange channel `name` carries, if it is one of the recording channels.
pub fn interchange_unit(name: &str) -> Option<&'static str> {
    crate::recording::csv_reader::KNOWN_CHANNELS
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, u)| *u)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn converts_the_units_of_nhtsa_and_iso_mme_files() {
        assert_eq!(to_si("G'S").unwrap().factor, STANDARD_GRAVITY_MPS2);
        assert_eq!(to_si("NWT").unwrap().si_unit, "N");
        assert_eq!(to_si("MM").unwrap().factor, 1e-3);
        assert_eq!(to_si("daN").unwrap().factor, 10.0);
        assert_eq!(to_si("m/sec^2").unwrap().si_unit, "m/s^2");
        assert_eq!(to_si("mm/s").unwrap().factor, 1e-3);
        assert_eq!(to_si("m / s2").unwrap().si_unit, "m/s^2");
        assert_eq!(to_si("m/s**2").unwrap().si_unit, "m/s^2");
        assert!((to_si("km/h").unwrap().factor * 57.09 - 15.858_333).abs() < 1e-5);
        assert!(to_si("furlong").is_none());
    }
}
