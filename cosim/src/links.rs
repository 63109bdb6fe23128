//! A [`System`] resolved against its components' variables: the loop's index tables, built
//! once before a flight (docs/system-format.md "The loop over N components").
//!
//! The values moved between components live in one flat buffer: component `i`'s outputs that
//! drive a connection (once each, in the connection file's order) at
//! [`Links::outputs`]`(i)`, read with one `get_real` per component per point. Each
//! [`Write`] sets inputs of one component from that buffer with one `set_real`: per driven
//! component for Jacobi, per (source, driven) pair for Gauss-Seidel and initialization.

use std::ops::Range;

use crate::system::{System, NREF};

/// The causality of a variable, as the loop needs to know it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    Input,
    Output,
    Parameter,
    Other,
}

impl Causality {
    pub fn as_str(self) -> &'static str {
        match self {
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Parameter => "parameter",
            Causality::Other => "local or other variable",
        }
    }
}

/// The type of a variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VarType {
    Real,
    Integer,
    Boolean,
    Enumeration,
    Other,
}

impl VarType {
    pub fn as_str(self) -> &'static str {
        match self {
            VarType::Real => "Real",
            VarType::Integer => "Integer",
            VarType::Boolean => "Boolean",
            VarType::Enumeration => "Enumeration",
            VarType::Other => "String or other",
        }
    }
}

/// What a component's lookup tells of one of its variables.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Port {
    pub vr: u32,
    pub causality: Causality,
    pub ty: VarType,
}

/// Inputs of one component set from the exchange buffer in one `set_real`.
#[derive(Clone, Debug)]
pub struct Write {
    /// The component whose inputs are set.
    pub target: usize,
    pub vrs: Vec<u32>,
    /// For each input, the index of its value in the exchange buffer.
    pub src: Vec<usize>,
    /// `Some(a)` when `src` is `a, a + 1, ...`: the values are set straight from the buffer.
    pub run: Option<usize>,
    /// The inputs' names, space-separated (a failure's message).
    pub names: String,
}

/// The outputs of one component read in one `get_real`: first those that drive a
/// connection, then any an observer asked for ([`Links::with_extra_reads`]).
#[derive(Clone, Debug, Default)]
pub(crate) struct Read {
    pub vrs: Vec<u32>,
    pub names: Vec<String>,
    /// Space-separated (a failure's message).
    pub joined: String,
    pub at: usize,
    /// How many of `vrs` drive a connection (the rest are extra reads).
    pub conn: usize,
}

/// The reference inputs of one component.
#[derive(Clone, Debug)]
pub(crate) struct RefInputs {
    pub component: usize,
    pub vrs: [u32; NREF],
    pub names: String,
}

/// The loop's tables of one system, resolved against its components' variables.
#[derive(Clone, Debug)]
pub struct Links {
    pub(crate) names: Vec<String>,
    pub(crate) reads: Vec<Read>,
    pub(crate) len: usize,
    /// Gauss-Seidel: the writes after component `i` stepped (its values into each component
    /// it drives, the targets in the order of their first connection from `i`).
    pub(crate) after: Vec<Vec<Write>>,
    /// Jacobi: one write per driven component (in the order of their first connection).
    pub(crate) jacobi: Vec<Write>,
    pub(crate) reference: Option<RefInputs>,
    /// The longest write.
    pub(crate) widest: usize,
}

impl Links {
    /// Look every name of `system` up: `lookup(i, name)` gives the variable `name` of
    /// component `i`, or `None` when it has none. Each connection must join a Real output to
    /// a Real input; the reference inputs must be Real inputs (the selector is the caller's
    /// start value, not looked up here). An error names the file, the key and the variable.
    pub fn resolve(
        system: &System,
        mut lookup: impl FnMut(usize, &str) -> Option<Port>,
    ) -> Result<Links, String> {
        let n = system.components.len();
        let src = &system.source;
        let comp = |i: usize| &system.components[i];
        let mut check = |what: &str, i: usize, name: &str, causality: Causality| {
            let c = comp(i);
            let p = lookup(i, name).ok_or_else(|| {
                format!(
                    "{src}: {what} {}.{name}: {} has no variable {name:?}",
                    c.name, c.model
                )
            })?;
            if p.causality != causality {
                return Err(format!(
                    "{src}: {what} {}.{name} is not an {} of {} (its causality: {})",
                    c.name,
                    causality.as_str(),
                    c.model,
                    p.causality.as_str()
                ));
            }
            if p.ty != VarType::Real {
                return Err(format!(
                    "{src}: {what} {}.{name} is {}, not Real",
                    c.name,
                    p.ty.as_str()
                ));
            }
            Ok(p.vr)
        };
        let mut reads: Vec<Read> = vec![Read::default(); n];
        let mut in_vrs = Vec::with_capacity(system.connections.len());
        for c in &system.connections {
            let what = format!(
                "connection [\"{}.{}\", \"{}.{}\"]:",
                comp(c.from.component).name,
                c.from.name,
                comp(c.to.component).name,
                c.to.name
            );
            let out = check(&what, c.from.component, &c.from.name, Causality::Output)?;
            let r = &mut reads[c.from.component];
            if !r.names.contains(&c.from.name) {
                r.names.push(c.from.name.clone());
                r.vrs.push(out);
            }
            in_vrs.push(check(&what, c.to.component, &c.to.name, Causality::Input)?);
        }
        let mut len = 0;
        for r in &mut reads {
            r.at = len;
            r.conn = r.vrs.len();
            len += r.vrs.len();
            r.joined = r.names.join(" ");
        }
        let index = |i: usize, name: &str| {
            let r = &reads[i];
            r.at + r.names.iter().position(|n| n == name).expect("read above")
        };
        // writes, grouped in the order of first appearance
        let mut after: Vec<Vec<Write>> = vec![vec![]; n];
        let mut jacobi: Vec<Write> = vec![];
        let push = |list: &mut Vec<Write>, target: usize, vr: u32, at: usize, name: &str| {
            let w = match list.iter_mut().position(|w| w.target == target) {
                Some(k) => &mut list[k],
                None => {
                    list.push(Write {
                        target,
                        vrs: vec![],
                        src: vec![],
                        run: None,
                        names: String::new(),
                    });
                    list.last_mut().expect("pushed")
                }
            };
            w.vrs.push(vr);
            w.src.push(at);
            if !w.names.is_empty() {
                w.names.push(' ');
            }
            w.names.push_str(name);
        };
        for (c, &vr) in system.connections.iter().zip(&in_vrs) {
            let at = index(c.from.component, &c.from.name);
            push(
                &mut after[c.from.component],
                c.to.component,
                vr,
                at,
                &c.to.name,
            );
            push(&mut jacobi, c.to.component, vr, at, &c.to.name);
        }
        let reference = match &system.reference {
            None => None,
            Some(r) => {
                let mut vrs = [0; NREF];
                for (vr, name) in vrs.iter_mut().zip(&r.inputs) {
                    *vr = check("reference input", r.component, name, Causality::Input)?;
                }
                Some(RefInputs {
                    component: r.component,
                    vrs,
                    names: r.inputs.join(" "),
                })
            }
        };
        for w in after.iter_mut().flatten().chain(jacobi.iter_mut()) {
            let a = w.src[0];
            w.run = w
                .src
                .iter()
                .enumerate()
                .all(|(k, &i)| i == a + k)
                .then_some(a);
        }
        let widest = jacobi.iter().map(|w| w.vrs.len()).max().unwrap_or(0);
        Ok(Links {
            names: system.components.iter().map(|c| c.name.clone()).collect(),
            reads,
            len,
            after,
            jacobi,
            reference,
            widest,
        })
    }

    /// The number of components.
    pub fn components(&self) -> usize {
        self.names.len()
    }

    /// The length of the exchange buffer.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether no value is exchanged.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Where component `i`'s driving outputs are in the exchange buffer.
    pub fn outputs(&self, i: usize) -> Range<usize> {
        let r = &self.reads[i];
        r.at..r.at + r.conn
    }

    /// These tables with extra reads: each component's read after its step also gets the
    /// variables `extra[i]` (value reference, name) in the same `get_real`, after its driving
    /// outputs (a missing `extra[i]`: none). The buffer then holds each component's driving
    /// outputs and its extras together ([`Links::outputs`], [`Links::extras`]); the loop checks
    /// only the driving outputs finite, reads the extras only in step mode (not in
    /// initialization), and in Gauss-Seidel reads a component with extras after its step even
    /// when it drives nothing. What an extra is worth at an observation: [`Links::set_after_read`].
    pub fn with_extra_reads(&self, extra: &[Vec<(u32, String)>]) -> Links {
        let mut l = self.clone();
        let mut shift = vec![0usize; l.reads.len()];
        let mut len = 0;
        for (i, r) in l.reads.iter_mut().enumerate() {
            shift[i] = len - r.at; // (the buffer only grows: every `at` moves right)
            r.at = len;
            for (vr, name) in extra.get(i).map_or(&[][..], Vec::as_slice) {
                r.vrs.push(*vr);
                r.names.push(name.clone());
            }
            len += r.vrs.len();
            r.joined = r.names.join(" ");
        }
        // a value at old index k of component c's outputs moves by that component's shift
        let old: Vec<Range<usize>> = self.reads.iter().map(|r| r.at..r.at + r.conn).collect();
        let moved = |k: usize| {
            let c = old
                .iter()
                .position(|o| o.contains(&k))
                .expect("an output's index");
            k + shift[c]
        };
        for w in l.after.iter_mut().flatten().chain(l.jacobi.iter_mut()) {
            for k in &mut w.src {
                *k = moved(*k);
            }
            w.run = w.run.map(moved);
        }
        l.len = len;
        l
    }

    /// Where component `i`'s extra reads are in the exchange buffer ([`Links::with_extra_reads`]).
    pub fn extras(&self, i: usize) -> Range<usize> {
        let r = &self.reads[i];
        r.at + r.conn..r.at + r.vrs.len()
    }

    /// The driving outputs of `x` (a buffer of these tables), in the layout of the tables
    /// without extra reads.
    pub fn connection_values(&self, x: &[f64]) -> Vec<f64> {
        (0..self.components())
            .flat_map(|i| x[self.outputs(i)].iter().copied())
            .collect()
    }

    /// Gauss-Seidel: whether an input of component `i` can be set between its read after its
    /// step and the end of the step (a connection from `i` itself or from a later component
    /// into `i`). When not, what that read got of `i` (its extras included) is what `i` gives
    /// at the end of the step; when so, only variables that depend on no input are (the
    /// reference inputs are set before their component's step, never after its read).
    pub fn set_after_read(&self, i: usize) -> bool {
        self.after[i..].iter().flatten().any(|w| w.target == i)
    }

    /// The names of component `i`'s driving outputs (in the order of [`Links::outputs`]).
    pub fn output_names(&self, i: usize) -> &[String] {
        let r = &self.reads[i];
        &r.names[..r.conn]
    }

    /// The index in the exchange buffer of output `name` of component `i`, if it drives a
    /// connection.
    pub fn index_of(&self, i: usize, name: &str) -> Option<usize> {
        let r = self.reads.get(i)?;
        r.names[..r.conn]
            .iter()
            .position(|n| n == name)
            .map(|k| r.at + k)
    }

    /// Whether the system has reference inputs (an external reference can be set).
    pub fn has_reference(&self) -> bool {
        self.reference.is_some()
    }

    /// The component of the reference inputs.
    pub fn reference_component(&self) -> Option<usize> {
        self.reference.as_ref().map(|r| r.component)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `a.y` a Real output, `a.b` a Boolean output, `b.u` a Real input, `b.k` an Integer input.
    fn lookup(_: usize, name: &str) -> Option<Port> {
        let (causality, ty) = match name {
            "y" => (Causality::Output, VarType::Real),
            "b" => (Causality::Output, VarType::Boolean),
            "u" | "v" => (Causality::Input, VarType::Real),
            "k" => (Causality::Input, VarType::Integer),
            _ => return None,
        };
        Some(Port {
            vr: name.len() as u32,
            causality,
            ty,
        })
    }

    fn resolve(conn: &str) -> Result<Links, String> {
        let text = format!(
            r#"{{"components": [{{"name": "a", "model": "A"}}, {{"name": "b", "model": "B"}}],
                "connections": [{conn}]}}"#
        );
        let s = System::from_json_str(&text, "sys.json", None)?;
        Links::resolve(&s, lookup)
    }

    #[test]
    fn one_read_per_component_and_the_index_of_each_value() {
        let l = resolve(r#"["a.y", "b.u"], ["a.y", "b.v"]"#).unwrap();
        // a.y is read once, set twice (one write of two inputs)
        assert_eq!((l.len(), l.outputs(0), l.outputs(1)), (1, 0..1, 1..1));
        assert_eq!(l.jacobi.len(), 1);
        assert_eq!((l.jacobi[0].target, &l.jacobi[0].src[..]), (1, &[0, 0][..]));
        assert_eq!(l.jacobi[0].names, "u v");
        assert_eq!(l.jacobi[0].run, None);
        let l = resolve(r#"["a.y", "b.u"]"#).unwrap();
        assert_eq!(l.jacobi[0].run, Some(0));
        assert_eq!(l.index_of(0, "y"), Some(0));
        assert_eq!(l.index_of(1, "y"), None);
    }

    /// Three components (as systems/quadrotor_wind.json: w drives p, p drives w and c, c
    /// drives p) with extra reads of p and c: the buffer holds each component's driving
    /// outputs, then its extras; every write still takes the same values.
    #[test]
    fn extra_reads_follow_each_components_driving_outputs() {
        let text = r#"{"components": [{"name": "w", "model": "W"}, {"name": "p", "model": "P"},
                                      {"name": "c", "model": "C"}],
                       "connections": [["w.y", "p.u"], ["p.y", "w.u"], ["p.y", "c.u"],
                                       ["c.y", "p.v"]]}"#;
        let s = System::from_json_str(text, "sys.json", None).unwrap();
        let l = Links::resolve(&s, lookup).unwrap();
        assert_eq!(
            (l.outputs(0), l.outputs(1), l.outputs(2)),
            (0..1, 1..2, 2..3)
        );
        let e = l.with_extra_reads(&[
            vec![],
            vec![(7, "a".into()), (8, "b".into())],
            vec![(9, "d".into())],
        ]);
        assert_eq!(
            (e.len(), e.outputs(0), e.outputs(1), e.outputs(2)),
            (6, 0..1, 1..2, 4..5)
        );
        assert_eq!((e.extras(0), e.extras(1), e.extras(2)), (1..1, 2..4, 5..6));
        assert_eq!(e.reads[1].vrs, [1, 7, 8]);
        assert_eq!((e.reads[1].conn, e.reads[1].joined.as_str()), (1, "y a b"));
        assert_eq!(e.output_names(1), ["y"]);
        assert_eq!((e.index_of(2, "y"), e.index_of(1, "a")), (Some(4), None));
        // a buffer of the new layout, each value its old index: every write reads the same
        let mut x = vec![f64::NAN; e.len()];
        for i in 0..3 {
            for (k, o) in e.outputs(i).zip(l.outputs(i)) {
                x[k] = o as f64;
            }
        }
        for (old, new) in l.after.iter().flatten().zip(e.after.iter().flatten()) {
            let vals: Vec<f64> = new.src.iter().map(|&k| x[k]).collect();
            assert_eq!(vals, old.src.iter().map(|&k| k as f64).collect::<Vec<_>>());
            assert_eq!(new.run.map(|k| x[k]), old.run.map(|k| k as f64));
        }
        for (old, new) in l.jacobi.iter().zip(&e.jacobi) {
            let vals: Vec<f64> = new.src.iter().map(|&k| x[k]).collect();
            assert_eq!(vals, old.src.iter().map(|&k| k as f64).collect::<Vec<_>>());
        }
        assert_eq!(e.connection_values(&x), [0.0, 1.0, 2.0]);
        // Gauss-Seidel: p is set by c after p's read; w by p (a later component); c by none
        assert_eq!(
            (0..3).map(|i| e.set_after_read(i)).collect::<Vec<_>>(),
            [true, true, false]
        );
    }

    #[test]
    fn names_are_checked_against_the_variables() {
        let bad = |conn: &str, want: &str| {
            let e = resolve(conn).expect_err(conn);
            assert!(e.starts_with("sys.json: ") && e.contains(want), "{e}");
        };
        bad(r#"["a.z", "b.u"]"#, "a.z: A has no variable \"z\"");
        bad(
            r#"["a.u", "b.u"]"#,
            "a.u is not an output of A (its causality: input)",
        );
        bad(
            r#"["a.y", "b.y"]"#,
            "b.y is not an input of B (its causality: output)",
        );
        bad(r#"["a.b", "b.u"]"#, "a.b is Boolean, not Real");
        bad(r#"["a.y", "b.k"]"#, "b.k is Integer, not Real");
    }
}
