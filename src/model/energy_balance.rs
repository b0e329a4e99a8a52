//! The energy balance of the discrete model with drag, damping, a drum and a moving sheave
//! (test-only; derivation in docs/sea-and-winch.md, "The energy balance").

use super::motion::AxialState;
use super::vessel::VesselState;
use super::CableModel;
use nalgebra::Vector3;

/// The rates of the energy balance at one instant [W].
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct EnergyRates {
    /// `d(T + U)/dt` along the motion (a difference of the model's energy along the state's
    /// tangent; `T` without the entrained fluid's, whose force's work is `added_mass`).
    pub energy: f64,
    /// The drum's power on the cable, `l' F_l` (the discrete `W l'`).
    pub drum: f64,
    /// The sheave's power on the cable, `D' . F_D`, `F_D` the generalised force on the
    /// sheave's displacement: the rate of the hanging system's momentum less the fluid's
    /// force on it, which is also the row of the fixed node at `x = 0`.
    pub sheave: f64,
    /// The power dissipated by the axial damping, `P_d >= 0`.
    pub dissipated: f64,
    /// The power the drag takes, `-Int f_D . V ds` (cable and end body), `>= 0`.
    pub drag: f64,
    /// The added mass's power on the cable, `Int -M_a A . V ds` (a force: not potential).
    pub added_mass: f64,
    /// Physical (continuum) estimates of the drum's and sheave's power together, with
    /// `a = e_x + d_x(0)`, `V0 = D' + l' a` the material's velocity at `x = 0` and
    /// `e0 = rho |V0|^2/2 + phi(0)`: `[-(N(0) - H(0)) l' + l' (rho l'^2/2 + phi(0)),
    /// -F(0) . V0 + l' e0, (F_D - rho l' V0) . V0 + l' e0]` (docs/sea-and-winch.md).
    pub physical: [f64; 3],
}

impl EnergyRates {
    /// What `energy` must equal: the drum's, sheave's and added mass's powers less the
    /// drag's and the damping's dissipation.
    pub(crate) fn net(&self) -> f64 {
        self.drum + self.sheave + self.added_mass - self.drag - self.dissipated
    }
}

/// Richardson-extrapolated central difference of `f` at 0 with step `h`: error
/// `h^4 |f^(5)| / 480` (the `h^2` terms cancel).
fn derivative(h: f64, mut f: impl FnMut(f64) -> f64) -> f64 {
    let d1 = (f(h) - f(-h)) / (2.0 * h);
    let d2 = (f(0.5 * h) - f(-0.5 * h)) / h;
    (4.0 * d2 - d1) / 3.0
}

/// The fluid's part of the balance at one instant.
#[derive(Default)]
struct FluidTerms {
    drag: f64,
    added_mass: f64,
    on_length: f64,
    on_frame: Vector3<f64>,
}

impl CableModel {
    /// Why the energy balance does not hold exactly for this model (`None` if it does).
    pub(crate) fn energy_balance_refusal(&self) -> Option<&'static str> {
        if self.compensator.is_some() {
            Some("[vessel.compensator]: the sheave's stroke is a state; a prescribed sheave only")
        } else if self
            .fluid
            .as_ref()
            .is_some_and(|f| !f.current.is_still() || f.surface.is_some())
        {
            Some("[fluid] with a current or a surface: still water, all of the cable wet, only")
        } else if self.seabed.is_some() {
            Some("[seabed]: the contact's energy does not see a varied length")
        } else if self.anchor.is_some() {
            Some("an anchored end's prescribed motion works on the cable")
        } else if !(0..3).all(|c| self.case.end.condition.is_free(c)) {
            Some("a constrained end: its reaction's work is not formed")
        } else {
            None
        }
    }

    /// The first slack element at `(q, p)` with the tension-only law (`None` if all are
    /// taut): a slack element's clamped damping is no Rayleigh dissipation.
    fn slack_element(&self, q: &[f64], p: &[f64], ax: &AxialState) -> Option<usize> {
        if !self.slack {
            return None;
        }
        (0..self.elements.len()).find(|&e| {
            let ek = self.kinematics(e, ax, &VesselState::default(), q, p);
            let hl = self.elements[e].width() * ax.l;
            let s = (ek.q[1] - ek.q[0]) / hl;
            let r = (ek.p[1] - ek.p[0]) / hl - (ax.dl / ax.l) * s;
            self.element_switch(e, ax.l, &s, &r) <= 0.0
        })
    }

    /// The fluid's powers and generalised forces on `l` and `D` (cable and end body), with
    /// `pd` the nodal accelerations.
    fn fluid_terms(
        &self,
        q: &[f64],
        p: &[f64],
        pd: &[f64],
        ax: &AxialState,
        vs: &VesselState,
    ) -> FluidTerms {
        let mut out = FluidTerms::default();
        if let Some(f) = &self.fluid {
            for e in 0..self.elements.len() {
                let ek = self.kinematics(e, ax, vs, q, p);
                let a = [
                    self.layout.nodal(pd, e).into(),
                    self.layout.nodal(pd, e + 1).into(),
                ];
                let w = f.element_power(&ek, &a);
                out.drag -= w.drag;
                out.added_mass += w.added_mass;
                out.on_length += w.on_length;
                out.on_frame += w.on_frame;
            }
        }
        if let Some(b) = &self.body {
            // The end's velocity is `D' + l' e_x + p_end` (all directions free).
            let (force, _) = b.drag(&self.body_relative_velocity(ax, vs, p));
            out.drag -= force.dot(&self.end_velocity(ax, vs, p));
            out.on_length += force.x;
            out.on_frame += force;
        }
        out
    }

    /// The rates of the balance at `(t, y)` with `ydot = (p, p')` the state's rate (the
    /// winch's `l''` in `p'`; a prescribed law's from the law). `dt` is the time step of
    /// the difference of the energy along the motion and of `dT/dl'`, `dT/dD'` (error `dt^4`
    /// times the fifth time derivative, see [`derivative`]).
    pub(crate) fn energy_rates(
        &self,
        t: f64,
        y: &[f64],
        ydot: &[f64],
        dt: f64,
    ) -> Result<EnergyRates, String> {
        if let Some(why) = self.energy_balance_refusal() {
            return Err(format!("energy balance: {why}"));
        }
        let nq = self.layout.nq();
        let (q, p) = y.split_at(nq);
        let pd = &ydot[nq..];
        let ax = self.axial(t, q, p);
        let vs = self.sheave_at(t, q, p, &ax);
        if let Some(e) = self.slack_element(q, p, &ax) {
            return Err(format!(
                "energy balance: element {e} is slack (cable.compression = \"slack\"): its \
                 clamped damping is no Rayleigh dissipation"
            ));
        }
        // The cable's and end's energies (the entrained fluid's is not: its force works).
        let energies = |q: &[f64], p: &[f64], ax: &AxialState, vs: &VesselState| {
            self.energies_with(t, q, p, ax, vs, false)
        };
        // Along the state's tangent line, `l` and the sheave on their own (`l + s l'`,
        // `l' + s l''`, `D + s D'`, `D' + s D''`): the chain rule's derivative at `t`, where
        // a law's `l'''` may jump (a profile's jerk).
        let along = |s: f64, qs: &mut [f64], ps: &mut [f64]| {
            for i in 0..nq {
                qs[i] = q[i] + s * p[i];
                ps[i] = p[i] + s * pd[i];
            }
            let ax = AxialState {
                l: ax.l + s * ax.dl,
                dl: ax.dl + s * ax.ddl,
                ddl: 0.0,
            };
            let vs = VesselState {
                d: vs.d + s * vs.dd,
                dd: vs.dd + s * vs.ddd,
                ddd: vs.ddd,
            };
            (ax, vs)
        };
        let (mut qs, mut ps) = (vec![0.0; nq], vec![0.0; nq]);
        let energy = derivative(dt, |s| {
            let (ax, vs) = along(s, &mut qs, &mut ps);
            let (k, u) = energies(&qs, &ps, &ax, &vs);
            k + u
        });
        // T is quadratic in l' and D': central differences are exact at any step (1 m/s
        // keeps their round-off at eps T). `rate` 0..3 is D'_rate, 3 is l'.
        let momentum = |rate: usize, q: &[f64], p: &[f64], ax: &AxialState, vs: &VesselState| {
            let (mut ax_up, mut ax_down, mut vs_up, mut vs_down) = (*ax, *ax, *vs, *vs);
            if rate == 3 {
                ax_up.dl += 1.0;
                ax_down.dl -= 1.0;
            } else {
                vs_up.dd[rate] += 1.0;
                vs_down.dd[rate] -= 1.0;
            }
            0.5 * (energies(q, p, &ax_up, &vs_up).0 - energies(q, p, &ax_down, &vs_down).0)
        };
        let mut rate_of_momentum = |rate: usize| {
            derivative(dt, |s| {
                let (ax, vs) = along(s, &mut qs, &mut ps);
                momentum(rate, &qs, &ps, &ax, &vs)
            })
        };
        let fluid = self.fluid_terms(q, p, pd, &ax, &vs);
        // dT/dD = dU/dD = 0 (translation), and the damping does not see D.
        let f_d = Vector3::new(
            rate_of_momentum(0),
            rate_of_momentum(1),
            rate_of_momentum(2),
        ) - fluid.on_frame;
        let dl_dt = rate_of_momentum(3);
        // T and U are smooth in l (1/l, H(l)): a step of 1e-4 l errs by ~1e-16 relative.
        let dl_step = 1e-4 * ax.l;
        let varied = |s: f64| AxialState {
            l: ax.l + s,
            ddl: 0.0,
            ..ax
        };
        let dt_dl = derivative(dl_step, |s| energies(q, p, &varied(s), &vs).0);
        let du_dl = derivative(dl_step, |s| energies(q, p, &varied(s), &vs).1);
        // The damping's Rayleigh function is P_d / 2, quadratic in l': exact difference.
        let damped = |dl: f64| self.dissipation_rate_at(q, p, &AxialState { dl, ..ax });
        let q_l = -0.25 * (damped(ax.dl + 1.0) - damped(ax.dl - 1.0));
        let f_l = dl_dt - dt_dl + du_dl - q_l - fluid.on_length;
        Ok(EnergyRates {
            energy,
            drum: ax.dl * f_l,
            sheave: vs.dd.dot(&f_d),
            dissipated: damped(ax.dl),
            drag: fluid.drag,
            added_mass: fluid.added_mass,
            physical: self.physical_powers(q, p, &ax, &vs, &f_d),
        })
    }

    /// [`EnergyRates::physical`]: the continuum's drum and sheave power with the first
    /// element's strain at `x = 0`.
    fn physical_powers(
        &self,
        q: &[f64],
        p: &[f64],
        ax: &AxialState,
        vs: &VesselState,
        f_d: &Vector3<f64>,
    ) -> [f64; 3] {
        let h0 = self.prestress(0.0, ax.l);
        let n0 = self.drum_tension_of(q, p, ax);
        let first =
            self.element_elastic(0, ax.l, &self.layout.nodal(q, 0), &self.layout.nodal(q, 1));
        let (s0, _) = self.element_gradients(0, ax, q, p);
        let a = Vector3::x() + s0;
        let v0 = vs.dd + ax.dl * a;
        let cut = n0 * a - h0 * Vector3::x();
        let e0 = 0.5 * self.rho * v0.norm_squared() + first.energy;
        let old = -(n0 - h0) * ax.dl + ax.dl * (0.5 * self.rho * ax.dl * ax.dl + first.energy);
        let reaction = f_d - self.rho * ax.dl * v0;
        [
            old,
            -cut.dot(&v0) + ax.dl * e0,
            reaction.dot(&v0) + ax.dl * e0,
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::problem::FirstOrderSystem;
    use crate::solver::{integrator_for, Recorder};

    /// 100 m of 25 mm wire (2.6 kg/m, EA 8e7 N, axial damping 2e4 N s) with a 5 t end mass,
    /// swinging with a 1 m/s transverse sine, 2 s, on `elements` elements; `motion` is the
    /// `[motion]` table, `end` more `[end]` keys, `extra` more tables (`[fluid]`, `[vessel]`).
    fn case(motion: &str, end: &str, extra: &str, elements: usize) -> CableModel {
        let text = format!(
            r#"
title = "energy balance"
[cable]
length = 100.0
mass_per_length = 2.6
axial_stiffness = 8.0e7
axial_damping = 2.0e4
diameter = 0.025
[end]
condition = "free"
mass = 5000.0
{end}
[tension]
model = "gravity"
[motion]
{motion}
[initial]
u = "static"
v = {{ shape = "sine", amplitude = 1.0 }}
[model]
dimension = 2
elements = {elements}
[solver]
t_end = 2.0
method = "rk45"
rtol = 1e-10
atol = 1e-12
{extra}
"#
        );
        let case = crate::case::parse(&text, &[]).unwrap_or_else(|e| panic!("{e}"));
        CableModel::new(&case).unwrap_or_else(|e| panic!("{e}"))
    }

    /// Still sea water with constant coefficients (a smooth drag for Simpson's rule).
    const WATER: &str = "[fluid]\ndensity = 1025.0\nviscosity = 1.08e-3\n\
                         coefficients = { normal = 1.2, tangential = 0.02, added_mass = 1.0 }";
    /// A 0.5 m heave of the sheave with a 4 s period.
    const HEAVE: &str = "[vessel]\nx = [{ amplitude = 0.5, period = 4.0 }]";
    const TENSION: &str = "law = \"tension\"\ntension = 45000.0\ninertia = 2000.0\n\
                           drum_radius = 1.0\nmax_accel = 1.5\nmax_length = 200.0";
    const PROFILE: &str = "law = \"profile\"\nv0 = 2.0\nmax_accel = 1.0\nmax_jerk = 2.0";

    /// The run's samples every `interval` and the solver's step count.
    fn run(model: &CableModel, interval: f64) -> (Recorder, u64) {
        let mut sys = FirstOrderSystem::new(model);
        let mut rec = Recorder::default();
        let opts = &model.case().solver;
        let sol = integrator_for(opts.method)
            .integrate(
                &mut sys,
                0.0,
                &model.initial_state(),
                opts,
                interval,
                &mut rec,
            )
            .unwrap_or_else(|e| panic!("{e}"));
        (rec, sol.stats.steps)
    }

    /// The cable's and end's energy `T + U` at a sample (without the entrained fluid's).
    fn energy_of(model: &CableModel, t: f64, y: &[f64]) -> f64 {
        let nq = model.layout.nq();
        let (q, p) = y.split_at(nq);
        let ax = model.axial(t, q, p);
        let vs = model.sheave_at(t, q, p, &ax);
        let (k, u) = model.energies_with(t, q, p, &ax, &vs, false);
        k + u
    }

    /// What the integrated balance measured.
    struct Balance {
        /// Largest `|E(t) - E(0) - Int net dt|` over the samples [J].
        worst: f64,
        /// The derived tolerance of `worst` [J].
        tol: f64,
        /// The largest integrated term [J].
        largest: f64,
        /// The run's end: `Int (drum + sheave)` and the physical estimates' integrals [J].
        machine: f64,
        physical: [f64; 3],
        /// At the run's end, the integrals of each term [J]: drum, sheave, added mass, drag,
        /// damping.
        terms: [f64; 5],
        /// Largest `|E(t) - E(0) - Int net dt|` with the drum's and sheave's power taken
        /// from the drum's reaction, `physical[2]` [J].
        worst_physical: f64,
    }

    /// The pointwise identity `dE/dt = net` at every sample (asserted) and the integrated
    /// balance `E(t) - E(0) = Int net dt` (Simpson's rule on the samples), with the error
    /// of each term dropped from the sum.
    fn balance(model: &CableModel, interval: f64, pointwise_check: bool) -> (Balance, [f64; 5]) {
        let (rec, steps) = run(model, interval);
        let mut sys = FirstOrderSystem::new(model);
        let mut ydot = vec![0.0; rec.y[0].len()];
        // The differences' step: the mesh's highest axial frequency is ~ 2 n c / l =
        // 2 * 8 * 5547 / 100 ~ 890 rad/s on 8 elements; at dt = 1e-4 s the extrapolated
        // difference errs by at most (dt omega)^4 / 480 ~ 1.3e-7 of the rate (dt ~ 1/n keeps
        // it on finer meshes).
        let dt = 1e-4 * 8.0 / model.elements.len() as f64;
        let mut rates = Vec::with_capacity(rec.t.len());
        let (mut pointwise, mut at, mut largest_rate) = (0.0_f64, 0.0, 0.0_f64);
        let mut physical_pointwise = [0.0_f64; 3];
        for (&t, y) in rec.t.iter().zip(&rec.y) {
            sys.rhs(t, y, &mut ydot).unwrap();
            let fine = model.energy_rates(t, y, &ydot, 0.5 * dt).unwrap();
            let error = (fine.energy - fine.net()).abs();
            if pointwise_check {
                let coarse = model.energy_rates(t, y, &ydot, dt).unwrap();
                // A posteriori: the O(dt^4) truncation at dt / 2 is 1/15 of the change from
                // dt (bounded here by the whole change), plus the round-off of a difference
                // of energies of size E over the step, 100 eps E / (dt / 2).
                let change = ((fine.energy - fine.net()) - (coarse.energy - coarse.net())).abs();
                let bound = change + 100.0 * f64::EPSILON * energy_of(model, t, y) / (0.5 * dt);
                assert!(
                    error <= bound,
                    "t = {t}: dE/dt {} W against the powers {} W, off by {error:e} > {bound:e}",
                    fine.energy,
                    fine.net()
                );
            }
            if error > pointwise {
                (pointwise, at) = (error, t);
            }
            largest_rate = [
                fine.energy,
                fine.drum,
                fine.sheave,
                fine.added_mass,
                fine.drag,
            ]
            .iter()
            .fold(largest_rate.max(fine.dissipated), |m, r| m.max(r.abs()));
            for (worst, p) in physical_pointwise.iter_mut().zip(fine.physical) {
                *worst = worst.max((p - fine.drum - fine.sheave).abs());
            }
            rates.push(fine);
        }
        for p in &mut physical_pointwise {
            *p /= largest_rate;
        }
        eprintln!("pointwise {pointwise:e} W at t = {at} s of {largest_rate:e} W");
        if pointwise_check {
            // The a-priori bound above, 1.3e-7 of the largest rate, with room for the fifth
            // derivative's peaks above omega^5 times the rate.
            assert!(
                pointwise <= 1e-6 * largest_rate,
                "dE/dt against the powers: {pointwise:e} W of {largest_rate:e} W"
            );
        }
        // Simpson on pairs of intervals: error (T / 180) h^4 max|f''''| per term, with
        // h^4 f'''' estimated by the samples' fourth differences.
        let h = interval;
        let terms: [fn(&EnergyRates) -> f64; 5] = [
            |r| r.drum,
            |r| r.sheave,
            |r| r.added_mass,
            |r| -r.drag,
            |r| -r.dissipated,
        ];
        let simpson = |f: &dyn Fn(&EnergyRates) -> f64, k: usize| {
            h / 3.0 * (f(&rates[k - 2]) + 4.0 * f(&rates[k - 1]) + f(&rates[k]))
        };
        let fourth = |f: &dyn Fn(&EnergyRates) -> f64| {
            rates
                .windows(5)
                .map(|w| {
                    (f(&w[0]) - 4.0 * f(&w[1]) + 6.0 * f(&w[2]) - 4.0 * f(&w[3]) + f(&w[4])).abs()
                })
                .fold(0.0, f64::max)
        };
        let span = rec.t.last().unwrap() - rec.t[0];
        let quadrature = span / 180.0 * terms.iter().map(|f| fourth(f)).sum::<f64>();
        let e0 = energy_of(model, rec.t[0], &rec.y[0]);
        let mut integrals = [0.0; 5];
        let mut physical = [0.0; 3];
        let (mut worst, mut largest, mut largest_energy) = (0.0_f64, 0.0_f64, e0.abs());
        let mut dropped = [0.0_f64; 5];
        let mut worst_physical = 0.0_f64;
        for k in (2..rec.t.len()).step_by(2) {
            for (sum, f) in integrals.iter_mut().zip(&terms) {
                *sum += simpson(f, k);
            }
            for (i, sum) in physical.iter_mut().enumerate() {
                *sum += simpson(&|r: &EnergyRates| r.physical[i], k);
            }
            let change = energy_of(model, rec.t[k], &rec.y[k]) - e0;
            let net: f64 = integrals.iter().sum();
            worst = worst.max((change - net).abs());
            let machine = integrals[0] + integrals[1];
            worst_physical = worst_physical.max((change - (net - machine + physical[2])).abs());
            for (d, term) in dropped.iter_mut().zip(integrals) {
                *d = d.max((change - (net - term)).abs());
            }
            largest = integrals
                .iter()
                .fold(largest.max(change.abs()), |m, x| m.max(x.abs()));
            largest_energy = largest_energy.max(change.abs() + e0.abs());
        }
        // The solver's error in the energy, steps * rtol of it (as in physics_dynamics), and
        // the quadrature's.
        let solver = steps as f64 * model.case().solver.rtol * largest_energy;
        let tol = solver + quadrature;
        let out = Balance {
            worst,
            tol,
            largest,
            machine: integrals[0] + integrals[1],
            physical,
            terms: integrals,
            worst_physical,
        };
        eprintln!(
            "{} elements, {steps} steps: drum {:.6e} J, sheave {:.6e} J, added mass {:.6e} J, \
             drag {:.6e} J, damping {:.6e} J; balance error {worst:.2e} J (derived tol {tol:.2e}: \
             solver {solver:.2e}, Simpson {quadrature:.2e}) = {:.2e} of the largest term \
             {largest:.4e} J; physical - (drum + sheave) integrated / largest: {:?}, pointwise / \
             largest rate: {:?}; each term dropped / largest: {:?}; with the reaction's \
             power: {:.2e}",
            model.elements.len(),
            integrals[0],
            integrals[1],
            integrals[2],
            -integrals[3],
            -integrals[4],
            worst / largest,
            physical.map(|p| (p - out.machine) / largest),
            physical_pointwise,
            dropped.map(|d| d / largest),
            worst_physical / largest,
        );
        (out, dropped)
    }

    /// The balance holds within its derived tolerance, which is tighter than the issue's
    /// 1e-4; dropping any of `needed` (indices of [`Balance::terms`]) breaks it.
    fn assert_balances(model: &CableModel, needed: &[usize]) -> Balance {
        let (b, dropped) = balance(model, 1e-4, true);
        assert!(
            b.tol <= 1e-4 * b.largest,
            "the derived tolerance {:e} is looser than the issue's 1e-4 of {:e}",
            b.tol,
            b.largest
        );
        assert!(
            b.worst <= b.tol,
            "balance off by {:e} J (tol {:e})",
            b.worst,
            b.tol
        );
        for &i in needed {
            assert!(
                dropped[i] > b.tol,
                "dropping term {i} leaves the balance within its tolerance: {:e} J",
                dropped[i]
            );
        }
        assert!(
            b.terms[0].abs() > 1e-2 * b.largest,
            "the drum must work: {:?}",
            b.terms
        );
        // The physical drum and sheave power from the reaction at x = 0 differs from the
        // discrete one by the mesh's error (h^1.5, `physical_drum_power_converges_with_the_mesh`):
        // the issue's 1e-4 is what it must meet, on 8 elements already.
        assert!(
            b.worst_physical <= 1e-4 * b.largest,
            "with the reaction's power the balance is off by {:e} J of {:e} J",
            b.worst_physical,
            b.largest
        );
        b
    }

    /// A constant-tension winch set 13 % below the static drum tension renders (pays out at
    /// its acceleration limit) while the load swings, in vacuum.
    #[test]
    fn a_constant_tension_winch_balances_its_energy() {
        assert_balances(&case(TENSION, "", "", 8), &[0, 4]);
    }

    /// A prescribed pay-out profile (to 2 m/s at 1 m/s^2, jerk 2 m/s^3), in vacuum.
    #[test]
    fn a_prescribed_payout_balances_its_energy() {
        assert_balances(&case(PROFILE, "", "", 8), &[0, 4]);
    }

    /// The tension winch in still water, with the cable's drag and added mass and an end
    /// body's drag (1 m^2, Cd 1) and added mass (2 t).
    #[test]
    fn a_tension_winch_in_still_water_balances_its_energy() {
        let body = "added_mass = 2000.0\ndrag = { area = 1.0, coefficient = 1.0 }";
        assert_balances(&case(TENSION, body, WATER, 8), &[0, 2, 3, 4]);
    }

    /// The pay-out profile in still water under a heaving sheave.
    #[test]
    fn a_heaving_sheave_in_still_water_balances_its_energy() {
        let extra = format!("{WATER}\n{HEAVE}");
        assert_balances(&case(PROFILE, "", &extra, 8), &[0, 1, 2, 3, 4]);
    }

    /// The physical drum power against the discrete `l' F_l + D' . F_D` on 8, 16 and 32
    /// elements: from the first element's cut force it converges like `h` (that force is
    /// the strain at the element's middle, the first half element's inertia is missing);
    /// from the reaction at `x = 0` it is within 1e-4 and converges.
    #[test]
    fn physical_drum_power_converges_with_the_mesh() {
        for (motion, extra) in [(TENSION, ""), (PROFILE, HEAVE)] {
            let gaps: Vec<[f64; 3]> = [8, 16, 32]
                .iter()
                .map(|&n| {
                    let (b, _) = balance(&case(motion, "", extra, n), 1e-4, false);
                    b.physical.map(|p| (p - b.machine).abs() / b.largest)
                })
                .collect();
            // First order: a factor 4 from 8 to 32 elements; 3 leaves room for the
            // next-order terms.
            assert!(gaps[0][1] >= 3.0 * gaps[2][1], "cut force: {gaps:?}");
            assert!(
                gaps.iter().all(|g| g[2] <= 1e-4) && gaps[2][2] < gaps[0][2],
                "reaction: {gaps:?}"
            );
        }
    }

    /// Each model the balance does not cover is refused with the reason.
    #[test]
    fn models_outside_the_balance_are_refused() {
        let current = "[fluid]\ndensity = 1025.0\nviscosity = 1.08e-3\ncurrent = [0.0, 0.5, 0.0]";
        let model = case(PROFILE, "", current, 8);
        let y = model.initial_state();
        let err = model.energy_rates(0.0, &y, &y, 1e-4).unwrap_err();
        assert!(err.contains("current"), "{err}");
        let text = "title = \"x\"\n[end]\ncondition = \"fixed\"\n[cable]\nlength = 10.0\nmass_per_length = 1.0\n\
                    axial_stiffness = 1e6\n[solver]\nt_end = 1.0\n";
        let case = crate::case::parse(text, &[]).unwrap_or_else(|e| panic!("{e}"));
        let model = CableModel::new(&case).unwrap();
        let y = model.initial_state();
        let err = model.energy_rates(0.0, &y, &y, 1e-4).unwrap_err();
        assert!(err.contains("constrained end"), "{err}");
    }
}
