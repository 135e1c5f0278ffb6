//! The hybrid motor as the flight loop sees it: a state (port, throat, propellants left, time),
//! one evaluation at a flow demand and ambient pressure, and an explicit-Euler advance
//! (SI: m, kg, s, Pa, N).
//!
//! `evaluate` strings the models together — flow split by the swirl mode (Eq. 2, 34), chamber
//! balance with η_c* (Eq. 13–14) and the frozen nozzle (§III.A), throat erosion (Eq. 15–22) —
//! and does not change the state; `advance` commits an output over a time step: dr_p/dt = ṙ,
//! dr_t/dt = ṙ_t, dm/dt = −ṁ, the last step burning only what remains (§V.D).
//! `mdot_min` is the separation-limited flow (Eq. 33), `mdot_max` the flow at ṁo,max (§V.D).
//! Every solve is warm-started from the previous one (the flight loop calls this every 10 ms).
//!
//! ## Reference
//! Paper §V.C–D (block diagram, Fig. 8); docs/model.md §3–6, §10–11.

use crate::chamber::{self, ChamberInput, ChamberSolution, EtaCstar, OxidizerIndices};
use crate::cstar::{l_star_m, CstarEfficiency};
use crate::erosion::{Erosion, ErosionModel, ThroatEdge};
use crate::error::{from_root_error, non_negative, positive, MotorError, MotorResult};
use crate::of_control::{split_oxidizer, split_total, FlowSplit, OfTarget, SwirlLimit, SwirlMode};
use crate::regression::{Grain, RegressionLaw};
use crate::separation::separation_margin;
use hyflight_numerics::{secant, SecantOptions, Tolerance};
use hyflight_thermo::{Equilibrium, RocketSystem, Transport};
use std::f64::consts::PI;
use std::sync::{Arc, Mutex, MutexGuard};

/// Everything fixed about a motor.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct MotorDesign {
    /// Fuel grain length L_sf (m).
    pub grain_length_m: f64,
    /// Grain outer radius (m).
    pub grain_outer_radius_m: f64,
    /// Solid fuel density (kg/m³).
    pub fuel_density_kg_m3: f64,
    /// Nozzle exit area A_e (m²).
    pub exit_area_m2: f64,
    /// Post-combustion chamber volume V_pc (m³) for L* (0 in the paper's design).
    pub post_chamber_volume_m3: f64,
    /// Maximum oxidizer flow ṁo,max = Go_max π r_p0² (kg/s), fixed by the design (§V.D).
    pub mdot_o_max_kg_s: f64,
    pub regression: RegressionLaw,
    pub cstar: CstarEfficiency,
    pub erosion: ErosionModel,
    pub swirl: SwirlMode,
}

impl MotorDesign {
    /// Check the design's numbers.
    pub fn validate(&self) -> MotorResult<()> {
        positive("grain length", self.grain_length_m)?;
        positive("grain outer radius", self.grain_outer_radius_m)?;
        positive("fuel density", self.fuel_density_kg_m3)?;
        positive("nozzle exit area", self.exit_area_m2)?;
        non_negative("post-chamber volume", self.post_chamber_volume_m3)?;
        positive("maximum oxidizer flow", self.mdot_o_max_kg_s)?;
        self.erosion.validate()?;
        self.swirl.validate()?;
        Ok(())
    }
}

/// The motor's state.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct MotorState {
    /// Time since ignition (s).
    pub t_s: f64,
    /// Port radius (m).
    pub r_port_m: f64,
    /// Throat radius (m).
    pub r_throat_m: f64,
    /// Oxidizer left (kg).
    pub m_ox_kg: f64,
    /// Fuel left (kg).
    pub m_fuel_kg: f64,
}

impl MotorState {
    /// Initial state: fuel mass from the grain geometry, ρ π (r_out² − r_p²) L.
    pub fn initial(
        design: &MotorDesign,
        r_port_m: f64,
        r_throat_m: f64,
        m_ox_kg: f64,
    ) -> MotorResult<Self> {
        positive("port radius", r_port_m)?;
        positive("throat radius", r_throat_m)?;
        positive("oxidizer mass", m_ox_kg)?;
        if r_port_m >= design.grain_outer_radius_m {
            return Err(MotorError::OutOfRange {
                field: "port radius",
                value: r_port_m,
                bound: format!(
                    "must be < the grain outer radius {} m",
                    design.grain_outer_radius_m
                ),
            });
        }
        let a_t = PI * r_throat_m * r_throat_m;
        if a_t >= design.exit_area_m2 {
            return Err(MotorError::OutOfRange {
                field: "throat radius",
                value: r_throat_m,
                bound: format!(
                    "throat area must be < the exit area {} m²",
                    design.exit_area_m2
                ),
            });
        }
        let m_fuel = design.fuel_density_kg_m3
            * PI
            * (design.grain_outer_radius_m.powi(2) - r_port_m.powi(2))
            * design.grain_length_m;
        Ok(MotorState {
            t_s: 0.0,
            r_port_m,
            r_throat_m,
            m_ox_kg,
            m_fuel_kg: m_fuel,
        })
    }

    /// Throat area π r_t² (m²).
    pub fn throat_area_m2(&self) -> f64 {
        PI * self.r_throat_m * self.r_throat_m
    }

    /// O/F of the propellants on board.
    pub fn onboard_of(&self) -> f64 {
        self.m_ox_kg / self.m_fuel_kg
    }

    /// Whether a propellant is spent.
    pub fn burnt_out(&self) -> bool {
        self.m_ox_kg <= 0.0 || self.m_fuel_kg <= 0.0
    }
}

/// What the flow is asked to be.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum FlowDemand {
    /// Total propellant flow ṁo + ṁf (kg/s), as the throttle law asks.
    Total(f64),
    /// Oxidizer flow (kg/s), as a ground test schedules it.
    Oxidizer(f64),
}

/// Switches for replays (share estimation, §VI.C).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EvalOptions {
    /// Use this η_c* instead of Eq. (13).
    pub eta_cstar_override: Option<f64>,
    /// Compute the throat erosion (otherwise ṙ_t = 0).
    pub erosion: bool,
}

impl Default for EvalOptions {
    fn default() -> Self {
        EvalOptions {
            eta_cstar_override: None,
            erosion: true,
        }
    }
}

/// The motor at one instant.
#[derive(Debug, Clone)]
pub struct MotorOutput {
    /// The state this output was evaluated at.
    pub state: MotorState,
    pub mdot_o_kg_s: f64,
    pub mdot_f_kg_s: f64,
    pub mdot_kg_s: f64,
    /// Chamber O/F ṁo/ṁf.
    pub of: f64,
    /// The O/F aimed at (on-board or fixed; for constant swirl the on-board O/F, for reference).
    pub target_of: f64,
    pub sg: f64,
    pub swirl_limit: SwirlLimit,
    /// Oxidizer mass flux (kg/(m² s)).
    pub go_kg_m2_s: f64,
    /// Regression rate (m/s).
    pub rdot_m_s: f64,
    /// Throat recession rate (m/s).
    pub rdot_throat_m_s: f64,
    pub pc_pa: f64,
    pub eta_cstar: f64,
    pub thrust_n: f64,
    /// Instantaneous Isp F/(ṁ g0) (s).
    pub isp_s: f64,
    pub pe_pa: f64,
    pub p_amb_pa: f64,
    /// Chamber balance with the nozzle and compositions (shared with the warm-start cache,
    /// so that no copy is made per step).
    pub chamber: Arc<ChamberSolution>,
    /// Erosion details (None when switched off).
    pub erosion: Option<Erosion>,
}

/// Which propellant ran out in an advance.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Burnout {
    Oxidizer,
    Fuel,
    Both,
}

/// What an advance did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Advance {
    /// Time actually advanced (s): `dt`, or less on the last step.
    pub dt_s: f64,
    pub burnout: Option<Burnout>,
}

/// Starting points of one evaluation.
#[derive(Clone, Copy)]
struct Warm<'a> {
    chamber: Option<&'a ChamberSolution>,
    mdot_o: Option<f64>,
    throat: Option<&'a Equilibrium>,
    edge: Option<&'a EdgeCache>,
    /// The converged chamber balance for exactly this evaluation's inputs (skips the solve).
    solved: Option<&'a Arc<ChamberSolution>>,
}

/// Where the last ṁ_min was found: the state, the ambient pressure and the flow.
#[derive(Debug, Clone, Copy, PartialEq)]
struct MinKey {
    state: MotorState,
    p_amb_pa: f64,
    mdot_kg_s: f64,
}

/// The last three ṁ_min of consecutive calls, newest first: (t, ln ṁ_min).
#[derive(Debug, Clone, Copy, Default)]
struct MinHistory {
    points: [(f64, f64); 3],
    len: usize,
}

impl MinHistory {
    fn push(&mut self, t_s: f64, ln_m: f64) {
        // Not later than the newest (or NaN): a new history.
        if self.len > 0 && t_s.partial_cmp(&self.points[0].0) != Some(std::cmp::Ordering::Greater) {
            self.len = 0;
        }
        self.points.copy_within(0..2, 1);
        self.points[0] = (t_s, ln_m);
        self.len = (self.len + 1).min(3);
    }

    /// ln ṁ_min at `t_s` by quadratic extrapolation in time, where the last three calls were
    /// evenly enough spaced (no gap more than 1.5 times another) and `t_s` is next.
    fn extrapolate(&self, t_s: f64) -> Option<f64> {
        if self.len < 3 {
            return None;
        }
        let [(t0, x0), (t1, x1), (t2, x2)] = self.points;
        let gaps = [t_s - t0, t0 - t1, t1 - t2];
        let lo = gaps.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = gaps.iter().copied().fold(0.0, f64::max);
        if !(lo > 0.0 && hi <= 1.5 * lo) {
            return None;
        }
        let x = x0 * (t_s - t1) * (t_s - t2) / ((t0 - t1) * (t0 - t2))
            + x1 * (t_s - t0) * (t_s - t2) / ((t1 - t0) * (t1 - t2))
            + x2 * (t_s - t0) * (t_s - t1) / ((t2 - t0) * (t2 - t1));
        // A start, not a result: only where it stays near the last root.
        (x.is_finite() && (x - x0).abs() < 0.1).then_some(x)
    }
}

/// A throat-edge state and the chamber O/F and throat pressure it was computed at, with the
/// derivative of its fields with respect to ln p_t where the last two fresh edges give it.
#[derive(Debug, Clone, Copy)]
struct EdgeCache {
    of: f64,
    p_throat_pa: f64,
    edge: ThroatEdge,
    /// d(fields)/d ln p_t and d ln O/F / d ln p_t along the line through the last two edges.
    d_dlnp: Option<([f64; 8], f64)>,
}

/// The edge's fields that depend on the equilibrium: T, M, μ_film, x_i.
fn edge_fields(e: &ThroatEdge) -> [f64; 8] {
    let [a, b, c, d, f] = e.x;
    [
        e.t_k,
        e.molar_mass_kg_mol,
        e.viscosity_film_pa_s,
        a,
        b,
        c,
        d,
        f,
    ]
}

impl EdgeCache {
    fn fresh(of: f64, p_throat_pa: f64, edge: ThroatEdge, last: Option<&EdgeCache>) -> Self {
        // The line in (ln p_t, ln O/F) through the previous fresh edge and this one: along a
        // throttle history the chamber moves along it (at constant O/F when controlled, with
        // O/F following the flow at constant swirl).
        let d_dlnp = last.and_then(|l| {
            let dlnp = (p_throat_pa / l.p_throat_pa).ln();
            let dlnof = (of / l.of).ln();
            (dlnp.abs() > 1e-6 && dlnp.abs() < 0.05).then(|| {
                let (a, b) = (edge_fields(&edge), edge_fields(&l.edge));
                (std::array::from_fn(|k| (a[k] - b[k]) / dlnp), dlnof / dlnp)
            })
        });
        EdgeCache {
            of,
            p_throat_pa,
            edge,
            d_dlnp,
        }
    }

    /// The edge at throat pressure `p_t` and `of`: first order along the line of the last two
    /// fresh edges where (p_t, O/F) lies on it (to 10 % of the step), else the edge itself.
    fn at(&self, p_t: f64, of: f64) -> ThroatEdge {
        let mut f = edge_fields(&self.edge);
        if let Some((d, dof)) = self.d_dlnp {
            let dlnp = (p_t / self.p_throat_pa).ln();
            let off_line = (of / self.of).ln() - dof * dlnp;
            if off_line.abs() <= 0.1 * (dof * dlnp).abs().max(1e-12) {
                for (v, dv) in f.iter_mut().zip(d) {
                    *v += dv * dlnp;
                }
            }
        }
        let [t_k, molar_mass_kg_mol, viscosity_film_pa_s, a, b, c, d, e] = f;
        ThroatEdge {
            t_k,
            p_pa: p_t,
            molar_mass_kg_mol,
            viscosity_film_pa_s,
            x: [a, b, c, d, e].map(|x| x.max(0.0)),
        }
    }
}

/// Default of [`Motor::set_edge_reuse_tolerance`].
pub const EDGE_REUSE_TOL: f64 = 5e-3;

#[derive(Debug, Clone, Default)]
struct WarmCache {
    chamber: Option<Arc<ChamberSolution>>,
    throat: Option<Equilibrium>,
    edge: Option<EdgeCache>,
    mdot_o: Option<f64>,
    mdot_min: Option<f64>,
    /// The ambient pressure of the last ṁ_min (Pa).
    mdot_min_p_amb: Option<f64>,
    /// d(margin)/d ln ṁ at the last ṁ_min.
    mdot_min_slope: Option<f64>,
    min_chamber: Option<Arc<ChamberSolution>>,
    /// Where `min_chamber` is the converged balance (the last ṁ_min's final evaluation).
    min_key: Option<MinKey>,
    min_history: MinHistory,
}

/// A motor: design, thermochemistry, state and warm-start caches.
///
/// `evaluate`, `evaluate_at` and `mdot_min` take `&self`: they never change the state; they
/// only refresh the warm-start caches, which sit behind a mutex (uncontended in a flight loop).
#[derive(Debug)]
pub struct Motor {
    design: MotorDesign,
    system: RocketSystem,
    viscous: RocketSystem,
    idx: OxidizerIndices,
    state: MotorState,
    edge_reuse_tol: f64,
    cache: Mutex<WarmCache>,
}

impl Clone for Motor {
    fn clone(&self) -> Self {
        Motor {
            design: self.design.clone(),
            system: self.system.clone(),
            viscous: self.viscous.clone(),
            idx: self.idx,
            state: self.state,
            edge_reuse_tol: self.edge_reuse_tol,
            cache: Mutex::new(self.cache().clone()),
        }
    }
}

impl Motor {
    /// A motor in state `state`. `system` must contain O2, CO2, H2O, OH and O; `transport`
    /// gives the throat-film viscosity.
    ///
    /// Pass `system` **without** transport data: the chamber iteration then skips the station
    /// viscosities the thermo crate computes when transport is attached (half the cost of a
    /// rocket solve); a copy with transport is kept for the one viscosity the erosion needs.
    pub fn new(
        design: MotorDesign,
        system: RocketSystem,
        transport: &Transport,
        state: MotorState,
    ) -> MotorResult<Self> {
        design.validate()?;
        let idx = OxidizerIndices::new(&system)?;
        let viscous = if system.has_transport() {
            system.clone()
        } else {
            system
                .clone()
                .with_transport(transport)
                .map_err(|source| MotorError::Thermo {
                    context: "attaching transport data for the throat viscosity".into(),
                    source,
                })?
        };
        Ok(Motor {
            design,
            system,
            viscous,
            idx,
            state,
            edge_reuse_tol: EDGE_REUSE_TOL,
            cache: Mutex::new(WarmCache::default()),
        })
    }

    fn cache(&self) -> MutexGuard<'_, WarmCache> {
        // A panic elsewhere cannot leave the cache inconsistent (it only holds starting points).
        self.cache.lock().unwrap_or_else(|e| e.into_inner())
    }

    pub fn design(&self) -> &MotorDesign {
        &self.design
    }
    pub fn system(&self) -> &RocketSystem {
        &self.system
    }
    pub fn state(&self) -> &MotorState {
        &self.state
    }
    /// Change the swirl mode (e.g. while searching the constant Sg of an uncontrolled rocket).
    pub fn set_swirl(&mut self, swirl: SwirlMode) -> MotorResult<()> {
        swirl.validate()?;
        self.design.swirl = swirl;
        Ok(())
    }

    /// How far the chamber may move before the throat-edge equilibrium of the erosion model is
    /// computed afresh. Between fresh computations the edge (temperature, molar mass, film
    /// viscosity, oxidizer fractions) is taken from the last fresh one, to first order along
    /// the line in (ln p_t, ln O/F) through the last two fresh ones where the chamber is on
    /// that line (else as it was), at the current throat pressure — while both
    /// |ln(O/F / O/F₀)| and |ln(p_t / p_t,0)| stay within `tol` of the state it was computed
    /// at. 0 computes it at every evaluation. Default [`EDGE_REUSE_TOL`] (5e-3): in the paper
    /// campaign the throat-area growth then moves by at most 3e-6 relative and the apogee by
    /// 2.4e-7 (docs/speed.md, "Coupled flight: profile and speed-up").
    pub fn set_edge_reuse_tolerance(&mut self, tol: f64) -> MotorResult<()> {
        self.edge_reuse_tol = non_negative("throat-edge reuse tolerance", tol)?;
        Ok(())
    }

    /// Replace the state (replays); the warm caches stay (they are only starting points).
    pub fn set_state(&mut self, state: MotorState) {
        self.state = state;
    }

    fn grain(&self, s: &MotorState) -> MotorResult<Grain> {
        Grain::new(
            s.r_port_m,
            self.design.grain_length_m,
            self.design.fuel_density_kg_m3,
        )
    }

    fn target_of(&self, s: &MotorState) -> f64 {
        match self.design.swirl {
            SwirlMode::OfControlled {
                target: OfTarget::Fixed(of),
                ..
            }
            | SwirlMode::OfControlledByModel {
                target: OfTarget::Fixed(of),
                ..
            } => of,
            _ => s.onboard_of(),
        }
    }

    fn no_flow(&self, s: &MotorState, why: String) -> MotorError {
        MotorError::NoSolution {
            what: "motor evaluation",
            context: format!(
                "{why} at t = {:.4} s (port radius {:.6} m, throat radius {:.6} m, oxidizer {:.6} \
                 kg, fuel {:.6} kg)",
                s.t_s, s.r_port_m, s.r_throat_m, s.m_ox_kg, s.m_fuel_kg
            ),
        }
    }

    /// Flow split for a demand in state `s`.
    pub fn split(&self, s: &MotorState, demand: FlowDemand) -> MotorResult<FlowSplit> {
        self.split_guess(s, demand, None)
    }

    fn split_guess(
        &self,
        s: &MotorState,
        demand: FlowDemand,
        guess: Option<f64>,
    ) -> MotorResult<FlowSplit> {
        if s.burnt_out() {
            return Err(self.no_flow(s, "a propellant is spent".into()));
        }
        let grain = self.grain(s)?;
        let target = self.target_of(s);
        let (value, what) = match demand {
            FlowDemand::Total(m) => (m, "total"),
            FlowDemand::Oxidizer(m) => (m, "oxidizer"),
        };
        if !(value.is_finite() && value > 0.0) {
            return Err(self.no_flow(s, format!("no propellant flow ({what} flow {value} kg/s)")));
        }
        match demand {
            FlowDemand::Total(m) => split_total(
                &self.design.regression,
                &grain,
                m,
                &self.design.swirl,
                target,
                guess,
            ),
            FlowDemand::Oxidizer(mo) => split_oxidizer(
                &self.design.regression,
                &grain,
                mo,
                &self.design.swirl,
                target,
            ),
        }
    }

    /// Evaluate the motor in its current state. Changes only the warm-start caches.
    pub fn evaluate(&self, demand: FlowDemand, p_amb_pa: f64) -> MotorResult<MotorOutput> {
        let s = self.state;
        self.evaluate_at(&s, demand, p_amb_pa, EvalOptions::default())
    }

    /// Evaluate the motor in state `s` with options (replays). Changes only the warm caches.
    pub fn evaluate_at(
        &self,
        s: &MotorState,
        demand: FlowDemand,
        p_amb_pa: f64,
        opts: EvalOptions,
    ) -> MotorResult<MotorOutput> {
        let mut cache = self.cache();
        // The flight loop flies ṁ_min itself where the throttle law says so: the chamber of
        // that flow, state and ambient pressure was the last ṁ_min's final evaluation.
        let solved = match cache.min_key {
            Some(k)
                if k.state == *s
                    && k.p_amb_pa == p_amb_pa
                    && demand == FlowDemand::Total(k.mdot_kg_s)
                    && opts.eta_cstar_override.is_none() =>
            {
                cache.min_chamber.as_ref()
            }
            _ => None,
        };
        let (out, fresh) = self.evaluate_inner(
            s,
            demand,
            p_amb_pa,
            opts,
            Warm {
                chamber: cache.chamber.as_deref(),
                mdot_o: cache.mdot_o,
                throat: cache.throat.as_ref(),
                edge: cache.edge.as_ref(),
                solved,
            },
        )?;
        cache.mdot_o = Some(out.mdot_o_kg_s);
        cache.chamber = Some(Arc::clone(&out.chamber));
        if let Some((eq, edge)) = fresh {
            cache.throat = Some(eq);
            cache.edge = Some(edge);
        }
        Ok(out)
    }

    fn evaluate_inner(
        &self,
        s: &MotorState,
        demand: FlowDemand,
        p_amb_pa: f64,
        opts: EvalOptions,
        warm: Warm<'_>,
    ) -> MotorResult<(MotorOutput, Option<(Equilibrium, EdgeCache)>)> {
        non_negative("ambient pressure", p_amb_pa)?;
        let split = self.split_guess(s, demand, warm.mdot_o)?;
        let a_t = s.throat_area_m2();
        let l_star = l_star_m(
            s.r_port_m,
            self.design.grain_length_m,
            self.design.post_chamber_volume_m3,
            a_t,
        );
        let eta = match opts.eta_cstar_override {
            Some(v) => EtaCstar::Fixed(positive("c* efficiency override", v)?),
            None => EtaCstar::Model {
                model: &self.design.cstar,
                sg: split.sg,
                l_star_m: l_star,
            },
        };
        let input = ChamberInput {
            mdot_o_kg_s: split.mdot_o_kg_s,
            mdot_f_kg_s: split.mdot_f_kg_s,
            a_throat_m2: a_t,
            a_exit_m2: self.design.exit_area_m2,
            p_amb_pa,
        };
        let ch = match warm.solved {
            Some(c) => Arc::clone(c),
            None => Arc::new(
                chamber::solve(&self.system, &input, eta, warm.chamber)
                    .map_err(|e| self.with_state(e, s))?,
            ),
        };
        let (erosion, fresh) = if opts.erosion {
            let p_t = ch.rocket.throat.p_pa;
            let tol = self.edge_reuse_tol;
            let reuse = warm.edge.filter(|c| {
                tol > 0.0
                    && (p_t / c.p_throat_pa).ln().abs() <= tol
                    && (ch.of / c.of).ln().abs() <= tol
            });
            let (edge, fresh) = match reuse {
                Some(c) => (c.at(p_t, ch.of), None),
                None => {
                    let (edge, eq) = chamber::throat_edge(
                        &self.system,
                        &self.viscous,
                        &self.idx,
                        &ch,
                        self.design.erosion.recovery_factor,
                        warm.throat,
                    )
                    .map_err(|e| self.with_state(e, s))?;
                    let key = EdgeCache::fresh(ch.of, p_t, edge, warm.edge);
                    (edge, Some((eq, key)))
                }
            };
            let g_t = ch.mdot_kg_s / a_t;
            let er = self
                .design
                .erosion
                .erosion(&edge, 2.0 * s.r_throat_m, g_t)
                .map_err(|e| self.with_state(e, s))?;
            (Some(er), fresh)
        } else {
            (None, None)
        };
        let out = MotorOutput {
            state: *s,
            mdot_o_kg_s: split.mdot_o_kg_s,
            mdot_f_kg_s: split.mdot_f_kg_s,
            mdot_kg_s: ch.mdot_kg_s,
            of: ch.of,
            target_of: self.target_of(s),
            sg: split.sg,
            swirl_limit: split.limit,
            go_kg_m2_s: split.go_kg_m2_s,
            rdot_m_s: split.rdot_m_s,
            rdot_throat_m_s: erosion.as_ref().map_or(0.0, |e| e.rate_m_s),
            pc_pa: ch.pc_pa,
            eta_cstar: ch.eta_cstar,
            thrust_n: ch.thrust_n,
            isp_s: ch.isp_s,
            pe_pa: ch.pe_pa,
            p_amb_pa,
            chamber: ch,
            erosion,
        };
        Ok((out, fresh))
    }

    fn with_state(&self, e: MotorError, s: &MotorState) -> MotorError {
        let where_ = format!(
            " [motor state: t = {:.4} s, port radius {:.6} m, throat radius {:.6} m, oxidizer \
             {:.6} kg, fuel {:.6} kg]",
            s.t_s, s.r_port_m, s.r_throat_m, s.m_ox_kg, s.m_fuel_kg
        );
        match e {
            MotorError::Thermo { context, source } => MotorError::Thermo {
                context: context + &where_,
                source,
            },
            MotorError::NotConverged {
                what,
                iterations,
                residual,
                tolerance,
                context,
            } => MotorError::NotConverged {
                what,
                iterations,
                residual,
                tolerance,
                context: context + &where_,
            },
            MotorError::NoSolution { what, context } => MotorError::NoSolution {
                what,
                context: context + &where_,
            },
            other => other,
        }
    }

    /// Commit `out` over `dt_s` by explicit Euler. If a propellant would be over-drawn, the step
    /// is shortened so that it burns exactly what remains (the returned `dt_s`).
    /// `out` must have been evaluated at the current state.
    pub fn advance(&mut self, out: &MotorOutput, dt_s: f64) -> MotorResult<Advance> {
        positive("time step", dt_s)?;
        if out.state != self.state {
            return Err(MotorError::NoSolution {
                what: "motor advance",
                context: format!(
                    "the output was evaluated at t = {} s, the motor is at t = {} s (state {:?})",
                    out.state.t_s, self.state.t_s, self.state
                ),
            });
        }
        let Advance { dt_s: dt, burnout } = self.step_duration(out, dt_s);
        let s = &mut self.state;
        s.t_s += dt;
        s.r_port_m = (s.r_port_m + out.rdot_m_s * dt).min(self.design.grain_outer_radius_m);
        s.r_throat_m += out.rdot_throat_m_s * dt;
        s.m_ox_kg -= out.mdot_o_kg_s * dt;
        s.m_fuel_kg -= out.mdot_f_kg_s * dt;
        match burnout {
            Some(Burnout::Oxidizer) => s.m_ox_kg = 0.0,
            Some(Burnout::Fuel) => s.m_fuel_kg = 0.0,
            Some(Burnout::Both) => {
                s.m_ox_kg = 0.0;
                s.m_fuel_kg = 0.0;
            }
            None => {}
        }
        s.m_ox_kg = s.m_ox_kg.max(0.0);
        s.m_fuel_kg = s.m_fuel_kg.max(0.0);
        Ok(Advance { dt_s: dt, burnout })
    }

    /// How long `out` can be held from its state within a step of `dt_s`: `dt_s`, or the time
    /// to empty the first propellant to run out (with which one). Pure; `advance` uses it.
    pub fn step_duration(&self, out: &MotorOutput, dt_s: f64) -> Advance {
        let s = &out.state;
        let t_ox = s.m_ox_kg / out.mdot_o_kg_s;
        let t_fu = s.m_fuel_kg / out.mdot_f_kg_s;
        if t_ox > dt_s && t_fu > dt_s {
            return Advance {
                dt_s,
                burnout: None,
            };
        }
        let dt = t_ox.min(t_fu).max(0.0);
        let burnout = if (t_ox - t_fu).abs() <= 1e-12 * dt.max(1e-300) {
            Burnout::Both
        } else if t_ox < t_fu {
            Burnout::Oxidizer
        } else {
            Burnout::Fuel
        };
        Advance {
            dt_s: dt,
            burnout: Some(burnout),
        }
    }

    /// ṁ_max: the total flow at the design's maximum oxidizer flow, in the current state.
    pub fn mdot_max(&self) -> MotorResult<f64> {
        let s = self.state;
        Ok(self
            .split(&s, FlowDemand::Oxidizer(self.design.mdot_o_max_kg_s))?
            .mdot_kg_s())
    }

    /// ṁ_min: the total flow at which the nozzle is on the Kalt–Badal separation limit at
    /// ambient pressure `p_amb_pa` (Eq. 33), in the current state and swirl mode. 0 in vacuum.
    /// Found by a safeguarded secant iteration on ln ṁ (the margin is close to 1.2 ln ṁ + const),
    /// warm-started from the previous ṁ_min; erosion is not evaluated.
    /// The result may exceed [`Motor::mdot_max`] (the nozzle then separates even at full flow);
    /// the throttle law decides what to do with it.
    pub fn mdot_min(&self, p_amb_pa: f64) -> MotorResult<f64> {
        non_negative("ambient pressure", p_amb_pa)?;
        if p_amb_pa == 0.0 {
            return Ok(0.0);
        }
        let s = self.state;
        let opts = EvalOptions {
            eta_cstar_override: None,
            erosion: false,
        };
        let mut cache = self.cache();
        // Asked again in the same state at the same ambient pressure (the throttle law may ask
        // twice in a step): the same answer.
        if let Some(k) = cache.min_key {
            if k.state == s && k.p_amb_pa == p_amb_pa {
                return Ok(k.mdot_kg_s);
            }
        }
        // Start from the last call's slope (≈ 1.2: p_e ∝ p_c ∝ ṁ, margin = ln p_e + 0.2 ln p_c).
        let slope0 = cache.mdot_min_slope.unwrap_or(1.2);
        // Start from the last call's ṁ_min, moved for the change of ambient pressure: at a
        // given flow p_c and p_e do not depend on p_a, so the margin
        // ln(p_e/p_a) − ln((2/3)(p_c/p_a)^−0.2) falls by exactly 1.2 Δln p_a; one Newton step
        // with the last slope takes that out, and only the change of the motor's state is left
        // for the iteration.
        // Where ṁ_min was asked for in the last three steps, its quadratic extrapolation in
        // time is closer still (the state and p_a change smoothly along the flight).
        let x0 = match (
            cache.min_history.extrapolate(s.t_s),
            cache.mdot_min,
            cache.mdot_min_p_amb,
        ) {
            (Some(x), _, _) => x,
            (None, Some(m), Some(pa)) if m.is_finite() && m > 0.0 && pa > 0.0 => {
                m.ln() + 1.2 * (p_amb_pa / pa).ln() / slope0.clamp(0.2, 5.0)
            }
            _ => (0.3 * self.mdot_max()?).ln(),
        };
        let mut warm = cache.min_chamber.take().or_else(|| cache.chamber.clone());
        let margin = |ln_m: f64| -> MotorResult<f64> {
            let (out, _) = self.evaluate_inner(
                &s,
                FlowDemand::Total(ln_m.exp()),
                p_amb_pa,
                opts,
                Warm {
                    chamber: warm.as_deref(),
                    mdot_o: None,
                    throat: None,
                    edge: None,
                    solved: None,
                },
            )?;
            let m = separation_margin(out.pc_pa, out.pe_pa, p_amb_pa);
            warm = Some(out.chamber);
            Ok(m)
        };
        // Converged when the margin (≈ 1.2 ln ṁ + const) is below 5e-9, i.e. ṁ to ~4e-9
        // relative: four times the margin's own noise, which is the chamber balance's
        // convergence of 1e-9 in ln p_c (× 1.2).
        const TOL: f64 = 5e-9;
        const MAX_ITER: usize = 80;
        // Safeguard: the margin rises with ṁ, so every evaluation narrows a bracket
        // [lo (margin < 0), hi (margin > 0)]; a secant step leaving it is replaced by bisection,
        // and a bracket narrower than X_TOL in ln ṁ is converged (this also ends the iteration
        // where the margin has a kink or a jump, e.g. where the swirl number reaches 0). Steps
        // are kept moderate (the chamber iteration warm-starts from the last solution), and
        // after 12 evaluations the bracket is bisected.
        const X_TOL: f64 = 1e-10;
        let secant_opts = SecantOptions {
            min_secant_step: 1e-7,
            max_step: 2.0,
            bisect_after: 13,
            ..SecantOptions::new(Tolerance::new(X_TOL, TOL, MAX_ITER), slope0, 0.2, 5.0)
        };
        let root =
            secant(margin, x0, f64::NEG_INFINITY, f64::INFINITY, &secant_opts).map_err(|e| {
                from_root_error(
                    e,
                    "separation-limited flow (Eq. 33)",
                    TOL,
                    format!(
                    "iterating on ln of the total flow (kg/s) at ambient pressure {p_amb_pa} Pa, \
                     t = {} s",
                    s.t_s
                ),
                )
            })?;
        let m = root.x.exp();
        cache.mdot_min = Some(m);
        cache.mdot_min_p_amb = Some(p_amb_pa);
        cache.mdot_min_slope = root.slope;
        cache.min_chamber = warm;
        cache.min_key = Some(MinKey {
            state: s,
            p_amb_pa,
            mdot_kg_s: m,
        });
        cache.min_history.push(s.t_s, root.x);
        Ok(m)
    }
}
