//! Output derivatives and directional (Jacobian) derivatives.

use super::*;

impl<M: Model> Instance<M> {
    /// `fmi2GetRealOutputDerivatives` / `fmi3GetOutputDerivatives`: `out[k]` is the
    /// `orders[k]`-th time derivative of the Real output `vrs[k]` at the current time
    /// ([`Model::output_derivative`]). Nothing is changed; a bad value reference or order, or
    /// a derivative the model cannot give (or that is not finite), is an error naming it.
    pub fn get_output_derivatives(
        &mut self,
        vrs: &[u32],
        orders: &[i32],
        out: &mut [f64],
    ) -> Status {
        let f = self.face.names().get_output_derivatives;
        if self.log.calls_enabled() {
            self.trace(format_args!("{f}(vr={vrs:?}, order={orders:?})"));
        }
        if let Err(s) = self.allowed_cs(f, allowed::OUTPUT_DERIVATIVES) {
            return s;
        }
        // the outputs a derivative reads (of inputs set since the step) brought up to date
        if let Err(s) = self.refresh(f) {
            return s;
        }
        let max = M::CAPABILITIES.max_output_derivative_order;
        if max == 0 {
            return self.fail(format_args!(
                "{f}: not supported by {}: maxOutputDerivativeOrder = 0",
                M::INFO.model_identifier
            ));
        }
        if vrs.len() != orders.len() || vrs.len() != out.len() {
            return self.fail(format_args!(
                "{f}: {} value references, {} orders and {} values: the three must be as many",
                vrs.len(),
                orders.len(),
                out.len()
            ));
        }
        let t = self.model_time;
        for (k, (&vr, &order)) in vrs.iter().zip(orders).enumerate() {
            let var = M::VARIABLES.iter().find(|v| v.vr == vr);
            let Some(var) =
                var.filter(|v| v.causality == Causality::Output && v.ty == VarType::Real)
            else {
                return self.fail(format_args!(
                    "{f}: value reference {vr} (valueReferences[{k}]) is not a Real output of {}",
                    M::INFO.model_identifier
                ));
            };
            if order < 1 || order as u32 > max {
                return self.fail(format_args!(
                    "{f}: order {order} of {} (orders[{k}]) is not in 1..={max} (maxOutputDerivativeOrder = {max})",
                    var.name
                ));
            }
            let r = catch_unwind(AssertUnwindSafe(|| {
                self.model
                    .output_derivative(&self.values, t, vr, order as u32)
            }));
            match r {
                Ok(Ok(x)) if x.is_finite() => out[k] = x,
                Ok(Ok(x)) => {
                    return self.fail(format_args!(
                        "{f}: derivative {order} of {} at t = {t} is {x} (not finite)",
                        var.name
                    ))
                }
                Ok(Err(e)) => return self.fail(format_args!("{f}: {}", e.message)),
                Err(p) => {
                    let msg = panic_message(&*p);
                    return self.fail(format_args!("{f}: internal error: {msg}"));
                }
            }
        }
        Status::Ok
    }

    /// `fmi2GetDirectionalDerivative` / `fmi3GetDirectionalDerivative` (`adjoint = false`:
    /// `sensitivity = J seed`, one seed per known, one sensitivity per unknown) and
    /// `fmi3GetAdjointDerivative` (`adjoint = true`: `sensitivity = J^T seed`, one seed per
    /// unknown, one sensitivity per known), `J[i][j] = d unknowns[i] / d knowns[j]`
    /// ([`Model::partial_derivative`]): the unknowns Real outputs, the knowns Real inputs, at the
    /// current point with the values set now. Nothing is changed; anything else is an error.
    pub fn get_directional_derivative(
        &mut self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        sensitivity: &mut [f64],
        adjoint: bool,
    ) -> Status {
        let f = if adjoint {
            "fmi3GetAdjointDerivative"
        } else {
            self.face.names().get_directional_derivative
        };
        if self.log.calls_enabled() {
            self.trace(format_args!(
                "{f}(unknowns={unknowns:?}, knowns={knowns:?}, seed={seed:?})"
            ));
        }
        if let Err(s) = self.allowed(f, allowed::GET) {
            return s;
        }
        if !M::CAPABILITIES.provides_directional_derivatives {
            return self.fail(format_args!(
                "{f}: not supported by {}: providesDirectionalDerivative = false",
                M::INFO.model_identifier
            ));
        }
        let (n_seed, n_sens) = if adjoint {
            (unknowns.len(), knowns.len())
        } else {
            (knowns.len(), unknowns.len())
        };
        if seed.len() != n_seed || sensitivity.len() != n_sens {
            return self.fail(format_args!(
                "{f}: {} unknowns and {} knowns need {n_seed} seed and {n_sens} sensitivity                  values, got {} and {}",
                unknowns.len(),
                knowns.len(),
                seed.len(),
                sensitivity.len()
            ));
        }
        // Co-Simulation: outputs by inputs; Model Exchange: outputs and derivatives by inputs
        // and continuous states (FMI 2.0 2.1.9, FMI 3.0 2.2.11)
        let me = self.interface == Interface::ModelExchange;
        for (what, list, causality) in [
            ("unknowns", unknowns, Causality::Output),
            ("knowns", knowns, Causality::Input),
        ] {
            for (k, &vr) in list.iter().enumerate() {
                let ok = M::VARIABLES.get(vr as usize).is_some_and(|v| {
                    let extra = me
                        && if causality == Causality::Output {
                            matches!(v.role, crate::model::Role::Derivative { .. })
                        } else {
                            self.me.states.contains(&vr)
                        };
                    v.vr == vr && v.ty == VarType::Real && (v.causality == causality || extra)
                });
                if !ok {
                    let role = match (causality == Causality::Output, me) {
                        (true, false) => "Real output",
                        (false, false) => "Real input",
                        (true, true) => "Real output or state derivative",
                        (false, true) => "Real input or continuous state",
                    };
                    let which = if me {
                        "model exchange: the Jacobian of the derivatives and outputs with \
                         respect to the states and inputs"
                    } else {
                        "co-simulation: the Jacobian of the outputs with respect to the inputs"
                    };
                    return self.fail(format_args!(
                        "{f}: value reference {vr} ({what}[{k}]) is not a {role} of {} ({which})",
                        M::INFO.model_identifier
                    ));
                }
            }
        }
        // the outputs the partial derivatives read, brought up to date after sets
        if let Err(s) = self.refresh(f) {
            return s;
        }
        let t = self.model_now();
        sensitivity.iter_mut().for_each(|x| *x = 0.0);
        for (i, &u) in unknowns.iter().enumerate() {
            for (j, &k) in knowns.iter().enumerate() {
                let r = catch_unwind(AssertUnwindSafe(|| {
                    self.model.partial_derivative(&self.values, t, u, k)
                }));
                let d = match r {
                    Ok(Ok(x)) if x.is_finite() => x,
                    Ok(Ok(x)) => {
                        let (a, b) = (M::VARIABLES[u as usize].name, M::VARIABLES[k as usize].name);
                        return self.fail(format_args!("{f}: d {a} / d {b} = {x} (not finite)"));
                    }
                    Ok(Err(e)) => return self.fail(format_args!("{f}: {}", e.message)),
                    Err(p) => {
                        let msg = panic_message(&*p);
                        return self.fail(format_args!("{f}: internal error: {msg}"));
                    }
                };
                if adjoint {
                    sensitivity[j] += d * seed[i];
                } else {
                    sensitivity[i] += d * seed[j];
                }
            }
        }
        Status::Ok
    }
}
