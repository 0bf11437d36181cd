//! Unit strings of Modelica's `unit` attribute (`"N.m"`, `"kg.m2"`, `"m/s2"`, `"kN"`) as SI
//! base-unit exponents (kg, m, s, A, K, mol, cd, rad) and a factor, for `UnitDefinitions`.
//!
//! Grammar (Modelica Language Specification, section 19.1): factors separated by `.`, one
//! optional `/` before the denominator's factors, each a unit symbol with an optional SI
//! prefix and an optional integer exponent. `1` is the dimensionless unit.

/// SI base and derived units: symbol, exponents (kg m s A K mol cd rad), factor.
const SYMBOLS: &[(&str, [i32; 8], f64)] = &[
    ("kg", [1, 0, 0, 0, 0, 0, 0, 0], 1.0),
    ("g", [1, 0, 0, 0, 0, 0, 0, 0], 1e-3),
    ("m", [0, 1, 0, 0, 0, 0, 0, 0], 1.0),
    ("s", [0, 0, 1, 0, 0, 0, 0, 0], 1.0),
    ("A", [0, 0, 0, 1, 0, 0, 0, 0], 1.0),
    ("K", [0, 0, 0, 0, 1, 0, 0, 0], 1.0),
    ("mol", [0, 0, 0, 0, 0, 1, 0, 0], 1.0),
    ("cd", [0, 0, 0, 0, 0, 0, 1, 0], 1.0),
    ("rad", [0, 0, 0, 0, 0, 0, 0, 1], 1.0),
    ("deg", [0, 0, 0, 0, 0, 0, 0, 1], std::f64::consts::PI / 180.0),
    ("N", [1, 1, -2, 0, 0, 0, 0, 0], 1.0),
    ("J", [1, 2, -2, 0, 0, 0, 0, 0], 1.0),
    ("W", [1, 2, -3, 0, 0, 0, 0, 0], 1.0),
    ("Pa", [1, -1, -2, 0, 0, 0, 0, 0], 1.0),
    ("bar", [1, -1, -2, 0, 0, 0, 0, 0], 1e5),
    ("Hz", [0, 0, -1, 0, 0, 0, 0, 0], 1.0),
    ("V", [1, 2, -3, -1, 0, 0, 0, 0], 1.0),
    ("C", [0, 0, 1, 1, 0, 0, 0, 0], 1.0),
    ("Ohm", [1, 2, -3, -2, 0, 0, 0, 0], 1.0),
    ("F", [-1, -2, 4, 2, 0, 0, 0, 0], 1.0),
    ("H", [1, 2, -2, -2, 0, 0, 0, 0], 1.0),
    ("l", [0, 3, 0, 0, 0, 0, 0, 0], 1e-3),
    ("min", [0, 0, 1, 0, 0, 0, 0, 0], 60.0),
    ("h", [0, 0, 1, 0, 0, 0, 0, 0], 3600.0),
    ("rpm", [0, 0, -1, 0, 0, 0, 0, 1], std::f64::consts::PI / 30.0),
];

const PREFIXES: &[(&str, f64)] = &[
    ("G", 1e9), ("M", 1e6), ("k", 1e3), ("h", 1e2), ("da", 1e1), ("d", 1e-1), ("c", 1e-2), ("m", 1e-3), ("u", 1e-6), ("n", 1e-9), ("p", 1e-12),
];

/// A unit in SI base units: `value_SI = factor · value`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SiUnit {
    pub exponents: [i32; 8],
    pub factor: f64,
}

fn factor(text: &str) -> Option<SiUnit> {
    let split = text.find(|c: char| c.is_ascii_digit() || c == '-').unwrap_or(text.len());
    let (symbol, power) = text.split_at(split);
    let power: i32 = if power.is_empty() { 1 } else { power.parse().ok()? };
    let base = |s: &str| SYMBOLS.iter().find(|(name, _, _)| *name == s).map(|&(_, e, f)| (e, f));
    // An exact symbol wins over a prefix reading ("min" is minutes, "m" is metre).
    let (exponents, scale) = base(symbol).or_else(|| {
        PREFIXES.iter().find_map(|&(p, f)| symbol.strip_prefix(p).and_then(base).map(|(e, g)| (e, f * g)))
    })?;
    Some(SiUnit { exponents: exponents.map(|x| x * power), factor: scale.powi(power) })
}

/// Parses a unit string; `None` when it is not one this grammar knows.
pub fn parse(text: &str) -> Option<SiUnit> {
    let text = text.trim();
    if text == "1" || text.is_empty() {
        return Some(SiUnit { exponents: [0; 8], factor: 1.0 });
    }
    let (numerator, denominator) = match text.split_once('/') {
        Some((n, d)) => (n, Some(d)),
        None => (text, None),
    };
    let mut unit = SiUnit { exponents: [0; 8], factor: 1.0 };
    let mut apply = |part: &str, sign: i32| -> Option<()> {
        if part == "1" {
            return Some(());
        }
        for f in part.split('.') {
            let u = factor(f)?;
            for k in 0..8 {
                unit.exponents[k] += sign * u.exponents[k];
            }
            unit.factor *= u.factor.powi(sign);
        }
        Some(())
    };
    apply(numerator, 1)?;
    if let Some(d) = denominator {
        let d = d.trim_start_matches('(').trim_end_matches(')');
        apply(d, -1)?;
    }
    Some(unit)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_the_units_of_mechanics() {
        assert_eq!(parse("N.m").unwrap().exponents, [1, 2, -2, 0, 0, 0, 0, 0]);
        assert_eq!(parse("kg.m2").unwrap().exponents, [1, 2, 0, 0, 0, 0, 0, 0]);
        assert_eq!(parse("m/s2").unwrap().exponents, [0, 1, -2, 0, 0, 0, 0, 0]);
        assert_eq!(parse("N.s/m").unwrap().exponents, [1, 0, -1, 0, 0, 0, 0, 0]);
        assert_eq!(parse("rad/s").unwrap().exponents, [0, 0, -1, 0, 0, 0, 0, 1]);
        let kn = parse("kN/m").unwrap();
        assert_eq!((kn.exponents, kn.factor), ([1, 0, -2, 0, 0, 0, 0, 0], 1e3));
        assert_eq!(parse("mm").unwrap().factor, 1e-3);
        assert_eq!(parse("min").unwrap().factor, 60.0);
        assert_eq!(parse("1").unwrap().exponents, [0; 8]);
        assert!(parse("furlong").is_none());
        assert!(parse("m^2").is_none());
    }
}
