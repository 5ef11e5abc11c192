//! A static curve placed by a rigid motion: `x -> at + e^{i angle} x`.

use crate::scalar::Cx;
use crate::shape::{BoundarySamples, Curve};

/// A curve moved rigidly to `at + e^{i angle} x`.
#[derive(Clone, Copy, Debug)]
pub struct Placed<'a> {
    /// The curve, in its own coordinates.
    pub curve: &'a Curve,
    /// Where its coordinates' origin goes.
    pub at: Cx<f64>,
    /// Its rotation.
    pub angle: f64,
}

impl<'a> Placed<'a> {
    /// The curve where it is.
    pub fn fixed(curve: &'a Curve) -> Self {
        Placed {
            curve,
            at: Cx::zero(),
            angle: 0.0,
        }
    }

    /// Number of samples the curve was given by.
    pub fn len(&self) -> usize {
        self.curve.len()
    }

    /// True if the curve has no samples (never).
    pub fn is_empty(&self) -> bool {
        self.curve.is_empty()
    }

    fn moved(&self, mut b: BoundarySamples) -> BoundarySamples {
        if self.angle == 0.0 && self.at == Cx::zero() {
            return b;
        }
        let rot = Cx::cis(self.angle);
        for j in 0..b.len() {
            b.x[j] = self.at + rot * b.x[j];
            b.dx[j] = rot * b.dx[j];
            b.ddx[j] = rot * b.ddx[j];
        }
        if let Some(a) = b.anchors.as_mut() {
            for (_, off) in a.iter_mut() {
                *off = rot * *off;
            }
        }
        b
    }

    /// [`Curve::samples`], placed.
    pub fn samples(&self, n: usize) -> BoundarySamples {
        self.moved(self.curve.samples(n))
    }

    /// [`Curve::samples_at`], placed.
    pub fn samples_at(&self, t: &[f64]) -> Option<BoundarySamples> {
        self.curve.samples_at(t).map(|b| self.moved(b))
    }
}
