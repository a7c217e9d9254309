//! The candidate forms of each function: every combination of the sources of what it returns.

use super::{Coriolis, Form, Forms, Gravity, Kinetic, Mass, Momenta, VelocityDerivative};
use crate::function::FunctionKind;
use crate::recursive::NewtonEulerForm;

impl Forms<'_> {
    /// The derivatives `kind` of each of `forms`: ∂τ/∂q̇ by forward mode, or as 2C from each
    /// source of C in `coriolis`.
    pub(super) fn derivative_forms(
        &self,
        kind: FunctionKind,
        forms: Vec<Form>,
        coriolis: &[Coriolis],
    ) -> Vec<Form> {
        forms
            .into_iter()
            .flat_map(|form| {
                let forward = Form {
                    kind,
                    velocity_derivative: VelocityDerivative::Forward,
                    ..form
                };
                let from_c = coriolis.iter().map(move |&coriolis| Form {
                    kind,
                    coriolis,
                    velocity_derivative: VelocityDerivative::Coriolis,
                    ..form
                });
                std::iter::once(forward).chain(from_c)
            })
            .collect()
    }

    /// Every candidate form of `kind`, the closed ones first.
    pub fn candidates(&self, kind: FunctionKind) -> Vec<Form> {
        let c = self.closed;
        let mass: Vec<Mass> =
            c.M.as_ref()
                .map(|_| Mass::Closed)
                .into_iter()
                .chain([Mass::Recursive])
                .collect();
        let coriolis: Vec<Coriolis> =
            c.C.as_ref()
                .map(|_| Coriolis::Closed)
                .into_iter()
                .chain([Coriolis::Recursive])
                .collect();
        let gravity: Vec<Gravity> =
            c.g.as_ref()
                .map(|_| Gravity::Closed)
                .into_iter()
                .chain([Gravity::Recursive, Gravity::Composite])
                .collect();
        let kinetic: Vec<Kinetic> =
            c.T.as_ref()
                .map(|_| Kinetic::Closed)
                .into_iter()
                .chain(mass.iter().map(|&m| Kinetic::FromMass(m)))
                .chain([Kinetic::Recursive])
                .collect();
        let base = Form {
            mass: mass[0],
            coriolis: coriolis[0],
            gravity: gravity[0],
            kinetic: kinetic[0],
            potential_closed: c.U.is_some(),
            momenta: Momenta::Recursive,
            newton_euler: false,
            newton_euler_form: NewtonEulerForm::Spatial,
            velocity_derivative: VelocityDerivative::Forward,
            kind,
        };
        let mut out = Vec::new();
        match kind {
            // The drives' functions have one form: their parameters.
            FunctionKind::Friction | FunctionKind::FrictionSlope | FunctionKind::Armature => {
                out.push(base)
            }
            // Differentiated on the DAG of each form of what they differentiate.
            FunctionKind::InverseDynamicsDerivatives => out.extend(self.derivative_forms(
                kind,
                self.candidates(FunctionKind::InverseDynamics),
                &coriolis,
            )),
            FunctionKind::ForwardDynamicsDerivatives => out.extend(self.derivative_forms(
                kind,
                self.candidates(FunctionKind::ForwardDynamics),
                &coriolis,
            )),
            FunctionKind::MassMatrix | FunctionKind::MassMatrixInverse => {
                out.extend(mass.iter().map(|&mass| Form { mass, ..base }))
            }
            // M⁻¹ (τ − τ_F − n): every source of M with every form of n = C q̇ + g.
            FunctionKind::ForwardDynamics => {
                for nle in self.candidates(FunctionKind::Nle) {
                    out.extend(mass.iter().map(|&mass| Form { mass, kind, ..nle }));
                }
            }
            FunctionKind::CoriolisMatrix => {
                out.extend(coriolis.iter().map(|&coriolis| Form { coriolis, ..base }))
            }
            FunctionKind::Gravity => {
                out.extend(gravity.iter().map(|&gravity| Form { gravity, ..base }))
            }
            FunctionKind::KineticEnergy => {
                out.extend(kinetic.iter().map(|&kinetic| Form { kinetic, ..base }))
            }
            FunctionKind::PotentialEnergy => out.extend(
                c.U.iter()
                    .map(|_| true)
                    .chain([false])
                    .map(|potential_closed| Form {
                        potential_closed,
                        ..base
                    }),
            ),
            FunctionKind::Momentum => {
                if c.p.is_some() {
                    out.push(Form {
                        momenta: Momenta::Closed,
                        ..base
                    });
                }
                for &mass in &mass {
                    out.push(Form {
                        mass,
                        momenta: Momenta::FromMatrix,
                        ..base
                    });
                }
                for momenta in [Momenta::Recursive, Momenta::Composite] {
                    out.push(Form { momenta, ..base });
                }
            }
            FunctionKind::Beta => {
                if c.beta.is_some() {
                    out.push(Form {
                        momenta: Momenta::Closed,
                        ..base
                    });
                }
                for &gravity in &gravity {
                    for &coriolis in &coriolis {
                        out.push(Form {
                            gravity,
                            coriolis,
                            momenta: Momenta::FromMatrix,
                            ..base
                        });
                    }
                    for momenta in [Momenta::Recursive, Momenta::Composite] {
                        out.push(Form {
                            gravity,
                            momenta,
                            ..base
                        });
                    }
                }
            }
            FunctionKind::Nle | FunctionKind::InverseDynamics => {
                for &gravity in &gravity {
                    for &coriolis in &coriolis {
                        for &mass in &mass {
                            out.push(Form {
                                gravity,
                                coriolis,
                                mass,
                                ..base
                            });
                            if kind == FunctionKind::Nle {
                                break;
                            }
                        }
                    }
                }
                for newton_euler_form in [
                    NewtonEulerForm::Spatial,
                    NewtonEulerForm::Centroidal,
                    NewtonEulerForm::Classical,
                    NewtonEulerForm::ClassicalMomentsFromU,
                ] {
                    out.push(Form {
                        newton_euler: true,
                        newton_euler_form,
                        ..base
                    });
                }
            }
            FunctionKind::Mcgt => {
                for &mass in &mass {
                    for &coriolis in &coriolis {
                        for &gravity in &gravity {
                            for &kinetic in &kinetic {
                                out.push(Form {
                                    mass,
                                    coriolis,
                                    gravity,
                                    kinetic,
                                    ..base
                                });
                            }
                        }
                    }
                }
            }
        }
        out
    }
}
