//! fmu-actuators (work in progress).
