//! Small fixed-size vector and rotation helpers (no allocation, no dependencies).

#![forbid(unsafe_code)]

/// A 3-vector `[x, y, z]`.
pub type V3 = [f64; 3];

/// `a + b`.
pub fn add(a: V3, b: V3) -> V3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

/// `a - b`.
pub fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// `k · a`.
pub fn scale(a: V3, k: f64) -> V3 {
    [a[0] * k, a[1] * k, a[2] * k]
}

/// Dot product.
pub fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// Cross product `a × b`.
pub fn cross(a: V3, b: V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Direction-cosine matrix from the runway frame to body axes, 3-2-1 (ψ, θ, φ) sequence
/// (Stevens, Lewis & Johnson 2015, eq. 1.3-20): `v_body = C · v_runway`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dcm(pub [[f64; 3]; 3]);

impl Dcm {
    /// Build from roll φ, pitch θ, yaw ψ (rad) relative to the runway frame.
    pub fn from_euler(phi: f64, theta: f64, psi: f64) -> Self {
        let (sf, cf) = phi.sin_cos();
        let (st, ct) = theta.sin_cos();
        let (sp, cp) = psi.sin_cos();
        Dcm([
            [ct * cp, ct * sp, -st],
            [sf * st * cp - cf * sp, sf * st * sp + cf * cp, sf * ct],
            [cf * st * cp + sf * sp, cf * st * sp - sf * cp, cf * ct],
        ])
    }

    /// Runway-frame vector to body axes.
    pub fn to_body(&self, v: V3) -> V3 {
        let m = &self.0;
        [
            m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2],
            m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2],
            m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2],
        ]
    }

    /// Body-axes vector to the runway frame (transpose).
    pub fn to_runway(&self, v: V3) -> V3 {
        let m = &self.0;
        [
            m[0][0] * v[0] + m[1][0] * v[1] + m[2][0] * v[2],
            m[0][1] * v[0] + m[1][1] * v[1] + m[2][1] * v[2],
            m[0][2] * v[0] + m[1][2] * v[1] + m[2][2] * v[2],
        ]
    }
}

/// Euler-angle rates (φ̇, θ̇, ψ̇) from body rates (p, q, r), 3-2-1 sequence
/// (Stevens, Lewis & Johnson 2015, eq. 1.4-4). Singular at θ = ±90°, clamped there.
pub fn euler_rates(euler: V3, pqr: V3) -> V3 {
    let (sf, cf) = euler[0].sin_cos();
    let ct = euler[1].cos().abs().max(1e-6).copysign(euler[1].cos());
    let tt = euler[1].sin() / ct;
    let [p, q, r] = pqr;
    [
        p + (q * sf + r * cf) * tt,
        q * cf - r * sf,
        (q * sf + r * cf) / ct,
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dcm_round_trip_and_pitch_sign() {
        let c = Dcm::from_euler(0.1, 0.2, -0.3);
        let v = [1.0, -2.0, 3.0];
        let back = c.to_runway(c.to_body(v));
        for i in 0..3 {
            assert!((back[i] - v[i]).abs() < 1e-12);
        }
        // nose up: body x axis points up (negative runway z)
        let c = Dcm::from_euler(0.0, 0.1, 0.0);
        assert!(c.to_runway([1.0, 0.0, 0.0])[2] < 0.0);
    }
}
