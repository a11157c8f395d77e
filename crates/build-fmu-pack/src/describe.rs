//! `modelDescription.xml` from a model's variable table (FMI 2.0, element order
//! as the XSD requires: CoSimulation, UnitDefinitions, TypeDefinitions,
//! LogCategories, DefaultExperiment, ModelVariables, ModelStructure).

use build_fmu::units::{self, UnitDef};
use build_fmu::{
    Causality, CoSimModel, Dependencies, EnumType, Initial, ModelInfo, Start, VarSpec, VarType,
};
use std::fmt::Write;

/// Inputs of the writer, taken from a [`CoSimModel`] by [`model_description`].
#[derive(Debug, Clone)]
pub struct ModelDescription<'a> {
    /// Identity and flags.
    pub info: &'a ModelInfo,
    /// Variable table.
    pub variables: &'a [VarSpec],
    /// Enumeration types.
    pub enums: &'a [EnumType],
    /// Declare the enumeration-typed variables as FMI `Integer`
    /// ([`CoSimModel::ENUMERATIONS_AS_INTEGER`]).
    pub enums_as_integer: bool,
    /// GUID (from [`build_fmu::model_guid`]).
    pub guid: String,
    /// `generationDateAndTime`, an `xs:dateTime` such as `2026-01-01T00:00:00Z`.
    /// Fixed by default so the same inputs give the same archive.
    pub generation_date: &'a str,
}

/// The fixed generation date used for reproducible archives.
pub const REPRODUCIBLE_DATE: &str = "2026-01-01T00:00:00Z";

/// Write the model description of `M`.
pub fn model_description<M: CoSimModel>() -> Result<String, String> {
    build_fmu::check_model::<M>().map_err(|e| format!("{}: {e}", M::INFO.model_identifier))?;
    let md = ModelDescription {
        info: &M::INFO,
        variables: M::VARIABLES,
        enums: M::ENUMERATIONS,
        enums_as_integer: M::ENUMERATIONS_AS_INTEGER,
        guid: build_fmu::model_guid::<M>(),
        generation_date: REPRODUCIBLE_DATE,
    };
    Ok(md.to_xml())
}

/// Escape text for an XML attribute.
pub fn esc(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            '\'' => o.push_str("&apos;"),
            c if (c as u32) < 0x20 && c != '\t' && c != '\n' && c != '\r' => o.push(' '),
            c => o.push(c),
        }
    }
    o
}

/// The description of an enumeration declared as Integer: the variable's own, then its
/// items, e.g. `Runway surface condition (0 = dry, 1 = wet, 2 = icy)`.
fn integer_description(own: &str, e: &EnumType) -> String {
    if own.is_empty() {
        format!("{}: {}", e.description, e.items_text())
    } else {
        format!("{own} ({})", e.items_text())
    }
}

/// Shortest text that reads back as the same `f64`.
pub fn real(x: f64) -> String {
    if x == 0.0 || (1e-5..1e16).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

impl ModelDescription<'_> {
    fn used_units(&self) -> Vec<&'static UnitDef> {
        let mut v: Vec<&'static UnitDef> = Vec::new();
        for var in self.variables {
            if let Some(u) = var.unit
                && let Some(d) = units::find(u)
                && !v.iter().any(|x| x.name == d.name)
            {
                v.push(d);
            }
        }
        v.sort_by(|a, b| a.name.cmp(b.name));
        v
    }

    /// Serialise to XML.
    pub fn to_xml(&self) -> String {
        let i = self.info;
        let mut x = String::with_capacity(16 * 1024);
        x.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
        let _ = writeln!(
            x,
            "<fmiModelDescription fmiVersion=\"2.0\" modelName=\"{}\" guid=\"{}\" description=\"{}\" author=\"{}\" version=\"{}\" license=\"{}\" generationTool=\"build-fmu {}\" generationDateAndTime=\"{}\" variableNamingConvention=\"structured\" numberOfEventIndicators=\"0\">",
            esc(i.model_name),
            esc(&self.guid),
            esc(i.description),
            esc(i.author),
            esc(i.version),
            esc(i.license),
            env!("CARGO_PKG_VERSION"),
            self.generation_date
        );
        let _ = writeln!(
            x,
            "  <CoSimulation modelIdentifier=\"{}\" needsExecutionTool=\"false\" canHandleVariableCommunicationStepSize=\"{}\" canInterpolateInputs=\"false\" maxOutputDerivativeOrder=\"0\" canRunAsynchronuously=\"false\" canBeInstantiatedOnlyOncePerProcess=\"false\" canNotUseMemoryManagementFunctions=\"true\" canGetAndSetFMUstate=\"true\" canSerializeFMUstate=\"true\" providesDirectionalDerivative=\"false\"/>",
            esc(i.model_identifier),
            i.variable_step
        );
        let units = self.used_units();
        if !units.is_empty() {
            x.push_str("  <UnitDefinitions>\n");
            for u in units {
                let b = u.base;
                let mut attrs = String::new();
                for (n, e) in [
                    ("kg", b.kg),
                    ("m", b.m),
                    ("s", b.s),
                    ("A", b.a),
                    ("K", b.k),
                    ("mol", b.mol),
                    ("cd", b.cd),
                    ("rad", b.rad),
                ] {
                    if e != 0 {
                        let _ = write!(attrs, " {n}=\"{e}\"");
                    }
                }
                let _ = writeln!(x, "    <Unit name=\"{}\">", esc(u.name));
                let _ = writeln!(x, "      <BaseUnit{attrs}/>");
                for d in u.display {
                    if d.offset == 0.0 {
                        let _ = writeln!(
                            x,
                            "      <DisplayUnit name=\"{}\" factor=\"{}\"/>",
                            esc(d.name),
                            real(d.factor)
                        );
                    } else {
                        let _ = writeln!(
                            x,
                            "      <DisplayUnit name=\"{}\" factor=\"{}\" offset=\"{}\"/>",
                            esc(d.name),
                            real(d.factor),
                            real(d.offset)
                        );
                    }
                }
                x.push_str("    </Unit>\n");
            }
            x.push_str("  </UnitDefinitions>\n");
        }
        if !self.enums.is_empty() && !self.enums_as_integer {
            x.push_str("  <TypeDefinitions>\n");
            for e in self.enums {
                let _ = writeln!(
                    x,
                    "    <SimpleType name=\"{}\" description=\"{}\">",
                    esc(e.name),
                    esc(e.description)
                );
                x.push_str("      <Enumeration>\n");
                for it in e.items {
                    let _ = writeln!(
                        x,
                        "        <Item name=\"{}\" value=\"{}\" description=\"{}\"/>",
                        esc(it.name),
                        it.value,
                        esc(it.description)
                    );
                }
                x.push_str("      </Enumeration>\n    </SimpleType>\n");
            }
            x.push_str("  </TypeDefinitions>\n");
        }
        x.push_str("  <LogCategories>\n");
        for (n, d) in build_fmu::LOG_CATEGORIES {
            let _ = writeln!(x, "    <Category name=\"{n}\" description=\"{}\"/>", esc(d));
        }
        x.push_str("  </LogCategories>\n");
        let de = i.default_experiment;
        let _ = writeln!(
            x,
            "  <DefaultExperiment startTime=\"{}\" stopTime=\"{}\" stepSize=\"{}\"/>",
            real(de.start_time),
            real(de.stop_time),
            real(de.step_size)
        );
        x.push_str("  <ModelVariables>\n");
        for (k, v) in self.variables.iter().enumerate() {
            let _ = writeln!(x, "    <!-- index {} -->", k + 1);
            // An enumeration declared as Integer: its items in the description, its range
            // from the items unless the table gives one.
            let as_integer = v.ty.enum_type(self.enums).filter(|_| self.enums_as_integer);
            let description = match as_integer {
                Some(e) => integer_description(v.description, e),
                None => v.description.to_owned(),
            };
            let mut a = format!(
                "    <ScalarVariable name=\"{}\" valueReference=\"{}\" description=\"{}\" causality=\"{}\" variability=\"{}\"",
                esc(v.name),
                v.vr,
                esc(&description),
                v.causality.as_str(),
                v.variability.as_str()
            );
            if let Some(init) = v.initial {
                // `initial` is not allowed on inputs and independent variables.
                if !matches!(v.causality, Causality::Input | Causality::Independent) {
                    let _ = write!(a, " initial=\"{}\"", init.as_str());
                }
            }
            a.push('>');
            x.push_str(&a);
            x.push('\n');
            let mut t = String::new();
            let (tag, declared) = match v.ty {
                VarType::Real => ("Real", None),
                VarType::Integer => ("Integer", None),
                VarType::Boolean => ("Boolean", None),
                VarType::String => ("String", None),
                VarType::Enumeration(_) if self.enums_as_integer => ("Integer", None),
                VarType::Enumeration(n) => ("Enumeration", Some(n)),
            };
            let _ = write!(t, "      <{tag}");
            if let Some(d) = declared {
                let _ = write!(t, " declaredType=\"{}\"", esc(d));
            }
            if let Some(u) = v.unit {
                let _ = write!(t, " unit=\"{}\"", esc(u));
            }
            if let Some(d) = v.display_unit {
                let _ = write!(t, " displayUnit=\"{}\"", esc(d));
            }
            let int_like = matches!(v.ty, VarType::Integer | VarType::Enumeration(_));
            let item_range = as_integer.and_then(EnumType::value_range);
            if let Some(m) = v.min.or(item_range.map(|r| f64::from(r.0))) {
                if int_like {
                    let _ = write!(t, " min=\"{}\"", m as i64);
                } else if v.ty == VarType::Real {
                    let _ = write!(t, " min=\"{}\"", real(m));
                }
            }
            if let Some(m) = v.max.or(item_range.map(|r| f64::from(r.1))) {
                if int_like {
                    let _ = write!(t, " max=\"{}\"", m as i64);
                } else if v.ty == VarType::Real {
                    let _ = write!(t, " max=\"{}\"", real(m));
                }
            }
            match v.start {
                Start::None => {}
                Start::Real(s) => {
                    let _ = write!(t, " start=\"{}\"", real(s));
                }
                Start::Integer(s) => {
                    let _ = write!(t, " start=\"{s}\"");
                }
                Start::Boolean(s) => {
                    let _ = write!(t, " start=\"{s}\"");
                }
                Start::String(s) => {
                    let _ = write!(t, " start=\"{}\"", esc(s));
                }
            }
            t.push_str("/>\n");
            x.push_str(&t);
            x.push_str("    </ScalarVariable>\n");
        }
        x.push_str("  </ModelVariables>\n");
        x.push_str("  <ModelStructure>\n");
        let index_of = |name: &str| {
            self.variables
                .iter()
                .position(|w| w.name == name)
                .map(|p| p + 1)
        };
        let outputs: Vec<(usize, &VarSpec)> = self
            .variables
            .iter()
            .enumerate()
            .filter(|(_, v)| v.causality == Causality::Output)
            .map(|(k, v)| (k + 1, v))
            .collect();
        if !outputs.is_empty() {
            x.push_str("    <Outputs>\n");
            for (idx, v) in &outputs {
                match v.dependencies {
                    Dependencies::All => {
                        let _ = writeln!(x, "      <Unknown index=\"{idx}\"/>");
                    }
                    Dependencies::None => {
                        let _ = writeln!(x, "      <Unknown index=\"{idx}\" dependencies=\"\"/>");
                    }
                    Dependencies::On(names) => {
                        let mut deps: Vec<usize> =
                            names.iter().filter_map(|n| index_of(n)).collect();
                        deps.sort_unstable();
                        let list: Vec<String> = deps.iter().map(|d| d.to_string()).collect();
                        let kinds: Vec<&str> = deps.iter().map(|_| "dependent").collect();
                        let _ = writeln!(
                            x,
                            "      <Unknown index=\"{idx}\" dependencies=\"{}\" dependenciesKind=\"{}\"/>",
                            list.join(" "),
                            kinds.join(" ")
                        );
                    }
                }
            }
            x.push_str("    </Outputs>\n");
        }
        // InitialUnknowns: outputs with initial approx/calculated and all
        // calculated parameters (no states in co-simulation). Their dependencies
        // are left unstated (they may depend on any parameter or input).
        let initial_unknowns: Vec<usize> = self
            .variables
            .iter()
            .enumerate()
            .filter(|(_, v)| {
                (v.causality == Causality::Output
                    && matches!(
                        v.effective_initial(),
                        Some(Initial::Approx | Initial::Calculated)
                    ))
                    || v.causality == Causality::CalculatedParameter
            })
            .map(|(k, _)| k + 1)
            .collect();
        if !initial_unknowns.is_empty() {
            x.push_str("    <InitialUnknowns>\n");
            for idx in initial_unknowns {
                let _ = writeln!(x, "      <Unknown index=\"{idx}\"/>");
            }
            x.push_str("    </InitialUnknowns>\n");
        }
        x.push_str("  </ModelStructure>\n");
        x.push_str("</fmiModelDescription>\n");
        x
    }
}
