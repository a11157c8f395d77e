//! build-fmu-pack (work in progress).
