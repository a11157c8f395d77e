//! The declarative variable table: one row per FMI variable, the single source
//! of truth for the C ABI (value references, settability, start values), the
//! generated `modelDescription.xml` and the generated documentation.
//!
//! Value references are dense per type: the Real variables of a model use
//! `0..n_real`, the Integer and Enumeration variables share `0..n_int`, and so on.
//! [`check_table`] enforces this, so the ABI can index plain vectors.
//!
//! ```
//! use build_fmu::VarSpec;
//! const TABLE: &[VarSpec] = &[
//!     VarSpec::real("h", 0).output().no_feedthrough().unit("m").describe("Height of the ball"),
//!     VarSpec::real("g", 1).parameter().start_real(-9.81).unit("m/s2").describe("Gravity"),
//! ];
//! build_fmu::check_table(TABLE).unwrap();
//! ```

/// FMI base type of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VarType {
    /// `fmi2Real`.
    Real,
    /// `fmi2Integer`.
    Integer,
    /// `fmi2Boolean`.
    Boolean,
    /// `fmi2String`.
    String,
    /// An Enumeration (accessed as `fmi2Integer`); the name of its type definition.
    Enumeration(&'static str),
}

impl VarType {
    /// The value-reference namespace this type lives in.
    pub const fn store(self) -> Store {
        match self {
            VarType::Real => Store::Real,
            VarType::Integer | VarType::Enumeration(_) => Store::Integer,
            VarType::Boolean => Store::Boolean,
            VarType::String => Store::String,
        }
    }

    /// The declared type of an Enumeration among `enums` (`None` for the other types, or
    /// when no type of that name is declared).
    pub fn enum_type(self, enums: &[EnumType]) -> Option<&EnumType> {
        match self {
            VarType::Enumeration(t) => enums.iter().find(|e| e.name == t),
            _ => None,
        }
    }
}

/// The four value-reference namespaces of FMI 2.0.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Store {
    /// Real variables.
    Real,
    /// Integer and Enumeration variables.
    Integer,
    /// Boolean variables.
    Boolean,
    /// String variables.
    String,
}

/// FMI 2.0 causality.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    /// Set by the user before initialization (or while running, if tunable).
    Parameter,
    /// Computed from parameters during initialization.
    CalculatedParameter,
    /// Set by the importer from other models.
    Input,
    /// Computed by the model, for other models.
    Output,
    /// Internal, readable for inspection.
    Local,
    /// The independent variable (time).
    Independent,
}

impl Causality {
    /// The XML attribute value.
    pub const fn as_str(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::CalculatedParameter => "calculatedParameter",
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Local => "local",
            Causality::Independent => "independent",
        }
    }
}

/// FMI 2.0 variability.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    /// Never changes.
    Constant,
    /// Fixed after initialization.
    Fixed,
    /// May be changed between steps (by the importer, for parameters).
    Tunable,
    /// Changes only at discrete instants.
    Discrete,
    /// Changes continuously (Real only).
    Continuous,
}

impl Variability {
    /// The XML attribute value.
    pub const fn as_str(self) -> &'static str {
        match self {
            Variability::Constant => "constant",
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Discrete => "discrete",
            Variability::Continuous => "continuous",
        }
    }
}

/// FMI 2.0 `initial` attribute.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Initial {
    /// The start value is used as the initial value.
    Exact,
    /// The start value is a guess the model may change during initialization.
    Approx,
    /// Computed during initialization; no start value.
    Calculated,
}

impl Initial {
    /// The XML attribute value.
    pub const fn as_str(self) -> &'static str {
        match self {
            Initial::Exact => "exact",
            Initial::Approx => "approx",
            Initial::Calculated => "calculated",
        }
    }
}

/// A start value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Start {
    /// No start value (calculated variables, time).
    None,
    /// Real start value.
    Real(f64),
    /// Integer or Enumeration start value.
    Integer(i32),
    /// Boolean start value.
    Boolean(bool),
    /// String start value.
    String(&'static str),
}

/// Direct feed-through of an output (FMI `ModelStructure/Outputs/Unknown/@dependencies`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dependencies {
    /// Not stated: importers assume the output depends on every input.
    All,
    /// No direct feed-through (`dependencies=""`): the output depends only on states.
    None,
    /// Depends directly on the named inputs (and states).
    On(&'static [&'static str]),
}

/// One row of a model's variable table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VarSpec {
    /// Structured FMI name, e.g. `gear.nose.force.z`.
    pub name: &'static str,
    /// Value reference within the type's namespace.
    pub vr: u32,
    /// FMI type.
    pub ty: VarType,
    /// Causality.
    pub causality: Causality,
    /// Variability.
    pub variability: Variability,
    /// `initial`, or `None` to leave the attribute out (FMI default applies).
    pub initial: Option<Initial>,
    /// Start value.
    pub start: Start,
    /// Minimum value (Real, Integer).
    pub min: Option<f64>,
    /// Maximum value (Real, Integer).
    pub max: Option<f64>,
    /// SI unit name, as in [`crate::units::UNITS`].
    pub unit: Option<&'static str>,
    /// Display unit name (a display unit of `unit`).
    pub display_unit: Option<&'static str>,
    /// One-line description (units and frame belong here too).
    pub description: &'static str,
    /// Feed-through of an output.
    pub dependencies: Dependencies,
}

impl VarSpec {
    const fn new(name: &'static str, vr: u32, ty: VarType, variability: Variability) -> Self {
        VarSpec {
            name,
            vr,
            ty,
            causality: Causality::Local,
            variability,
            initial: None,
            start: Start::None,
            min: None,
            max: None,
            unit: None,
            display_unit: None,
            description: "",
            dependencies: Dependencies::All,
        }
    }

    /// A Real variable (local and continuous until changed).
    pub const fn real(name: &'static str, vr: u32) -> Self {
        Self::new(name, vr, VarType::Real, Variability::Continuous)
    }
    /// An Integer variable (local and discrete until changed).
    pub const fn integer(name: &'static str, vr: u32) -> Self {
        Self::new(name, vr, VarType::Integer, Variability::Discrete)
    }
    /// A Boolean variable (local and discrete until changed).
    pub const fn boolean(name: &'static str, vr: u32) -> Self {
        Self::new(name, vr, VarType::Boolean, Variability::Discrete)
    }
    /// A String variable (a parameter: strings cannot be continuous).
    pub const fn string(name: &'static str, vr: u32) -> Self {
        Self::new(name, vr, VarType::String, Variability::Fixed)
    }
    /// An Enumeration variable of the named type (see [`crate::EnumType`]).
    pub const fn enumeration(name: &'static str, vr: u32, type_name: &'static str) -> Self {
        Self::new(
            name,
            vr,
            VarType::Enumeration(type_name),
            Variability::Discrete,
        )
    }

    const fn is_real(&self) -> bool {
        matches!(self.ty, VarType::Real)
    }

    /// Output: continuous for Real, discrete otherwise; initial calculated unless a start is given.
    pub const fn output(mut self) -> Self {
        self.causality = Causality::Output;
        self.variability = if self.is_real() {
            Variability::Continuous
        } else {
            Variability::Discrete
        };
        self
    }
    /// Input: continuous for Real, discrete otherwise (needs a start value).
    pub const fn input(mut self) -> Self {
        self.causality = Causality::Input;
        self.variability = if self.is_real() {
            Variability::Continuous
        } else {
            Variability::Discrete
        };
        self
    }
    /// Fixed parameter (set before initialization), initial exact.
    pub const fn parameter(mut self) -> Self {
        self.causality = Causality::Parameter;
        self.variability = Variability::Fixed;
        self.initial = Some(Initial::Exact);
        self
    }
    /// Tunable parameter (may also be set between steps), initial exact.
    pub const fn tunable(mut self) -> Self {
        self.causality = Causality::Parameter;
        self.variability = Variability::Tunable;
        self.initial = Some(Initial::Exact);
        self
    }
    /// Parameter computed during initialization (fixed, initial calculated).
    pub const fn calculated_parameter(mut self) -> Self {
        self.causality = Causality::CalculatedParameter;
        self.variability = Variability::Fixed;
        self.initial = Some(Initial::Calculated);
        self
    }
    /// Local variable (discrete or continuous as created), initial calculated.
    pub const fn local(mut self) -> Self {
        self.causality = Causality::Local;
        self.initial = Some(Initial::Calculated);
        self
    }
    /// The independent variable `time` (Real only).
    pub const fn independent(mut self) -> Self {
        self.causality = Causality::Independent;
        self.variability = Variability::Continuous;
        self.initial = None;
        self
    }
    /// Set variability explicitly (e.g. a discrete Real output).
    pub const fn variability(mut self, v: Variability) -> Self {
        self.variability = v;
        self
    }
    /// Set `initial` explicitly.
    pub const fn initial(mut self, i: Initial) -> Self {
        self.initial = Some(i);
        self
    }
    /// Real start value. On an output this makes the start value exact.
    pub const fn start_real(mut self, v: f64) -> Self {
        self.start = Start::Real(v);
        self.fix_output_initial()
    }
    /// Integer or Enumeration start value.
    pub const fn start_int(mut self, v: i32) -> Self {
        self.start = Start::Integer(v);
        self.fix_output_initial()
    }
    /// Boolean start value.
    pub const fn start_bool(mut self, v: bool) -> Self {
        self.start = Start::Boolean(v);
        self.fix_output_initial()
    }
    /// String start value.
    pub const fn start_str(mut self, v: &'static str) -> Self {
        self.start = Start::String(v);
        self.fix_output_initial()
    }
    const fn fix_output_initial(mut self) -> Self {
        if matches!(self.causality, Causality::Output | Causality::Local)
            && let Some(Initial::Calculated) | None = self.initial
        {
            self.initial = Some(Initial::Exact);
        }
        self
    }
    /// Allowed range; the ABI refuses values outside it.
    pub const fn range(mut self, min: f64, max: f64) -> Self {
        self.min = Some(min);
        self.max = Some(max);
        self
    }
    /// SI unit (must be in [`crate::units::UNITS`]).
    pub const fn unit(mut self, u: &'static str) -> Self {
        self.unit = Some(u);
        self
    }
    /// Display unit (must be a display unit of the unit).
    pub const fn display(mut self, d: &'static str) -> Self {
        self.display_unit = Some(d);
        self
    }
    /// Description.
    pub const fn describe(mut self, d: &'static str) -> Self {
        self.description = d;
        self
    }
    /// Output without direct feed-through (`dependencies=""`).
    pub const fn no_feedthrough(mut self) -> Self {
        self.dependencies = Dependencies::None;
        self
    }
    /// Output with direct feed-through from the named inputs.
    pub const fn depends_on(mut self, names: &'static [&'static str]) -> Self {
        self.dependencies = Dependencies::On(names);
        self
    }

    /// Effective `initial` (the FMI 2.0 default when not stated).
    pub fn effective_initial(&self) -> Option<Initial> {
        if let Some(i) = self.initial {
            return Some(i);
        }
        match (self.causality, self.variability) {
            (Causality::Independent, _) => None,
            (Causality::Input, _) => None,
            (Causality::Parameter, _) => Some(Initial::Exact),
            (Causality::CalculatedParameter, _) => Some(Initial::Calculated),
            (_, Variability::Constant) => Some(Initial::Exact),
            (Causality::Output, _) | (Causality::Local, _) => Some(Initial::Calculated),
        }
    }

    /// May the importer set this variable now? Before and during initialization
    /// (`initialized == false`) FMI 2.0 allows every non-constant variable with
    /// initial exact or approx, and inputs; afterwards only inputs and tunable
    /// parameters.
    pub fn set_allowed(&self, initialized: bool) -> bool {
        if self.causality == Causality::Independent || self.variability == Variability::Constant {
            return false;
        }
        if initialized {
            self.causality == Causality::Input
                || (self.causality == Causality::Parameter
                    && self.variability == Variability::Tunable)
        } else {
            self.causality == Causality::Input
                || matches!(
                    self.effective_initial(),
                    Some(Initial::Exact | Initial::Approx)
                )
        }
    }
}

/// One item of an Enumeration type.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct EnumItem {
    /// Item name (an FMI identifier).
    pub name: &'static str,
    /// Integer value.
    pub value: i32,
    /// Description.
    pub description: &'static str,
}

/// An Enumeration type definition (`TypeDefinitions/SimpleType/Enumeration`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct EnumType {
    /// Type name, referenced by [`VarType::Enumeration`].
    pub name: &'static str,
    /// Description.
    pub description: &'static str,
    /// Items, in value order.
    pub items: &'static [EnumItem],
}

impl EnumType {
    /// The items as text, e.g. `1 = Mission, 2 = RejectedTakeoff` (for descriptions and
    /// messages where the type is shown as an Integer).
    pub fn items_text(&self) -> String {
        let items: Vec<String> = self
            .items
            .iter()
            .map(|i| format!("{} = {}", i.value, i.name))
            .collect();
        items.join(", ")
    }

    /// Smallest and largest item value (`None` without items).
    pub fn value_range(&self) -> Option<(i32, i32)> {
        let values = self.items.iter().map(|i| i.value);
        Some((values.clone().min()?, values.max()?))
    }

    /// Whether `x` is the value of one of the items.
    pub fn has_value(&self, x: i32) -> bool {
        self.items.iter().any(|i| i.value == x)
    }
}

/// Why a variable table is not acceptable.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TableError(pub String);

impl std::fmt::Display for TableError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}
impl std::error::Error for TableError {}

/// Count of variables per value-reference namespace.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct StoreSizes {
    /// Number of Real variables.
    pub real: usize,
    /// Number of Integer and Enumeration variables.
    pub integer: usize,
    /// Number of Boolean variables.
    pub boolean: usize,
    /// Number of String variables.
    pub string: usize,
}

/// Check a table against the FMI 2.0 rules and our own (dense value references,
/// unique names, legal causality/variability/initial combinations, start values
/// where required and absent where forbidden, known units, dependencies naming
/// inputs). Returns the store sizes.
pub fn check_table(table: &[VarSpec]) -> Result<StoreSizes, TableError> {
    use std::collections::HashSet;
    let err = |v: &VarSpec, m: &str| Err(TableError(format!("variable `{}`: {m}", v.name)));
    let mut names = HashSet::new();
    let mut seen: [HashSet<u32>; 4] = Default::default();
    let mut sizes = StoreSizes::default();
    for v in table {
        if v.name.is_empty() || !names.insert(v.name) {
            return err(v, "name empty or duplicated");
        }
        let store = v.ty.store();
        let (idx, n) = match store {
            Store::Real => (0, &mut sizes.real),
            Store::Integer => (1, &mut sizes.integer),
            Store::Boolean => (2, &mut sizes.boolean),
            Store::String => (3, &mut sizes.string),
        };
        if !seen[idx].insert(v.vr) {
            return err(v, "value reference used twice in its type");
        }
        *n += 1;
        let real = v.ty == VarType::Real;
        if !real && v.variability == Variability::Continuous {
            return err(v, "only Real variables may be continuous");
        }
        if v.ty == VarType::String
            && matches!(v.variability, Variability::Discrete)
            && v.causality == Causality::Input
        {
            // legal in FMI 2.0, supported by the store
        }
        let init = v.effective_initial();
        let legal = match (v.causality, v.variability, init) {
            (Causality::Independent, Variability::Continuous, None) => real,
            (Causality::Input, Variability::Discrete | Variability::Continuous, None) => true,
            (
                Causality::Parameter,
                Variability::Fixed | Variability::Tunable,
                Some(Initial::Exact),
            ) => true,
            (
                Causality::CalculatedParameter,
                Variability::Fixed | Variability::Tunable,
                Some(Initial::Calculated | Initial::Approx),
            ) => true,
            (Causality::Output, Variability::Constant, Some(Initial::Exact)) => true,
            (Causality::Output, Variability::Discrete | Variability::Continuous, Some(_)) => true,
            (Causality::Local, Variability::Constant, Some(Initial::Exact)) => true,
            (
                Causality::Local,
                Variability::Fixed | Variability::Tunable,
                Some(Initial::Calculated | Initial::Approx),
            ) => true,
            (Causality::Local, Variability::Discrete | Variability::Continuous, Some(_)) => true,
            _ => false,
        };
        if !legal {
            return err(
                v,
                "illegal combination of causality, variability and initial",
            );
        }
        let needs_start = matches!(init, Some(Initial::Exact | Initial::Approx))
            || v.causality == Causality::Input;
        let has_start = v.start != Start::None;
        if needs_start && !has_start {
            return err(v, "a start value is required");
        }
        if !needs_start && has_start {
            return err(
                v,
                "a start value is not allowed (initial calculated or independent)",
            );
        }
        let start_ok = match (v.ty, v.start) {
            (_, Start::None) => true,
            (VarType::Real, Start::Real(x)) => x.is_finite(),
            (VarType::Integer | VarType::Enumeration(_), Start::Integer(_)) => true,
            (VarType::Boolean, Start::Boolean(_)) => true,
            (VarType::String, Start::String(_)) => true,
            _ => false,
        };
        if !start_ok {
            return err(v, "start value has the wrong type or is not finite");
        }
        if let (Some(lo), Some(hi)) = (v.min, v.max)
            && (lo.is_nan() || hi.is_nan() || lo > hi)
        {
            return err(v, "min > max");
        }
        if let Start::Real(x) = v.start
            && (v.min.is_some_and(|lo| x < lo) || v.max.is_some_and(|hi| x > hi))
        {
            return err(v, "start value outside [min, max]");
        }
        if let Some(u) = v.unit {
            let Some(def) = crate::units::find(u) else {
                return err(v, &format!("unit `{u}` is not in build_fmu::units::UNITS"));
            };
            if let Some(d) = v.display_unit
                && !def.display.iter().any(|du| du.name == d)
            {
                return err(
                    v,
                    &format!("display unit `{d}` is not a display unit of `{u}`"),
                );
            }
        } else if v.display_unit.is_some() {
            return err(v, "display unit without unit");
        }
        if !real && v.unit.is_some() {
            return err(v, "units are only allowed on Real variables here");
        }
        if v.causality != Causality::Output && v.dependencies != Dependencies::All {
            return err(v, "dependencies are only meaningful on outputs");
        }
    }
    // Second pass: dependencies must name inputs; VRs must be dense.
    for v in table {
        if let Dependencies::On(deps) = v.dependencies {
            for d in deps {
                match table.iter().find(|w| w.name == *d) {
                    Some(w) if w.causality == Causality::Input => {}
                    _ => {
                        return err(
                            v,
                            &format!("dependency `{d}` is not an input of this model"),
                        );
                    }
                }
            }
        }
    }
    for (i, n) in [sizes.real, sizes.integer, sizes.boolean, sizes.string]
        .into_iter()
        .enumerate()
    {
        for vr in 0..n as u32 {
            if !seen[i].contains(&vr) {
                return Err(TableError(format!(
                    "value references of {} variables must be 0..{n} without gaps; {vr} is missing",
                    ["Real", "Integer", "Boolean", "String"][i]
                )));
            }
        }
    }
    Ok(sizes)
}

/// Check enumeration references: every Enumeration variable names a declared type
/// and its start value is one of the items.
pub fn check_enums(table: &[VarSpec], enums: &[EnumType]) -> Result<(), TableError> {
    for v in table {
        if let VarType::Enumeration(t) = v.ty {
            let Some(e) = v.ty.enum_type(enums) else {
                return Err(TableError(format!(
                    "variable `{}`: enumeration type `{t}` not declared",
                    v.name
                )));
            };
            if let Start::Integer(s) = v.start
                && !e.has_value(s)
            {
                return Err(TableError(format!(
                    "variable `{}`: start {s} is not an item of `{t}`",
                    v.name
                )));
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn enum_type_items_text_range_and_membership() {
        const GAPPED: EnumType = EnumType {
            name: "Gapped",
            description: "Items with a gap and a negative value",
            items: &[
                EnumItem {
                    name: "off",
                    value: -1,
                    description: "",
                },
                EnumItem {
                    name: "low",
                    value: 2,
                    description: "",
                },
                EnumItem {
                    name: "high",
                    value: 7,
                    description: "",
                },
            ],
        };
        assert_eq!(GAPPED.items_text(), "-1 = off, 2 = low, 7 = high");
        assert_eq!(GAPPED.value_range(), Some((-1, 7)));
        assert!(GAPPED.has_value(2) && !GAPPED.has_value(3) && !GAPPED.has_value(0));
        let empty = EnumType {
            items: &[],
            ..GAPPED
        };
        assert_eq!(empty.value_range(), None);
        assert_eq!(empty.items_text(), "");
    }
}
