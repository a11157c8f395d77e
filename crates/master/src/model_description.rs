//! A small reader for FMI 2.0 `modelDescription.xml` files.
//!
//! It reads what a co-simulation master needs: identity (`guid`, model identifiers), the
//! co-simulation capability flags, unit and simple-type definitions, the default experiment and
//! the scalar variables with their value reference, type, causality, variability, initial, start
//! value and unit. Everything else in the file is ignored. Defaults follow the FMI 2.0 standard
//! (causality `local`, variability `continuous`, boolean flags `false`).
#![forbid(unsafe_code)]

use std::collections::HashMap;
use std::fmt;
use std::str::FromStr;

/// The data type of a scalar variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum VarType {
    /// `fmi2Real` (f64).
    Real,
    /// `fmi2Integer` (i32).
    Integer,
    /// `fmi2Boolean` (C `int`, 0 or 1).
    Boolean,
    /// `fmi2String`.
    String,
    /// An enumeration, accessed through the Integer functions.
    Enumeration,
}

impl VarType {
    /// The type used by the FMI get/set functions (enumerations use Integer).
    pub fn access_type(self) -> VarType {
        match self {
            VarType::Enumeration => VarType::Integer,
            t => t,
        }
    }
}

impl fmt::Display for VarType {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            VarType::Real => "Real",
            VarType::Integer => "Integer",
            VarType::Boolean => "Boolean",
            VarType::String => "String",
            VarType::Enumeration => "Enumeration",
        })
    }
}

/// FMI 2.0 causality of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Causality {
    /// Independent parameter, fixed or tunable.
    Parameter,
    /// Parameter computed from other parameters.
    CalculatedParameter,
    /// Input, set by the environment.
    Input,
    /// Output, read by the environment.
    Output,
    /// Internal variable (the FMI 2 default).
    Local,
    /// The independent variable (time).
    Independent,
}

/// FMI 2.0 variability of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Variability {
    /// Never changes.
    Constant,
    /// Fixed after initialization.
    Fixed,
    /// Changes only at event instants, under the environment's control.
    Tunable,
    /// Changes only at event instants.
    Discrete,
    /// May change at any time (the FMI 2 default; Real only).
    Continuous,
}

/// FMI 2.0 `initial` attribute.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Initial {
    /// The start value is used exactly.
    Exact,
    /// The start value is an iteration guess.
    Approx,
    /// Computed during initialization; no start value.
    Calculated,
}

macro_rules! enum_from_str {
    ($ty:ident, $what:literal, { $($text:literal => $variant:ident),+ $(,)? }) => {
        impl FromStr for $ty {
            type Err = String;
            fn from_str(s: &str) -> Result<Self, String> {
                match s {
                    $($text => Ok($ty::$variant),)+
                    other => Err(format!(concat!("unknown ", $what, " \"{}\""), other)),
                }
            }
        }
        impl fmt::Display for $ty {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str(match self { $($ty::$variant => $text,)+ })
            }
        }
    };
}
enum_from_str!(Causality, "causality", {
    "parameter" => Parameter, "calculatedParameter" => CalculatedParameter, "input" => Input,
    "output" => Output, "local" => Local, "independent" => Independent,
});
enum_from_str!(Variability, "variability", {
    "constant" => Constant, "fixed" => Fixed, "tunable" => Tunable, "discrete" => Discrete,
    "continuous" => Continuous,
});
enum_from_str!(Initial, "initial", {
    "exact" => Exact, "approx" => Approx, "calculated" => Calculated,
});

/// A typed start value from the model description.
#[derive(Debug, Clone, PartialEq)]
pub enum StartValue {
    /// Real start value.
    Real(f64),
    /// Integer or enumeration start value.
    Integer(i32),
    /// Boolean start value.
    Boolean(bool),
    /// String start value.
    String(String),
}

/// SI base-unit exponents plus factor and offset of a `<BaseUnit>`
/// (value in base units = factor · value + offset).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BaseUnit {
    /// Exponent of kilogram.
    pub kg: i32,
    /// Exponent of metre.
    pub m: i32,
    /// Exponent of second.
    pub s: i32,
    /// Exponent of ampere.
    pub a: i32,
    /// Exponent of kelvin.
    pub k: i32,
    /// Exponent of mole.
    pub mol: i32,
    /// Exponent of candela.
    pub cd: i32,
    /// Exponent of radian.
    pub rad: i32,
    /// Scale factor to the base units.
    pub factor: f64,
    /// Offset to the base units.
    pub offset: f64,
}

impl Default for BaseUnit {
    fn default() -> Self {
        BaseUnit {
            kg: 0,
            m: 0,
            s: 0,
            a: 0,
            k: 0,
            mol: 0,
            cd: 0,
            rad: 0,
            factor: 1.0,
            offset: 0.0,
        }
    }
}

impl fmt::Display for BaseUnit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "kg^{} m^{} s^{} A^{} K^{} mol^{} cd^{} rad^{} factor={} offset={}",
            self.kg,
            self.m,
            self.s,
            self.a,
            self.k,
            self.mol,
            self.cd,
            self.rad,
            self.factor,
            self.offset
        )
    }
}

/// A display unit declared under a unit.
#[derive(Debug, Clone, PartialEq)]
pub struct DisplayUnit {
    /// Display unit name, e.g. `deg`.
    pub name: String,
    /// display = factor · value + offset.
    pub factor: f64,
    /// Offset of the conversion.
    pub offset: f64,
}

/// A `<Unit>` from `<UnitDefinitions>`.
#[derive(Debug, Clone, PartialEq)]
pub struct UnitDefinition {
    /// Unit name, e.g. `m/s`.
    pub name: String,
    /// Its base-unit definition, if given.
    pub base_unit: Option<BaseUnit>,
    /// Display units declared for it.
    pub display_units: Vec<DisplayUnit>,
}

/// A `<SimpleType>` from `<TypeDefinitions>` (only what matters for connections).
#[derive(Debug, Clone, PartialEq)]
pub struct SimpleType {
    /// Type name referenced by `declaredType`.
    pub name: String,
    /// Its base type.
    pub var_type: VarType,
    /// Its unit (Real types only).
    pub unit: Option<String>,
}

/// The `<DefaultExperiment>` element.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DefaultExperiment {
    /// Start time, s.
    pub start_time: Option<f64>,
    /// Stop time, s.
    pub stop_time: Option<f64>,
    /// Relative tolerance.
    pub tolerance: Option<f64>,
    /// Suggested step size, s.
    pub step_size: Option<f64>,
}

/// The `<CoSimulation>` element: model identifier and capability flags.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CoSimulation {
    /// Name of the shared library without suffix.
    pub model_identifier: String,
    /// `needsExecutionTool`.
    pub needs_execution_tool: bool,
    /// `canHandleVariableCommunicationStepSize`.
    pub can_handle_variable_communication_step_size: bool,
    /// `canInterpolateInputs`.
    pub can_interpolate_inputs: bool,
    /// `maxOutputDerivativeOrder`.
    pub max_output_derivative_order: u32,
    /// `canRunAsynchronuously` (spelled as in the XSD).
    pub can_run_asynchronuously: bool,
    /// `canBeInstantiatedOnlyOncePerProcess`.
    pub can_be_instantiated_only_once_per_process: bool,
    /// `canNotUseMemoryManagementFunctions`.
    pub can_not_use_memory_management_functions: bool,
    /// `canGetAndSetFMUstate`.
    pub can_get_and_set_fmu_state: bool,
    /// `canSerializeFMUstate`.
    pub can_serialize_fmu_state: bool,
    /// `providesDirectionalDerivative`.
    pub provides_directional_derivative: bool,
}

/// One `<ScalarVariable>`.
#[derive(Debug, Clone, PartialEq)]
pub struct ScalarVariable {
    /// Variable name (unique in the FMU).
    pub name: String,
    /// Value reference.
    pub value_reference: u32,
    /// Description text, if any.
    pub description: Option<String>,
    /// Causality (default `local`).
    pub causality: Causality,
    /// Variability (default `continuous`).
    pub variability: Variability,
    /// The `initial` attribute, if given.
    pub initial: Option<Initial>,
    /// Data type.
    pub var_type: VarType,
    /// Start value, if given.
    pub start: Option<StartValue>,
    /// `unit` attribute of the type element (Real only), if given.
    pub unit: Option<String>,
    /// `declaredType`, if given.
    pub declared_type: Option<String>,
    /// `displayUnit`, if given.
    pub display_unit: Option<String>,
}

/// The parsed model description.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelDescription {
    /// `fmiVersion` (must be `2.0`).
    pub fmi_version: String,
    /// `modelName`.
    pub model_name: String,
    /// `guid`, passed to `fmi2Instantiate`.
    pub guid: String,
    /// `description`, if any.
    pub description: Option<String>,
    /// `generationTool`, if any.
    pub generation_tool: Option<String>,
    /// `variableNamingConvention` (default `flat`).
    pub variable_naming_convention: String,
    /// Co-simulation interface, if the FMU provides one.
    pub co_simulation: Option<CoSimulation>,
    /// Model-exchange model identifier, if the FMU provides ME.
    pub model_exchange_identifier: Option<String>,
    /// `<UnitDefinitions>`.
    pub unit_definitions: Vec<UnitDefinition>,
    /// `<TypeDefinitions>`.
    pub type_definitions: Vec<SimpleType>,
    /// Names of `<LogCategories>`.
    pub log_categories: Vec<String>,
    /// `<DefaultExperiment>`, if present.
    pub default_experiment: Option<DefaultExperiment>,
    /// `<ModelVariables>` in file order.
    pub variables: Vec<ScalarVariable>,
    /// 0-based indices into `variables` listed under `<ModelStructure><Outputs>`.
    pub outputs: Vec<usize>,
    by_name: HashMap<String, usize>,
}

/// A model-description parse error.
#[derive(Debug, Clone, PartialEq)]
pub struct ParseError {
    /// 1-based line in the XML text (0 when unknown).
    pub line: u32,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for ParseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.line > 0 {
            write!(f, "line {}: {}", self.line, self.message)
        } else {
            f.write_str(&self.message)
        }
    }
}

impl std::error::Error for ParseError {}

fn err_at(
    doc: &roxmltree::Document<'_>,
    node: roxmltree::Node<'_, '_>,
    message: String,
) -> ParseError {
    ParseError {
        line: doc.text_pos_at(node.range().start).row,
        message,
    }
}

fn parse_attr<T: FromStr>(
    doc: &roxmltree::Document<'_>,
    node: roxmltree::Node<'_, '_>,
    name: &str,
) -> Result<Option<T>, ParseError>
where
    T::Err: fmt::Display,
{
    match node.attribute(name) {
        None => Ok(None),
        Some(text) => text.trim().parse::<T>().map(Some).map_err(|e| {
            err_at(
                doc,
                node,
                format!(
                    "<{}> attribute {name}=\"{text}\": {e}",
                    node.tag_name().name()
                ),
            )
        }),
    }
}

fn parse_bool_attr(
    doc: &roxmltree::Document<'_>,
    node: roxmltree::Node<'_, '_>,
    name: &str,
) -> Result<bool, ParseError> {
    match node.attribute(name) {
        None => Ok(false),
        Some("true") | Some("1") => Ok(true),
        Some("false") | Some("0") => Ok(false),
        Some(other) => Err(err_at(
            doc,
            node,
            format!("attribute {name}=\"{other}\" is not a boolean"),
        )),
    }
}

fn children<'a, 'input>(
    node: roxmltree::Node<'a, 'input>,
    name: &'static str,
) -> impl Iterator<Item = roxmltree::Node<'a, 'input>> {
    node.children()
        .filter(move |c| c.is_element() && c.tag_name().name() == name)
}

fn child<'a, 'input>(
    node: roxmltree::Node<'a, 'input>,
    name: &'static str,
) -> Option<roxmltree::Node<'a, 'input>> {
    children(node, name).next()
}

impl ModelDescription {
    /// Parses the text of a `modelDescription.xml`.
    pub fn parse(xml: &str) -> Result<ModelDescription, ParseError> {
        let doc = roxmltree::Document::parse(xml).map_err(|e| ParseError {
            line: e.pos().row,
            message: format!("XML syntax: {e}"),
        })?;
        let root = doc.root_element();
        if root.tag_name().name() != "fmiModelDescription" {
            return Err(err_at(
                &doc,
                root,
                format!(
                    "root element is <{}>, expected <fmiModelDescription>",
                    root.tag_name().name()
                ),
            ));
        }
        let required = |name: &str| -> Result<String, ParseError> {
            root.attribute(name).map(str::to_owned).ok_or_else(|| {
                err_at(
                    &doc,
                    root,
                    format!("<fmiModelDescription> lacks the {name} attribute"),
                )
            })
        };
        let fmi_version = required("fmiVersion")?;
        if fmi_version != "2.0" {
            return Err(err_at(
                &doc,
                root,
                format!("fmiVersion is \"{fmi_version}\"; only FMI 2.0 is supported"),
            ));
        }
        let model_name = required("modelName")?;
        let guid = required("guid")?;

        let co_simulation = match child(root, "CoSimulation") {
            None => None,
            Some(cs) => Some(CoSimulation {
                model_identifier: cs
                    .attribute("modelIdentifier")
                    .ok_or_else(|| err_at(&doc, cs, "<CoSimulation> lacks modelIdentifier".into()))?
                    .to_owned(),
                needs_execution_tool: parse_bool_attr(&doc, cs, "needsExecutionTool")?,
                can_handle_variable_communication_step_size: parse_bool_attr(
                    &doc,
                    cs,
                    "canHandleVariableCommunicationStepSize",
                )?,
                can_interpolate_inputs: parse_bool_attr(&doc, cs, "canInterpolateInputs")?,
                max_output_derivative_order: parse_attr(&doc, cs, "maxOutputDerivativeOrder")?
                    .unwrap_or(0),
                can_run_asynchronuously: parse_bool_attr(&doc, cs, "canRunAsynchronuously")?,
                can_be_instantiated_only_once_per_process: parse_bool_attr(
                    &doc,
                    cs,
                    "canBeInstantiatedOnlyOncePerProcess",
                )?,
                can_not_use_memory_management_functions: parse_bool_attr(
                    &doc,
                    cs,
                    "canNotUseMemoryManagementFunctions",
                )?,
                can_get_and_set_fmu_state: parse_bool_attr(&doc, cs, "canGetAndSetFMUstate")?,
                can_serialize_fmu_state: parse_bool_attr(&doc, cs, "canSerializeFMUstate")?,
                provides_directional_derivative: parse_bool_attr(
                    &doc,
                    cs,
                    "providesDirectionalDerivative",
                )?,
            }),
        };
        let model_exchange_identifier = child(root, "ModelExchange")
            .and_then(|me| me.attribute("modelIdentifier"))
            .map(str::to_owned);

        let mut unit_definitions = Vec::new();
        if let Some(units) = child(root, "UnitDefinitions") {
            for unit in children(units, "Unit") {
                let name = unit
                    .attribute("name")
                    .ok_or_else(|| err_at(&doc, unit, "<Unit> lacks name".into()))?
                    .to_owned();
                let base_unit = match child(unit, "BaseUnit") {
                    None => None,
                    Some(b) => Some(BaseUnit {
                        kg: parse_attr(&doc, b, "kg")?.unwrap_or(0),
                        m: parse_attr(&doc, b, "m")?.unwrap_or(0),
                        s: parse_attr(&doc, b, "s")?.unwrap_or(0),
                        a: parse_attr(&doc, b, "A")?.unwrap_or(0),
                        k: parse_attr(&doc, b, "K")?.unwrap_or(0),
                        mol: parse_attr(&doc, b, "mol")?.unwrap_or(0),
                        cd: parse_attr(&doc, b, "cd")?.unwrap_or(0),
                        rad: parse_attr(&doc, b, "rad")?.unwrap_or(0),
                        factor: parse_attr(&doc, b, "factor")?.unwrap_or(1.0),
                        offset: parse_attr(&doc, b, "offset")?.unwrap_or(0.0),
                    }),
                };
                let mut display_units = Vec::new();
                for d in children(unit, "DisplayUnit") {
                    display_units.push(DisplayUnit {
                        name: d.attribute("name").unwrap_or_default().to_owned(),
                        factor: parse_attr(&doc, d, "factor")?.unwrap_or(1.0),
                        offset: parse_attr(&doc, d, "offset")?.unwrap_or(0.0),
                    });
                }
                unit_definitions.push(UnitDefinition {
                    name,
                    base_unit,
                    display_units,
                });
            }
        }

        let mut type_definitions = Vec::new();
        if let Some(types) = child(root, "TypeDefinitions") {
            for st in children(types, "SimpleType") {
                let name = st.attribute("name").unwrap_or_default().to_owned();
                let Some(elem) = st.children().find(|c| c.is_element()) else {
                    return Err(err_at(
                        &doc,
                        st,
                        format!("<SimpleType name=\"{name}\"> has no type element"),
                    ));
                };
                let var_type = type_from_tag(elem.tag_name().name()).ok_or_else(|| {
                    err_at(
                        &doc,
                        elem,
                        format!("unknown type element <{}>", elem.tag_name().name()),
                    )
                })?;
                type_definitions.push(SimpleType {
                    name,
                    var_type,
                    unit: elem.attribute("unit").map(str::to_owned),
                });
            }
        }

        let log_categories = child(root, "LogCategories")
            .map(|lc| {
                children(lc, "Category")
                    .filter_map(|c| c.attribute("name").map(str::to_owned))
                    .collect()
            })
            .unwrap_or_default();

        let default_experiment = match child(root, "DefaultExperiment") {
            None => None,
            Some(de) => Some(DefaultExperiment {
                start_time: parse_attr(&doc, de, "startTime")?,
                stop_time: parse_attr(&doc, de, "stopTime")?,
                tolerance: parse_attr(&doc, de, "tolerance")?,
                step_size: parse_attr(&doc, de, "stepSize")?,
            }),
        };

        let mut variables = Vec::new();
        let mut by_name = HashMap::new();
        if let Some(mv) = child(root, "ModelVariables") {
            for sv in children(mv, "ScalarVariable") {
                let var = parse_variable(&doc, sv)?;
                if by_name.insert(var.name.clone(), variables.len()).is_some() {
                    return Err(err_at(
                        &doc,
                        sv,
                        format!("duplicate variable name \"{}\"", var.name),
                    ));
                }
                variables.push(var);
            }
        }

        let mut outputs = Vec::new();
        if let Some(outs) = child(root, "ModelStructure").and_then(|ms| child(ms, "Outputs")) {
            for u in children(outs, "Unknown") {
                let index: usize = parse_attr(&doc, u, "index")?
                    .ok_or_else(|| err_at(&doc, u, "<Unknown> lacks index".into()))?;
                if index == 0 || index > variables.len() {
                    return Err(err_at(
                        &doc,
                        u,
                        format!(
                            "output index {index} is out of range 1..={}",
                            variables.len()
                        ),
                    ));
                }
                outputs.push(index - 1);
            }
        }

        Ok(ModelDescription {
            fmi_version,
            model_name,
            guid,
            description: root.attribute("description").map(str::to_owned),
            generation_tool: root.attribute("generationTool").map(str::to_owned),
            variable_naming_convention: root
                .attribute("variableNamingConvention")
                .unwrap_or("flat")
                .to_owned(),
            co_simulation,
            model_exchange_identifier,
            unit_definitions,
            type_definitions,
            log_categories,
            default_experiment,
            variables,
            outputs,
            by_name,
        })
    }

    /// Looks a variable up by name.
    pub fn variable(&self, name: &str) -> Option<&ScalarVariable> {
        self.by_name.get(name).map(|&i| &self.variables[i])
    }

    /// Looks a unit definition up by name.
    pub fn unit_definition(&self, name: &str) -> Option<&UnitDefinition> {
        self.unit_definitions.iter().find(|u| u.name == name)
    }

    /// The effective unit of a variable: its own `unit`, else that of its `declaredType`.
    pub fn effective_unit<'a>(&'a self, var: &'a ScalarVariable) -> Option<&'a str> {
        if let Some(u) = var.unit.as_deref() {
            return Some(u);
        }
        let declared = var.declared_type.as_deref()?;
        self.type_definitions
            .iter()
            .find(|t| t.name == declared)
            .and_then(|t| t.unit.as_deref())
    }

    /// Up to `max` variable names closest to `name` (edit distance, then common prefix), for
    /// "did you mean" messages.
    pub fn similar_names(&self, name: &str, max: usize) -> Vec<&str> {
        closest(name, self.variables.iter().map(|v| v.name.as_str()), max)
    }
}

fn type_from_tag(tag: &str) -> Option<VarType> {
    Some(match tag {
        "Real" => VarType::Real,
        "Integer" => VarType::Integer,
        "Boolean" => VarType::Boolean,
        "String" => VarType::String,
        "Enumeration" => VarType::Enumeration,
        _ => return None,
    })
}

fn parse_variable(
    doc: &roxmltree::Document<'_>,
    sv: roxmltree::Node<'_, '_>,
) -> Result<ScalarVariable, ParseError> {
    let name = sv
        .attribute("name")
        .ok_or_else(|| err_at(doc, sv, "<ScalarVariable> lacks name".into()))?
        .to_owned();
    let value_reference = parse_attr::<u32>(doc, sv, "valueReference")?
        .ok_or_else(|| err_at(doc, sv, format!("variable \"{name}\" lacks valueReference")))?;
    let causality = parse_attr(doc, sv, "causality")?.unwrap_or(Causality::Local);
    let variability = parse_attr(doc, sv, "variability")?.unwrap_or(Variability::Continuous);
    let initial = parse_attr(doc, sv, "initial")?;
    let Some(elem) = sv
        .children()
        .find(|c| c.is_element() && type_from_tag(c.tag_name().name()).is_some())
    else {
        return Err(err_at(
            doc,
            sv,
            format!("variable \"{name}\" has no Real/Integer/Boolean/String/Enumeration element"),
        ));
    };
    let var_type = type_from_tag(elem.tag_name().name()).unwrap_or(VarType::Real);
    let start = match elem.attribute("start") {
        None => None,
        Some(text) => Some(match var_type {
            VarType::Real => StartValue::Real(text.trim().parse().map_err(|e| {
                err_at(
                    doc,
                    elem,
                    format!("variable \"{name}\": start=\"{text}\": {e}"),
                )
            })?),
            VarType::Integer | VarType::Enumeration => {
                StartValue::Integer(text.trim().parse().map_err(|e| {
                    err_at(
                        doc,
                        elem,
                        format!("variable \"{name}\": start=\"{text}\": {e}"),
                    )
                })?)
            }
            VarType::Boolean => StartValue::Boolean(match text.trim() {
                "true" | "1" => true,
                "false" | "0" => false,
                other => {
                    return Err(err_at(
                        doc,
                        elem,
                        format!("variable \"{name}\": start=\"{other}\" is not a boolean"),
                    ));
                }
            }),
            VarType::String => StartValue::String(text.to_owned()),
        }),
    };
    Ok(ScalarVariable {
        name,
        value_reference,
        description: sv.attribute("description").map(str::to_owned),
        causality,
        variability,
        initial,
        var_type,
        start,
        unit: elem.attribute("unit").map(str::to_owned),
        declared_type: elem.attribute("declaredType").map(str::to_owned),
        display_unit: elem.attribute("displayUnit").map(str::to_owned),
    })
}

/// Levenshtein distance between two strings (by `char`).
pub(crate) fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    let mut cur = vec![0; b.len() + 1];
    for (i, ca) in a.chars().enumerate() {
        cur[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let sub = prev[j] + usize::from(ca != cb);
            cur[j + 1] = sub.min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        std::mem::swap(&mut prev, &mut cur);
    }
    prev[b.len()]
}

/// The `max` candidates closest to `name`; candidates further than half the name's length
/// (and not sharing a prefix or containment) are left out.
pub(crate) fn closest<'a>(
    name: &str,
    candidates: impl Iterator<Item = &'a str>,
    max: usize,
) -> Vec<&'a str> {
    let lower = name.to_lowercase();
    let mut scored: Vec<(usize, &str)> = candidates
        .filter_map(|c| {
            let cl = c.to_lowercase();
            let d = edit_distance(&lower, &cl);
            let related = cl.contains(&lower) || lower.contains(&cl);
            if d <= (name.chars().count() / 2).max(2) || related {
                Some((if related { d.min(1) } else { d }, c))
            } else {
                None
            }
        })
        .collect();
    scored.sort();
    scored.into_iter().take(max).map(|(_, c)| c).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    pub(crate) const XML: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Mass" guid="{1234-abcd}"
    generationTool="test" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="OscillatorMass" canHandleVariableCommunicationStepSize="true"
      canGetAndSetFMUstate="true" canSerializeFMUstate="true" canNotUseMemoryManagementFunctions="true"/>
  <UnitDefinitions>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/><DisplayUnit name="km/h" factor="3.6"/></Unit>
    <Unit name="N"><BaseUnit kg="1" m="1" s="-2"/></Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Force"><Real unit="N"/></SimpleType>
  </TypeDefinitions>
  <LogCategories><Category name="logEvents"/><Category name="logStatusError"/></LogCategories>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="1e-3"/>
  <ModelVariables>
    <ScalarVariable name="time" valueReference="0" causality="independent"><Real/></ScalarVariable>
    <ScalarVariable name="x" valueReference="1" causality="output" description="position">
      <Real unit="m"/></ScalarVariable>
    <ScalarVariable name="v" valueReference="2" causality="output"><Real unit="m/s" displayUnit="km/h"/></ScalarVariable>
    <ScalarVariable name="F" valueReference="3" causality="input"><Real declaredType="Force" start="0"/></ScalarVariable>
    <ScalarVariable name="m" valueReference="4" causality="parameter" variability="fixed"><Real start="1.5" unit="kg"/></ScalarVariable>
    <ScalarVariable name="n" valueReference="0" causality="parameter" variability="fixed"><Integer start="-3"/></ScalarVariable>
    <ScalarVariable name="on" valueReference="0" causality="output" variability="discrete"><Boolean/></ScalarVariable>
    <ScalarVariable name="label" valueReference="0" causality="parameter" variability="fixed"><String start="hi"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs><Unknown index="2" dependencies=""/><Unknown index="3" dependencies=""/><Unknown index="7"/></Outputs>
    <InitialUnknowns><Unknown index="2"/><Unknown index="3"/><Unknown index="7"/></InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>"#;

    #[test]
    fn reads_identity_flags_and_experiment() {
        let md = ModelDescription::parse(XML).unwrap();
        assert_eq!(md.model_name, "Mass");
        assert_eq!(md.guid, "{1234-abcd}");
        let cs = md.co_simulation.as_ref().unwrap();
        assert_eq!(cs.model_identifier, "OscillatorMass");
        assert!(cs.can_handle_variable_communication_step_size);
        assert!(cs.can_get_and_set_fmu_state && cs.can_serialize_fmu_state);
        assert!(!cs.can_interpolate_inputs);
        assert_eq!(md.log_categories, ["logEvents", "logStatusError"]);
        let de = md.default_experiment.unwrap();
        assert_eq!(de.stop_time, Some(10.0));
        assert_eq!(de.step_size, Some(1e-3));
        assert_eq!(de.tolerance, None);
        assert_eq!(md.outputs, vec![1, 2, 6]);
    }

    #[test]
    fn reads_variables_with_defaults_and_units() {
        let md = ModelDescription::parse(XML).unwrap();
        let time = md.variable("time").unwrap();
        assert_eq!(time.causality, Causality::Independent);
        assert_eq!(time.variability, Variability::Continuous);
        let x = md.variable("x").unwrap();
        assert_eq!(
            (x.value_reference, x.var_type, x.causality),
            (1, VarType::Real, Causality::Output)
        );
        assert_eq!(x.description.as_deref(), Some("position"));
        assert_eq!(md.effective_unit(x), Some("m"));
        let f = md.variable("F").unwrap();
        assert_eq!(md.effective_unit(f), Some("N"));
        assert_eq!(f.start, Some(StartValue::Real(0.0)));
        assert_eq!(md.variable("m").unwrap().start, Some(StartValue::Real(1.5)));
        assert_eq!(
            md.variable("n").unwrap().start,
            Some(StartValue::Integer(-3))
        );
        assert_eq!(
            md.variable("on").unwrap().variability,
            Variability::Discrete
        );
        assert_eq!(
            md.variable("label").unwrap().start,
            Some(StartValue::String("hi".into()))
        );
        let ms = md.unit_definition("m/s").unwrap();
        assert_eq!(
            ms.base_unit.unwrap(),
            BaseUnit {
                m: 1,
                s: -1,
                ..BaseUnit::default()
            }
        );
        assert_eq!(ms.display_units[0].factor, 3.6);
        assert_eq!(md.unit_definition("N").unwrap().base_unit.unwrap().kg, 1);
    }

    #[test]
    fn suggests_close_names() {
        let md = ModelDescription::parse(XML).unwrap();
        assert_eq!(md.similar_names("lable", 3)[0], "label");
        assert!(md.similar_names("tim", 3).contains(&"time"));
    }

    #[test]
    fn rejects_bad_documents_with_line_numbers() {
        let e = ModelDescription::parse(
            "<fmiModelDescription fmiVersion=\"3.0\" modelName=\"a\" guid=\"g\"/>",
        )
        .unwrap_err();
        assert!(e.message.contains("only FMI 2.0"), "{e}");
        let bad = XML.replace(r#"valueReference="2""#, r#"valueReference="two""#);
        let e = ModelDescription::parse(&bad).unwrap_err();
        assert!(e.message.contains("valueReference"), "{e}");
        assert_eq!(e.line, 20, "{e}");
        let dup = XML.replace(r#"name="v""#, r#"name="x""#);
        assert!(
            ModelDescription::parse(&dup)
                .unwrap_err()
                .message
                .contains("duplicate")
        );
        assert!(
            ModelDescription::parse("<a>")
                .unwrap_err()
                .message
                .contains("XML syntax")
        );
        let bad_causality = XML.replace(r#"causality="input""#, r#"causality="inptu""#);
        assert!(
            ModelDescription::parse(&bad_causality)
                .unwrap_err()
                .message
                .contains("unknown causality")
        );
    }
}
