//! The GUID: a stable hash of everything that defines the model's interface.
//!
//! The same table gives the same GUID on every build; any change to a name,
//! value reference, type, causality, variability, start value or unit gives a
//! new one, so an importer holding an old `modelDescription.xml` is refused in
//! `fmi2Instantiate`.

use crate::model::ModelInfo;
use crate::variables::{EnumType, VarSpec};

/// 64-bit FNV-1a with a given offset basis (FNV prime 0x100000001b3, from
/// Fowler, Noll and Vo's published parameters).
fn fnv1a(basis: u64, bytes: &[u8]) -> u64 {
    let mut h = basis;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// The canonical text the GUID is computed from (also useful in diffs).
pub fn canonical_text(info: &ModelInfo, table: &[VarSpec], enums: &[EnumType]) -> String {
    let mut s = format!(
        "{}|{}|{}|{}\n",
        info.model_identifier,
        info.version,
        info.variable_step,
        table.len()
    );
    for v in table {
        s.push_str(&format!(
            "{}|{}|{:?}|{:?}|{:?}|{:?}|{:?}|{:?}|{:?}|{:?}|{:?}|{:?}\n",
            v.name,
            v.vr,
            v.ty,
            v.causality,
            v.variability,
            v.effective_initial(),
            v.start,
            v.min,
            v.max,
            v.unit,
            v.display_unit,
            v.dependencies
        ));
    }
    for e in enums {
        s.push_str(&format!("{e:?}\n"));
    }
    s
}

/// The GUID in the usual `{8-4-4-4-12}` form.
pub fn guid(info: &ModelInfo, table: &[VarSpec], enums: &[EnumType]) -> String {
    let text = canonical_text(info, table, enums);
    // Two independent 64-bit hashes: the standard FNV offset basis and a second basis.
    let a = fnv1a(0xcbf2_9ce4_8422_2325, text.as_bytes());
    let b = fnv1a(0x6c62_272e_07bb_0142, text.as_bytes());
    format!(
        "{{{:08x}-{:04x}-{:04x}-{:04x}-{:012x}}}",
        (a >> 32) as u32,
        (a >> 16) as u16,
        a as u16,
        (b >> 48) as u16,
        b & 0xffff_ffff_ffff
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::DefaultExperiment;

    const INFO: ModelInfo = ModelInfo {
        model_identifier: "T",
        model_name: "T",
        description: "",
        version: "1",
        author: "",
        license: "",
        default_experiment: DefaultExperiment {
            start_time: 0.0,
            stop_time: 1.0,
            step_size: 0.1,
        },
        variable_step: true,
    };

    #[test]
    fn guid_is_stable_and_sensitive() {
        let t1 = [VarSpec::real("x", 0).output().no_feedthrough()];
        let t2 = [VarSpec::real("x", 0).output().no_feedthrough().unit("m")];
        let g1 = guid(&INFO, &t1, &[]);
        assert_eq!(g1, guid(&INFO, &t1, &[]));
        assert_ne!(g1, guid(&INFO, &t2, &[]));
        assert_eq!(g1.len(), 38);
        // FNV-1a test vector: "a" with the standard basis is 0xaf63dc4c8601ec8c.
        assert_eq!(fnv1a(0xcbf2_9ce4_8422_2325, b"a"), 0xaf63_dc4c_8601_ec8c);
    }
}
