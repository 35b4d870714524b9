//! `modelDescription.xml` of an FMI 2.0 co-simulation FMU, written from the
//! model's variable table: units, log categories, the
//! variables and the model structure (every output, in order).

use super::message::Category;
use super::variables::{Causality, Start, Type, Variable};
use super::ModelKind;
use crate::output::xml::escape_attribute;
use std::fmt::Write;

/// A unit's SI base-unit exponents (kg, m, s, rad) and factor.
struct UnitDef {
    name: &'static str,
    kg: i32,
    m: i32,
    s: i32,
    rad: i32,
    factor: f64,
}

const UNITS: [UnitDef; 15] = [
    UnitDef {
        name: "1",
        kg: 0,
        m: 0,
        s: 0,
        rad: 0,
        factor: 1.0,
    },
    UnitDef {
        name: "s",
        kg: 0,
        m: 0,
        s: 1,
        rad: 0,
        factor: 1.0,
    },
    UnitDef {
        name: "m",
        kg: 0,
        m: 1,
        s: 0,
        rad: 0,
        factor: 1.0,
    },
    UnitDef {
        name: "kg",
        kg: 1,
        m: 0,
        s: 0,
        rad: 0,
        factor: 1.0,
    },
    UnitDef {
        name: "rad",
        kg: 0,
        m: 0,
        s: 0,
        rad: 1,
        factor: 1.0,
    },
    UnitDef {
        name: "deg",
        kg: 0,
        m: 0,
        s: 0,
        rad: 1,
        factor: std::f64::consts::PI / 180.0,
    },
    UnitDef {
        name: "m/s",
        kg: 0,
        m: 1,
        s: -1,
        rad: 0,
        factor: 1.0,
    },
    UnitDef {
        name: "rad/s",
        kg: 0,
        m: 0,
        s: -1,
        rad: 1,
        factor: 1.0,
    },
    UnitDef {
        name: "m/s2",
        kg: 0,
        m: 1,
        s: -2,
        rad: 0,
        factor: 1.0,
    },
    UnitDef {
        name: "rad/s2",
        kg: 0,
        m: 0,
        s: -2,
        rad: 1,
        factor: 1.0,
    },
    UnitDef {
        name: "Pa",
        kg: 1,
        m: -1,
        s: -2,
        rad: 0,
        factor: 1.0,
    },
    UnitDef {
        name: "N",
        kg: 1,
        m: 1,
        s: -2,
        rad: 0,
        factor: 1.0,
    },
    UnitDef {
        name: "N/s",
        kg: 1,
        m: 1,
        s: -3,
        rad: 0,
        factor: 1.0,
    },
    UnitDef {
        name: "m3/s",
        kg: 0,
        m: 3,
        s: -1,
        rad: 0,
        factor: 1.0,
    },
    UnitDef {
        name: "W",
        kg: 1,
        m: 2,
        s: -3,
        rad: 0,
        factor: 1.0,
    },
];

fn description_of(kind: ModelKind) -> &'static str {
    match kind {
        ModelKind::Gangway => {
            "Offshore motion-compensated gangway on a moving vessel: URDF mechanics, hydraulics, AMC and bumper control, safety system (gangway-sim)"
        }
        ModelKind::Vessel => "Vessel motion: a sea state through the RAO table to the 6-DOF motion of the vessel's origin (gangway-sim)",
    }
}

/// A Real's attribute text, every bit kept.
fn real(x: f64) -> String {
    format!("{x:?}")
}

fn element(v: &Variable) -> String {
    let mut a = String::new();
    if let Type::Enumeration(e) = v.ty {
        let last = e.first + e.items.len() as i32 - 1;
        let _ = write!(a, " min=\"{}\" max=\"{last}\"", e.first);
    }
    if let Some(u) = v.unit {
        if v.ty == Type::Real {
            let _ = write!(a, " unit=\"{}\"", escape_attribute(u));
        }
    }
    if matches!(v.ty, Type::Real | Type::Integer) {
        if let (Some(lo), Some(hi)) = (v.min, v.max) {
            let (lo, hi) = if v.ty == Type::Integer {
                (format!("{}", lo as i64), format!("{}", hi as i64))
            } else {
                (real(lo), real(hi))
            };
            let _ = write!(a, " min=\"{lo}\" max=\"{hi}\"");
        }
    }
    match &v.start {
        Some(Start::Real(x)) => {
            let _ = write!(a, " start=\"{}\"", real(*x));
        }
        Some(Start::Integer(x)) => {
            let _ = write!(a, " start=\"{x}\"");
        }
        Some(Start::Boolean(x)) => {
            let _ = write!(a, " start=\"{x}\"");
        }
        Some(Start::String(x)) => {
            let _ = write!(a, " start=\"{}\"", escape_attribute(x));
        }
        None => {}
    }
    let tag = match v.ty {
        Type::Real => "Real",
        Type::Integer => "Integer",
        Type::Boolean => "Boolean",
        Type::String => "String",
        // an Integer whose values the description names: OSP's libcosim
        // ignores Enumeration variables, and FMPy reads both alike
        Type::Enumeration(_) => "Integer",
    };
    format!("<{tag}{a}/>")
}

/// The model description of `kind`.
pub fn model_description(kind: ModelKind) -> String {
    let vars = kind.variables();
    let mut x = String::new();
    let _ = writeln!(x, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        x,
        r#"<fmiModelDescription fmiVersion="2.0" modelName="{id}" guid="{guid}" description="{desc}" generationTool="gangway-sim {ver}" variableNamingConvention="structured" numberOfEventIndicators="0">"#,
        id = kind.identifier(),
        guid = kind.guid(),
        desc = escape_attribute(description_of(kind)),
        ver = env!("CARGO_PKG_VERSION"),
    );
    let _ = writeln!(
        x,
        r#"  <CoSimulation modelIdentifier="{}" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>"#,
        kind.identifier()
    );
    let used: Vec<&str> = vars
        .iter()
        .filter(|v| v.ty == Type::Real)
        .filter_map(|v| v.unit)
        .collect();
    x.push_str("  <UnitDefinitions>\n");
    for u in UNITS.iter().filter(|u| used.contains(&u.name)) {
        let mut b = String::new();
        for (n, e) in [("kg", u.kg), ("m", u.m), ("s", u.s), ("rad", u.rad)] {
            if e != 0 {
                let _ = write!(b, " {n}=\"{e}\"");
            }
        }
        if u.factor != 1.0 {
            let _ = write!(b, " factor=\"{}\"", real(u.factor));
        }
        let _ = writeln!(
            x,
            "    <Unit name=\"{}\"><BaseUnit{b}/></Unit>",
            escape_attribute(u.name)
        );
    }
    x.push_str("  </UnitDefinitions>\n");
    x.push_str("  <LogCategories>\n");
    for c in Category::ALL {
        let _ = writeln!(
            x,
            "    <Category name=\"{}\" description=\"{}\"/>",
            c.name(),
            escape_attribute(c.description())
        );
    }
    x.push_str("  </LogCategories>\n");
    x.push_str("  <DefaultExperiment startTime=\"0.0\" stopTime=\"60.0\" stepSize=\"0.01\"/>\n");
    x.push_str("  <ModelVariables>\n");
    for (k, v) in vars.iter().enumerate() {
        let _ = writeln!(
            x,
            "    <!-- index {} -->\n    <ScalarVariable name=\"{}\" valueReference=\"{}\" causality=\"{}\" variability=\"{}\" description=\"{}\">",
            k + 1,
            escape_attribute(&v.name),
            v.vr,
            v.causality.name(),
            v.variability(),
            escape_attribute(&v.described())
        );
        let _ = writeln!(x, "      {}", element(v));
        x.push_str("    </ScalarVariable>\n");
    }
    x.push_str("  </ModelVariables>\n");
    x.push_str("  <ModelStructure>\n");
    let outputs: Vec<usize> = vars
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output)
        .map(|(k, _)| k + 1)
        .collect();
    for section in ["Outputs", "InitialUnknowns"] {
        let _ = writeln!(x, "    <{section}>");
        for k in &outputs {
            let _ = writeln!(x, "      <Unknown index=\"{k}\"/>");
        }
        let _ = writeln!(x, "    </{section}>");
    }
    x.push_str("  </ModelStructure>\n");
    x.push_str("</fmiModelDescription>\n");
    x
}

/// The units a table uses that the description does not define (none, or
/// the description would be invalid).
pub fn undefined_units(vars: &[Variable]) -> Vec<&'static str> {
    vars.iter()
        .filter_map(|v| v.unit)
        .filter(|u| !UNITS.iter().any(|d| d.name == *u))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_unit_is_defined_and_every_output_listed() {
        for kind in [ModelKind::Gangway, ModelKind::Vessel] {
            let vars = kind.variables();
            assert!(undefined_units(vars).is_empty(), "{:?}", undefined_units(vars));
            let xml = model_description(kind);
            let outputs = vars.iter().filter(|v| v.causality == Causality::Output).count();
            assert_eq!(xml.matches("<Unknown ").count(), 2 * outputs);
            assert_eq!(xml.matches("<ScalarVariable ").count(), vars.len());
            assert!(xml.contains(&format!("modelIdentifier=\"{}\"", kind.identifier())));
        }
    }

    #[test]
    fn text_is_escaped() {
        assert_eq!(escape_attribute("a<b & \"c\""), "a&lt;b &amp; &quot;c&quot;");
    }
}
