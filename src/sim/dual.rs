//! Forward-mode dual numbers with K derivative parts, v + Σ d_k ε_k (ε_j ε_k = 0): the
//! simulator differentiates the mass matrix's coefficient matrix C(z) with respect to its
//! seven configuration scalars in one pass (model::arm::mass). Fixed size, `Copy`, no allocation.

use crate::model::arm::mass::MassScalar;
use std::ops::{Add, Mul, Neg, Sub};

/// A dual number with K derivative parts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DualV<const K: usize> {
    /// Value.
    pub v: f64,
    /// Partial derivatives.
    pub d: [f64; K],
}

impl<const K: usize> DualV<K> {
    /// The variable x with derivative part e_k (seed of the k-th independent variable).
    pub fn var(x: f64, k: usize) -> DualV<K> {
        let mut d = [0.0; K];
        d[k] = 1.0;
        DualV { v: x, d }
    }

    /// self · a for a constant a.
    #[inline]
    pub fn scale(self, a: f64) -> DualV<K> {
        DualV {
            v: self.v * a,
            d: self.d.map(|x| x * a),
        }
    }
}

impl<const K: usize> Add for DualV<K> {
    type Output = DualV<K>;
    #[inline]
    fn add(self, o: DualV<K>) -> DualV<K> {
        DualV {
            v: self.v + o.v,
            d: std::array::from_fn(|k| self.d[k] + o.d[k]),
        }
    }
}

impl<const K: usize> Sub for DualV<K> {
    type Output = DualV<K>;
    #[inline]
    fn sub(self, o: DualV<K>) -> DualV<K> {
        DualV {
            v: self.v - o.v,
            d: std::array::from_fn(|k| self.d[k] - o.d[k]),
        }
    }
}

impl<const K: usize> Mul for DualV<K> {
    type Output = DualV<K>;
    #[allow(
        clippy::suspicious_arithmetic_impl,
        reason = "the product rule (a + a'ε)(b + b'ε) = ab + (a'b + ab')ε adds inside a product"
    )]
    #[inline]
    fn mul(self, o: DualV<K>) -> DualV<K> {
        DualV {
            v: self.v * o.v,
            d: std::array::from_fn(|k| self.d[k] * o.v + self.v * o.d[k]),
        }
    }
}

impl<const K: usize> Neg for DualV<K> {
    type Output = DualV<K>;
    #[inline]
    fn neg(self) -> DualV<K> {
        self.scale(-1.0)
    }
}

impl<const K: usize> MassScalar for DualV<K> {
    fn cst(x: f64) -> DualV<K> {
        DualV { v: x, d: [0.0; K] }
    }
    fn sin_cos(self) -> (DualV<K>, DualV<K>) {
        let (s, c) = self.v.sin_cos();
        (
            DualV {
                v: s,
                d: self.d.map(|x| c * x),
            },
            DualV {
                v: c,
                d: self.d.map(|x| -s * x),
            },
        )
    }
    fn is_zero(self) -> bool {
        self.v == 0.0 && self.d.iter().all(|x| *x == 0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// d/dx and d/dy of f(x, y) = x² sin y − y at (0.7, −1.3) against the analytic partials
    /// (2x sin y, x² cos y − 1); exact up to a few ulps (tolerance 1e-15).
    #[test]
    fn partials_match_analytic() {
        let (x, y) = (0.7, -1.3);
        let dx = DualV::<2>::var(x, 0);
        let dy = DualV::<2>::var(y, 1);
        let (s, _) = dy.sin_cos();
        let f = dx * dx * s - dy;
        assert!((f.v - (x * x * y.sin() - y)).abs() < 1e-15);
        assert!((f.d[0] - 2.0 * x * y.sin()).abs() < 1e-15);
        assert!((f.d[1] - (x * x * y.cos() - 1.0)).abs() < 1e-15);
    }
}
