//! Generated documentation of a model's variables (`documentation/variables.md`
//! in the FMU, and the per-FMU tables in `docs/`).

use build_fmu::{Causality, CoSimModel, EnumType, Start, VarType};
use std::fmt::Write;

fn cell(s: &str) -> String {
    s.replace('|', "\\|")
}

/// A Markdown page listing every variable of `M`.
pub fn variable_table_markdown<M: CoSimModel>() -> String {
    let i = M::INFO;
    let mut s = String::new();
    let _ = writeln!(s, "# {} — variables\n", i.model_name);
    let _ = writeln!(s, "{}\n", i.description);
    let _ = writeln!(
        s,
        "Model identifier `{}`, version {}, GUID `{}`. Default experiment: {} s to {} s, step {} s.\n",
        i.model_identifier,
        i.version,
        build_fmu::model_guid::<M>(),
        i.default_experiment.start_time,
        i.default_experiment.stop_time,
        i.default_experiment.step_size
    );
    for (title, pred) in [
        (
            "Parameters",
            &(|c: Causality| matches!(c, Causality::Parameter | Causality::CalculatedParameter))
                as &dyn Fn(Causality) -> bool,
        ),
        ("Inputs", &|c| c == Causality::Input),
        ("Outputs", &|c| c == Causality::Output),
        ("Locals", &|c| {
            matches!(c, Causality::Local | Causality::Independent)
        }),
    ] {
        let rows: Vec<_> = M::VARIABLES.iter().filter(|v| pred(v.causality)).collect();
        if rows.is_empty() {
            continue;
        }
        let _ = writeln!(s, "## {title}\n");
        s.push_str("| Name | Type | VR | Variability | Start | Unit | Range | Description |\n");
        s.push_str("|---|---|---|---|---|---|---|---|\n");
        for v in rows {
            let ty = match v.ty {
                VarType::Real => "Real".to_string(),
                VarType::Integer => "Integer".to_string(),
                VarType::Boolean => "Boolean".to_string(),
                VarType::String => "String".to_string(),
                VarType::Enumeration(t) if M::ENUMERATIONS_AS_INTEGER => {
                    format!("Integer (enumeration `{t}`)")
                }
                VarType::Enumeration(t) => format!("Enumeration `{t}`"),
            };
            let start = match v.start {
                Start::None => String::new(),
                Start::Real(x) => format!("{x}"),
                Start::Integer(x) => format!("{x}"),
                Start::Boolean(x) => format!("{x}"),
                Start::String(x) => format!("`{x}`"),
            };
            let unit = match (v.unit, v.display_unit) {
                (Some(u), Some(d)) => format!("{u} ({d})"),
                (Some(u), None) => u.to_string(),
                _ => String::new(),
            };
            // An enumeration's range is that of its items unless the table gives one.
            let item_range =
                v.ty.enum_type(M::ENUMERATIONS)
                    .and_then(EnumType::value_range);
            let range = match (
                v.min.or(item_range.map(|r| f64::from(r.0))),
                v.max.or(item_range.map(|r| f64::from(r.1))),
            ) {
                (None, None) => String::new(),
                (a, b) => format!(
                    "{} … {}",
                    a.map(|x| x.to_string()).unwrap_or_default(),
                    b.map(|x| x.to_string()).unwrap_or_default()
                ),
            };
            let _ = writeln!(
                s,
                "| `{}` | {} | {} | {} | {} | {} | {} | {} |",
                v.name,
                ty,
                v.vr,
                v.variability.as_str(),
                cell(&start),
                unit,
                range,
                cell(v.description)
            );
        }
        s.push('\n');
    }
    for e in M::ENUMERATIONS {
        let _ = writeln!(s, "## Enumeration `{}`\n\n{}\n", e.name, e.description);
        if M::ENUMERATIONS_AS_INTEGER {
            s.push_str(
                "Declared as `Integer` in modelDescription.xml, with the items' range (libcosim \
                 drops FMI 2.0 Enumeration variables); setting a value that is no item is \
                 rejected.\n\n",
            );
        }
        s.push_str("| Value | Name | Description |\n|---|---|---|\n");
        for it in e.items {
            let _ = writeln!(
                s,
                "| {} | `{}` | {} |",
                it.value,
                it.name,
                cell(it.description)
            );
        }
        s.push('\n');
    }
    s
}
