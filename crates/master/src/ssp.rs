//! SSP 1.0 export: a `.ssp` archive with `SystemStructure.ssd` at its root and the scenario's
//! FMUs under `resources/`, runnable by `fmpy.ssp.simulation.simulate_ssp` and libcosimpy's
//! `CosimExecution.from_ssp_file`.
//!
//! The SSD has one `root` system; one component per instance with a connector for every
//! connected input and every output, parameter and calculated parameter (Real, Integer,
//! Boolean or String; FMI Enumerations are left out, and the product FMUs declare theirs as
//! Integer; an unconnected input keeps its start value or the one a binding gives it),
//! the scenario's parameters as an inline `ssv:ParameterSet` in the component's
//! `ParameterBindings` (but a String equal to the FMU's start value), the connections, and a
//! `DefaultExperiment` with start and stop time. Step size and coupling are not part of
//! SSP 1.0; importers take them as arguments.
#![forbid(unsafe_code)]

use std::collections::HashMap;
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::Path;

use crate::error::{Error, io_err};
use crate::fmu::read_model_description;
use crate::model_description::{Causality, ModelDescription, StartValue, VarType};
use crate::scenario::{ParamValue, Scenario};

const NS_SSD: &str = "http://ssp-standard.org/SSP1/SystemStructureDescription";
const NS_SSC: &str = "http://ssp-standard.org/SSP1/SystemStructureCommon";
const NS_SSV: &str = "http://ssp-standard.org/SSP1/SystemStructureParameterValues";

/// Escapes text for an XML attribute value.
fn esc(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c => out.push(c),
        }
    }
    out
}

/// One component for [`system_structure_xml`].
#[derive(Debug, Clone, Copy)]
pub struct SspComponent<'a> {
    /// Instance name.
    pub name: &'a str,
    /// Archive-relative FMU path, e.g. `resources/Mass.fmu`.
    pub source: &'a str,
    /// The FMU's model description.
    pub model: &'a ModelDescription,
}

fn ssc_type(t: VarType) -> Option<&'static str> {
    match t {
        VarType::Real => Some("Real"),
        VarType::Integer => Some("Integer"),
        VarType::Boolean => Some("Boolean"),
        VarType::String => Some("String"),
        VarType::Enumeration => None,
    }
}

fn connector_kind(c: Causality) -> Option<&'static str> {
    match c {
        Causality::Input => Some("input"),
        Causality::Output => Some("output"),
        Causality::Parameter => Some("parameter"),
        Causality::CalculatedParameter => Some("calculatedParameter"),
        Causality::Local | Causality::Independent => None,
    }
}

/// Writes the `SystemStructure.ssd` text for a scenario whose components are given in the
/// scenario's instance order. Checks that connection ends and parameters exist and have a
/// connector type.
pub fn system_structure_xml(
    scenario: &Scenario,
    components: &[SspComponent<'_>],
) -> Result<String, Error> {
    let by_name: HashMap<&str, &SspComponent<'_>> =
        components.iter().map(|c| (c.name, c)).collect();
    let mut x = String::new();
    let w = &mut x;
    // Writing to a String cannot fail.
    let _ = writeln!(w, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        w,
        r#"<ssd:SystemStructureDescription xmlns:ssd="{NS_SSD}" xmlns:ssc="{NS_SSC}" xmlns:ssv="{NS_SSV}" version="1.0" name="{}" generationTool="master {}">"#,
        esc(&scenario.name),
        env!("CARGO_PKG_VERSION")
    );
    let _ = writeln!(w, r#"  <ssd:System name="root">"#);
    let _ = writeln!(w, "    <ssd:Elements>");
    for (spec, comp) in scenario.fmus.iter().zip(components) {
        debug_assert_eq!(spec.name, comp.name);
        let _ = writeln!(
            w,
            r#"      <ssd:Component name="{}" source="{}" type="application/x-fmu-sharedlibrary">"#,
            esc(comp.name),
            esc(comp.source)
        );
        let _ = writeln!(w, "        <ssd:Connectors>");
        for v in &comp.model.variables {
            let (Some(kind), Some(ty)) = (connector_kind(v.causality), ssc_type(v.var_type)) else {
                continue;
            };
            // An unconnected input gets no connector: it keeps its start value or the one a
            // parameter binding gives it (bindings name the FMU's variables, which importers
            // resolve through its model description). fmpy.ssp 0.3.32 sets every input
            // connector each step, an unconnected one to 0.0 or to the source of the
            // connection listed before it.
            if v.causality == Causality::Input
                && !scenario
                    .connections
                    .iter()
                    .any(|c| c.to.instance == comp.name && c.to.variable == v.name)
            {
                continue;
            }
            let _ = writeln!(
                w,
                r#"          <ssd:Connector name="{}" kind="{kind}"><ssc:{ty}/></ssd:Connector>"#,
                esc(&v.name)
            );
        }
        let _ = writeln!(w, "        </ssd:Connectors>");
        // A String parameter set to the FMU's own start value is left out: fmpy.ssp 0.3.32
        // cannot set Strings ("Unsupported type: String"), and the value is the start anyway.
        let at_start = |name: &str, value: &ParamValue| match (comp.model.variable(name), value) {
            (Some(v), ParamValue::String(s)) => {
                matches!(&v.start, Some(StartValue::String(t)) if t == s)
            }
            _ => false,
        };
        let bound: Vec<_> = spec
            .parameters
            .iter()
            .filter(|p| !at_start(&p.value.0, &p.value.1))
            .collect();
        if !bound.is_empty() {
            let _ = writeln!(w, "        <ssd:ParameterBindings>");
            let _ = writeln!(w, "          <ssd:ParameterBinding>");
            let _ = writeln!(w, "            <ssd:ParameterValues>");
            let _ = writeln!(
                w,
                r#"              <ssv:ParameterSet version="1.0" name="{}">"#,
                esc(&spec.name)
            );
            let _ = writeln!(w, "                <ssv:Parameters>");
            for p in bound {
                let (name, value) = &p.value;
                let var = comp
                    .model
                    .variable(name)
                    .ok_or_else(|| Error::UnknownVariable {
                        instance: spec.name.clone(),
                        name: name.clone(),
                        suggestions: comp
                            .model
                            .similar_names(name, 5)
                            .into_iter()
                            .map(str::to_owned)
                            .collect(),
                        location: Some(p.location.clone()),
                    })?;
                let mismatch = || Error::TypeMismatch {
                    what: format!("parameter {}.{name}", spec.name),
                    expected: var.var_type,
                    found: value.type_name().to_owned(),
                    location: Some(p.location.clone()),
                };
                let element = match (var.var_type.access_type(), value) {
                    (VarType::Real, ParamValue::Real(v)) => format!(r#"<ssv:Real value="{v:?}"/>"#),
                    (VarType::Real, ParamValue::Integer(v)) => {
                        format!(r#"<ssv:Real value="{:?}"/>"#, *v as f64)
                    }
                    (VarType::Integer, ParamValue::Integer(v)) => {
                        format!(r#"<ssv:Integer value="{v}"/>"#)
                    }
                    (VarType::Boolean, ParamValue::Boolean(v)) => {
                        format!(r#"<ssv:Boolean value="{v}"/>"#)
                    }
                    (VarType::String, ParamValue::String(v)) => {
                        format!(r#"<ssv:String value="{}"/>"#, esc(v))
                    }
                    _ => return Err(mismatch()),
                };
                let _ = writeln!(
                    w,
                    r#"                  <ssv:Parameter name="{}">{element}</ssv:Parameter>"#,
                    esc(name)
                );
            }
            let _ = writeln!(w, "                </ssv:Parameters>");
            let _ = writeln!(w, "              </ssv:ParameterSet>");
            let _ = writeln!(w, "            </ssd:ParameterValues>");
            let _ = writeln!(w, "          </ssd:ParameterBinding>");
            let _ = writeln!(w, "        </ssd:ParameterBindings>");
        }
        let _ = writeln!(w, "      </ssd:Component>");
    }
    let _ = writeln!(w, "    </ssd:Elements>");
    if !scenario.connections.is_empty() {
        let _ = writeln!(w, "    <ssd:Connections>");
        for c in &scenario.connections {
            for r in [&c.from, &c.to] {
                let comp =
                    by_name
                        .get(r.instance.as_str())
                        .ok_or_else(|| Error::UnknownInstance {
                            name: r.instance.clone(),
                            known: components.iter().map(|c| c.name.to_owned()).collect(),
                            location: Some(c.location.clone()),
                        })?;
                let var =
                    comp.model
                        .variable(&r.variable)
                        .ok_or_else(|| Error::UnknownVariable {
                            instance: r.instance.clone(),
                            name: r.variable.clone(),
                            suggestions: comp
                                .model
                                .similar_names(&r.variable, 5)
                                .into_iter()
                                .map(str::to_owned)
                                .collect(),
                            location: Some(c.location.clone()),
                        })?;
                if connector_kind(var.causality).is_none() || ssc_type(var.var_type).is_none() {
                    return Err(Error::Invalid {
                        message: format!(
                            "{r} ({} {}) has no SSP connector; connections must join inputs, outputs or parameters of type Real, Integer, Boolean or String",
                            var.causality, var.var_type
                        ),
                        location: Some(c.location.clone()),
                    });
                }
            }
            let _ = writeln!(
                w,
                r#"      <ssd:Connection startElement="{}" startConnector="{}" endElement="{}" endConnector="{}"/>"#,
                esc(&c.from.instance),
                esc(&c.from.variable),
                esc(&c.to.instance),
                esc(&c.to.variable)
            );
        }
        let _ = writeln!(w, "    </ssd:Connections>");
    }
    let _ = writeln!(w, "  </ssd:System>");
    let _ = writeln!(
        w,
        r#"  <ssd:DefaultExperiment startTime="{:?}" stopTime="{:?}"/>"#,
        scenario.start_time, scenario.stop_time
    );
    let _ = writeln!(w, "</ssd:SystemStructureDescription>");
    Ok(x)
}

/// Writes `path` (conventionally `<out>/<scenario>.ssp`): `SystemStructure.ssd` plus each
/// distinct FMU file under `resources/`. Entries are written in a fixed order with fixed
/// timestamps, so the archive is reproducible.
pub fn export_ssp(scenario: &Scenario, path: impl AsRef<Path>) -> Result<(), Error> {
    let path = path.as_ref();
    let mut models = Vec::new();
    let mut sources: Vec<(String, std::path::PathBuf)> = Vec::new();
    for spec in &scenario.fmus {
        let fmu_path = spec.resolved_path()?;
        models.push(read_model_description(&fmu_path)?);
        let canonical = std::fs::canonicalize(&fmu_path).map_err(io_err(&fmu_path))?;
        if let Some((entry, _)) = sources.iter().find(|(_, p)| *p == canonical) {
            let entry = entry.clone();
            sources.push((entry, canonical));
            continue;
        }
        let file_name = canonical
            .file_name()
            .map(|f| f.to_string_lossy().into_owned())
            .unwrap_or_else(|| "model.fmu".into());
        let mut entry = format!("resources/{file_name}");
        if sources.iter().any(|(e, _)| *e == entry) {
            entry = format!("resources/{}-{file_name}", spec.name);
        }
        sources.push((entry, canonical));
    }
    let components: Vec<SspComponent<'_>> = scenario
        .fmus
        .iter()
        .zip(&models)
        .zip(&sources)
        .map(|((spec, model), (source, _))| SspComponent {
            name: &spec.name,
            source,
            model,
        })
        .collect();
    let ssd = system_structure_xml(scenario, &components)?;

    if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent).map_err(io_err(parent))?;
    }
    let zip_err = |e: zip::result::ZipError| Error::Io {
        path: path.to_path_buf(),
        source: std::io::Error::other(e),
    };
    let file = std::fs::File::create(path).map_err(io_err(path))?;
    let mut zip = zip::ZipWriter::new(file);
    let deflated = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated);
    let stored =
        zip::write::SimpleFileOptions::default().compression_method(zip::CompressionMethod::Stored);
    zip.start_file("SystemStructure.ssd", deflated)
        .map_err(zip_err)?;
    zip.write_all(ssd.as_bytes()).map_err(io_err(path))?;
    let mut written: Vec<&str> = Vec::new();
    for (entry, fmu_path) in &sources {
        if written.contains(&entry.as_str()) {
            continue;
        }
        written.push(entry);
        let bytes = std::fs::read(fmu_path).map_err(io_err(fmu_path))?;
        zip.start_file(entry.as_str(), stored).map_err(zip_err)?;
        zip.write_all(&bytes).map_err(io_err(path))?;
    }
    zip.finish().map_err(zip_err)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    const MD: &str = r#"<fmiModelDescription fmiVersion="2.0" modelName="M" guid="g">
  <CoSimulation modelIdentifier="M"/>
  <ModelVariables>
    <ScalarVariable name="time" valueReference="0" causality="independent"><Real/></ScalarVariable>
    <ScalarVariable name="x" valueReference="1" causality="output"><Real/></ScalarVariable>
    <ScalarVariable name="u" valueReference="2" causality="input"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="k" valueReference="3" causality="parameter" variability="fixed"><Real start="1"/></ScalarVariable>
    <ScalarVariable name="n" valueReference="4" causality="parameter" variability="fixed"><Integer start="1"/></ScalarVariable>
    <ScalarVariable name="on" valueReference="5" causality="parameter" variability="fixed"><Boolean start="false"/></ScalarVariable>
    <ScalarVariable name="s&amp;t" valueReference="6" causality="parameter" variability="fixed"><String start=""/></ScalarVariable>
    <ScalarVariable name="loc" valueReference="7"><Real/></ScalarVariable>
  </ModelVariables>
</fmiModelDescription>"#;

    fn scenario(extra: &str) -> Scenario {
        let text = format!(
            r#"
name = "pair"
stop_time = 2.5
[step]
size = 0.1
[[fmu]]
name = "a"
path = "A.fmu"
[fmu.parameters]
k = 3
n = 4
on = true
"s&t" = "x<y"
[[fmu]]
name = "b"
path = "B.fmu"
[[connection]]
from = "a.x"
to = "b.u"
[[connection]]
from = "b.x"
to = "a.u"
{extra}"#
        );
        Scenario::parse(&text, Path::new("/nowhere/pair.toml")).unwrap()
    }

    fn xml(s: &Scenario) -> Result<String, Error> {
        let md = ModelDescription::parse(MD).unwrap();
        let comps = [
            SspComponent {
                name: "a",
                source: "resources/A.fmu",
                model: &md,
            },
            SspComponent {
                name: "b",
                source: "resources/B.fmu",
                model: &md,
            },
        ];
        system_structure_xml(s, &comps)
    }

    #[test]
    fn writes_components_connectors_bindings_connections_and_experiment() {
        let x = xml(&scenario("")).unwrap();
        let doc = roxmltree::Document::parse(&x).unwrap();
        let root = doc.root_element();
        assert_eq!(root.tag_name().namespace(), Some(NS_SSD));
        assert_eq!(root.tag_name().name(), "SystemStructureDescription");
        assert_eq!(root.attribute("version"), Some("1.0"));
        assert_eq!(root.attribute("name"), Some("pair"));
        let comps: Vec<_> = doc
            .descendants()
            .filter(|n| n.has_tag_name((NS_SSD, "Component")))
            .collect();
        assert_eq!(comps.len(), 2);
        assert_eq!(comps[0].attribute("source"), Some("resources/A.fmu"));
        assert_eq!(
            comps[0].attribute("type"),
            Some("application/x-fmu-sharedlibrary")
        );
        let connectors: Vec<(&str, &str, &str)> = comps[0]
            .descendants()
            .filter(|n| n.has_tag_name((NS_SSD, "Connector")))
            .map(|n| {
                let ty = n.first_element_child().unwrap();
                assert_eq!(ty.tag_name().namespace(), Some(NS_SSC));
                (
                    n.attribute("name").unwrap(),
                    n.attribute("kind").unwrap(),
                    ty.tag_name().name(),
                )
            })
            .collect();
        assert_eq!(
            connectors,
            vec![
                ("x", "output", "Real"),
                ("u", "input", "Real"),
                ("k", "parameter", "Real"),
                ("n", "parameter", "Integer"),
                ("on", "parameter", "Boolean"),
                ("s&t", "parameter", "String"),
            ]
        );
        let params: Vec<(&str, &str, &str)> = comps[0]
            .descendants()
            .filter(|n| n.has_tag_name((NS_SSV, "Parameter")))
            .map(|n| {
                let v = n.first_element_child().unwrap();
                (
                    n.attribute("name").unwrap(),
                    v.tag_name().name(),
                    v.attribute("value").unwrap(),
                )
            })
            .collect();
        assert!(params.contains(&("k", "Real", "3.0")), "{params:?}");
        assert!(params.contains(&("n", "Integer", "4")));
        assert!(params.contains(&("on", "Boolean", "true")));
        assert!(params.contains(&("s&t", "String", "x<y")));
        assert!(
            comps[1]
                .descendants()
                .all(|n| !n.has_tag_name((NS_SSD, "ParameterBindings")))
        );
        let conns: Vec<_> = doc
            .descendants()
            .filter(|n| n.has_tag_name((NS_SSD, "Connection")))
            .collect();
        assert_eq!(conns.len(), 2);
        assert_eq!(
            [
                "startElement",
                "startConnector",
                "endElement",
                "endConnector"
            ]
            .map(|a| conns[0].attribute(a).unwrap()),
            ["a", "x", "b", "u"]
        );
        let de = doc
            .descendants()
            .find(|n| n.has_tag_name((NS_SSD, "DefaultExperiment")))
            .unwrap();
        assert_eq!(
            (de.attribute("startTime"), de.attribute("stopTime")),
            (Some("0.0"), Some("2.5"))
        );
        // Element order required by the SSD schema: System, then DefaultExperiment.
        let kids: Vec<_> = root
            .children()
            .filter(|n| n.is_element())
            .map(|n| n.tag_name().name())
            .collect();
        assert_eq!(kids, ["System", "DefaultExperiment"]);
    }

    #[test]
    fn string_parameters_at_their_start_value_are_not_bound() {
        // "s&t" set to its start value "": left out; the others are bound as they are.
        let mut s = scenario("");
        for p in &mut s.fmus[0].parameters {
            if p.value.0 == "s&t" {
                p.value.1 = ParamValue::String(String::new());
            }
        }
        let x = xml(&s).unwrap();
        let doc = roxmltree::Document::parse(&x).unwrap();
        let params: Vec<&str> = doc
            .descendants()
            .filter(|n| n.has_tag_name((NS_SSV, "Parameter")))
            .map(|n| n.attribute("name").unwrap())
            .collect();
        assert_eq!(params, ["k", "n", "on"]);
    }

    #[test]
    fn unconnected_inputs_have_no_connector() {
        let mut s = scenario("");
        s.connections.retain(|c| c.to.instance != "a");
        let x = xml(&s).unwrap();
        let doc = roxmltree::Document::parse(&x).unwrap();
        let names = |comp: &str| -> Vec<String> {
            doc.descendants()
                .filter(|n| n.has_tag_name((NS_SSD, "Component")))
                .find(|n| n.attribute("name") == Some(comp))
                .unwrap()
                .descendants()
                .filter(|n| n.has_tag_name((NS_SSD, "Connector")))
                .map(|n| n.attribute("name").unwrap().to_owned())
                .collect()
        };
        // a.u is no longer connected; b.u still is (a.x -> b.u).
        assert_eq!(names("a"), ["x", "k", "n", "on", "s&t"]);
        assert_eq!(names("b"), ["x", "u", "k", "n", "on", "s&t"]);
        // An unconnected input set by a parameter has no connector either; its binding
        // names the FMU variable.
        let mut s = scenario("");
        s.connections.retain(|c| c.to.instance != "a");
        let mut bound = s.fmus[0].parameters[0].clone();
        bound.value = ("u".to_owned(), ParamValue::Real(2.0));
        s.fmus[0].parameters.push(bound);
        let x = xml(&s).unwrap();
        let doc = roxmltree::Document::parse(&x).unwrap();
        let a = doc
            .descendants()
            .filter(|n| n.has_tag_name((NS_SSD, "Component")))
            .find(|n| n.attribute("name") == Some("a"))
            .unwrap();
        let connectors: Vec<&str> = a
            .descendants()
            .filter(|n| n.has_tag_name((NS_SSD, "Connector")))
            .map(|n| n.attribute("name").unwrap())
            .collect();
        assert_eq!(connectors, ["x", "k", "n", "on", "s&t"]);
        assert!(
            a.descendants()
                .any(|n| n.has_tag_name((NS_SSV, "Parameter")) && n.attribute("name") == Some("u"))
        );
    }

    #[test]
    fn rejects_unknown_and_unconnectable_variables() {
        let mut s = scenario("");
        s.connections[0].to.variable = "uu".into();
        let e = xml(&s).unwrap_err().to_string();
        assert!(
            e.contains("no variable \"uu\"") && e.contains("did you mean: u"),
            "{e}"
        );
        let mut s = scenario("");
        s.connections[0].from.variable = "loc".into();
        assert!(
            xml(&s)
                .unwrap_err()
                .to_string()
                .contains("has no SSP connector")
        );
        let mut s = scenario("");
        s.fmus[0].parameters[0].value.1 = ParamValue::Boolean(true);
        let e = xml(&s).unwrap_err().to_string();
        assert!(
            e.contains("type mismatch") && e.contains("expected Real, found boolean"),
            "{e}"
        );
    }
}
