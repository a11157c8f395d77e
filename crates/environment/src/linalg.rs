//! Small fixed-size linear algebra: 3-vectors, 3×3 matrices and unit quaternions.
//!
//! Conventions used throughout the workspace:
//! - A direction cosine matrix `C_ab` maps components in frame `b` to components in frame `a`:
//!   `v_a = C_ab * v_b`. Its transpose is `C_ba`.
//! - [`Quat`] is a Hamilton quaternion, scalar first, `q = [w, x, y, z]`. A quaternion `q_ab`
//!   rotates frame `a` into frame `b`, so that `q_ab.to_dcm()` is `C_ab` (it maps body components
//!   to reference components when `a` is the reference frame and `b` the body frame), and
//!   `v_a = q_ab ⊗ [0, v_b] ⊗ q_abᶜ`.
//! - Euler angles are the aerospace 3-2-1 sequence: yaw ψ about z, then pitch θ about the new y,
//!   then roll φ about the new x (all rad). `C_bn = R1(φ)·R2(θ)·R3(ψ)`.
//!
//! All types are `Copy`; nothing allocates.

use core::ops::{Add, AddAssign, Div, Index, IndexMut, Mul, MulAssign, Neg, Sub, SubAssign};

/// A 3-vector (any unit, any frame; the frame is named by the variable).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Vec3 {
    /// First component (x, north, ...).
    pub x: f64,
    /// Second component (y, east, ...).
    pub y: f64,
    /// Third component (z, down, ...).
    pub z: f64,
}

impl Vec3 {
    /// The zero vector.
    pub const ZERO: Vec3 = Vec3 {
        x: 0.0,
        y: 0.0,
        z: 0.0,
    };
    /// Unit vector along x.
    pub const X: Vec3 = Vec3 {
        x: 1.0,
        y: 0.0,
        z: 0.0,
    };
    /// Unit vector along y.
    pub const Y: Vec3 = Vec3 {
        x: 0.0,
        y: 1.0,
        z: 0.0,
    };
    /// Unit vector along z.
    pub const Z: Vec3 = Vec3 {
        x: 0.0,
        y: 0.0,
        z: 1.0,
    };

    /// Build from components.
    pub const fn new(x: f64, y: f64, z: f64) -> Self {
        Self { x, y, z }
    }
    /// Build from an array `[x, y, z]`.
    pub const fn from_array(a: [f64; 3]) -> Self {
        Self {
            x: a[0],
            y: a[1],
            z: a[2],
        }
    }
    /// Components as an array `[x, y, z]`.
    pub const fn to_array(self) -> [f64; 3] {
        [self.x, self.y, self.z]
    }
    /// Dot product.
    pub fn dot(self, o: Vec3) -> f64 {
        self.x * o.x + self.y * o.y + self.z * o.z
    }
    /// Cross product `self × o` (right-handed).
    pub fn cross(self, o: Vec3) -> Vec3 {
        Vec3::new(
            self.y * o.z - self.z * o.y,
            self.z * o.x - self.x * o.z,
            self.x * o.y - self.y * o.x,
        )
    }
    /// Euclidean norm.
    pub fn norm(self) -> f64 {
        self.dot(self).sqrt()
    }
    /// Squared Euclidean norm.
    pub fn norm_squared(self) -> f64 {
        self.dot(self)
    }
    /// Unit vector in the same direction; the zero vector is returned unchanged.
    pub fn normalized(self) -> Vec3 {
        let n = self.norm();
        if n > 0.0 { self / n } else { self }
    }
    /// Multiply by a scalar.
    pub fn scale(self, s: f64) -> Vec3 {
        Vec3::new(self.x * s, self.y * s, self.z * s)
    }
    /// Component-wise product.
    pub fn hadamard(self, o: Vec3) -> Vec3 {
        Vec3::new(self.x * o.x, self.y * o.y, self.z * o.z)
    }
    /// Skew-symmetric cross-product matrix `[self×]`, so that `skew(a) * b = a × b`.
    pub fn skew(self) -> Mat3 {
        Mat3::from_rows([
            [0.0, -self.z, self.y],
            [self.z, 0.0, -self.x],
            [-self.y, self.x, 0.0],
        ])
    }
    /// True if every component is finite.
    pub fn is_finite(self) -> bool {
        self.x.is_finite() && self.y.is_finite() && self.z.is_finite()
    }
}

impl From<[f64; 3]> for Vec3 {
    fn from(a: [f64; 3]) -> Self {
        Vec3::from_array(a)
    }
}
impl From<Vec3> for [f64; 3] {
    fn from(v: Vec3) -> Self {
        v.to_array()
    }
}
impl Add for Vec3 {
    type Output = Vec3;
    fn add(self, o: Vec3) -> Vec3 {
        Vec3::new(self.x + o.x, self.y + o.y, self.z + o.z)
    }
}
impl Sub for Vec3 {
    type Output = Vec3;
    fn sub(self, o: Vec3) -> Vec3 {
        Vec3::new(self.x - o.x, self.y - o.y, self.z - o.z)
    }
}
impl Neg for Vec3 {
    type Output = Vec3;
    fn neg(self) -> Vec3 {
        Vec3::new(-self.x, -self.y, -self.z)
    }
}
impl Mul<f64> for Vec3 {
    type Output = Vec3;
    fn mul(self, s: f64) -> Vec3 {
        self.scale(s)
    }
}
impl Mul<Vec3> for f64 {
    type Output = Vec3;
    fn mul(self, v: Vec3) -> Vec3 {
        v.scale(self)
    }
}
impl Div<f64> for Vec3 {
    type Output = Vec3;
    fn div(self, s: f64) -> Vec3 {
        Vec3::new(self.x / s, self.y / s, self.z / s)
    }
}
impl AddAssign for Vec3 {
    fn add_assign(&mut self, o: Vec3) {
        *self = *self + o;
    }
}
impl SubAssign for Vec3 {
    fn sub_assign(&mut self, o: Vec3) {
        *self = *self - o;
    }
}
impl MulAssign<f64> for Vec3 {
    fn mul_assign(&mut self, s: f64) {
        *self = *self * s;
    }
}
impl Index<usize> for Vec3 {
    type Output = f64;
    fn index(&self, i: usize) -> &f64 {
        match i {
            0 => &self.x,
            1 => &self.y,
            2 => &self.z,
            _ => panic!("Vec3 index {i} out of range"),
        }
    }
}
impl IndexMut<usize> for Vec3 {
    fn index_mut(&mut self, i: usize) -> &mut f64 {
        match i {
            0 => &mut self.x,
            1 => &mut self.y,
            2 => &mut self.z,
            _ => panic!("Vec3 index {i} out of range"),
        }
    }
}

/// A 3×3 matrix stored row-major: `m[row][col]`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Mat3 {
    /// Rows of the matrix.
    pub m: [[f64; 3]; 3],
}

impl Mat3 {
    /// The identity matrix.
    pub const IDENTITY: Mat3 = Mat3 {
        m: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
    };
    /// The zero matrix.
    pub const ZERO: Mat3 = Mat3 { m: [[0.0; 3]; 3] };

    /// Build from rows.
    pub const fn from_rows(m: [[f64; 3]; 3]) -> Self {
        Self { m }
    }
    /// Build from three row vectors.
    pub fn from_row_vecs(r0: Vec3, r1: Vec3, r2: Vec3) -> Self {
        Self::from_rows([r0.to_array(), r1.to_array(), r2.to_array()])
    }
    /// Build from three column vectors.
    pub fn from_col_vecs(c0: Vec3, c1: Vec3, c2: Vec3) -> Self {
        Self::from_row_vecs(c0, c1, c2).transpose()
    }
    /// Diagonal matrix.
    pub fn diag(d: Vec3) -> Self {
        Self::from_rows([[d.x, 0.0, 0.0], [0.0, d.y, 0.0], [0.0, 0.0, d.z]])
    }
    /// Row `i` as a vector.
    pub fn row(&self, i: usize) -> Vec3 {
        Vec3::from_array(self.m[i])
    }
    /// Column `j` as a vector.
    pub fn col(&self, j: usize) -> Vec3 {
        Vec3::new(self.m[0][j], self.m[1][j], self.m[2][j])
    }
    /// Transpose (the inverse of a rotation matrix).
    pub fn transpose(&self) -> Mat3 {
        let m = &self.m;
        Mat3::from_rows([
            [m[0][0], m[1][0], m[2][0]],
            [m[0][1], m[1][1], m[2][1]],
            [m[0][2], m[1][2], m[2][2]],
        ])
    }
    /// Determinant.
    pub fn det(&self) -> f64 {
        self.row(0).dot(self.row(1).cross(self.row(2)))
    }
    /// Inverse, or `None` if the matrix is singular (|det| below 1e-300).
    pub fn inverse(&self) -> Option<Mat3> {
        let (r0, r1, r2) = (self.row(0), self.row(1), self.row(2));
        let det = r0.dot(r1.cross(r2));
        if det.abs() < 1e-300 {
            return None;
        }
        // Columns of the inverse are the cross products of the rows, divided by det.
        Some(Mat3::from_col_vecs(r1.cross(r2), r2.cross(r0), r0.cross(r1)) * (1.0 / det))
    }
    /// Trace.
    pub fn trace(&self) -> f64 {
        self.m[0][0] + self.m[1][1] + self.m[2][2]
    }
    /// Matrix–vector product.
    pub fn mul_vec(&self, v: Vec3) -> Vec3 {
        Vec3::new(self.row(0).dot(v), self.row(1).dot(v), self.row(2).dot(v))
    }
    /// Transpose times vector, `selfᵀ v`, without forming the transpose.
    pub fn tmul_vec(&self, v: Vec3) -> Vec3 {
        self.col(0).dot(v) * Vec3::X + self.col(1).dot(v) * Vec3::Y + self.col(2).dot(v) * Vec3::Z
    }
    /// Matrix product `self * o`.
    pub fn mul_mat(&self, o: &Mat3) -> Mat3 {
        let mut r = [[0.0; 3]; 3];
        for (i, ri) in r.iter_mut().enumerate() {
            for (j, rij) in ri.iter_mut().enumerate() {
                *rij =
                    self.m[i][0] * o.m[0][j] + self.m[i][1] * o.m[1][j] + self.m[i][2] * o.m[2][j];
            }
        }
        Mat3::from_rows(r)
    }
    /// Elementary rotation of the *frame* about x by `a` (rad): components in the rotated frame
    /// are `rot_x(a) * v`.
    pub fn rot_x(a: f64) -> Mat3 {
        let (s, c) = a.sin_cos();
        Mat3::from_rows([[1.0, 0.0, 0.0], [0.0, c, s], [0.0, -s, c]])
    }
    /// Elementary frame rotation about y by `a` (rad).
    pub fn rot_y(a: f64) -> Mat3 {
        let (s, c) = a.sin_cos();
        Mat3::from_rows([[c, 0.0, -s], [0.0, 1.0, 0.0], [s, 0.0, c]])
    }
    /// Elementary frame rotation about z by `a` (rad).
    pub fn rot_z(a: f64) -> Mat3 {
        let (s, c) = a.sin_cos();
        Mat3::from_rows([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])
    }
    /// `C_bn` from 3-2-1 Euler angles (rad): maps reference (e.g. NED) components to body
    /// components. `C_bn = rot_x(φ)·rot_y(θ)·rot_z(ψ)`.
    pub fn from_euler_321(phi: f64, theta: f64, psi: f64) -> Mat3 {
        Mat3::rot_x(phi)
            .mul_mat(&Mat3::rot_y(theta))
            .mul_mat(&Mat3::rot_z(psi))
    }
    /// 3-2-1 Euler angles `(φ, θ, ψ)` in rad from `C_bn` (reference → body). θ ∈ [−π/2, π/2],
    /// φ, ψ ∈ (−π, π]. At θ = ±π/2 the roll is set to 0 and the whole rotation put in ψ.
    pub fn to_euler_321(&self) -> (f64, f64, f64) {
        let m = &self.m;
        let s_theta = (-m[0][2]).clamp(-1.0, 1.0);
        let theta = s_theta.asin();
        if (1.0 - s_theta.abs()) < 1e-12 {
            // Gimbal lock: only ψ − sign·φ is observable.
            let psi = (-m[1][0]).atan2(m[1][1]);
            return (0.0, theta, psi);
        }
        let phi = m[1][2].atan2(m[2][2]);
        let psi = m[0][1].atan2(m[0][0]);
        (phi, theta, psi)
    }
    /// Re-orthonormalise a nearly orthogonal matrix (one symmetric correction step,
    /// `C ← C − ½ C (CᵀC − I)`), for DCM integration drift.
    pub fn orthonormalized(&self) -> Mat3 {
        let e = self.transpose().mul_mat(self) - Mat3::IDENTITY;
        *self - self.mul_mat(&e) * 0.5
    }
}

impl Mul<Vec3> for Mat3 {
    type Output = Vec3;
    fn mul(self, v: Vec3) -> Vec3 {
        self.mul_vec(v)
    }
}
impl Mul<Mat3> for Mat3 {
    type Output = Mat3;
    fn mul(self, o: Mat3) -> Mat3 {
        self.mul_mat(&o)
    }
}
impl Mul<f64> for Mat3 {
    type Output = Mat3;
    fn mul(self, s: f64) -> Mat3 {
        let mut r = self;
        for row in r.m.iter_mut() {
            for x in row.iter_mut() {
                *x *= s;
            }
        }
        r
    }
}
impl Add for Mat3 {
    type Output = Mat3;
    fn add(self, o: Mat3) -> Mat3 {
        let mut r = self;
        for i in 0..3 {
            for j in 0..3 {
                r.m[i][j] += o.m[i][j];
            }
        }
        r
    }
}
impl Sub for Mat3 {
    type Output = Mat3;
    fn sub(self, o: Mat3) -> Mat3 {
        self + o * -1.0
    }
}

/// A quaternion `w + x i + y j + z k` (Hamilton convention, scalar first).
///
/// `Default` is the identity rotation `[1, 0, 0, 0]` (not the zero quaternion).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quat {
    /// Scalar part.
    pub w: f64,
    /// i component.
    pub x: f64,
    /// j component.
    pub y: f64,
    /// k component.
    pub z: f64,
}

impl Default for Quat {
    fn default() -> Self {
        Quat::IDENTITY
    }
}

impl Quat {
    /// The identity rotation.
    pub const IDENTITY: Quat = Quat {
        w: 1.0,
        x: 0.0,
        y: 0.0,
        z: 0.0,
    };

    /// Build from components (scalar first).
    pub const fn new(w: f64, x: f64, y: f64, z: f64) -> Self {
        Self { w, x, y, z }
    }
    /// Components as `[w, x, y, z]`.
    pub const fn to_array(self) -> [f64; 4] {
        [self.w, self.x, self.y, self.z]
    }
    /// Build from `[w, x, y, z]`.
    pub const fn from_array(a: [f64; 4]) -> Self {
        Self {
            w: a[0],
            x: a[1],
            y: a[2],
            z: a[3],
        }
    }
    /// Pure quaternion `[0, v]`.
    pub fn pure(v: Vec3) -> Self {
        Self::new(0.0, v.x, v.y, v.z)
    }
    /// Vector part.
    pub fn vec(self) -> Vec3 {
        Vec3::new(self.x, self.y, self.z)
    }
    /// Rotation by `angle` (rad) about the unit `axis` (right-hand rule), i.e. the quaternion
    /// `q_ab` of a frame `b` obtained by rotating `a` about `axis` by `angle`.
    pub fn from_axis_angle(axis: Vec3, angle: f64) -> Self {
        let (s, c) = (0.5 * angle).sin_cos();
        let a = axis.normalized();
        Self::new(c, a.x * s, a.y * s, a.z * s)
    }
    /// Hamilton product `self ⊗ o`.
    pub fn mul_quat(self, o: Quat) -> Quat {
        Quat::new(
            self.w * o.w - self.x * o.x - self.y * o.y - self.z * o.z,
            self.w * o.x + self.x * o.w + self.y * o.z - self.z * o.y,
            self.w * o.y - self.x * o.z + self.y * o.w + self.z * o.x,
            self.w * o.z + self.x * o.y - self.y * o.x + self.z * o.w,
        )
    }
    /// Conjugate (the inverse rotation for a unit quaternion).
    pub fn conj(self) -> Quat {
        Quat::new(self.w, -self.x, -self.y, -self.z)
    }
    /// Norm.
    pub fn norm(self) -> f64 {
        (self.w * self.w + self.x * self.x + self.y * self.y + self.z * self.z).sqrt()
    }
    /// Unit quaternion in the same direction, with the sign chosen so that `w ≥ 0`.
    /// A zero quaternion gives the identity.
    pub fn normalized(self) -> Quat {
        let n = self.norm();
        if n == 0.0 || !n.is_finite() {
            return Quat::IDENTITY;
        }
        let s = if self.w < 0.0 { -1.0 / n } else { 1.0 / n };
        Quat::new(self.w * s, self.x * s, self.y * s, self.z * s)
    }
    /// Unit quaternion in the same direction, keeping the sign (use inside integrators, where
    /// flipping the sign would make the state discontinuous).
    pub fn normalized_keep_sign(self) -> Quat {
        let n = self.norm();
        if n == 0.0 || !n.is_finite() {
            return Quat::IDENTITY;
        }
        let s = 1.0 / n;
        Quat::new(self.w * s, self.x * s, self.y * s, self.z * s)
    }
    /// Scale every component.
    pub fn scale(self, s: f64) -> Quat {
        Quat::new(self.w * s, self.x * s, self.y * s, self.z * s)
    }
    /// Component-wise sum (same as the `+` operator; kept as a method for call sites that
    /// integrate `q.add(q̇.scale(Δt))`).
    #[allow(clippy::should_implement_trait)]
    pub fn add(self, o: Quat) -> Quat {
        Quat::new(self.w + o.w, self.x + o.x, self.y + o.y, self.z + o.z)
    }
    /// Direction cosine matrix `C_ab` of `q_ab` (maps `b` components to `a` components).
    pub fn to_dcm(self) -> Mat3 {
        let Quat { w, x, y, z } = self;
        Mat3::from_rows([
            [
                w * w + x * x - y * y - z * z,
                2.0 * (x * y - w * z),
                2.0 * (x * z + w * y),
            ],
            [
                2.0 * (x * y + w * z),
                w * w - x * x + y * y - z * z,
                2.0 * (y * z - w * x),
            ],
            [
                2.0 * (x * z - w * y),
                2.0 * (y * z + w * x),
                w * w - x * x - y * y + z * z,
            ],
        ])
    }
    /// Quaternion `q_ab` from a rotation matrix `C_ab` (Shepperd's method; result has `w ≥ 0`).
    pub fn from_dcm(c: &Mat3) -> Quat {
        let m = &c.m;
        let tr = c.trace();
        let q = if tr >= m[0][0] && tr >= m[1][1] && tr >= m[2][2] {
            let w = 0.5 * (1.0 + tr).max(0.0).sqrt();
            let f = 0.25 / w;
            Quat::new(
                w,
                (m[2][1] - m[1][2]) * f,
                (m[0][2] - m[2][0]) * f,
                (m[1][0] - m[0][1]) * f,
            )
        } else if m[0][0] >= m[1][1] && m[0][0] >= m[2][2] {
            let x = 0.5 * (1.0 + 2.0 * m[0][0] - tr).max(0.0).sqrt();
            let f = 0.25 / x;
            Quat::new(
                (m[2][1] - m[1][2]) * f,
                x,
                (m[0][1] + m[1][0]) * f,
                (m[0][2] + m[2][0]) * f,
            )
        } else if m[1][1] >= m[2][2] {
            let y = 0.5 * (1.0 + 2.0 * m[1][1] - tr).max(0.0).sqrt();
            let f = 0.25 / y;
            Quat::new(
                (m[0][2] - m[2][0]) * f,
                (m[0][1] + m[1][0]) * f,
                y,
                (m[1][2] + m[2][1]) * f,
            )
        } else {
            let z = 0.5 * (1.0 + 2.0 * m[2][2] - tr).max(0.0).sqrt();
            let f = 0.25 / z;
            Quat::new(
                (m[1][0] - m[0][1]) * f,
                (m[0][2] + m[2][0]) * f,
                (m[1][2] + m[2][1]) * f,
                z,
            )
        };
        q.normalized()
    }
    /// `q_nb` (body → NED, so `to_dcm()` is `C_nb`) from 3-2-1 Euler angles (rad).
    pub fn from_euler_321(phi: f64, theta: f64, psi: f64) -> Quat {
        let (sf, cf) = (0.5 * phi).sin_cos();
        let (st, ct) = (0.5 * theta).sin_cos();
        let (sp, cp) = (0.5 * psi).sin_cos();
        Quat::new(
            cf * ct * cp + sf * st * sp,
            sf * ct * cp - cf * st * sp,
            cf * st * cp + sf * ct * sp,
            cf * ct * sp - sf * st * cp,
        )
        .normalized()
    }
    /// 3-2-1 Euler angles `(φ, θ, ψ)` (rad) of `q_nb`. θ is clamped to [−π/2, π/2].
    pub fn to_euler_321(self) -> (f64, f64, f64) {
        let Quat { w, x, y, z } = self.normalized_keep_sign();
        let s_theta = (2.0 * (w * y - x * z)).clamp(-1.0, 1.0);
        let theta = s_theta.asin();
        if (1.0 - s_theta.abs()) < 1e-12 {
            // Gimbal lock: put the rotation into ψ, roll = 0.
            let psi = (2.0 * (w * z - x * y)).atan2(1.0 - 2.0 * (x * x + z * z));
            return (0.0, theta, psi);
        }
        let phi = (2.0 * (w * x + y * z)).atan2(1.0 - 2.0 * (x * x + y * y));
        let psi = (2.0 * (w * z + x * y)).atan2(1.0 - 2.0 * (y * y + z * z));
        (phi, theta, psi)
    }
    /// Rotate a vector: `v_a = C_ab v_b` for `self = q_ab`.
    pub fn rotate(self, v: Vec3) -> Vec3 {
        // v + 2 w (u × v) + 2 u × (u × v), u = vector part
        let u = self.vec();
        let t = u.cross(v) * 2.0;
        v + t * self.w + u.cross(t)
    }
    /// Inverse rotation: `v_b = C_abᵀ v_a` for `self = q_ab`.
    pub fn rotate_inv(self, v: Vec3) -> Vec3 {
        self.conj().rotate(v)
    }
    /// Kinematic derivative `q̇_ab = ½ q_ab ⊗ [0, ω_ab^b]` (1/s), with `ω` the angular velocity of
    /// `b` relative to `a` in `b` components (rad/s).
    pub fn derivative(self, omega_b: Vec3) -> Quat {
        self.mul_quat(Quat::pure(omega_b)).scale(0.5)
    }
}

/// Component-wise sum (for integrating `q + q̇ Δt`).
impl Add for Quat {
    type Output = Quat;
    fn add(self, o: Quat) -> Quat {
        Quat::add(self, o)
    }
}

/// Scale every component.
impl Mul<f64> for Quat {
    type Output = Quat;
    fn mul(self, s: f64) -> Quat {
        self.scale(s)
    }
}

impl Mul for Quat {
    type Output = Quat;
    fn mul(self, o: Quat) -> Quat {
        self.mul_quat(o)
    }
}

/// Wrap an angle (rad) into (−π, π].
///
/// An angle already in (−π, π] comes back unchanged, bit for bit: the remainder `a % 2π` is
/// exact, and 2π is added or subtracted only to an angle outside the interval.
#[inline]
pub fn wrap_pi(a: f64) -> f64 {
    use core::f64::consts::{PI, TAU};
    let mut r = a % TAU;
    if r > PI {
        r -= TAU;
    } else if r <= -PI {
        r += TAU;
    }
    r
}

/// Wrap an angle (rad) into [0, 2π).
pub fn wrap_2pi(a: f64) -> f64 {
    let r = a.rem_euclid(core::f64::consts::TAU);
    if r >= core::f64::consts::TAU { 0.0 } else { r }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol
    }

    fn mat_close(a: &Mat3, b: &Mat3, tol: f64) -> bool {
        (0..3).all(|i| (0..3).all(|j| close(a.m[i][j], b.m[i][j], tol)))
    }

    #[test]
    fn vector_algebra() {
        let a = Vec3::new(1.0, 2.0, 3.0);
        let b = Vec3::new(-2.0, 0.5, 4.0);
        assert_eq!(a + b, Vec3::new(-1.0, 2.5, 7.0));
        assert_eq!(a - b, Vec3::new(3.0, 1.5, -1.0));
        assert_eq!(a.dot(b), -2.0 + 1.0 + 12.0);
        let c = a.cross(b);
        assert!(close(c.dot(a), 0.0, 1e-12) && close(c.dot(b), 0.0, 1e-12));
        assert_eq!(Vec3::X.cross(Vec3::Y), Vec3::Z);
        assert_eq!(a.skew() * b, c);
        assert!(close(Vec3::new(3.0, 4.0, 12.0).norm(), 13.0, 1e-15));
        assert_eq!(a[2], 3.0);
    }

    #[test]
    fn matrix_algebra() {
        let r = Mat3::from_euler_321(0.3, -0.2, 2.0);
        assert!(mat_close(&(r * r.transpose()), &Mat3::IDENTITY, 1e-15));
        assert!(close(r.det(), 1.0, 1e-14));
        let m = Mat3::from_rows([[2.0, 1.0, 0.0], [0.5, 3.0, 1.0], [0.0, -1.0, 4.0]]);
        let inv = m.inverse().unwrap();
        assert!(mat_close(&(m * inv), &Mat3::IDENTITY, 1e-14));
        let v = Vec3::new(0.1, -2.0, 3.0);
        assert!((m.transpose() * v - m.tmul_vec(v)).norm() < 1e-15);
        // rot_z(90°) expresses the x axis of the old frame as −y of the new one.
        let rz = Mat3::rot_z(core::f64::consts::FRAC_PI_2);
        assert!((rz * Vec3::X - Vec3::new(0.0, -1.0, 0.0)).norm() < 1e-15);
    }

    #[test]
    fn euler_round_trips() {
        for &(phi, theta, psi) in &[
            (0.1, 0.2, 0.3),
            (-2.5, 1.2, -3.0),
            (3.0, -1.5, 1.0),
            (0.0, 0.0, 0.0),
            (1.0, 0.0, -1.0),
        ] {
            let c = Mat3::from_euler_321(phi, theta, psi);
            let (p2, t2, s2) = c.to_euler_321();
            assert!(close(p2, phi, 1e-12) && close(t2, theta, 1e-12) && close(s2, psi, 1e-12));
            let q = Quat::from_euler_321(phi, theta, psi);
            // q_nb.to_dcm() = C_nb = C_bnᵀ
            assert!(mat_close(&q.to_dcm(), &c.transpose(), 1e-14));
            let (p3, t3, s3) = q.to_euler_321();
            assert!(close(p3, phi, 1e-12) && close(t3, theta, 1e-12) && close(s3, psi, 1e-12));
            let q2 = Quat::from_dcm(&c.transpose());
            assert!(
                (q2.to_array()
                    .iter()
                    .zip(q.to_array())
                    .all(|(a, b)| close(*a, b, 1e-14)))
            );
        }
        let q = Quat::from_euler_321(0.7, core::f64::consts::FRAC_PI_2, 0.2);
        let (_, t, _) = q.to_euler_321();
        assert!(close(t, core::f64::consts::FRAC_PI_2, 1e-6));
    }

    #[test]
    fn quaternion_product_composes_rotations() {
        let qa = Quat::from_euler_321(0.2, 0.1, 0.5);
        let qb = Quat::from_axis_angle(Vec3::new(1.0, 1.0, 0.0), 0.7);
        let c = (qa * qb).to_dcm();
        assert!(mat_close(&c, &(qa.to_dcm() * qb.to_dcm()), 1e-14));
        let v = Vec3::new(1.0, -3.0, 0.5);
        assert!((qa.rotate(v) - qa.to_dcm() * v).norm() < 1e-14);
        assert!((qa.rotate_inv(qa.rotate(v)) - v).norm() < 1e-14);
        // Yaw by +90°: body x points east.
        let q = Quat::from_euler_321(0.0, 0.0, core::f64::consts::FRAC_PI_2);
        assert!((q.rotate(Vec3::X) - Vec3::Y).norm() < 1e-15);
        let n = Quat::new(2.0, 0.0, 0.0, 0.0).normalized();
        assert_eq!(n, Quat::IDENTITY);
        assert_eq!(Quat::default(), Quat::IDENTITY);
    }

    #[test]
    fn quaternion_derivative_matches_rotation() {
        // Integrate a constant body rate with small Euler steps and compare with the closed form.
        let w = Vec3::new(0.1, -0.2, 0.3);
        let mut q = Quat::IDENTITY;
        let dt = 1e-5;
        for _ in 0..100_000 {
            q = (q + q.derivative(w) * dt).normalized_keep_sign();
        }
        let exact = Quat::from_axis_angle(w, w.norm() * 1.0);
        for (a, b) in q.to_array().iter().zip(exact.to_array()) {
            assert!(close(*a, b, 1e-5));
        }
    }

    #[test]
    fn wrapping() {
        assert!(close(
            wrap_pi(3.0 * core::f64::consts::PI),
            core::f64::consts::PI,
            1e-12
        ));
        assert!(close(wrap_pi(-0.1), -0.1, 1e-15));
        assert!(close(wrap_2pi(-0.1), core::f64::consts::TAU - 0.1, 1e-15));
        // Inside (−π, π] the angle is returned exactly, also tiny negative ones (adding and
        // subtracting 2π would round −1e-20 to 0), and the ends map into the interval.
        use core::f64::consts::PI;
        for a in [-1e-20, -3.0, -PI + 1e-15, 0.0, 1e-300, 3.0, PI] {
            assert_eq!(wrap_pi(a).to_bits(), a.to_bits(), "{a}");
        }
        assert_eq!(wrap_pi(-PI), PI);
        assert!(close(wrap_pi(-3.0 * PI - 0.5), PI - 0.5, 1e-12));
        assert!(close(wrap_pi(7.0), 7.0 - 2.0 * PI, 1e-15));
    }
}
