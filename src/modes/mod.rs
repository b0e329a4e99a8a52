//! `drumline modes`: natural frequencies and mode shapes of the discrete model, linearised
//! about its static state at a frozen length (`compute_at`), beside the continuum's.

pub mod sweep;

use crate::config::{Case, Dimension, Motion, Tension};
use crate::model::CableModel;
use crate::problem::{JacobianBlocks, SecondOrderProblem};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;
use std::fmt::Write;

/// Axial (`u`) or transverse (`v`, `w`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ModeKind {
    /// In `v` or `w`.
    Transverse,
    /// In `u`.
    Axial,
}

/// One natural mode.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Mode {
    /// Natural frequency \[Hz\].
    pub frequency_hz: f64,
    /// Axial or transverse.
    pub kind: ModeKind,
    /// `k`: this is the `k`-th mode of its component (`u`, `v` or `w`).
    pub order: usize,
    /// The continuum value of the `k`-th mode of this kind, where a closed form exists.
    pub continuum_hz: Option<f64>,
    /// Nodal values in the order of `q`, scaled to a largest entry of `+1`.
    pub shape: Vec<f64>,
}

/// The modes of one case, lowest first.
#[derive(Debug, Clone, PartialEq)]
pub struct Modes {
    /// The case's title.
    pub title: String,
    /// Number of elements of the model.
    pub elements: usize,
    /// The cable length `l0` \[m\] at which the modes are taken.
    pub length: f64,
    /// `coordinates[i]`: what entry `i` of a shape is (e.g. `v at node 3 (x/l = 0.1875)`).
    pub coordinates: Vec<String>,
    /// The modes, lowest frequency first.
    pub modes: Vec<Mode>,
    /// What was left out or approximated (frozen motion, symmetrised stiffness, ...).
    pub notes: Vec<String>,
}

/// The `modes.json` layout: parallel arrays, one entry per mode.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModesJson {
    /// [`Modes::title`].
    pub title: String,
    /// [`Modes::elements`].
    pub elements: usize,
    /// [`Modes::length`] \[m\].
    pub length_m: f64,
    /// [`Mode::frequency_hz`] of each mode \[Hz\].
    pub frequencies_hz: Vec<f64>,
    /// [`Mode::kind`] of each mode.
    pub kind: Vec<ModeKind>,
    /// [`Mode::order`] of each mode.
    pub order: Vec<usize>,
    /// [`Mode::continuum_hz`] of each mode \[Hz\] (null: no closed form).
    pub continuum_hz: Vec<Option<f64>>,
    /// [`Modes::coordinates`].
    pub coordinates: Vec<String>,
    /// [`Mode::shape`] of each mode.
    pub shapes: Vec<Vec<f64>>,
    /// [`Modes::notes`].
    pub notes: Vec<String>,
}

/// Why the modes could not be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ModesError {
    /// The case describes no model (the reason).
    #[error("{0}")]
    Model(String),
    /// The mass matrix could not be `L D L^T`-factored.
    #[error("the mass matrix is not positive definite: {0}")]
    Mass(String),
    /// The symmetric eigen-solver did not converge.
    #[error("the eigen-solver failed: {0}")]
    Eigen(String),
}

/// The lowest `count` modes of `case` (all of them if `count` exceeds the unknowns).
pub fn compute(case: &Case, count: usize) -> Result<Modes, ModesError> {
    compute_at(case, count, case.cable.length)
}

/// The lowest `count` modes of `case` with `length` \[m\] deployed (the static state of
/// that length; `case.cable.length` is `l(0)`).
///
/// The model is linearised about its static configuration P (`q = p = 0`) and frozen at
/// that length: the axial motion is replaced by a fixed length, because the transport
/// terms of a moving cable (the gyroscopic `C` and the `-rho l'^2/l K2` stiffness) make
/// natural modes meaningless (the paper's introduction). What remains is the generalised
/// symmetric eigenproblem `K x = omega^2 M x` of the banded Jacobian blocks
/// ([`SecondOrderProblem::jacobian`], [`SecondOrderProblem::mass`]), `M` symmetric
/// positive definite, reduced to a standard one by the Cholesky factor `M = L L^T`:
/// `(L^-1 K L^-T) z = omega^2 z`, `x = L^-T z`, solved densely with faer (at most
/// `3 (n + 1)` unknowns). A fluid adds its added mass to `M`; its drag, quadratic in the
/// relative velocity, adds no stiffness in still water (a current's linearised drag would:
/// `K` is symmetrised and its damping `C` left out, which the output says). Each mode is
/// classified by the component holding most of its squared amplitude: `u` axial, `v` or
/// `w` transverse.
pub(crate) fn compute_at(case: &Case, count: usize, length: f64) -> Result<Modes, ModesError> {
    if case.end.condition == crate::config::EndCondition::Anchored {
        return Err(ModesError::Model(
            "an anchored line's modes would need its static catenary as the state to \
             linearise about; drumline modes linearises about P (not supported for \
             end.condition = \"anchored\")"
                .into(),
        ));
    }
    let mut notes = Vec::new();
    let mut frozen = case.clone();
    frozen.cable.length = length;
    if frozen.motion != Motion::Fixed {
        notes.push(format!(
            "the axial motion ({}) is frozen at l = {length} m: transport terms left out",
            crate::case::resolved::motion_text(&case.motion)
        ));
        frozen.motion = Motion::Fixed;
    }
    let case = &frozen;
    let model = CableModel::new(&frozen).map_err(|e| ModesError::Model(e.to_string()))?;
    let n = model.nq();
    let z = vec![0.0; n];
    let mut jac = JacobianBlocks::zeros(n, model.half_bandwidth());
    model.jacobian(0.0, &z, &z, &z, &mut jac);
    let m = jac.m.to_dense();
    let k = jac.k.to_dense();
    let asym = (0..n)
        .flat_map(|i| (0..n).map(move |j| (i, j)))
        .map(|(i, j)| (k[(i, j)] - k[(j, i)]).abs())
        .fold(0.0, f64::max);
    if asym > 1e-12 * jac.k.max_abs() {
        notes.push(format!(
            "K is not symmetric (largest |K - K^T| = {asym:.3e}): its symmetric part is used"
        ));
    }
    if jac.c.max_abs() > 0.0 {
        notes.push("the damping block C (linearised drag) is left out: undamped modes".into());
    }
    let sym = |a: &faer::Mat<f64>| faer::Mat::from_fn(n, n, |i, j| 0.5 * (a[(i, j)] + a[(j, i)]));
    let (m, k) = (sym(&m), sym(&k));
    let llt = m
        .llt(faer::Side::Lower)
        .map_err(|e| ModesError::Mass(format!("{e:?}")))?;
    let l = llt.L();
    // A = L^-1 K L^-T: solve L X = K, then L Y = X^T (A = Y^T = Y by symmetry).
    let mut x = k.clone();
    l.solve_lower_triangular_in_place(x.as_mut());
    let mut y = x.transpose().to_owned();
    l.solve_lower_triangular_in_place(y.as_mut());
    let a = sym(&y);
    let eig = a
        .self_adjoint_eigen(faer::Side::Lower)
        .map_err(|e| ModesError::Eigen(format!("{e:?}")))?;
    // x = L^-T z.
    let mut shapes = eig.U().to_owned();
    l.transpose()
        .solve_upper_triangular_in_place(shapes.as_mut());

    let layout = model.layout();
    let continuum = Continuum::of(case);
    let mut seen = [0usize; 3];
    let mut modes = Vec::new();
    for r in 0..n.min(count) {
        let lambda = eig.S()[r];
        let mut shape: Vec<f64> = (0..n).map(|i| shapes[(i, r)]).collect();
        let mut energy = [0.0; 3];
        for (i, s) in shape.iter().enumerate() {
            energy[layout.locate(i).1] += s * s;
        }
        let comp = (0..3)
            .max_by(|&a, &b| energy[a].total_cmp(&energy[b]))
            .unwrap_or(1);
        seen[comp] += 1;
        let kind = if comp == 0 {
            ModeKind::Axial
        } else {
            ModeKind::Transverse
        };
        normalise(&mut shape);
        modes.push(Mode {
            frequency_hz: lambda.max(0.0).sqrt() / (2.0 * PI),
            kind,
            order: seen[comp],
            continuum_hz: continuum.frequency_hz(kind, seen[comp]),
            shape,
        });
    }
    notes.extend(continuum.note());
    Ok(Modes {
        title: case.title.clone(),
        elements: case.model.elements,
        length: case.cable.length,
        coordinates: (0..n).map(|i| model.coordinate_name(i)).collect(),
        modes,
        notes,
    })
}

/// Scale to a largest entry of `+1` (a sign convention makes shapes comparable).
fn normalise(shape: &mut [f64]) {
    let big = shape
        .iter()
        .copied()
        .max_by(|a, b| a.abs().total_cmp(&b.abs()))
        .unwrap_or(1.0);
    if big != 0.0 {
        for s in shape.iter_mut() {
            *s /= big;
        }
    }
}

/// The continuum closed forms of a case, shown beside each frequency, for the mean static
/// tension `Hbar` and `kbar = k(Hbar)`:
/// - fixed (held) end: `f_k = (k / 2l) sqrt(S / rho_e)`, with `S = Hbar` (transverse) or
///   `Hbar + kbar` (axial) and `rho_e` the cable's mass per length plus the fluid's added
///   mass (transverse: the normal added mass; axial: the axial added mass,
///   `fluid.coefficients.axial_added_mass`, 0 by default);
/// - end free with the mass `m` (the flexible pendulum): `f_k = beta_k c / (2 pi l)`,
///   `beta_k` the `k`-th root of `beta tan(beta) = rho_e l / m`, `c = sqrt(S / rho_e)`.
///   Its first root gives the pendulum, `omega^2 ~ Hbar / (l (m + rho l / 3))`, close to
///   `g / l`, and the spring-mass `omega^2 ~ (Hbar + kbar) / (l (m + rho l / 3))`.
#[derive(Debug, Clone, Copy)]
struct Continuum {
    length: f64,
    rho: f64,
    added_mass: f64,
    /// The axial added mass (`fluid.coefficients.axial_added_mass`; 0 by default).
    axial_added_mass: f64,
    hbar: f64,
    kbar: f64,
    /// `None`: end held in that direction; `Some(m)`: free with the mass `m`.
    end_axial: Option<f64>,
    end_transverse: Option<f64>,
    axial_modelled: bool,
    gravity: f64,
}

impl Continuum {
    fn of(case: &Case) -> Self {
        let (l, rho, m) = (case.cable.length, case.cable.mass_per_length, case.end.mass);
        let hbar = match case.tension {
            Tension::Gravity => case.gravity * (m + rho * l / 2.0),
            Tension::Constant { value } => value,
        };
        let ea = case.cable.axial_stiffness;
        let (added_mass, axial_added_mass) = match (&case.fluid, case.cable.diameter) {
            (Some(f), Some(d)) => f.added_masses(d),
            _ => (0.0, 0.0),
        };
        let end = case.end.condition;
        let free = |c: usize| end.is_free(c).then_some(m);
        Self {
            length: l,
            rho,
            added_mass,
            axial_added_mass,
            hbar,
            kbar: ea * (1.0 + hbar / ea).powi(3),
            end_axial: free(0),
            end_transverse: free(1),
            axial_modelled: case.model.dimension != Dimension::One,
            gravity: case.gravity,
        }
    }

    fn frequency_hz(&self, kind: ModeKind, k: usize) -> Option<f64> {
        let (stiffness, rho_e, end) = match kind {
            ModeKind::Transverse => (self.hbar, self.rho + self.added_mass, self.end_transverse),
            ModeKind::Axial => (
                self.hbar + self.kbar,
                self.rho + self.axial_added_mass,
                self.end_axial,
            ),
        };
        if !(stiffness > 0.0 && rho_e > 0.0) {
            return None;
        }
        let c = (stiffness / rho_e).sqrt();
        let beta = match end {
            None => k as f64 * PI,
            Some(m) if m > 0.0 => root_beta_tan_beta(rho_e * self.length / m, k)?,
            Some(_) => (k as f64 - 0.5) * PI, // a free end without mass
        };
        Some(beta * c / (2.0 * PI * self.length))
    }

    fn note(&self) -> Vec<String> {
        let mut notes = vec![format!(
            "continuum: mean static tension Hbar = {:.4} N, kbar = k(Hbar) = {:.1} N{}",
            self.hbar,
            self.kbar,
            if self.added_mass > 0.0 {
                format!(", transverse added mass {:.4} kg/m", self.added_mass)
            } else {
                String::new()
            }
        )];
        if self.end_transverse.is_some() {
            notes.push(format!(
                "simple pendulum 2 pi sqrt(l/g) = {:.4} s (massless cable)",
                2.0 * PI * (self.length / self.gravity).sqrt()
            ));
        }
        if let (Some(m), true) = (self.end_axial, self.axial_modelled) {
            notes.push(format!(
                "spring-mass with k = (Hbar + kbar)/l: {:.4} Hz",
                ((self.hbar + self.kbar) / (self.length * m)).sqrt() / (2.0 * PI)
            ));
        }
        notes
    }
}

/// The `k`-th positive root of `beta tan(beta) = mu` (`mu > 0`): it lies in
/// `((k - 1) pi, (k - 1/2) pi)`, where the left side increases from 0 to infinity.
fn root_beta_tan_beta(mu: f64, k: usize) -> Option<f64> {
    if mu.is_nan() || mu <= 0.0 || k == 0 {
        return None;
    }
    let f = |b: f64| b * b.tan() - mu;
    let mut lo = (k as f64 - 1.0) * PI;
    let mut hi = (k as f64 - 0.5) * PI * (1.0 - 1e-15);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if f(mid) > 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Some(0.5 * (lo + hi))
}

impl Modes {
    /// The `modes.json` layout of these modes.
    pub fn to_json(&self) -> ModesJson {
        ModesJson {
            title: self.title.clone(),
            elements: self.elements,
            length_m: self.length,
            frequencies_hz: self.modes.iter().map(|m| m.frequency_hz).collect(),
            kind: self.modes.iter().map(|m| m.kind).collect(),
            order: self.modes.iter().map(|m| m.order).collect(),
            continuum_hz: self.modes.iter().map(|m| m.continuum_hz).collect(),
            coordinates: self.coordinates.clone(),
            shapes: self.modes.iter().map(|m| m.shape.clone()).collect(),
            notes: self.notes.clone(),
        }
    }

    /// The lowest mode of a kind.
    pub fn first(&self, kind: ModeKind) -> Option<&Mode> {
        self.modes.iter().find(|m| m.kind == kind)
    }

    /// The table printed by `drumline modes`.
    pub fn table(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "{}: {} elements, l = {} m, linearised about the static state of that length",
            self.title, self.elements, self.length
        );
        let _ = writeln!(
            s,
            "\n{:>3} {:<11} {:>3} {:>14} {:>12} {:>14} {:>11}",
            "#", "kind", "k", "f [Hz]", "period [s]", "continuum [Hz]", "rel. diff"
        );
        for (i, m) in self.modes.iter().enumerate() {
            let (cont, rel) = match m.continuum_hz {
                Some(c) => (
                    format!("{c:.6}"),
                    format!("{:.3e}", (m.frequency_hz - c) / c),
                ),
                None => ("-".into(), "-".into()),
            };
            let _ = writeln!(
                s,
                "{:>3} {:<11} {:>3} {:>14.6} {:>12.6} {:>14} {:>11}",
                i + 1,
                match m.kind {
                    ModeKind::Transverse => "transverse",
                    ModeKind::Axial => "axial",
                },
                m.order,
                m.frequency_hz,
                1.0 / m.frequency_hz,
                cont,
                rel
            );
        }
        for n in &self.notes {
            let _ = writeln!(s, "note: {n}");
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn roots_of_beta_tan_beta() {
        for mu in [1e-3, 0.05, 1.0, 20.0] {
            for k in 1..5 {
                let b = root_beta_tan_beta(mu, k).unwrap();
                assert!(
                    (b * b.tan() - mu).abs() < 1e-9 * mu.max(1.0),
                    "mu {mu} k {k}"
                );
                assert!(b > (k as f64 - 1.0) * PI && b < (k as f64 - 0.5) * PI);
            }
        }
        // Small mu: beta^2 ~ mu (1 - mu/3).
        let b = root_beta_tan_beta(1e-3, 1).unwrap();
        assert!((b * b - 1e-3 * (1.0 - 1e-3 / 3.0)).abs() < 1e-9);
    }
}
