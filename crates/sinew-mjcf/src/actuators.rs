//! `<actuator>`: MuJoCo muscles (`<general>` with muscle dynamics, gain and bias) on tendons.

use crate::attributes;
use crate::types::{MuscleActuator, MuscleParameters, Tendon};
use crate::xml::{elements, Defaults, Element, Reader, Result};
use roxmltree::Node;

/// The muscle actuators, in order.
pub(crate) fn read<'n, 'input>(
    reader: &Reader<'_, 'input>,
    defaults: &Defaults<'n, 'input>,
    tendons: &[Tendon],
    sections: impl Iterator<Item = Node<'n, 'input>>,
) -> Result<Vec<MuscleActuator>> {
    let mut muscles: Vec<MuscleActuator> = Vec::new();
    for section in sections {
        reader.check_attributes(section, &[])?;
        reader.check_children(section, &["general"])?;
        for node in elements(section) {
            reader.check_attributes(node, attributes::GENERAL)?;
            let class = node.attribute("class").unwrap_or("main").to_string();
            if !defaults.has(&class) {
                return Err(reader.error(node, format!("default class {class} is not defined")));
            }
            let element = Element { reader, defaults, node, class, kind: "general" };
            let name = reader.name(node)?;
            for attribute in ["dyntype", "gaintype", "biastype"] {
                element.keyword(attribute, &["muscle"], "none")?;
                if !element.has(attribute) {
                    return Err(element.error(format!("{attribute} must be muscle: other actuators are outside the supported subset")));
                }
            }
            let tendon_name = node.attribute("tendon").ok_or_else(|| element.error("an actuator on anything but a tendon is outside the supported subset"))?;
            let tendon = tendons.iter().position(|t| t.name == tendon_name).ok_or_else(|| element.error(format!("tendon {tendon_name} is not defined")))?;
            if element.prefix("gear", [1.0, 0.0, 0.0, 0.0, 0.0, 0.0])? != [1.0, 0.0, 0.0, 0.0, 0.0, 0.0] {
                return Err(element.error("a gear other than 1 is outside the supported subset"));
            }
            let control_range = match element.keyword("ctrllimited", &["true", "false", "auto"], "auto")? {
                "false" => None,
                "true" => Some(element.array("ctrlrange", [0.0, 0.0])?),
                _ => element.has("ctrlrange").then(|| element.array("ctrlrange", [0.0, 0.0])).transpose()?,
            };
            let force_range = match element.keyword("forcelimited", &["true", "false", "auto"], "auto")? {
                "false" => None,
                "true" => Some(element.array("forcerange", [0.0, 0.0])?),
                _ => element.has("forcerange").then(|| element.array("forcerange", [0.0, 0.0])).transpose()?,
            };
            if let Some([low, high]) = force_range {
                if low > high {
                    return Err(element.error(format!("forcerange [{low}, {high}] is empty")));
                }
            }
            let dynamics = element.prefix("dynprm", [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0])?;
            let gain = element.prefix("gainprm", [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0])?;
            let bias = element.prefix("biasprm", [0.0; 10])?;
            muscles.push(MuscleActuator {
                name,
                tendon,
                control_range,
                force_range,
                length_range: element.array("lengthrange", [0.0, 0.0])?,
                dynamics: [dynamics[0], dynamics[1], dynamics[2]],
                gain: MuscleParameters::from_prm(&gain),
                bias: MuscleParameters::from_prm(&bias),
            });
        }
    }
    Ok(muscles)
}
