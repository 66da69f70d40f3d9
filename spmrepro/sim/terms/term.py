"""What a term of the pair loop declares, as data the assembler (sim/pairloop.py) reads.

A `Term` is one physical term of the rates: what it packs into the per-particle table (`columns`, from
the arrays `inputs`), what it reads of the partner (`partner`: table columns gathered into scratch rows
NAME_B), its own scratch rows, its pair sums (`sums`), the arguments and outputs of the compiled loop it
needs, compiled functions of its own (`functions`, placed before the pair loop), and its code for each
phase of the loop (`code`: phase name -> source lines). Any declaration may instead be a function of the
effect set returning it, for a term whose form depends on another term (the Riemann stress with or
without a field, the heat of each stress treatment).

The phases, in the order the loop runs them (the placeholders of pairloop.SKELETON):
  load       particle a's values, before its row
  gather     partner values that are not table columns (the partner's gradients), after the table's
  solve      passes over a chunk of pairs before the pair terms (the Riemann problems)
  force      the pair force (pfx, pfy) and what it needs: the stress T.e of each side, the stress treatment
  pair       the other pair terms, each stored into its scratch rows for the sums
The per-particle table's pack lines, the partner's rows, the sums, the scatter into b's accumulator
row and the rates are derived from `columns`, `partner`, `sums` and `rates`.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Callable

F2 = "float64[:, ::1]"
F1 = "float64[::1]"
I1 = "int64[::1]"


@dataclass
class LoopInputs:
    """What the engine holds for one evaluation, from which each argument of the loop is taken (`Arg.value`)."""

    state: Any  # sim.state.State: the real particles
    physics: Any  # sim.engine.Physics
    ghosts: Any  # neighbours.Ghosts: parent, flip
    neighbours: Any  # the neighbour rows: start, count, nbr
    x_ext: Any = None  # positions of real and ghost particles (N_ext, 2)
    P: Any = None  # pressure
    cs2: Any = None  # squared sound speed
    cf: Any = None  # fast speed
    B: Any = None  # field (N, 2), HL units
    cnorm: float = 0.0  # the kernel's normalisation C_2
    tab: Any = None  # the per-particle table (N_ext, N_COL)
    grad: Any = None  # the gradients (N_ext, N_GRAD), second order only
    partner: Any = None  # the real particle receiving b's side of a pair, -1 for a mirror ghost
    acc: Any = None  # the half-pair accumulator
    out: dict = field(default_factory=dict)  # the rates' output arrays, by name


@dataclass(frozen=True)
class Arg:
    """An argument of a generated function: its name, numba type and where the engine takes it from.

    `value` is None for an output (allocated per real particle from its type: F2 is (N, 2), F1 is (N,)).
    `pairs`: a parameter of the pair terms, passed on to pair_block; False for one used only in the rates'
    last pass (xi)."""

    name: str
    type: str
    value: Callable[[LoopInputs], Any] | None = None
    pairs: bool = True


# the arguments every loop has: the particle count, the table, the neighbour rows and the kernel
N_REAL = Arg("n_real", "int64", lambda c: c.state.n)
TAB = Arg("tab", F2, lambda c: c.tab)
START = Arg("start", I1, lambda c: c.neighbours.start)
COUNT = Arg("count", I1, lambda c: c.neighbours.count)
NBR = Arg("nbr", "int32[::1]", lambda c: c.neighbours.nbr)
KID = Arg("kid", "int64", lambda c: c.physics.kernel.kid)


@dataclass(frozen=True)
class Column:
    """A column of the per-particle table and its pack expression: a's value, `sx`/`sy` the mirror signs."""

    name: str
    pack: str


@dataclass(frozen=True)
class PairSum:
    """A pair sum with its own accumulator: a's side m_b w[a_row] summed in `local`, b's side m_a w[b_row]
    added to b's accumulator row with `sign`."""

    acc: str
    local: str
    a_row: str
    b_row: str
    sign: str = "+"


@dataclass(frozen=True)
class Function:
    """A compiled function of the module besides pack and rates: its source and its arguments."""

    name: str
    source: str
    args: tuple[Arg, ...]


def lines(*pieces: str) -> str:
    """Pieces of a term's code (each a run of lines) as one."""
    return "".join(piece.strip("\n") + "\n" for piece in pieces if piece.strip())


def always(fx) -> bool:
    return True


@dataclass(frozen=True)
class Term:
    """One term of the pair loop (module docstring). `stress`: the stress treatment this term is (the
    effect set's `stress` selects it); `needs`: the effect sets that have it."""

    name: str
    needs: Callable[[Any], bool] = always
    stress: str | None = None
    columns: Any = ()  # tuple[Column, ...]
    inputs: Any = ()  # tuple[Arg, ...]: pack's arrays
    partner: Any = ()  # tuple[str, ...]: table columns gathered from the partner
    scratch: Any = ()  # tuple[str, ...]: own scratch rows
    sums: Any = ()  # tuple[PairSum, ...]
    arrays: Any = ()  # tuple[Arg, ...]: rates' array inputs
    parameters: Any = ()  # tuple[Arg, ...]: rates' scalars
    outputs: Any = ()  # tuple[Arg, ...]: rates' outputs
    rates: Any = ()  # tuple[(target, expression), ...]: a later term's expression for a target is appended
    functions: Any = ()  # tuple[Function, ...]
    code: dict = field(default_factory=dict)  # phase -> source lines, or a function of the effect set

    def selected(self, fx) -> bool:
        return (self.stress is None or fx.stress == self.stress) and self.needs(fx)

    def get(self, what: str, fx):
        """A declaration for this effect set."""
        value = getattr(self, what)
        return value(fx) if callable(value) else value

    def phase(self, name: str, fx) -> str:
        value = self.code.get(name, "")
        return value(fx) if callable(value) else value
