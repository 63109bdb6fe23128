//! Declaring a model's variables: one declaration per variable, everything else derived.
//!
//! A model crate writes its variables once, with [`variables!`](crate::variables), in its
//! `variables.rs`. Each row gives the name of the value-reference constant, the FMI name (when
//! it differs from the constant's), and a `const` [`Var`] expression built from a template of
//! [`templates`] and builders. From the rows come:
//!
//! - the value references `vr::NAME`, numbered 0, 1, 2, ... in declaration order (never by
//!   hand), and `vr::NAMES`, the FMI names in that order;
//! - the table `VARIABLES` that the layer derives everything else from: `modelDescription.xml`
//!   and its GUID, `documentation/index.html`, the get/set checks, and the parameter checks at
//!   initialization ([`check_parameters`]).
//!
//! Typed parameter readers come from [`parameters!`](crate::parameters): a struct whose fields
//! name the variables they are read from. Its [`Parameters::read`] first checks every
//! parameter of the table against its declared bounds (strict ones included), then fills the
//! struct; [`Parameters::start`] is the same struct from the declared start values (the
//! defaults, stated nowhere else).
//!
//! # Adding a variable
//!
//! 1. Add one row to the model's `variables!` table where it belongs (the position is the value
//!    reference: rows after it move up by one, which is fine, since masters bind by name):
//!
//!    ```text
//!    MASS "mass": param(0.650, "kg", "Mass m (> 0)").gt(0.0),     // constant MASS, FMI name "mass"
//!    tau: param(0.1, "s", "Time constant (> 0)").gt(0.0),          // constant and name both `tau`
//!    omega1: input(0.0, "rad/s", "Rotor 1 speed command"),
//!    U_p: output("N", "Total thrust").depends(&[vr::omega1]),      // direct feedthrough
//!    ```
//!
//!    Templates ([`templates`]): `input(start, unit, description)`, `output(unit,
//!    description)`, `bool_output(description)`, `param(start, unit, description)`,
//!    `bool_param(start, description)`, `int_param(start, description)`, `enum_param(type,
//!    start, description)` with `type` the index into `ModelInfo::enum_types`. Builders
//!    ([`Var`]): `.gt(a)` strict lower bound `> a`, `.ge(a)` / `.min(a)` lower bound `>= a`,
//!    `.lt(b)`, `.le(b)`, `.range(a, b)`, `.tunable()` (settable at communication points),
//!    `.depends(&[vr::INPUT, ...])` (the inputs an output depends on directly). Any other
//!    `const` expression of type `Var` works too (`Var { ..Var::REAL }` for the unusual ones).
//!
//!    Bounds are checked twice: on every `fmi2Set*` (the XML's `min`/`max`, inclusive; a
//!    strict bound `> 0` is declared there as `min="0"`), and at initialization, where a strict
//!    bound is enforced too and every Real parameter must be finite. The messages name the
//!    parameter and the value: `"mass = 0 must be > 0"` (see [`Wording`]).
//! 2. For a parameter, add a field to the model's `parameters!` struct that names it
//!    (`pub m: f64 = MASS,`), or to an array field (`pub p: [f64; 6] = [p_phi, ...]`). The
//!    compiler insists that every field names its source; a parameter read nowhere is still
//!    checked at initialization. Checks between parameters (`omega_max > omega_min`) stay in
//!    the model, after [`Parameters::read`].
//! 3. Regenerate and check in the XML: `scripts/gen_model_description.sh` (`cargo test` fails
//!    while the checked-in `modelDescription/<id>.xml` differs from the table).

use crate::model::{Causality, ModelError, Var, VarType};
use crate::values::Values;

/// The templates a row of [`variables!`](crate::variables) starts from (imported into every
/// row). Name and value reference are filled in by the macro.
pub mod templates {
    use crate::model::{Causality, Var, VarType, Variability};

    /// A continuous Real input with a start value.
    pub const fn input(start: f64, unit: &'static str, description: &'static str) -> Var {
        Var::input(0, "", start, unit, description)
    }

    /// A continuous Real output (no direct feedthrough unless `.depends(..)` says so).
    pub const fn output(unit: &'static str, description: &'static str) -> Var {
        Var::output(0, "", unit, description)
    }

    /// A discrete Boolean output.
    pub const fn bool_output(description: &'static str) -> Var {
        Var {
            ty: VarType::Boolean,
            causality: Causality::Output,
            variability: Variability::Discrete,
            description,
            ..Var::REAL
        }
    }

    /// The time derivative of the continuous state `of` (Model Exchange): computed by the
    /// layer from the model's derivatives when read; `.depends(..)` lists the inputs and
    /// states it depends on.
    pub const fn derivative(of: u32, unit: &'static str, description: &'static str) -> Var {
        Var::derivative(0, "", of, unit, description)
    }

    /// An event indicator (Model Exchange): computed by the layer when read.
    pub const fn event_indicator(description: &'static str) -> Var {
        Var::event_indicator(0, "", description)
    }

    /// A fixed Real parameter (`.tunable()` makes it tunable).
    pub const fn param(start: f64, unit: &'static str, description: &'static str) -> Var {
        Var::param(0, "", start, unit, description)
    }

    /// A fixed Boolean parameter.
    pub const fn bool_param(start: bool, description: &'static str) -> Var {
        Var::bool_param(0, "", start, description)
    }

    /// A fixed Integer parameter.
    pub const fn int_param(start: i32, description: &'static str) -> Var {
        Var::int_param(0, "", start, description)
    }

    /// A fixed Enumeration parameter of the model's enumeration type `ty`
    /// (index into `ModelInfo::enum_types`).
    pub const fn enum_param(ty: usize, start: i32, description: &'static str) -> Var {
        Var::enum_param(0, "", ty, start, description)
    }
}

/// How the messages of [`check_parameters`] word a violated bound. Both name the parameter
/// and its value first (`"mass = 0 ..."`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Wording {
    /// `must be finite`, `must be > 0`, `must be >= 0`, `must be < b`, `must be <= b`.
    Relations,
    /// A bound at 0 in words, any value that fails it (non-finite included) named by it:
    /// `must be positive` (`> 0`), `must be non-negative` (`>= 0`); other bounds as
    /// [`Wording::Relations`]. (The controller's messages, as published.)
    Words,
}

/// Check one parameter value against its declaration: finite, and within its bounds (strict
/// ones strictly). `Ok(x)` when it passes; the error names the parameter and the value.
/// (Inline: a model may call it at every step for a tunable parameter.)
#[inline]
pub fn check_parameter(var: &Var, x: f64, wording: Wording) -> Result<f64, ModelError> {
    let fail = |what: String| {
        Err(ModelError::error(format!(
            "{} = {x} must be {what}",
            var.name
        )))
    };
    if wording == Wording::Words {
        if let Some(min) = var.min.filter(|m| *m == 0.0) {
            let (holds, word) = if var.min_exclusive {
                (x > min, "positive")
            } else {
                (x >= min, "non-negative")
            };
            if !(holds && x.is_finite()) {
                return fail(word.into());
            }
        }
    }
    if !x.is_finite() {
        return fail("finite".into());
    }
    if let Some(min) = var.min {
        if var.min_exclusive && x <= min {
            return fail(format!("> {min}"));
        }
        if x < min {
            return fail(format!(">= {min}"));
        }
    }
    if let Some(max) = var.max {
        if var.max_exclusive && x >= max {
            return fail(format!("< {max}"));
        }
        if x > max {
            return fail(format!("<= {max}"));
        }
    }
    Ok(x)
}

/// Check every Real and Integer parameter of the table in `v`, in table order (the first
/// violation is the error). Booleans need no check; enumeration values are checked on every
/// set and by their [`FromSlot`] conversion.
pub fn check_parameters(vars: &[Var], v: &Values, wording: Wording) -> Result<(), ModelError> {
    for var in vars {
        if var.causality == Causality::Parameter
            && matches!(var.ty, VarType::Real | VarType::Integer)
        {
            check_parameter(var, v.raw(var.vr), wording)?;
        }
    }
    Ok(())
}

/// The error of an enumeration value that is not one of `items`:
/// `"reference = 4 is not 1 (paper_helix), 2 (external) or 3 (hover)"`.
pub fn not_an_item(var: &Var, x: i32, items: &[(&str, i32, &str)]) -> ModelError {
    let names: Vec<String> = items.iter().map(|(n, v, _)| format!("{v} ({n})")).collect();
    let list = match names.split_last() {
        Some((last, rest)) if !rest.is_empty() => format!("{} or {last}", rest.join(", ")),
        _ => names.join(""),
    };
    ModelError::error(format!("{} = {x} is not {list}", var.name))
}

/// A field type of a [`parameters!`](crate::parameters) struct: made from one value slot
/// (every value is stored as an `f64`, see [`Values`]). Implement it for a model's
/// enumeration types (with [`not_an_item`] for the values that are not items).
pub trait FromSlot: Sized {
    /// The value of variable `var` whose slot holds `x`.
    fn from_slot(var: &Var, x: f64) -> Result<Self, ModelError>;
}

impl FromSlot for f64 {
    fn from_slot(_: &Var, x: f64) -> Result<Self, ModelError> {
        Ok(x)
    }
}

impl FromSlot for bool {
    /// As [`Values::bool`].
    fn from_slot(_: &Var, x: f64) -> Result<Self, ModelError> {
        Ok(x != 0.0)
    }
}

impl FromSlot for i32 {
    /// As [`Values::int`].
    fn from_slot(_: &Var, x: f64) -> Result<Self, ModelError> {
        Ok(x as i32)
    }
}

/// A typed parameter reader, implemented by [`parameters!`](crate::parameters).
pub trait Parameters: Sized {
    /// The table the fields are read from.
    const VARIABLES: &'static [Var];
    /// The wording of [`Parameters::read`]'s messages.
    const WORDING: Wording;

    /// The struct from value slots (`slot(vr)`), converted but not checked against bounds.
    fn from_slots(slot: &dyn Fn(u32) -> f64) -> Result<Self, ModelError>;

    /// Check every parameter of the table ([`check_parameters`]), then read the struct.
    /// For initialization: it formats messages and does not run on the step path.
    fn read(v: &Values) -> Result<Self, ModelError> {
        check_parameters(Self::VARIABLES, v, Self::WORDING)?;
        Self::from_values(v)
    }

    /// The struct from `v` without the bound checks (a nested struct of [`Parameters::read`]).
    fn from_values(v: &Values) -> Result<Self, ModelError> {
        Self::from_slots(&|r| v.raw(r))
    }

    /// The struct of the declared start values (the model's defaults).
    ///
    /// # Panics
    /// When a start value does not convert (a bad declaration; every model tests `start`).
    fn start() -> Self {
        let vars = Self::VARIABLES;
        Self::from_slots(&|r| vars[r as usize].start.unwrap_or(0.0))
            .unwrap_or_else(|e| panic!("a declared start value: {}", e.message))
    }
}

/// Declare a model's variables: the value-reference module and the table. See [`crate::declare`].
///
/// ```
/// fmi_cs::variables! {
///     /// Value references.
///     pub mod vr {
///         /// Extra items of the module, e.g. groups of value references.
///         pub const BOTH: [u32; 2] = [U, k];
///     }
///     /// The table.
///     pub const VARIABLES = [
///         U "u": input(0.5, "m/s", "an input"),
///         Y "y": output("m/s", "k u").depends(&[vr::U]),
///         k: param(2.0, "1", "a gain (> 0)").gt(0.0),
///     ];
/// }
/// assert_eq!((vr::U, vr::Y, vr::k), (0, 1, 2));
/// assert_eq!(VARIABLES[2].name, "k");
/// assert_eq!(vr::NAMES, &["u", "y", "k"]);
/// assert!(VARIABLES[2].min_exclusive);
/// ```
#[macro_export]
macro_rules! variables {
    (
        $(#[$vm:meta])*
        $vv:vis mod $vr:ident { $($extra:item)* }
        $(#[$tm:meta])*
        $tv:vis const $table:ident = [
            $( $c:ident $($name:literal)? : $e:expr ),* $(,)?
        ];
    ) => {
        $(#[$vm])*
        #[allow(non_upper_case_globals)]
        $vv mod $vr {
            #[allow(non_camel_case_types, clippy::upper_case_acronyms, dead_code)]
            #[repr(u32)]
            enum Position { $($c),* }
            $(
                #[doc = concat!("Value reference of `", $crate::__fmi2_name!($c $($name)?), "`.")]
                pub const $c: u32 = Position::$c as u32;
            )*
            /// The variable names, in value-reference order.
            pub const NAMES: &[&str] = &[$($crate::__fmi2_name!($c $($name)?)),*];
            $($extra)*
        }
        $(#[$tm])*
        $tv const $table: &[$crate::Var] = &[
            $(
                $crate::Var {
                    name: $crate::__fmi2_name!($c $($name)?),
                    vr: $vr::$c,
                    ..{
                        #[allow(unused_imports)]
                        use $crate::declare::templates::*;
                        $e
                    }
                }
            ),*
        ];
    };
}

/// Typed parameter readers: structs whose fields name the variables they are read from. See
/// [`crate::declare`] and [`Parameters`].
///
/// A field's source is a value-reference constant of module `vr` (`= MASS`), an array of them
/// (`= [p_phi, p_theta]`, for an array field), or `_`: a nested struct that has its own
/// `parameters!` reader. The field type implements [`FromSlot`] (`f64`, `bool`, `i32`, the
/// model's enumerations).
///
/// ```
/// fmi_cs::variables! {
///     pub mod vr {}
///     pub const VARIABLES = [
///         k: param(2.0, "1", "a gain (> 0)").gt(0.0),
///         on: bool_param(true, "a switch"),
///         a: param(1.0, "m", "first"),
///         b: param(2.0, "m", "second"),
///     ];
/// }
/// fmi_cs::parameters! {
///     table: VARIABLES, vr: vr, wording: Relations;
///     /// What the model reads.
///     #[derive(Debug, PartialEq)]
///     pub struct Params {
///         pub k: f64 = k,
///         pub on: bool = on,
///         pub ab: [f64; 2] = [a, b],
///     }
/// }
/// use fmi_cs::Parameters;
/// assert_eq!(Params::start(), Params { k: 2.0, on: true, ab: [1.0, 2.0] });
/// let mut v = fmi_cs::Values::from_start(VARIABLES);
/// v.set_real(vr::k, 0.0);
/// assert_eq!(Params::read(&v).unwrap_err().message, "k = 0 must be > 0");
/// ```
#[macro_export]
macro_rules! parameters {
    (
        table: $vars:path, vr: $vr:ident, wording: $w:ident;
        $(
            $(#[$sm:meta])*
            $sv:vis struct $s:ident {
                $( $(#[$fm:meta])* $fv:vis $f:ident : $ft:ty = $src:tt ),* $(,)?
            }
        )*
    ) => {
        $(
            $(#[$sm])*
            $sv struct $s {
                $( $(#[$fm])* $fv $f: $ft, )*
            }

            impl $crate::declare::Parameters for $s {
                const VARIABLES: &'static [$crate::Var] = $vars;
                const WORDING: $crate::declare::Wording = $crate::declare::Wording::$w;

                fn from_slots(
                    slot: &dyn Fn(u32) -> f64,
                ) -> ::core::result::Result<Self, $crate::ModelError> {
                    ::core::result::Result::Ok($s {
                        $( $f: $crate::__fmi2_source!(slot, $vars, $vr, $src), )*
                    })
                }
            }
        )*
    };
}

/// A row's FMI name: the literal when given, else the constant's name (internal).
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi2_name {
    ($c:ident) => {
        stringify!($c)
    };
    ($c:ident $name:literal) => {
        $name
    };
}

/// The value of a `parameters!` field from its source (internal).
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi2_source {
    ($slot:ident, $vars:path, $vr:ident, _) => {
        $crate::declare::Parameters::from_slots($slot)?
    };
    ($slot:ident, $vars:path, $vr:ident, [$($r:ident),* $(,)?]) => {
        [$( $crate::__fmi2_source!($slot, $vars, $vr, $r) ),*]
    };
    ($slot:ident, $vars:path, $vr:ident, $r:ident) => {
        $crate::declare::FromSlot::from_slot(&$vars[$vr::$r as usize], $slot($vr::$r))?
    };
}

#[cfg(test)]
mod tests {
    use super::templates::*;
    use super::*;

    fn msg(var: &Var, x: f64, w: Wording) -> String {
        check_parameter(var, x, w).unwrap_err().message
    }

    #[test]
    fn bounds_and_their_messages() {
        let pos = Var {
            name: "m",
            ..param(1.0, "kg", "").gt(0.0)
        };
        let nonneg = Var {
            name: "a",
            ..param(1.0, "kg/s", "").ge(0.0)
        };
        let free = Var {
            name: "x0",
            ..param(0.0, "m", "")
        };
        let upper = Var {
            name: "t",
            ..param(0.1, "rad", "").ge(-1.0).lt(1.5)
        };
        use Wording::{Relations as R, Words as W};
        assert_eq!(msg(&pos, 0.0, R), "m = 0 must be > 0");
        assert_eq!(msg(&pos, -1.0, R), "m = -1 must be > 0");
        assert_eq!(msg(&pos, f64::NAN, R), "m = NaN must be finite");
        assert_eq!(msg(&nonneg, -0.5, R), "a = -0.5 must be >= 0");
        assert_eq!(msg(&free, f64::INFINITY, R), "x0 = inf must be finite");
        assert_eq!(msg(&upper, 1.5, R), "t = 1.5 must be < 1.5");
        assert_eq!(msg(&upper, -2.0, R), "t = -2 must be >= -1");
        assert_eq!(msg(&pos, 0.0, W), "m = 0 must be positive");
        assert_eq!(msg(&pos, f64::INFINITY, W), "m = inf must be positive");
        assert_eq!(msg(&nonneg, -0.5, W), "a = -0.5 must be non-negative");
        assert_eq!(msg(&upper, -2.0, W), "t = -2 must be >= -1");
        for w in [R, W] {
            assert_eq!(check_parameter(&pos, 1e-300, w), Ok(1e-300));
            assert_eq!(check_parameter(&nonneg, 0.0, w), Ok(0.0));
            assert_eq!(check_parameter(&upper, 1.4999, w), Ok(1.4999));
        }
    }

    #[test]
    fn only_parameters_are_checked() {
        let vars = [
            Var {
                name: "u",
                ..input(-1.0, "m", "").ge(0.0)
            },
            Var {
                name: "k",
                vr: 1,
                ..param(0.0, "1", "").gt(0.0)
            },
        ];
        let mut v = Values::from_start(&vars);
        assert_eq!(
            check_parameters(&vars, &v, Wording::Relations)
                .unwrap_err()
                .message,
            "k = 0 must be > 0"
        );
        v.set_real(1, 2.0);
        assert_eq!(check_parameters(&vars, &v, Wording::Relations), Ok(()));
    }

    #[test]
    fn enumeration_items_in_words() {
        let var = Var {
            name: "reference",
            ..enum_param(0, 1, "")
        };
        let items = [
            ("paper_helix", 1, ""),
            ("external", 2, ""),
            ("hover", 3, ""),
        ];
        assert_eq!(
            not_an_item(&var, 4, &items).message,
            "reference = 4 is not 1 (paper_helix), 2 (external) or 3 (hover)"
        );
        assert_eq!(
            not_an_item(&var, 0, &items[..2]).message,
            "reference = 0 is not 1 (paper_helix) or 2 (external)"
        );
    }
}
