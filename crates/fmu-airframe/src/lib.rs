//! fmu-airframe (work in progress).
