//! Shared helpers of the fuzz targets: a byte reader and a generic driver of the
//! FMI 2.0 co-simulation call surface (`build_fmu::abi`) for any `CoSimModel`.
//!
//! Each fuzz target binary links exactly one FMU crate (their `#[no_mangle]`
//! exports would collide otherwise) and calls [`fmi::drive`] with its model type.
#![feature(c_variadic)]
#![allow(unsafe_code)]

/// A cursor over the fuzzer's bytes; returns zeros once exhausted.
pub struct Bytes<'a> {
    data: &'a [u8],
    pos: usize,
}

impl<'a> Bytes<'a> {
    /// Wrap the fuzzer input.
    pub fn new(data: &'a [u8]) -> Self {
        Self { data, pos: 0 }
    }
    /// True once every byte was consumed.
    pub fn is_empty(&self) -> bool {
        self.pos >= self.data.len()
    }
    /// Next byte (0 past the end).
    pub fn u8(&mut self) -> u8 {
        let b = self.data.get(self.pos).copied().unwrap_or(0);
        self.pos += 1;
        b
    }
    /// Next little-endian u32.
    pub fn u32(&mut self) -> u32 {
        u32::from_le_bytes([self.u8(), self.u8(), self.u8(), self.u8()])
    }
    /// Next little-endian u64.
    pub fn u64(&mut self) -> u64 {
        (self.u32() as u64) | ((self.u32() as u64) << 32)
    }
    /// The rest of the input.
    pub fn rest(&mut self) -> &'a [u8] {
        let r = self.data.get(self.pos..).unwrap_or(&[]);
        self.pos = self.data.len();
        r
    }
    /// `n` bytes (fewer at the end).
    pub fn take(&mut self, n: usize) -> &'a [u8] {
        let start = self.pos.min(self.data.len());
        let end = (start + n).min(self.data.len());
        self.pos = end;
        &self.data[start..end]
    }
}

/// Split a parser target's input into (selector byte, UTF-8 text); lossy decoding so
/// every input reaches the parser.
pub fn text_input(data: &[u8]) -> String {
    String::from_utf8_lossy(data).into_owned()
}

pub mod fmi {
    //! The FMI call-surface driver.
    use super::Bytes;
    use build_fmu::CoSimModel;
    use build_fmu::abi;
    use build_fmu::types::*;
    use build_fmu::variables::{Start, VarSpec, VarType};
    use std::ffi::{CString, c_char, c_void};
    use std::path::Path;

    unsafe extern "C" fn logger(
        _env: Fmi2ComponentEnvironment,
        _name: Fmi2String,
        status: Fmi2Status,
        _category: Fmi2String,
        format: Fmi2String,
        mut args: ...
    ) {
        assert!(
            (0..=4).contains(&status),
            "logger called with status {status}"
        );
        // SAFETY: the kit always calls the logger with format "%s" and one C string.
        let fmt = unsafe { std::ffi::CStr::from_ptr(format) };
        assert_eq!(fmt.to_bytes(), b"%s", "the kit must log with format %s");
        let msg: *const c_char = unsafe { args.next_arg::<*const c_char>() };
        let text = unsafe { std::ffi::CStr::from_ptr(msg) }.to_string_lossy();
        if text.contains("non-finite value") || text.contains("is non-finite (") {
            NON_FINITE.with(|f| *f.borrow_mut() = Some(text.into_owned()));
        }
    }

    thread_local! {
        /// Set by the logger when the kit caught a model computing NaN/Inf.
        static NON_FINITE: std::cell::RefCell<Option<String>> = const { std::cell::RefCell::new(None) };
    }

    fn check(function: &str, s: Fmi2Status) -> Fmi2Status {
        assert!(
            (0..=4).contains(&s),
            "{function} returned {s}, not a legal fmi2Status"
        );
        s
    }

    fn real(b: &mut Bytes, spec: Option<&VarSpec>) -> f64 {
        match b.u8() % 20 {
            0 => f64::NAN,
            1 => f64::INFINITY,
            2 => f64::NEG_INFINITY,
            3 => 1e300,
            4 => -1e300,
            5 => 0.0,
            6 => -0.0,
            7 => f64::MIN_POSITIVE,
            8 => 1e6,
            9 => -1e6,
            10 => f64::from_bits(b.u64()),
            11 | 12 => spec.and_then(|s| s.min).unwrap_or(-1.0),
            13 | 14 => spec.and_then(|s| s.max).unwrap_or(1.0),
            15 | 16 => match spec.map(|s| s.start) {
                Some(Start::Real(v)) => v,
                _ => 0.5,
            },
            _ => {
                let (lo, hi) = spec
                    .map(|s| (s.min.unwrap_or(-1e3), s.max.unwrap_or(1e3)))
                    .unwrap_or((-1e3, 1e3));
                let f = b.u8() as f64 / 255.0;
                lo + (hi - lo) * f
            }
        }
    }

    fn integer(b: &mut Bytes, spec: Option<&VarSpec>) -> i32 {
        match b.u8() % 8 {
            0 => i32::MIN,
            1 => i32::MAX,
            2 => -1,
            3 => b.u32() as i32,
            4 => spec.and_then(|s| s.min).map_or(0, |v| v as i32),
            5 => spec.and_then(|s| s.max).map_or(3, |v| v as i32),
            _ => (b.u8() % 8) as i32,
        }
    }

    fn is_type(spec: &VarSpec, t: u8) -> bool {
        matches!(
            (t, spec.ty),
            (0, VarType::Real)
                | (1, VarType::Integer | VarType::Enumeration(_))
                | (2, VarType::Boolean)
                | (3, VarType::String)
        )
    }

    /// Choose `n` value references of type `t` (0 Real, 1 Integer, 2 Boolean, 3 String),
    /// mostly valid ones, sometimes out of range.
    fn vrs<'v>(b: &mut Bytes, vars: &'v [VarSpec], t: u8) -> (Vec<u32>, Vec<Option<&'v VarSpec>>) {
        let of_type: Vec<&VarSpec> = vars.iter().filter(|v| is_type(v, t)).collect();
        let n = (b.u8() % 5) as usize;
        let mut r = Vec::with_capacity(n);
        let mut s = Vec::with_capacity(n);
        for _ in 0..n {
            let sel = b.u8();
            if sel >= 240 || of_type.is_empty() {
                let vr = if sel % 2 == 0 {
                    b.u32()
                } else {
                    of_type.len() as u32 + (sel % 4) as u32
                };
                r.push(vr);
                s.push(None);
            } else {
                let v = of_type[sel as usize % of_type.len()];
                r.push(v.vr);
                s.push(Some(v));
            }
        }
        (r, s)
    }

    fn n_of(vars: &[VarSpec], t: u8) -> Vec<u32> {
        vars.iter()
            .filter(|v| is_type(v, t))
            .map(|v| v.vr)
            .collect()
    }

    /// Drive one instance of `M` through a random sequence of FMI calls.
    ///
    /// `resources`: the model's resources folder (the workspace `data/`).
    pub fn drive<M: CoSimModel>(data: &[u8], resources: &Path) {
        let mut b = Bytes::new(data);
        let vars = M::VARIABLES;
        let guid = CString::new(build_fmu::model_guid::<M>()).unwrap();
        let name = c"fuzz";
        let uri = CString::new(format!("file://{}", resources.display())).unwrap();
        let functions = Fmi2CallbackFunctions {
            logger: Some(logger),
            allocate_memory: None,
            free_memory: None,
            step_finished: None,
            component_environment: std::ptr::null_mut(),
        };
        // Instantiation: mostly valid, sometimes broken arguments.
        let how = b.u8();
        let bad_guid = c"{00000000-0000-0000-0000-000000000000}";
        let bad_uri = c"http://example.invalid/x%zz";
        let c = unsafe {
            abi::instantiate::<M>(
                if how == 1 {
                    std::ptr::null()
                } else {
                    name.as_ptr()
                },
                if how == 2 { 0 } else { FMI2_COSIMULATION },
                if how == 3 {
                    bad_guid.as_ptr()
                } else {
                    guid.as_ptr()
                },
                match how {
                    4 => bad_uri.as_ptr(),
                    5 => std::ptr::null(),
                    _ => uri.as_ptr(),
                },
                if how == 6 {
                    std::ptr::null()
                } else {
                    &functions
                },
                0,
                (how & 0x80 != 0) as i32,
            )
        };
        if c.is_null() {
            // Valid arguments (how == 0 or > 6) must give an instance.
            assert!(
                (1..=6).contains(&how),
                "fmi2Instantiate failed with valid arguments"
            );
            return;
        }
        let reals = n_of(vars, 0);
        let mut states: Vec<Fmi2FmuState> = Vec::new();
        let mut errored = false;
        let mut steps = 0u32;
        let keep: Vec<CString> = vec![
            c"a320".into(),
            c"".into(),
            c"../etc".into(),
            c"nesc-sphere".into(),
            c"logAll".into(),
            c"logStatusError".into(),
        ];
        while !b.is_empty() && steps < 64 {
            let op = b.u8() % 26;
            let s: Fmi2Status;
            unsafe {
                match op {
                    0 => {
                        let tol_def = b.u8() as i32 & 1;
                        let tol = real(&mut b, None);
                        let start = real(&mut b, None);
                        let stop_def = b.u8() as i32 & 1;
                        let stop = real(&mut b, None);
                        s = check(
                            "setup",
                            abi::setup_experiment::<M>(c, tol_def, tol, start, stop_def, stop),
                        );
                    }
                    1 => s = check("enter", abi::enter_initialization_mode::<M>(c)),
                    2 => s = check("exit", abi::exit_initialization_mode::<M>(c)),
                    3 => s = check("terminate", abi::terminate::<M>(c)),
                    4 => {
                        s = check("reset", abi::reset::<M>(c));
                        if s == FMI2_OK {
                            errored = false;
                        }
                    }
                    5 | 6 => {
                        let (vr, spec) = vrs(&mut b, vars, 0);
                        if op == 5 {
                            let mut out = vec![0.0f64; vr.len()];
                            s = check(
                                "getReal",
                                abi::get_real::<M>(c, vr.as_ptr(), vr.len(), out.as_mut_ptr()),
                            );
                            if s == FMI2_OK && !errored {
                                for (v, x) in vr.iter().zip(&out) {
                                    assert!(x.is_finite(), "fmi2GetReal OK but real vr {v} = {x}");
                                }
                            }
                        } else {
                            let vals: Vec<f64> = spec.iter().map(|sp| real(&mut b, *sp)).collect();
                            let null = b.u8() == 7 && !vr.is_empty();
                            s = check(
                                "setReal",
                                abi::set_real::<M>(
                                    c,
                                    vr.as_ptr(),
                                    vr.len(),
                                    if null {
                                        std::ptr::null()
                                    } else {
                                        vals.as_ptr()
                                    },
                                ),
                            );
                            if s == FMI2_OK {
                                for x in &vals {
                                    assert!(x.is_finite(), "fmi2SetReal accepted {x}");
                                }
                            }
                        }
                    }
                    7 | 8 => {
                        let (vr, spec) = vrs(&mut b, vars, 1);
                        if op == 7 {
                            let mut out = vec![0i32; vr.len()];
                            s = check(
                                "getInteger",
                                abi::get_integer::<M>(c, vr.as_ptr(), vr.len(), out.as_mut_ptr()),
                            );
                        } else {
                            let vals: Vec<i32> =
                                spec.iter().map(|sp| integer(&mut b, *sp)).collect();
                            s = check(
                                "setInteger",
                                abi::set_integer::<M>(c, vr.as_ptr(), vr.len(), vals.as_ptr()),
                            );
                        }
                    }
                    9 | 10 => {
                        let (vr, _) = vrs(&mut b, vars, 2);
                        if op == 9 {
                            let mut out = vec![0i32; vr.len()];
                            s = check(
                                "getBoolean",
                                abi::get_boolean::<M>(c, vr.as_ptr(), vr.len(), out.as_mut_ptr()),
                            );
                        } else {
                            let vals: Vec<i32> = vr
                                .iter()
                                .map(|_| match b.u8() % 4 {
                                    0 => 0,
                                    1 => 1,
                                    2 => -1,
                                    _ => 77,
                                })
                                .collect();
                            s = check(
                                "setBoolean",
                                abi::set_boolean::<M>(c, vr.as_ptr(), vr.len(), vals.as_ptr()),
                            );
                        }
                    }
                    11 => {
                        let (vr, _) = vrs(&mut b, vars, 3);
                        let mut out = vec![std::ptr::null::<c_char>(); vr.len()];
                        s = check(
                            "getString",
                            abi::get_string::<M>(c, vr.as_ptr(), vr.len(), out.as_mut_ptr()),
                        );
                        if s == FMI2_OK {
                            for p in &out {
                                assert!(!p.is_null(), "fmi2GetString OK with a NULL string");
                            }
                        }
                    }
                    12 => {
                        let (vr, _) = vrs(&mut b, vars, 3);
                        let mut owned: Vec<CString> = Vec::new();
                        let mut ptrs: Vec<*const c_char> = Vec::new();
                        for _ in &vr {
                            let k = b.u8();
                            if k == 0 {
                                ptrs.push(std::ptr::null());
                            } else if (k as usize) < keep.len() + 1 {
                                ptrs.push(keep[k as usize - 1].as_ptr());
                            } else {
                                let n = (b.u8() % 12) as usize;
                                let raw: Vec<u8> = b
                                    .take(n)
                                    .iter()
                                    .map(|&x| if x == 0 { b'x' } else { x })
                                    .collect();
                                owned.push(CString::new(raw).unwrap());
                                ptrs.push(owned.last().unwrap().as_ptr());
                            }
                        }
                        s = check(
                            "setString",
                            abi::set_string::<M>(c, vr.as_ptr(), vr.len(), ptrs.as_ptr()),
                        );
                    }
                    13 => {
                        let t = real(&mut b, None);
                        let h = real(&mut b, None);
                        s = check("doStep", abi::do_step::<M>(c, t, h, b.u8() as i32 & 1));
                    }
                    14 | 15 | 16 => {
                        let mut t = 0.0;
                        let st = check(
                            "getRealStatus",
                            abi::get_real_status::<M>(c, FMI2_LAST_SUCCESSFUL_TIME, &mut t),
                        );
                        let h = match b.u8() % 6 {
                            0 => 1e-3,
                            1 => 0.01,
                            2 => 0.1,
                            3 => 1.0,
                            4 => 1e-9,
                            _ => 7.3,
                        };
                        s = if st == FMI2_OK {
                            steps += 1;
                            check("doStep", abi::do_step::<M>(c, t, h, 1))
                        } else {
                            st
                        };
                        if s <= FMI2_WARNING && !errored {
                            // After a good step every Real must be finite.
                            let mut out = vec![0.0f64; reals.len()];
                            let g = check(
                                "getReal",
                                abi::get_real::<M>(
                                    c,
                                    reals.as_ptr(),
                                    reals.len(),
                                    out.as_mut_ptr(),
                                ),
                            );
                            if g == FMI2_OK {
                                for (v, x) in reals.iter().zip(&out) {
                                    let name = vars
                                        .iter()
                                        .find(|s| s.ty == VarType::Real && s.vr == *v)
                                        .map_or("?", |s| s.name);
                                    assert!(
                                        x.is_finite(),
                                        "after an OK fmi2DoStep, {name} (vr {v}) = {x}"
                                    );
                                }
                            }
                        }
                    }
                    17 => {
                        let mut st: Fmi2FmuState = std::ptr::null_mut();
                        let null = b.u8() == 3;
                        s = check(
                            "getFMUstate",
                            abi::get_fmu_state::<M>(
                                c,
                                if null { std::ptr::null_mut() } else { &mut st },
                            ),
                        );
                        if s == FMI2_OK && !st.is_null() {
                            states.push(st);
                        }
                    }
                    18 => {
                        let st = if states.is_empty() || b.u8() == 0 {
                            std::ptr::null_mut()
                        } else {
                            states[b.u8() as usize % states.len()]
                        };
                        s = check("setFMUstate", abi::set_fmu_state::<M>(c, st));
                    }
                    19 => {
                        if states.is_empty() {
                            let mut n: Fmi2FmuState = std::ptr::null_mut();
                            s = check("freeFMUstate", abi::free_fmu_state::<M>(c, &mut n));
                        } else {
                            let i = b.u8() as usize % states.len();
                            let mut st = states[i];
                            s = check("freeFMUstate", abi::free_fmu_state::<M>(c, &mut st));
                            if s == FMI2_OK {
                                states.swap_remove(i);
                            }
                        }
                    }
                    20 => {
                        // serialize a state, corrupt it, deserialize
                        if let Some(&st) = states.first() {
                            let mut size = 0usize;
                            s = check(
                                "serializedSize",
                                abi::serialized_fmu_state_size::<M>(c, st, &mut size),
                            );
                            if s == FMI2_OK && size < (1 << 24) {
                                let mut buf = vec![0 as c_char; size];
                                let s2 = check(
                                    "serialize",
                                    abi::serialize_fmu_state::<M>(c, st, buf.as_mut_ptr(), size),
                                );
                                if s2 == FMI2_OK {
                                    for _ in 0..(b.u8() % 4) {
                                        if !buf.is_empty() {
                                            let i = b.u32() as usize % buf.len();
                                            buf[i] = b.u8() as c_char;
                                        }
                                    }
                                    let cut = if b.u8() % 4 == 0 {
                                        b.u32() as usize % (size + 1)
                                    } else {
                                        size
                                    };
                                    let mut out: Fmi2FmuState = std::ptr::null_mut();
                                    let s3 = check(
                                        "deserialize",
                                        abi::deserialize_fmu_state::<M>(
                                            c,
                                            buf.as_ptr(),
                                            cut,
                                            &mut out,
                                        ),
                                    );
                                    if s3 == FMI2_OK && !out.is_null() {
                                        states.push(out);
                                    }
                                }
                            }
                        } else {
                            let junk: Vec<c_char> =
                                b.take(32).iter().map(|&x| x as c_char).collect();
                            let mut out: Fmi2FmuState = std::ptr::null_mut();
                            s = check(
                                "deserialize",
                                abi::deserialize_fmu_state::<M>(
                                    c,
                                    junk.as_ptr(),
                                    junk.len(),
                                    &mut out,
                                ),
                            );
                            if s == FMI2_OK && !out.is_null() {
                                states.push(out);
                            }
                        }
                    }
                    21 => {
                        let kind = (b.u8() % 6) as i32 - 1;
                        let mut st = 0;
                        let mut r = 0.0;
                        let mut i = 0;
                        let mut bo = 0;
                        let mut sp: Fmi2String = std::ptr::null();
                        s = match b.u8() % 5 {
                            0 => check("getStatus", abi::get_status::<M>(c, kind, &mut st)),
                            1 => check("getRealStatus", abi::get_real_status::<M>(c, kind, &mut r)),
                            2 => check(
                                "getIntegerStatus",
                                abi::get_integer_status::<M>(c, kind, &mut i),
                            ),
                            3 => check(
                                "getBooleanStatus",
                                abi::get_boolean_status::<M>(c, kind, &mut bo),
                            ),
                            _ => check(
                                "getStringStatus",
                                abi::get_string_status::<M>(c, kind, &mut sp),
                            ),
                        };
                    }
                    22 => {
                        let n = (b.u8() % 4) as usize;
                        let cats: Vec<*const c_char> = (0..n)
                            .map(|_| {
                                let k = b.u8() as usize;
                                if k == 0 {
                                    std::ptr::null()
                                } else {
                                    keep[k % keep.len()].as_ptr()
                                }
                            })
                            .collect();
                        let null = b.u8() == 1 && n > 0;
                        s = check(
                            "setDebugLogging",
                            abi::set_debug_logging::<M>(
                                c,
                                b.u8() as i32 & 1,
                                n,
                                if null {
                                    std::ptr::null()
                                } else {
                                    cats.as_ptr()
                                },
                            ),
                        );
                    }
                    23 => {
                        s = match b.u8() % 4 {
                            0 => check("cancelStep", abi::cancel_step::<M>(c)),
                            1 => check("dirDer", abi::get_directional_derivative::<M>(c)),
                            2 => check("setRID", abi::set_real_input_derivatives::<M>(c)),
                            _ => check("getROD", abi::get_real_output_derivatives::<M>(c)),
                        };
                    }
                    _ => {
                        // A NULL instance and a foreign pointer must be refused, not crash.
                        let mut dummy = [0u64; 8];
                        let foreign = dummy.as_mut_ptr() as *mut c_void;
                        s = check(
                            "nullDoStep",
                            abi::do_step::<M>(std::ptr::null_mut(), 0.0, 0.1, 0),
                        );
                        assert_eq!(s, FMI2_ERROR);
                        let s2 = check("foreignReset", abi::reset::<M>(foreign));
                        assert_eq!(s2, FMI2_ERROR);
                    }
                }
            }
            if let Some(m) = NON_FINITE.with(|f| f.borrow_mut().take()) {
                panic!("a model computed a non-finite value from legal inputs: {m}");
            }
            if s == FMI2_ERROR || s == FMI2_FATAL {
                errored = true;
            }
        }
        unsafe {
            for mut st in states.drain(..) {
                let _ = abi::free_fmu_state::<M>(c, &mut st);
            }
            abi::free_instance::<M>(c);
        }
    }
}
