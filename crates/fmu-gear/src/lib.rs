//! fmu-gear (work in progress).
