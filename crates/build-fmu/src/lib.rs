//! build-fmu (work in progress).
