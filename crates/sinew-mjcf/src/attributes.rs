//! The supported subset: the attributes read (or knowingly ignored) on each element.
//!
//! Attributes that only change display or contacts (`rgba`, `group` of sites, `material`,
//! `contype`, a geom's `margin`, the softness `solimp`/`solref` of contacts and equalities,
//! ...) are accepted and ignored: contacts and soft equalities are not imported (joint
//! couplings are exact in sinew). A joint's limit softness (`solreflimit`, `solimplimit`,
//! `margin`) is read. Anything else is an error naming the element and its line.

/// `<body>`.
pub(crate) const BODY: &[&str] = &["name", "childclass", "pos", "quat", "euler", "axisangle"];
/// `<frame>`.
pub(crate) const FRAME: &[&str] = &["name", "childclass", "pos", "quat", "euler", "axisangle"];
/// `<inertial>`.
pub(crate) const INERTIAL: &[&str] = &["pos", "quat", "euler", "axisangle", "mass", "diaginertia", "fullinertia"];
/// `<joint>` in a body.
pub(crate) const JOINT: &[&str] = &[
    "name",
    "class",
    "type",
    "pos",
    "axis",
    "range",
    "limited",
    "armature",
    "damping",
    "stiffness",
    "springref",
    "ref",
    "frictionloss",
    "solimplimit",
    "solreflimit",
    "solimpfriction",
    "solreffriction",
    "margin",
    "group",
    "user",
];
/// `<geom>`.
pub(crate) const GEOM: &[&str] = &[
    "name",
    "class",
    "type",
    "size",
    "pos",
    "quat",
    "euler",
    "axisangle",
    "mass",
    "density",
    "group",
    "mesh",
    "contype",
    "conaffinity",
    "condim",
    "margin",
    "gap",
    "friction",
    "solimp",
    "solref",
    "solmix",
    "priority",
    "rgba",
    "material",
];
/// `<site>` in a body.
pub(crate) const SITE: &[&str] = &["name", "class", "type", "size", "pos", "quat", "euler", "axisangle", "group", "rgba", "material"];
/// `<spatial>` and `<fixed>` tendons (and `<tendon>` defaults).
pub(crate) const TENDON: &[&str] = &[
    "name",
    "class",
    "limited",
    "range",
    "springlength",
    "stiffness",
    "damping",
    "frictionloss",
    "width",
    "rgba",
    "group",
    "material",
    "margin",
    "solimplimit",
    "solreflimit",
    "solimpfriction",
    "solreffriction",
];
/// `<general>` actuators.
pub(crate) const GENERAL: &[&str] = &[
    "name",
    "class",
    "tendon",
    "ctrlrange",
    "ctrllimited",
    "forcerange",
    "forcelimited",
    "lengthrange",
    "dyntype",
    "gaintype",
    "biastype",
    "dynprm",
    "gainprm",
    "biasprm",
    "gear",
    "group",
];
/// `<mesh>` assets.
pub(crate) const MESH: &[&str] = &["name", "class", "file", "scale", "content_type", "inertia"];
/// `<joint>` equality constraints.
pub(crate) const EQUALITY_JOINT: &[&str] = &["name", "class", "joint1", "joint2", "polycoef", "solimp", "solref", "active"];
/// `<weld>` equality constraints (read only to skip inactive ones).
pub(crate) const EQUALITY_WELD: &[&str] = &["name", "class", "body1", "body2", "relpose", "anchor", "torquescale", "solimp", "solref", "active"];
/// `<compiler>`.
pub(crate) const COMPILER: &[&str] =
    &["angle", "meshdir", "texturedir", "assetdir", "eulerseq", "inertiafromgeom", "inertiagrouprange", "autolimits", "boundmass", "boundinertia"];
/// `<option>`.
pub(crate) const OPTION: &[&str] = &["timestep", "gravity", "integrator"];

/// The attributes a default class may set for elements of `kind`.
pub(crate) fn for_default(kind: &str) -> &'static [&'static str] {
    match kind {
        "joint" => JOINT,
        "geom" => GEOM,
        "site" => SITE,
        "tendon" => TENDON,
        "general" => GENERAL,
        "mesh" => MESH,
        "equality" => EQUALITY_JOINT,
        _ => &[],
    }
}
