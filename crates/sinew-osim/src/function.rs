//! OpenSim `Function` elements.

use crate::xml::{child, Reader, Result};
use roxmltree::Node;
use sinew_model::{Function, Knots, Spline};

const FUNCTION_TAGS: [&str; 13] = [
    "Constant",
    "LinearFunction",
    "SimmSpline",
    "PiecewiseLinearFunction",
    "PolynomialFunction",
    "MultiplierFunction",
    "NaturalCubicSpline",
    "GCVSpline",
    "StepFunction",
    "Sine",
    "PiecewiseConstantFunction",
    "FunctionBasedPath",
    "MultivariatePolynomialFunction",
];

fn is_function(node: &Node) -> bool {
    node.is_element() && FUNCTION_TAGS.contains(&node.tag_name().name())
}

impl Reader<'_, '_> {
    /// The function held by property `property` of `node`: either `<property><Fn…/></property>`
    /// or `<Fn… name="property"/>` (both occur in OpenSim 4 files).
    pub fn function_property(&self, node: Node, property: &str) -> Result<Function> {
        if let Some(wrapper) = child(node, property) {
            let inner = wrapper.children().find(|c| c.is_element());
            return match inner {
                Some(f) => self.function(f),
                None => Err(self.error(wrapper, "holds no function")),
            };
        }
        match node.children().find(|c| is_function(c) && c.attribute("name") == Some(property)) {
            Some(f) => self.function(f),
            None => Err(self.error(node, format!("missing function <{property}>"))),
        }
    }

    /// One function element.
    pub fn function(&self, node: Node) -> Result<Function> {
        let knots = || -> Result<Knots> {
            let knots = Knots { x: self.numbers(self.child(node, "x")?)?, y: self.numbers(self.child(node, "y")?)? };
            knots.check().map_err(|e| self.error(node, e))?;
            Ok(knots)
        };
        match node.tag_name().name() {
            "Constant" => Ok(Function::Constant { value: self.number(node, "value")? }),
            "LinearFunction" => {
                let [slope, intercept] = self.array::<2>(node, "coefficients")?;
                Ok(Function::Linear { slope, intercept })
            }
            "SimmSpline" => Ok(Function::SimmSpline(Spline::try_from(knots()?).map_err(|e| self.error(node, e))?)),
            "PiecewiseLinearFunction" => Ok(Function::PiecewiseLinear(knots()?)),
            "PolynomialFunction" => {
                let coefficients = self.numbers(self.child(node, "coefficients")?)?;
                Ok(Function::Polynomial { coefficients })
            }
            "MultiplierFunction" => {
                let inner = self.function_property(node, "function")?;
                let scale = self.number_or(node, "scale", 1.0)?;
                Ok(Function::Multiplier { scale, function: Box::new(inner) })
            }
            other => Err(self.error(
                node,
                format!(
                    "function type {other} is not supported (supported: Constant, LinearFunction, \
                     SimmSpline, PiecewiseLinearFunction, PolynomialFunction, MultiplierFunction)"
                ),
            )),
        }
    }
}
