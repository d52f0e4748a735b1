//! What the importer reads of an FMU's `modelDescription.xml` (FMI 2.0 section 2.2, FMI 3.0
//! section 2.4): the version, the co-simulation interface's model identifier, the token the
//! binary checks, the default communication step and the floating-point variables.

/// The FMI version of an imported FMU.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Version {
    /// FMI 2.0.
    V2,
    /// FMI 3.0.
    V3,
}

/// What a variable is to the importer.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    /// Set by the importer at each communication point.
    Input,
    /// Computed by the FMU.
    Output,
    /// Anything else (parameters, locals, time): not touched by this importer.
    Other,
}

/// One scalar Real (FMI 2.0) or Float64 (FMI 3.0) variable.
#[derive(Clone, Debug, PartialEq)]
pub struct RealVariable {
    /// Name.
    pub name: String,
    /// Value reference.
    pub vr: u32,
    /// Causality.
    pub causality: Causality,
}

/// The parts of the model description the importer uses.
#[derive(Clone, Debug, PartialEq)]
pub struct Description {
    /// FMI version.
    pub version: Version,
    /// The model's name.
    pub model_name: String,
    /// The co-simulation interface's model identifier (the binary's file stem).
    pub model_identifier: String,
    /// The GUID (FMI 2.0) or instantiation token (FMI 3.0).
    pub token: String,
    /// The default experiment's step size, s, when given.
    pub step_s: Option<f64>,
    /// The scalar floating-point inputs and outputs (and the rest as [`Causality::Other`]).
    pub reals: Vec<RealVariable>,
    /// Inputs and outputs of other types (names): the importer cannot feed or read them.
    pub other_io: Vec<String>,
}

/// Parse `text` (named `file` in errors).
pub fn parse(text: &str, file: &str) -> Result<Description, String> {
    let doc = roxmltree::Document::parse(text).map_err(|e| format!("{file}: not XML: {e}"))?;
    let root = doc.root_element();
    let at = |node: roxmltree::Node, what: &str| {
        let pos = doc.text_pos_at(node.range().start);
        format!("{file}:{}: {what}", pos.row)
    };
    if root.tag_name().name() != "fmiModelDescription" {
        return Err(at(root, "the root element is not fmiModelDescription"));
    }
    let fmi_version = root.attribute("fmiVersion").unwrap_or("");
    let version = if fmi_version.starts_with("2.") {
        Version::V2
    } else if fmi_version.starts_with("3.") {
        Version::V3
    } else {
        return Err(at(
            root,
            &format!("fmiVersion {fmi_version:?}: only FMI 2.0 and 3.0 are read"),
        ));
    };
    let token_key = match version {
        Version::V2 => "guid",
        Version::V3 => "instantiationToken",
    };
    let token = root
        .attribute(token_key)
        .ok_or_else(|| at(root, &format!("no {token_key} attribute")))?
        .to_string();
    let cs = root
        .children()
        .find(|n| n.has_tag_name("CoSimulation"))
        .ok_or_else(|| {
            at(
                root,
                "no CoSimulation element: a model-exchange-only FMU needs a solver this \
                 importer does not have",
            )
        })?;
    let model_identifier = cs
        .attribute("modelIdentifier")
        .ok_or_else(|| at(cs, "CoSimulation has no modelIdentifier"))?
        .to_string();
    let step_s = match root
        .children()
        .find(|n| n.has_tag_name("DefaultExperiment"))
        .and_then(|n| n.attribute("stepSize"))
    {
        None => None,
        Some(s) => match s.trim().parse::<f64>() {
            Ok(v) if v.is_finite() && v > 0.0 => Some(v),
            _ => {
                return Err(at(
                    root,
                    &format!("DefaultExperiment stepSize {s:?} is not > 0"),
                ))
            }
        },
    };
    let mut reals = Vec::new();
    let mut other_io = Vec::new();
    let mut read = |node: roxmltree::Node, is_real: bool| -> Result<(), String> {
        let name = node
            .attribute("name")
            .ok_or_else(|| at(node, "a variable without a name"))?;
        let causality = match node.attribute("causality") {
            Some("input") => Causality::Input,
            Some("output") => Causality::Output,
            _ => Causality::Other,
        };
        if !is_real {
            if causality != Causality::Other {
                other_io.push(name.to_string());
            }
            return Ok(());
        }
        // A one-element Float64 array in FMI 3.0 would need a Dimension: scalars only.
        if node.children().any(|c| c.has_tag_name("Dimension")) {
            if causality != Causality::Other {
                other_io.push(name.to_string());
            }
            return Ok(());
        }
        let vr = node
            .attribute("valueReference")
            .ok_or_else(|| at(node, &format!("{name}: no valueReference")))?;
        let vr = vr
            .trim()
            .parse::<u32>()
            .map_err(|_| at(node, &format!("{name}: valueReference {vr:?} is not a u32")))?;
        reals.push(RealVariable {
            name: name.to_string(),
            vr,
            causality,
        });
        Ok(())
    };
    let variables = root
        .children()
        .find(|n| n.has_tag_name("ModelVariables"))
        .ok_or_else(|| at(root, "no ModelVariables"))?;
    for node in variables.children().filter(|n| n.is_element()) {
        match version {
            Version::V2 => {
                if node.tag_name().name() != "ScalarVariable" {
                    continue;
                }
                let is_real = node.children().any(|c| c.has_tag_name("Real"));
                read(node, is_real)?;
            }
            Version::V3 => read(node, node.tag_name().name() == "Float64")?,
        }
    }
    Ok(Description {
        version,
        model_name: root.attribute("modelName").unwrap_or("").to_string(),
        model_identifier,
        token,
        step_s,
        reals,
        other_io,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const V2: &str = r#"<?xml version="1.0"?>
<fmiModelDescription fmiVersion="2.0" modelName="m" guid="{abc}">
  <CoSimulation modelIdentifier="mid"/>
  <DefaultExperiment stepSize="0.01"/>
  <ModelVariables>
    <ScalarVariable name="u" valueReference="1" causality="input"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="y" valueReference="2" causality="output"><Real/></ScalarVariable>
    <ScalarVariable name="k" valueReference="3" causality="parameter"><Real start="1"/></ScalarVariable>
    <ScalarVariable name="b" valueReference="4" causality="input"><Boolean start="false"/></ScalarVariable>
  </ModelVariables>
</fmiModelDescription>"#;

    #[test]
    fn reads_fmi2_and_fmi3_variables() {
        let d = parse(V2, "m.xml").unwrap();
        assert_eq!(d.version, Version::V2);
        assert_eq!(d.model_identifier, "mid");
        assert_eq!(d.token, "{abc}");
        assert_eq!(d.step_s, Some(0.01));
        assert_eq!(d.reals.len(), 3);
        assert_eq!(d.reals[1].causality, Causality::Output);
        assert_eq!(d.other_io, vec!["b".to_string()]);
        let v3 = r#"<fmiModelDescription fmiVersion="3.0" modelName="m" instantiationToken="t">
  <CoSimulation modelIdentifier="x"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent"/>
    <Float64 name="u" valueReference="7" causality="input" start="0"/>
    <Int32 name="n" valueReference="8" causality="output"/>
  </ModelVariables>
</fmiModelDescription>"#;
        let d = parse(v3, "m.xml").unwrap();
        assert_eq!((d.version, d.step_s), (Version::V3, None));
        assert_eq!(d.reals[1].vr, 7);
        assert_eq!(d.other_io, vec!["n".to_string()]);
    }

    #[test]
    fn bad_descriptions_name_the_line() {
        let bad = V2.replace("valueReference=\"2\"", "valueReference=\"two\"");
        let e = parse(&bad, "m.xml").unwrap_err();
        assert!(e.contains("m.xml:7") && e.contains("\"two\""), "{e}");
        let me = V2.replace(
            "<CoSimulation modelIdentifier=\"mid\"/>",
            "<ModelExchange modelIdentifier=\"mid\"/>",
        );
        assert!(parse(&me, "m.xml").unwrap_err().contains("no CoSimulation"));
        assert!(parse(&V2.replace("2.0", "1.0"), "m.xml")
            .unwrap_err()
            .contains("fmiVersion"));
    }
}
