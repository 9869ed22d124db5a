//! Units and dimensions of the language. A quantity is stored in SI (m, kg,
//! s, rad, N) with its dimension; the checker compares dimensions and names
//! them in words when they differ.
//!
//! Angle is kept as its own base dimension, although SI calls it
//! dimensionless, so that `rotate 30` (a plain number) is caught and the user
//! is asked for `30 deg`.

use std::fmt;

/// Exponents of the base dimensions length, mass, time and angle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Dim {
    pub length: i8,
    pub mass: i8,
    pub time: i8,
    pub angle: i8,
}

impl Dim {
    const fn new(length: i8, mass: i8, time: i8, angle: i8) -> Dim {
        Dim {
            length,
            mass,
            time,
            angle,
        }
    }

    pub const PLAIN: Dim = Dim::new(0, 0, 0, 0);
    pub const LENGTH: Dim = Dim::new(1, 0, 0, 0);
    pub const MASS: Dim = Dim::new(0, 1, 0, 0);
    pub const TIME: Dim = Dim::new(0, 0, 1, 0);
    pub const ANGLE: Dim = Dim::new(0, 0, 0, 1);
    pub const FORCE: Dim = Dim::new(1, 1, -2, 0);
    pub const FREQUENCY: Dim = Dim::new(0, 0, -1, 0);
    pub const STIFFNESS: Dim = Dim::new(0, 1, -2, 0);
    pub const SPEED: Dim = Dim::new(1, 0, -1, 0);
    pub const ANGULAR_SPEED: Dim = Dim::new(0, 0, -1, 1);
    /// N·m: a joint torque (a torque per radian of turn is the same number,
    /// since a joint's torque does work on its angle in radians).
    pub const TORQUE: Dim = Dim::new(2, 1, -2, 0);
    /// N·m·s: a joint's viscous damping, the torque per rad/s of its rate.
    /// Written as N·m·s, as the robot file and the literature write it,
    /// although angles are a dimension of their own here.
    pub const DAMPING: Dim = Dim::new(2, 1, -1, 0);

    /// The dimension in words with an article: "a length", "a force".
    pub fn describe(self) -> String {
        match self.named() {
            Some(n) => n.words.to_string(),
            None => format!("a quantity in {self}"),
        }
    }

    /// Units a user can write for this dimension, for help lines.
    pub fn example_units(self) -> &'static str {
        self.named().map_or("no unit", |n| n.examples)
    }

    /// The unit a help line suggests for a bare number of this dimension.
    pub fn suggested_unit(self) -> &'static str {
        self.named().map_or("", |n| n.suggested)
    }

    /// The SI unit a value of this dimension is given in, for machine
    /// output: `kg`, `m`, `N·m`, `Hz`; empty for a plain number. A
    /// dimension with no name of its own is written in base units
    /// (`kg·m·s^-1`).
    pub fn si_unit(self) -> String {
        match self.named() {
            Some(n) => n.si.to_string(),
            None => self.to_string(),
        }
    }

    fn named(self) -> Option<&'static Named> {
        NAMED.iter().find(|n| n.dim == self)
    }
}

/// The dimensions the language names, and how help lines speak of them.
struct Named {
    dim: Dim,
    words: &'static str,
    examples: &'static str,
    /// The unit a help line writes a number with (one the grammar reads).
    suggested: &'static str,
    /// The SI unit machine output writes.
    si: &'static str,
}

const fn named(
    dim: Dim,
    words: &'static str,
    examples: &'static str,
    suggested: &'static str,
    si: &'static str,
) -> Named {
    Named {
        dim,
        words,
        examples,
        suggested,
        si,
    }
}

const NAMED: &[Named] = &[
    named(Dim::PLAIN, "a plain number", "no unit", "", ""),
    named(Dim::LENGTH, "a length", "m, cm or mm", "cm", "m"),
    named(Dim::MASS, "a mass", "kg or g", "kg", "kg"),
    named(Dim::TIME, "a duration", "s or ms", "s", "s"),
    named(Dim::ANGLE, "an angle", "deg or rad", "deg", "rad"),
    named(Dim::FORCE, "a force", "N", "N", "N"),
    named(
        Dim::FREQUENCY,
        "a frequency or rate",
        "Hz, kHz or /s",
        "Hz",
        "Hz",
    ),
    named(Dim::STIFFNESS, "a stiffness", "N/m", "N/m", "N/m"),
    named(Dim::SPEED, "a speed", "m/s", "m/s", "m/s"),
    named(
        Dim::ANGULAR_SPEED,
        "an angular speed",
        "deg/s or rad/s",
        "deg/s",
        "rad/s",
    ),
    named(Dim::TORQUE, "a torque", "Nm (or N·m, N*m)", "Nm", "N·m"),
    named(
        Dim::DAMPING,
        "a joint damping",
        "Nms (or N·m·s, N*m*s)",
        "Nms",
        "N·m·s",
    ),
];

impl Dim {
    /// `self · other`, or `None` beyond [`crate::lang::limits::MAX_EXPONENT`].
    pub fn checked_mul(self, other: Dim) -> Option<Dim> {
        self.combine(other, 1)
    }

    /// `self / other`, or `None` beyond [`crate::lang::limits::MAX_EXPONENT`].
    pub fn checked_div(self, other: Dim) -> Option<Dim> {
        self.combine(other, -1)
    }

    fn combine(self, other: Dim, sign: i8) -> Option<Dim> {
        let limit = super::limits::MAX_EXPONENT;
        let e = |a: i8, b: i8| {
            let v = a.checked_add(sign * b)?;
            (v.abs() <= limit).then_some(v)
        };
        Some(Dim::new(
            e(self.length, other.length)?,
            e(self.mass, other.mass)?,
            e(self.time, other.time)?,
            e(self.angle, other.angle)?,
        ))
    }
}

impl std::ops::Mul for Dim {
    type Output = Dim;
    fn mul(self, other: Dim) -> Dim {
        Dim::new(
            self.length + other.length,
            self.mass + other.mass,
            self.time + other.time,
            self.angle + other.angle,
        )
    }
}

impl std::ops::Div for Dim {
    type Output = Dim;
    fn div(self, other: Dim) -> Dim {
        Dim::new(
            self.length - other.length,
            self.mass - other.mass,
            self.time - other.time,
            self.angle - other.angle,
        )
    }
}

impl fmt::Display for Dim {
    /// SI base units with exponents, e.g. `kg·m·s⁻²`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let parts = [
            ("kg", self.mass),
            ("m", self.length),
            ("s", self.time),
            ("rad", self.angle),
        ];
        let mut first = true;
        for (symbol, exp) in parts {
            if exp == 0 {
                continue;
            }
            if !first {
                f.write_str("·")?;
            }
            first = false;
            write!(f, "{symbol}")?;
            if exp != 1 {
                write!(f, "^{exp}")?;
            }
        }
        if first {
            write!(f, "1")?;
        }
        Ok(())
    }
}

/// The units the grammar accepts (the `unit` rule of grammar/task.pest).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Unit {
    Metre,
    Centimetre,
    Millimetre,
    Degree,
    Radian,
    Second,
    Millisecond,
    Newton,
    Kilogram,
    Gram,
    Hertz,
    Kilohertz,
    PerSecond,
    NewtonPerMetre,
    MetrePerSecond,
    DegreePerSecond,
    RadianPerSecond,
    NewtonMetre,
    NewtonMetreSecond,
}

impl Unit {
    /// Reads a unit as the grammar spells it.
    pub fn from_symbol(symbol: &str) -> Option<Unit> {
        Some(match symbol {
            "m" => Unit::Metre,
            "cm" => Unit::Centimetre,
            "mm" => Unit::Millimetre,
            "deg" => Unit::Degree,
            "rad" => Unit::Radian,
            "s" => Unit::Second,
            "ms" => Unit::Millisecond,
            "N" => Unit::Newton,
            "kg" => Unit::Kilogram,
            "g" => Unit::Gram,
            "Hz" => Unit::Hertz,
            "kHz" => Unit::Kilohertz,
            "/s" => Unit::PerSecond,
            "N/m" => Unit::NewtonPerMetre,
            "m/s" => Unit::MetrePerSecond,
            "deg/s" => Unit::DegreePerSecond,
            "rad/s" => Unit::RadianPerSecond,
            // A product of units is written run together, with a middle
            // dot, or with `*`; each spelling is one unit, read whole.
            "Nm" | "N·m" | "N*m" => Unit::NewtonMetre,
            "Nms" | "N·m·s" | "N*m*s" => Unit::NewtonMetreSecond,
            _ => return None,
        })
    }

    pub fn symbol(self) -> &'static str {
        match self {
            Unit::Metre => "m",
            Unit::Centimetre => "cm",
            Unit::Millimetre => "mm",
            Unit::Degree => "deg",
            Unit::Radian => "rad",
            Unit::Second => "s",
            Unit::Millisecond => "ms",
            Unit::Newton => "N",
            Unit::Kilogram => "kg",
            Unit::Gram => "g",
            Unit::Hertz => "Hz",
            Unit::Kilohertz => "kHz",
            Unit::PerSecond => "/s",
            Unit::NewtonPerMetre => "N/m",
            Unit::MetrePerSecond => "m/s",
            Unit::DegreePerSecond => "deg/s",
            Unit::RadianPerSecond => "rad/s",
            Unit::NewtonMetre => "Nm",
            Unit::NewtonMetreSecond => "Nms",
        }
    }

    pub fn dim(self) -> Dim {
        match self {
            Unit::Metre | Unit::Centimetre | Unit::Millimetre => Dim::LENGTH,
            Unit::Degree | Unit::Radian => Dim::ANGLE,
            Unit::Second | Unit::Millisecond => Dim::TIME,
            Unit::Newton => Dim::FORCE,
            Unit::Kilogram | Unit::Gram => Dim::MASS,
            Unit::Hertz | Unit::Kilohertz | Unit::PerSecond => Dim::FREQUENCY,
            Unit::NewtonPerMetre => Dim::STIFFNESS,
            Unit::MetrePerSecond => Dim::SPEED,
            Unit::DegreePerSecond | Unit::RadianPerSecond => Dim::ANGULAR_SPEED,
            Unit::NewtonMetre => Dim::TORQUE,
            Unit::NewtonMetreSecond => Dim::DAMPING,
        }
    }

    /// The factor that takes a value in this unit to SI.
    pub fn to_si(self) -> f64 {
        match self {
            Unit::Metre => 1.0,
            Unit::Centimetre => 1e-2,
            Unit::Millimetre => 1e-3,
            Unit::Degree | Unit::DegreePerSecond => std::f64::consts::PI / 180.0,
            Unit::Radian | Unit::RadianPerSecond => 1.0,
            Unit::Second => 1.0,
            Unit::Millisecond => 1e-3,
            Unit::Newton => 1.0,
            Unit::Kilogram => 1.0,
            Unit::Gram => 1e-3,
            Unit::Hertz | Unit::PerSecond => 1.0,
            Unit::Kilohertz => 1e3,
            Unit::NewtonPerMetre => 1.0,
            Unit::MetrePerSecond => 1.0,
            Unit::NewtonMetre | Unit::NewtonMetreSecond => 1.0,
        }
    }

    /// The unit a user most likely meant by an unknown word, if any.
    pub fn suggest(word: &str) -> Option<Unit> {
        let alias = match word {
            "meter" | "meters" | "metre" | "metres" => "m",
            "sec" | "secs" | "second" | "seconds" | "S" => "s",
            "msec" | "millisecond" | "milliseconds" => "ms",
            "degree" | "degrees" | "°" => "deg",
            "radian" | "radians" => "rad",
            "newton" | "newtons" | "n" => "N",
            "Nxm" | "N.m" | "N-m" | "Nmeter" | "Nmetre" => "Nm",
            "N.m.s" | "N-m-s" => "Nms",
            "kilogram" | "kilograms" | "kgs" | "KG" | "Kg" => "kg",
            "gram" | "grams" => "g",
            "hz" | "HZ" => "Hz",
            "khz" | "KHz" | "KHZ" => "kHz",
            "CM" | "Cm" => "cm",
            "MM" | "Mm" => "mm",
            "M" => "m",
            _ => "",
        };
        Unit::from_symbol(alias)
    }
}

/// All unit symbols, for help lines.
pub const UNIT_SYMBOLS: &str = "m cm mm deg rad s ms N kg g Hz kHz /s N/m m/s deg/s rad/s Nm Nms";

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_symbol_round_trips() {
        for symbol in UNIT_SYMBOLS.split(' ') {
            let unit = Unit::from_symbol(symbol).unwrap();
            assert_eq!(unit.symbol(), symbol);
        }
    }

    #[test]
    fn newton_is_kilogram_metre_per_second_squared() {
        let accel = Dim::LENGTH / Dim::TIME / Dim::TIME;
        assert_eq!(Dim::MASS * accel, Dim::FORCE);
        assert_eq!(Dim::FORCE / Dim::LENGTH, Dim::STIFFNESS);
        assert_eq!(Dim::FORCE.describe(), "a force");
        assert_eq!((Dim::FORCE * Dim::TIME).to_string(), "kg·m·s^-1");
    }

    #[test]
    fn a_torque_is_a_newton_times_a_metre_in_every_spelling() {
        assert_eq!(Dim::FORCE * Dim::LENGTH, Dim::TORQUE);
        assert_eq!(Dim::TORQUE * Dim::TIME, Dim::DAMPING);
        for (spelling, unit) in [
            ("Nm", Unit::NewtonMetre),
            ("N·m", Unit::NewtonMetre),
            ("N*m", Unit::NewtonMetre),
            ("Nms", Unit::NewtonMetreSecond),
            ("N·m·s", Unit::NewtonMetreSecond),
            ("N*m*s", Unit::NewtonMetreSecond),
        ] {
            assert_eq!(Unit::from_symbol(spelling), Some(unit), "{spelling}");
            assert_eq!(unit.to_si(), 1.0);
        }
        // A milli-newton-metre is not a unit of the language.
        assert_eq!(Unit::from_symbol("mNm"), None);
        assert_eq!(Dim::TORQUE.si_unit(), "N·m");
        assert_eq!(Dim::DAMPING.si_unit(), "N·m·s");
        assert_eq!(Dim::MASS.si_unit(), "kg");
        assert_eq!(Dim::PLAIN.si_unit(), "");
        assert_eq!(Dim::FORCE.si_unit(), "N");
        assert_eq!((Dim::FORCE * Dim::TIME).si_unit(), "kg·m·s^-1");
    }

    #[test]
    fn scales_take_values_to_si() {
        assert!((12.0 * Unit::Centimetre.to_si() - 0.12).abs() < 1e-15);
        assert!((30.0 * Unit::Degree.to_si() - std::f64::consts::PI / 6.0).abs() < 1e-15);
        assert_eq!(Unit::Kilohertz.to_si(), 1000.0);
    }
}
