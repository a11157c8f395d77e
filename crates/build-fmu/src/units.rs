//! The unit catalogue used by every FMU of the workspace: SI units with their
//! base-unit exponents (how importers check that a connection is consistent) and
//! the display units engineers read (ft, kt, deg, ...).
//!
//! Conversion factors: 1 ft = 0.3048 m, 1 NM = 1852 m, 1 kt = 1852/3600 m/s,
//! 1 lbf = 4.4482216152605 N, 1 lb = 0.45359237 kg (exact by definition,
//! NIST SP 811 appendix B); 1 g = 9.80665 m/s² (CGPM 1901);
//! 1 inHg = 3386.389 Pa (NIST SP 811). Display value = factor · SI value + offset
//! is the FMI convention (`DisplayUnit` factor and offset convert *from* the unit).

/// Exponents of the SI base units (kg, m, s, A, K, mol, cd, rad).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct BaseExponents {
    /// kilogram
    pub kg: i8,
    /// metre
    pub m: i8,
    /// second
    pub s: i8,
    /// ampere
    pub a: i8,
    /// kelvin
    pub k: i8,
    /// mole
    pub mol: i8,
    /// candela
    pub cd: i8,
    /// radian
    pub rad: i8,
}

/// A display unit: display = factor · value + offset.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DisplayUnit {
    /// Name, e.g. `ft`.
    pub name: &'static str,
    /// Factor from the SI unit to the display unit.
    pub factor: f64,
    /// Offset (temperatures).
    pub offset: f64,
}

/// A unit definition.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UnitDef {
    /// Unit name as used in the `unit` attribute.
    pub name: &'static str,
    /// Base-unit exponents.
    pub base: BaseExponents,
    /// Display units of this unit.
    pub display: &'static [DisplayUnit],
}

const fn b(kg: i8, m: i8, s: i8, a: i8, k: i8, rad: i8) -> BaseExponents {
    BaseExponents {
        kg,
        m,
        s,
        a,
        k,
        mol: 0,
        cd: 0,
        rad,
    }
}
const fn du(name: &'static str, factor: f64) -> DisplayUnit {
    DisplayUnit {
        name,
        factor,
        offset: 0.0,
    }
}

const FT: f64 = 1.0 / 0.3048;
const KT: f64 = 3600.0 / 1852.0;
const DEG: f64 = 180.0 / std::f64::consts::PI;

/// Every unit an FMU of this workspace may use.
pub const UNITS: &[UnitDef] = &[
    UnitDef {
        name: "1",
        base: b(0, 0, 0, 0, 0, 0),
        display: &[du("%", 100.0)],
    },
    UnitDef {
        name: "s",
        base: b(0, 0, 1, 0, 0, 0),
        display: &[du("min", 1.0 / 60.0), du("h", 1.0 / 3600.0)],
    },
    UnitDef {
        name: "m",
        base: b(0, 1, 0, 0, 0, 0),
        display: &[
            du("ft", FT),
            du("NM", 1.0 / 1852.0),
            du("km", 1e-3),
            du("mm", 1e3),
            du("cm", 1e2),
        ],
    },
    UnitDef {
        name: "m/s",
        base: b(0, 1, -1, 0, 0, 0),
        display: &[du("kt", KT), du("ft/min", FT * 60.0), du("km/h", 3.6)],
    },
    UnitDef {
        name: "m/s2",
        base: b(0, 1, -2, 0, 0, 0),
        display: &[du("g", 1.0 / 9.80665), du("ft/s2", FT)],
    },
    UnitDef {
        name: "rad",
        base: b(0, 0, 0, 0, 0, 1),
        display: &[du("deg", DEG)],
    },
    UnitDef {
        name: "rad/s",
        base: b(0, 0, -1, 0, 0, 1),
        display: &[
            du("deg/s", DEG),
            du("rpm", 60.0 / (2.0 * std::f64::consts::PI)),
        ],
    },
    UnitDef {
        name: "rad/s2",
        base: b(0, 0, -2, 0, 0, 1),
        display: &[du("deg/s2", DEG)],
    },
    UnitDef {
        name: "kg",
        base: b(1, 0, 0, 0, 0, 0),
        display: &[du("t", 1e-3), du("lb", 1.0 / 0.45359237)],
    },
    UnitDef {
        name: "kg/s",
        base: b(1, 0, -1, 0, 0, 0),
        display: &[du("kg/h", 3600.0)],
    },
    UnitDef {
        name: "kg.m2",
        base: b(1, 2, 0, 0, 0, 0),
        display: &[],
    },
    UnitDef {
        name: "kg/m3",
        base: b(1, -3, 0, 0, 0, 0),
        display: &[],
    },
    UnitDef {
        name: "N",
        base: b(1, 1, -2, 0, 0, 0),
        display: &[du("kN", 1e-3), du("lbf", 1.0 / 4.4482216152605)],
    },
    UnitDef {
        name: "N.m",
        base: b(1, 2, -2, 0, 0, 0),
        display: &[du("kN.m", 1e-3)],
    },
    UnitDef {
        name: "N/m",
        base: b(1, 0, -2, 0, 0, 0),
        display: &[du("kN/m", 1e-3)],
    },
    UnitDef {
        name: "N.s/m",
        base: b(1, 0, -1, 0, 0, 0),
        display: &[],
    },
    UnitDef {
        name: "N.m/rad",
        base: b(1, 2, -2, 0, 0, -1),
        display: &[],
    },
    UnitDef {
        name: "Pa",
        base: b(1, -1, -2, 0, 0, 0),
        display: &[du("hPa", 1e-2), du("inHg", 1.0 / 3386.389)],
    },
    UnitDef {
        name: "K",
        base: b(0, 0, 0, 0, 1, 0),
        display: &[DisplayUnit {
            name: "degC",
            factor: 1.0,
            offset: -273.15,
        }],
    },
    UnitDef {
        name: "A",
        base: b(0, 0, 0, 1, 0, 0),
        display: &[],
    },
    UnitDef {
        name: "V",
        base: b(1, 2, -3, -1, 0, 0),
        display: &[],
    },
    UnitDef {
        name: "W",
        base: b(1, 2, -3, 0, 0, 0),
        display: &[du("kW", 1e-3)],
    },
    UnitDef {
        name: "J",
        base: b(1, 2, -2, 0, 0, 0),
        display: &[du("MJ", 1e-6)],
    },
    UnitDef {
        name: "1/s",
        base: b(0, 0, -1, 0, 0, 0),
        display: &[],
    },
];

/// Look a unit up by name.
pub fn find(name: &str) -> Option<&'static UnitDef> {
    UNITS.iter().find(|u| u.name == name)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn display_factors_match_definitions() {
        let ft = find("m")
            .unwrap()
            .display
            .iter()
            .find(|d| d.name == "ft")
            .unwrap();
        assert!((ft.factor * 0.3048 - 1.0).abs() < 1e-15);
        let kt = find("m/s")
            .unwrap()
            .display
            .iter()
            .find(|d| d.name == "kt")
            .unwrap();
        // 100 kt = 51.4444 m/s
        assert!((kt.factor * 51.444_444_444 - 100.0).abs() < 1e-6);
        let deg = find("rad").unwrap().display[0];
        assert!((deg.factor * std::f64::consts::PI - 180.0).abs() < 1e-12);
    }

    #[test]
    fn names_unique() {
        for (i, u) in UNITS.iter().enumerate() {
            assert!(
                UNITS[i + 1..].iter().all(|w| w.name != u.name),
                "{}",
                u.name
            );
        }
    }
}
