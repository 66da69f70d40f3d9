"""The particle engine: one right-hand-side evaluation and the kick-drift-kick step (physics §8, §11.6).

`Physics` names the effects of a run; `Engine.evaluate` builds ghosts and the neighbour list, solves
density/h/Omega, and calls the pair loop once; `Engine.step` is the leapfrog predictor-corrector of
physics §8 ([NDS] stepND_leapfrog): x += dt v + dt^2 a / 2 (reflected at walls), q* = q + dt qdot, rates at (x, q*),
q = q + dt (qdot_old + qdot_new) / 2 for q in (v, b, u, psi). A global step
dt = min_a(C_cour h_a / vsig_a, C_force sqrt(h_a / |a_a|)).
After every step the guards stop the run on a NaN or a non-positive density, h or energy.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError
from ..kernels import Kernel, get_kernel
from . import density as _density
from . import guards, leapfrog
from .effects import Adiabatic, Cleaning, Drag, Isothermal, TanhGravity
from .forces import N_GRAD, reflect_gradients
from .guards import GuardError
from .neighbours import fill_rows, make_ghosts
from .pairloop import EffectSet, LoopInputs, acc_rows, assemble, new_outputs, pair_loop, values
from .state import Box, State
from .terms import check_stress
from .terms.viscosity_switch import ViscositySwitch


XI_FORMS = ("symmetric", "paper")


@dataclass(frozen=True)
class Physics:
    """Everything that defines the equations of a run (the scene's `physics` section).

    xi_form: the B_b part of the xi term, sum_b m_b B_b / (Omega_b rho_b^2) . grad W, uses W(h_b)
    ("symmetric", [NDS] imagforce=6; default) or W(h_a) ("paper", [I15] eq 7 as printed). They agree
    for constant h (the linear analysis) but not across a shock: with "paper" the xi = 1/2
    cancellation of magnetic pressure and tension along B fails where h jumps, and the beta = 0.1
    colliding-flow plateau (physics §11.2) comes out at rho ~ 12 instead of 16 (tests/test_sim_shock.py).
    """

    kernel: Kernel = field(default_factory=lambda: get_kernel("truncated-gaussian"))
    eos: Isothermal | Adiabatic = field(default_factory=Isothermal)
    stress: str = "riemann"
    magnetic: bool = True
    xi: float = 1.0
    xi_form: str = "symmetric"
    h_fact: float = 1.2
    variable_h: bool = True
    second_order: bool = True
    cleaning: Cleaning | None = None
    gravity: TanhGravity | None = None
    drag: Drag | None = None
    alpha: tuple[float, float, float] = (1.0, 1.0, 1.0)
    viscosity_switch: ViscositySwitch | None = None
    courant: float = 0.3
    force_factor: float = 0.25
    density_tolerance: float = 1e-6
    search_skin: float = 1.05

    def __post_init__(self):
        check_stress(self.stress)
        if self.cleaning is not None and not self.magnetic:
            raise InputError("physics.cleaning: needs a magnetic field (initial.magnetic_field)")
        if self.viscosity_switch is not None and self.stress != "artificial":
            raise InputError(f"physics.viscosity_switch: needs physics.stress: artificial, not {self.stress!r}")
        if self.xi_form not in XI_FORMS:
            raise InputError(f"physics.xi_form: {self.xi_form!r} is not one of {', '.join(XI_FORMS)}")
        if not 0.0 <= self.xi <= 1.0:
            raise InputError(f"physics.xi: must be in [0, 1], got {self.xi!r}")
        if not self.h_fact > 0:
            raise InputError(f"h_fact: must be positive, got {self.h_fact!r}")
        if not self.search_skin > 1:  # the widening in Engine._density grows hs by this factor
            raise InputError(f"search_skin: must exceed 1, got {self.search_skin!r}")
        if not 0 < self.courant <= 1:
            raise InputError(f"run.courant: must be in (0, 1], got {self.courant!r}")

    @property
    def effects(self) -> EffectSet:
        """The terms the pair loop computes (pairloop.py): only those this physics names."""
        xi = self.magnetic and self.xi != 0.0
        return EffectSet(stress=self.stress, second_order=self.stress == "riemann" and self.second_order,
                         magnetic=self.magnetic, xi=xi, xi_own_h=not xi or self.xi_form == "symmetric",
                         cleaning=self.cleaning is not None, adiabatic=self.eos.adiabatic,
                         viscosity_switch=self.viscosity_switch is not None)


@dataclass
class Rates:
    """Time derivatives and per-particle by-products of one evaluation (real particles only).

    db and div_B exist only with a magnetic field, du only with the energy equation, dpsi only with
    cleaning, dalpha only with the viscosity switch; otherwise they are None.
    """

    dv: np.ndarray
    db: np.ndarray | None
    du: np.ndarray | None
    dpsi: np.ndarray | None
    div_B: np.ndarray | None
    div_v: np.ndarray
    vsig: np.ndarray
    P: np.ndarray
    c_h: float
    neighbours: float
    density_iterations: int
    dalpha: np.ndarray | None = None


class Engine:
    """Evolves a `State` in a `Box` under `Physics`."""

    def __init__(self, state: State, box: Box, physics: Physics, rates: Rates | None = None):
        """`rates`: those of the step that produced `state` (a resumed run), so the next step is exactly
        the one the uninterrupted run would take (its rates were evaluated at the predicted v, b, u, psi)."""
        self.state = state
        self.box = box
        self.physics = physics
        self.radius = physics.kernel.support
        self.cnorm = physics.kernel.norm(2)
        self.effects = physics.effects
        self._loop = pair_loop(self.effects)
        self._args = assemble(self.effects)  # the loop's arguments, as its terms declare them
        self._acc = np.empty((0, self._loop.N_ACC))  # the half-pair accumulator, reused while N holds
        self._neighbours = None
        self._ghosts = None  # of the last evaluation: its rows' extended indices refer to them
        self._old = None  # v, b, u, psi at the start of a step (the corrector's base), reused
        self._buffers = {}
        box.wrap(state.x)
        self.rates = self.evaluate() if rates is None else rates
        self.guard()
        self.dt = self.timestep(self.rates)

    # -- one right-hand side -------------------------------------------------------------------------
    def _density(self):
        """Ghosts, neighbours and the density/h/Omega solve, widening the search until every h fits."""
        s, ph = self.state, self.physics
        hs = s.h * ph.search_skin if ph.variable_h else s.h.copy()
        smoothing = _density.Smoothing(ph.kernel.kid, self.cnorm, ph.h_fact, ph.density_tolerance, ph.variable_h)
        while True:
            ghosts = make_ghosts(s.x, self.box, self.radius * float(hs.max()))
            parent = np.concatenate([np.arange(s.n), ghosts.parent])
            x_ext = np.concatenate([s.x, ghosts.x])
            # the last list is handed over (no reference kept here), so a rebuild can free it before allocating
            hs_ext = hs[parent]
            solve = _density.DensitySolve(s.m[parent], smoothing, s.h, s.rho, s.omega)
            nl = self._neighbours = fill_rows(x_ext, hs_ext, s.n, self.radius, self._hand_over(), solve)
            status, iterations = solve.status, solve.iterations
            if not (status == _density.NEEDS_WIDER_SEARCH).any():
                break
            hs = np.maximum(hs, s.h * ph.search_skin)
        bad = np.flatnonzero(status == _density.NOT_CONVERGED)
        if bad.size:
            a = int(bad[0])
            raise GuardError(f"step {s.step}, t = {s.t:.6g}: particle {a}: density/smoothing-length iteration "
                             f"did not converge (h = {s.h[a]:.6g})")
        self._ghosts = ghosts
        return ghosts, x_ext, nl, int(iterations)

    def _hand_over(self):
        nl, self._neighbours = self._neighbours, None
        return nl

    def evaluate(self) -> Rates:
        """All rates at the current positions and (predicted) v, b, u, psi: the effect set's pair loop."""
        s, ph, fx = self.state, self.physics, self.effects
        ghosts, x_ext, nl, iterations = self._density()
        n = s.n
        P = ph.eos.pressure(s.rho, s.u)
        cs2 = ph.eos.sound_speed2(s.rho, P)
        inputs = LoopInputs(state=s, physics=ph, ghosts=ghosts, neighbours=nl, x_ext=x_ext, P=P, cs2=cs2,
                            cnorm=self.cnorm)
        if fx.magnetic:
            inputs.B = s.B
            B2 = squared_norm(inputs.B)
            inputs.cf = np.sqrt(cs2 + B2 / s.rho)
            del B2
        else:
            inputs.cf = np.sqrt(cs2)
        del cs2
        c_f = inputs.cf if ph.viscosity_switch is not None else None  # the switch's decay rate reads it
        n_ext = x_ext.shape[0]
        inputs.tab = self._buffer("tab", n_ext, self._loop.N_COL)
        self._loop.pack(*values(self._args.pack_args, inputs))
        c_h = float(inputs.cf.max())
        # the table holds positions, B and the speeds from here on: their arrays are released
        del x_ext
        inputs.x_ext = inputs.cf = inputs.cs2 = inputs.B = None
        inputs.partner = np.concatenate([np.arange(n), np.where(ghosts.flip.any(axis=1), -1, ghosts.parent)])
        if fx.second_order:
            inputs.grad = self._buffer("grad", n_ext, N_GRAD)
            (gradients,) = self._args.functions
            self._loop.gradients(*values(gradients.args, inputs))
            reflect_gradients(n, ghosts.parent, ghosts.flip, inputs.grad)
        if self._acc.shape[0] != acc_rows(n):
            self._acc = np.empty((acc_rows(n), self._loop.N_ACC))
        inputs.acc = self._acc
        inputs.out = new_outputs(self.effects, n)
        self._loop.rates(*values(self._args.rates_args, inputs))
        out = {"db": None, "du": None, "div_B": None} | inputs.out  # the rates this set does not have are None
        if ph.gravity is not None:
            out["dv"] += ph.gravity.acceleration(s.x, s.t)
        out["dpsi"] = None
        if ph.cleaning is not None:
            out["dpsi"] = ph.cleaning.dpsi_dt(s.psi, c_h, s.h, out["div_B"], out["div_v"])
            np.maximum(out["vsig"], c_h, out=out["vsig"])
        if ph.viscosity_switch is not None:
            out["dalpha"] = ph.viscosity_switch.dalpha_dt(s.alpha, s.h, c_f, out["div_v"])
        return Rates(**out, P=P, c_h=c_h, neighbours=nl.mean_count, density_iterations=iterations)

    def _buffer(self, name: str, rows: int, cols: int) -> np.ndarray:
        """The first `rows` rows of a per-engine scratch array (the pair table, the gradients), kept from
        one evaluation to the next and regrown with 1/16 spare rows, so a step does not allocate it."""
        buf = self._buffers.get(name)
        if buf is None or buf.shape[0] < rows:
            self._buffers[name] = None  # release the old one first
            buf = self._buffers[name] = np.empty((rows + rows // 16, cols))
        return buf[:rows]

    def timestep(self, r: Rates) -> float:
        """dt = min(C_cour h / vsig, C_force sqrt(h / |a|)) over particles (physics §8)."""
        return float(leapfrog.timestep(self.state.h, r.vsig, r.dv, self.physics.courant, self.physics.force_factor))

    # -- the step --------------------------------------------------------------------------------------
    def step(self, dt: float | None = None) -> float:
        """Advance one leapfrog step (physics §8); returns the dt taken."""
        s, ph, r0 = self.state, self.physics, self.rates
        dt = self.dt if dt is None else dt
        leapfrog.drift(s.x, s.v, r0.dv, dt, 0.5 * dt * dt)
        self.box.wrap(s.x)
        # a particle past a wall continues the mirrored trajectory: its v^n and a^n are reflected too
        self.box.reflect(s.x, s.v, r0.dv)
        evolved = self._evolved(r0)
        if self._old is None:
            self._old = {q: np.empty_like(getattr(s, q)) for q in evolved}  # reused: no allocation per step
        for q, rate in evolved.items():
            leapfrog.kick(getattr(s, q), self._old[q], rate, dt)
        if ph.variable_h:
            leapfrog.predict_h(s.h, r0.div_v, 0.5 * dt)
        s.t += dt
        self.rates = r0 = None  # only the evolved rates are needed from here: the rest is released
        r1 = self.evaluate()
        for q, rate in self._evolved(r1).items():
            leapfrog.correct(getattr(s, q), self._old[q], evolved[q], rate, 0.5 * dt)
        if ph.drag is not None:
            ph.drag.apply(s.v)
        s.step += 1
        self.rates = r1
        self.guard()
        self.dt = self.timestep(r1)
        return dt

    def _evolved(self, r: Rates) -> dict[str, np.ndarray]:
        """The evolved variables this effect set integrates, with their rates: v, and b, u, psi, alpha if present."""
        rates = {"v": r.dv, "b": r.db, "u": r.du, "psi": r.dpsi, "alpha": r.dalpha}
        return {q: rate for q, rate in rates.items() if rate is not None}

    def guard(self) -> None:
        """Raise GuardError naming step, time and the first bad particle."""
        guards.check(self.state, self.physics.eos.adiabatic)

    # -- diagnostics (physics §11.7) ---------------------------------------------------------------------
    def near_pair_separation(self) -> np.ndarray:
        """Per particle: the distance to its nearest neighbour over the local mean spacing h / h_fact
        (guards.check_clumping), from the last evaluation's neighbour rows and pair table, i.e. at the
        positions the state holds after a step (a step changes no position after its evaluation).
        Exact wherever it is below the kernel's support in mean spacings (~3 h_fact), which is all the
        clumping check asks; inf for a particle with no neighbour."""
        if self._neighbours is None:
            raise RuntimeError("near_pair_separation: the engine has not evaluated the state (no neighbour rows)")
        s, nl, ghosts = self.state, self._neighbours, self._ghosts
        distance = guards.nearest_in_rows(self._buffers["tab"], nl, s.n, ghosts.parent)
        return distance / (s.h / self.physics.h_fact)

    def div_B_error(self, B2: np.ndarray | None = None) -> np.ndarray:
        """h |div B| / |B| per particle (physics §11.7); zero where B = 0 and for a run without a field.
        `B2`: |B|^2 per particle, if the caller has it."""
        s, r = self.state, self.rates
        if r.div_B is None:
            return np.zeros(s.n)
        B2 = squared_norm(s.B) if B2 is None else B2
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(B2 > 0, s.h * np.abs(r.div_B) / np.sqrt(B2), 0.0)

    def diagnostics(self) -> dict[str, float]:
        """The history's row for this step: energies, momentum, mass, max|v|, the div B error (physics §11.7).
        Run every step, so its reductions avoid numpy's slow paths over the length-2 axis of an (N, 2) array,
        with the same bits: the squares' sums by columns, the momentum's row-after-row sum as a cumsum."""
        s, r = self.state, self.rates
        B2 = squared_norm(s.B)
        v2 = squared_norm(s.v)
        e_kin = 0.5 * float((s.m * v2).sum())
        e_mag = 0.5 * float((s.m * B2 / s.rho).sum())
        e_th = float((s.m * s.u).sum()) if self.physics.eos.adiabatic else 0.0
        e_psi = 0.0
        if self.physics.cleaning is not None and r.c_h > 0:
            e_psi = 0.5 * float((s.m * s.psi ** 2 / (s.rho * r.c_h ** 2)).sum())
        div_err = self.div_B_error(B2)
        p = [float(np.cumsum(s.m * s.v[:, i])[-1]) for i in (0, 1)]
        return {
            "t": s.t, "step": s.step, "dt": self.dt,
            "momentum_x": p[0], "momentum_y": p[1],
            "mass": float(s.m.sum()),
            "e_kin": e_kin, "e_mag": e_mag, "e_th": e_th, "e_psi": e_psi,
            "e_total": e_kin + e_mag + e_th + e_psi,
            "v_max": float(np.sqrt(v2).max()),
            "div_B_mean": float(div_err.mean()), "div_B_max": float(div_err.max()),
            "neighbours": r.neighbours, "density_iterations": r.density_iterations,
        }


def squared_norm(a: np.ndarray) -> np.ndarray:
    """|a_i|^2 for an (N, 2) array, by columns: numpy's sum over the length-2 row axis gives the same bits,
    slower."""
    return a[:, 0] * a[:, 0] + a[:, 1] * a[:, 1]
