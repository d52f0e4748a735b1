//! `modelDescription.xml` for FMI 2.0 and FMI 3.0 co-simulation, written from the variable
//! table ([`crate::variables`]).

use std::fmt::Write;

use crate::variables::{Causality, Variable, UNITS};

/// The FMI version of an FMU.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FmiVersion {
    /// FMI 2.0 co-simulation.
    V2,
    /// FMI 3.0 co-simulation.
    V3,
}

impl FmiVersion {
    /// The platform folder of the Linux x86_64 binary (`binaries/<this>/`).
    pub fn platform(self) -> &'static str {
        match self {
            FmiVersion::V2 => "linux64",
            FmiVersion::V3 => "x86_64-linux",
        }
    }
}

/// The model identifier: the binary's file stem and the C functions' namespace.
pub const MODEL_IDENTIFIER: &str = "yawlab_fmu";

/// Log categories: (name, what is logged).
pub const LOG_CATEGORIES: [(&str, &str); 3] = [
    (
        "logStatusError",
        "Calls that fail, with the reason (always logged)",
    ),
    (
        "logStatusWarning",
        "Calls that succeed with a warning (always logged)",
    ),
    (
        "logCalls",
        "Every call of the FMI functions (when debug logging is on)",
    ),
];

/// What the description says about the model.
#[derive(Clone, Debug)]
pub struct DescriptionInfo {
    /// Model name (`yawlab plant: <vehicle name>`).
    pub model_name: String,
    /// What the model is.
    pub description: String,
    /// The GUID (FMI 2.0) or instantiation token (FMI 3.0); the binary checks it.
    pub token: String,
    /// Stop time of the default experiment, s.
    pub stop_time_s: f64,
    /// Step size of the default experiment, s.
    pub step_s: f64,
    /// The model's own fixed step, s (FMI 3.0 `fixedInternalStepSize`), if it has one.
    pub fixed_internal_step_s: Option<f64>,
    /// Whether the FMU state can be saved, restored and serialized.
    pub can_get_state: bool,
    /// The variables, in value-reference order.
    pub variables: &'static [Variable],
}

/// The `modelDescription.xml` text.
pub fn model_description(version: FmiVersion, info: &DescriptionInfo) -> String {
    let mut x = String::new();
    let tool = concat!("yawlab-fmu ", env!("CARGO_PKG_VERSION"));
    x.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let (fmi_version, token_key) = match version {
        FmiVersion::V2 => ("2.0", "guid"),
        FmiVersion::V3 => ("3.0", "instantiationToken"),
    };
    let _ = writeln!(
        x,
        "<fmiModelDescription fmiVersion=\"{fmi_version}\" modelName=\"{}\" {token_key}=\"{}\" \
         description=\"{}\" generationTool=\"{tool}\" variableNamingConvention=\"flat\"{}>",
        esc(&info.model_name),
        esc(&info.token),
        esc(&info.description),
        if version == FmiVersion::V2 {
            " numberOfEventIndicators=\"0\""
        } else {
            ""
        }
    );
    let state = info.can_get_state;
    let fixed = info
        .fixed_internal_step_s
        .map_or_else(String::new, |h| format!(" fixedInternalStepSize=\"{h}\""));
    match version {
        FmiVersion::V2 => {
            let _ = writeln!(
                x,
                "  <CoSimulation modelIdentifier=\"{MODEL_IDENTIFIER}\" \
                 canHandleVariableCommunicationStepSize=\"true\" canInterpolateInputs=\"false\" \
                 maxOutputDerivativeOrder=\"0\" canGetAndSetFMUstate=\"{state}\" \
                 canSerializeFMUstate=\"{state}\" canNotUseMemoryManagementFunctions=\"true\"/>"
            );
        }
        FmiVersion::V3 => {
            let _ = writeln!(
                x,
                "  <CoSimulation modelIdentifier=\"{MODEL_IDENTIFIER}\" \
                 canHandleVariableCommunicationStepSize=\"true\"{fixed} \
                 maxOutputDerivativeOrder=\"0\" canGetAndSetFMUState=\"{state}\" \
                 canSerializeFMUState=\"{state}\" hasEventMode=\"false\" \
                 providesIntermediateUpdate=\"false\"/>"
            );
        }
    }
    x.push_str("  <UnitDefinitions>\n");
    for (name, [kg, m, s]) in UNITS {
        let mut base = String::new();
        for (key, exponent) in [("kg", kg), ("m", m), ("s", s)] {
            if exponent != 0 {
                let _ = write!(base, " {key}=\"{exponent}\"");
            }
        }
        if name.contains("rad") {
            base.push_str(" rad=\"1\"");
        }
        let _ = writeln!(x, "    <Unit name=\"{name}\"><BaseUnit{base}/></Unit>");
    }
    x.push_str("  </UnitDefinitions>\n  <LogCategories>\n");
    for (name, what) in LOG_CATEGORIES {
        let _ = writeln!(
            x,
            "    <Category name=\"{name}\" description=\"{}\"/>",
            esc(what)
        );
    }
    let _ = writeln!(
        x,
        "  </LogCategories>\n  <DefaultExperiment startTime=\"0\" stopTime=\"{}\" stepSize=\"{}\"/>",
        info.stop_time_s, info.step_s
    );
    x.push_str("  <ModelVariables>\n");
    for v in info.variables {
        match version {
            FmiVersion::V2 => scalar_variable_v2(&mut x, v),
            FmiVersion::V3 => float64_v3(&mut x, v),
        }
    }
    x.push_str("  </ModelVariables>\n  <ModelStructure>\n");
    let outputs: Vec<(usize, &Variable)> = info
        .variables
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output)
        .collect();
    match version {
        FmiVersion::V2 => {
            // FMI 2.0 refers to variables by their 1-based index in ModelVariables.
            for section in ["Outputs", "InitialUnknowns"] {
                let _ = writeln!(x, "    <{section}>");
                for (i, _) in &outputs {
                    let _ = writeln!(x, "      <Unknown index=\"{}\"/>", i + 1);
                }
                let _ = writeln!(x, "    </{section}>");
            }
        }
        FmiVersion::V3 => {
            for element in ["Output", "InitialUnknown"] {
                for (_, v) in &outputs {
                    let _ = writeln!(x, "    <{element} valueReference=\"{}\"/>", v.vr);
                }
            }
        }
    }
    x.push_str("  </ModelStructure>\n</fmiModelDescription>\n");
    x
}

fn causality_attributes(v: &Variable) -> &'static str {
    match v.causality {
        Causality::Independent => "causality=\"independent\" variability=\"continuous\"",
        Causality::Parameter => "causality=\"parameter\" variability=\"fixed\"",
        Causality::Input => "causality=\"input\" variability=\"continuous\"",
        Causality::Output => "causality=\"output\" variability=\"continuous\"",
    }
}

/// ` unit="..." start="..." min="..." max="..."`, the attributes that are set.
fn value_attributes(v: &Variable) -> String {
    let mut a = String::new();
    if !v.unit.is_empty() {
        let _ = write!(a, " unit=\"{}\"", esc(v.unit));
    }
    for (key, value) in [("start", v.start), ("min", v.min), ("max", v.max)] {
        if let Some(value) = value {
            let _ = write!(a, " {key}=\"{value}\"");
        }
    }
    a
}

fn scalar_variable_v2(x: &mut String, v: &Variable) {
    let initial = match v.causality {
        Causality::Parameter => " initial=\"exact\"",
        Causality::Output => " initial=\"calculated\"",
        _ => "",
    };
    let _ = writeln!(
        x,
        "    <ScalarVariable name=\"{}\" valueReference=\"{}\" description=\"{}\" {}{initial}><Real{}/></ScalarVariable>",
        esc(&v.name),
        v.vr,
        esc(&v.description),
        causality_attributes(v),
        value_attributes(v)
    );
}

fn float64_v3(x: &mut String, v: &Variable) {
    let _ = writeln!(
        x,
        "    <Float64 name=\"{}\" valueReference=\"{}\" description=\"{}\" {}{}/>",
        esc(&v.name),
        v.vr,
        esc(&v.description),
        causality_attributes(v),
        value_attributes(v)
    );
}

/// Escape text for an XML attribute.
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
