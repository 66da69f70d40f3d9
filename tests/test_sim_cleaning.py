"""Dedner divergence cleaning on a seeded div B blob (physics §7)."""
import numpy as np

from spmrepro.sim.effects import Adiabatic, Cleaning
from spmrepro.sim.engine import Engine, Physics
from spmrepro.sim.state import Box, uniform_state
from spmrepro.sim.terms import STRESS_KINDS

BOX = Box((-0.5, -0.5), (0.5, 0.5))


def run_blob(cleaning, steps=60):
    s = uniform_state(BOX, (32, 32), 1.0, 1.2, B_hl=(1.0, 0.0), u0=1.0)
    s.b[:, 0] += 0.5 * np.exp(-(s.x ** 2).sum(axis=1) / 0.1 ** 2)  # div B = d B_x / dx != 0
    eng = Engine(s, BOX, Physics(stress="central", xi=0.0, eos=Adiabatic(5.0 / 3.0), cleaning=cleaning))
    history = [eng.diagnostics()]
    for _ in range(steps):
        eng.step()
        history.append(eng.diagnostics())
    return history


def test_cleaning_lowers_divergence_without_raising_energy():
    cleaned = run_blob(Cleaning(sigma=0.3))
    uncleaned = run_blob(None)
    start = cleaned[0]["div_B_max"]
    # measured: 0.102 -> 0.0035 with cleaning; 0.115 without (the blob only moves)
    assert cleaned[-1]["div_B_max"] < 0.1 * start
    assert cleaned[-1]["div_B_max"] < 0.1 * uncleaned[-1]["div_B_max"]
    energy = np.array([d["e_total"] for d in cleaned])
    # the total (kinetic + thermal + magnetic + psi) energy never rises; 1e-6 allows the truncated
    # Gaussian's edge jumps (5e-6 of E over this run without cleaning, either sign)
    assert energy.max() <= energy[0] * (1 + 1e-6)
    assert energy[-1] < energy[0]  # the parabolic term (sigma) removes energy
