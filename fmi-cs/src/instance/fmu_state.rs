//! FMU state: get, set, serialize.

use super::*;

impl<M: Model> Instance<M> {
    // ---------------------------------------------------------------- FMU state

    /// `fmi2GetFMUstate`: a copy of everything.
    pub fn snapshot(&mut self) -> Result<Snapshot<M>, Status> {
        let f = self.face.names().get_fmu_state;
        self.trace(format_args!("{f}()"));
        self.allowed(f, allowed::ANY)?;
        Ok(Snapshot {
            interface: self.interface,
            phase: self.phase,
            model: self.model.clone(),
            values: self.values.as_slice().to_vec(),
            time: self.time,
            model_time: self.model_time,
            clock: self.clock,
            start_time: self.start_time,
            stop_time: self.stop_time,
            tolerance: self.tolerance,
            last_successful_time: self.last_successful_time,
            dirty: self.dirty,
        })
    }

    /// Update an existing snapshot in place (`fmi2GetFMUstate` with a non-NULL state).
    pub fn snapshot_into(&mut self, s: &mut Snapshot<M>) -> Status {
        let f = self.face.names().get_fmu_state;
        self.trace(format_args!("{f}(existing)"));
        if let Err(st) = self.allowed(f, allowed::ANY) {
            return st;
        }
        s.interface = self.interface;
        s.phase = self.phase;
        s.model.clone_from(&self.model);
        s.values.clear();
        s.values.extend_from_slice(self.values.as_slice());
        s.time = self.time;
        s.model_time = self.model_time;
        s.clock = self.clock;
        s.start_time = self.start_time;
        s.stop_time = self.stop_time;
        s.tolerance = self.tolerance;
        s.last_successful_time = self.last_successful_time;
        s.dirty = self.dirty;
        Status::Ok
    }

    /// `fmi2SetFMUstate`.
    pub fn restore(&mut self, s: &Snapshot<M>) -> Status {
        let f = self.face.names().set_fmu_state;
        self.trace(format_args!("{f}()"));
        if let Err(st) = self.allowed(f, allowed::ANY) {
            return st;
        }
        if s.interface != self.interface {
            let (theirs, ours) = (s.interface, self.interface);
            return self.fail(format_args!(
                "{f}: the state was saved by a {theirs} instance; this one was instantiated for {ours}"
            ));
        }
        if !self.values.replace(&s.values) {
            return self.fail(format_args!(
                "{f}: the state holds {} values, the model has {}",
                s.values.len(),
                self.values.len()
            ));
        }
        self.phase = s.phase;
        // a state saved after an error brings the instance back to state Error (FMI 2.0: a
        // restart is from a state "called before in non-erroneous state")
        self.error_cause = (s.phase == Phase::Error)
            .then(|| format!("the FMU state restored by {f} was saved in state Error"));
        self.model.clone_from(&s.model);
        self.time = s.time;
        self.model_time = s.model_time;
        self.clock = s.clock;
        self.start_time = s.start_time;
        self.stop_time = s.stop_time;
        self.tolerance = s.tolerance;
        self.last_successful_time = s.last_successful_time;
        self.dirty = s.dirty;
        Status::Ok
    }

    /// `fmi2SerializeFMUstate`'s bytes for a snapshot.
    pub fn serialize(&mut self, s: &Snapshot<M>) -> Result<Vec<u8>, Status> {
        let f = self.face.names().serialize_fmu_state;
        match crate::state::encode::<M>(s) {
            Ok(b) => Ok(b),
            Err(e) => Err(self.fail(format_args!("{f}: {e}"))),
        }
    }

    /// `fmi2DeSerializeFMUstate`: check and decode bytes into a snapshot.
    pub fn deserialize(&mut self, bytes: &[u8]) -> Result<Snapshot<M>, Status> {
        let f = self.face.names().deserialize_fmu_state;
        self.trace(format_args!("{f}({} bytes)", bytes.len()));
        self.allowed(f, allowed::ANY)?;
        match crate::state::decode::<M>(bytes) {
            Ok(s) => match s.consistency() {
                Ok(()) => Ok(s),
                Err(e) => Err(self.fail(format_args!("{f}: {e}"))),
            },
            Err(e) => Err(self.fail(format_args!("{f}: {e}"))),
        }
    }
}
