//! fmu-fcs (work in progress).
