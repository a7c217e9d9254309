//! Which function a program computes ([`FunctionKind`]): its name, arguments and output shape,
//! made from the table of dynamics functions that the runtime's trait is made from
//! (`dynamics_shared::dynamics_functions!`), so the two cannot disagree.

use std::fmt;

use crate::ir::Input;

/// An argument of a generated function, a `&[f64; N]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub(crate) enum Argument {
    /// Joint positions `q`.
    Q,
    /// Joint velocities `qd`.
    Qd,
    /// Joint accelerations `qdd`.
    Qdd,
    /// Joint torques or forces `tau`.
    Tau,
}

impl Argument {
    /// Its name in the generated signature.
    pub(crate) fn name(self) -> &'static str {
        match self {
            Argument::Q => "q",
            Argument::Qd => "qd",
            Argument::Qdd => "qdd",
            Argument::Tau => "tau",
        }
    }
}

impl Input {
    /// The argument this input is an entry of, and the entry's index.
    pub(crate) fn argument(self) -> (Argument, usize) {
        match self {
            Input::Q(i) => (Argument::Q, i),
            Input::Qd(i) => (Argument::Qd, i),
            Input::Qdd(i) => (Argument::Qdd, i),
            Input::Tau(i) => (Argument::Tau, i),
        }
    }
}

/// The shape of a function's output.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Shape {
    /// `f64`.
    Scalar,
    /// `[f64; N]`.
    Vector,
    /// `[[f64; N]; N]`, by rows.
    Matrix,
    /// A struct of the runtime (`::dynamics::Mcgt<N>`) whose fields have these shapes.
    Struct(&'static StructShape),
}

/// A struct that a function returns.
#[derive(Debug, PartialEq, Eq)]
pub(crate) struct StructShape {
    /// Its name in `dynamics` (`Mcgt`).
    pub(crate) name: &'static str,
    /// Its fields, in order.
    pub(crate) fields: &'static [(&'static str, Shape)],
}

macro_rules! shape {
    (scalar) => {
        Shape::Scalar
    };
    (vector) => {
        Shape::Vector
    };
    (matrix) => {
        Shape::Matrix
    };
    ($name:ident) => {
        Shape::Struct(&structs::$name)
    };
}

macro_rules! argument {
    (q) => {
        Argument::Q
    };
    (qd) => {
        Argument::Qd
    };
    (qdd) => {
        Argument::Qdd
    };
    (tau) => {
        Argument::Tau
    };
}

macro_rules! stores_opaque {
    (opaque) => {
        true
    };
    (plain) => {
        false
    };
}

macro_rules! define_function_kinds {
    (
        structs { $(
            $(#[$struct_doc:meta])*
            $name:ident { $( $(#[$field_doc:meta])* $field:ident: $shape:ident ),* $(,)? }
        )* }
        functions { $(
            $(#[$doc:meta])*
            $method:ident / $camel:ident ($($argument:ident),*) -> $output:ident
                [$default:ident, $stores:ident, $masses:ident];
        )* }
    ) => {
        /// The structs functions return.
        #[allow(non_upper_case_globals, reason = "named as the runtime's structs")]
        mod structs {
            use super::{Shape, StructShape};
            $(
                pub(crate) const $name: StructShape = StructShape {
                    name: stringify!($name),
                    fields: &[$((stringify!($field), shape!($shape))),*],
                };
            )*
        }

        /// The functions of a generated model, in emission order.
        #[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
        pub enum FunctionKind {
            $( $(#[$doc])* $camel, )*
        }

        impl FunctionKind {
            /// All of them, in emission order.
            pub const ALL: &'static [FunctionKind] = &[$(FunctionKind::$camel),*];

            /// The `DynamicsModel` method's name (`mass_matrix`).
            pub fn name(self) -> &'static str {
                match self { $(FunctionKind::$camel => stringify!($method),)* }
            }

            /// The name of its type in `dynamics::function` (`MassMatrix`).
            pub(crate) fn type_name(self) -> &'static str {
                match self { $(FunctionKind::$camel => stringify!($camel),)* }
            }

            /// Its arguments, in order.
            pub(crate) fn arguments(self) -> &'static [Argument] {
                match self { $(FunctionKind::$camel => &[$(argument!($argument)),*],)* }
            }

            /// The shape of what it returns.
            pub(crate) fn output(self) -> Shape {
                match self { $(FunctionKind::$camel => shape!($output),)* }
            }

            /// Whether the emitted output entries pass through `dynamics::hint::opaque`, so
            /// that LLVM's vectorizer does not pack their stores (measured faster for M and
            /// the vectors; for C and `mcgt` it did not pay across the two industrial arms).
            pub(crate) fn has_opaque_outputs(self) -> bool {
                match self { $(FunctionKind::$camel => stores_opaque!($stores),)* }
            }
        }
    };
}

dynamics_shared::dynamics_functions!(define_function_kinds);

impl fmt::Display for FunctionKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kinds_carry_the_table_s_names_arguments_and_shapes() {
        let tau = FunctionKind::InverseDynamics;
        assert_eq!(
            (tau.name(), tau.type_name()),
            ("inverse_dynamics", "InverseDynamics")
        );
        assert_eq!(tau.arguments(), [Argument::Q, Argument::Qd, Argument::Qdd]);
        assert_eq!(FunctionKind::Gravity.arguments(), [Argument::Q]);
        let Shape::Struct(mcgt) = FunctionKind::Mcgt.output() else {
            panic!("mcgt returns a struct")
        };
        assert_eq!(mcgt.name, "Mcgt");
        let fields: Vec<&str> = mcgt.fields.iter().map(|(name, _)| *name).collect();
        assert_eq!(fields, ["m", "c", "g", "t"]);
        assert_eq!(FunctionKind::ALL.first(), Some(&FunctionKind::MassMatrix));
    }
}
