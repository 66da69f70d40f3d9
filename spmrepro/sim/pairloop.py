"""The pair loop of a scene, assembled from the terms its effect set selects and compiled once per set.

`EffectSet` names what the pair loop computes: the stress treatment, second-order reconstruction,
whether there is a magnetic field (then induction, div B, magnetic stress), the xi correction and its
form, Dedner cleaning, the energy equation and the artificial stress's viscosity switch. Each physical term is a module of `terms/` that declares
what it packs into the per-particle table, what it reads of the partner, its scratch rows, its pair sums,
its arguments and its code for each phase of the loop (terms/term.py). `assemble(effects)` takes the
terms the set selects, in `terms.TERMS` order, and derives from them the table's columns, the scratch
rows, the accumulator's columns and every function's arguments; `source(effects)` puts their code into
SKELETON, the loop without any term: `pack` (the per-particle table), `gradients` (a term's function,
second order only), `pair_block` (the pair terms of one block of particles, in structure-of-arrays chunks
of a row's pairs) and `rates` (the blocks in parallel, then their sums). What a set does not select is not
in its source, its table, its scratch rows or its accumulator. The arithmetic of the terms is in the
numba functions of `forces.py` and `riemann.py`, inlined into the loop.

`pair_loop(effects)` writes the module to PAIRLOOP_DIR (env SPMREPRO_PAIRLOOP_DIR; default `_pairloops/`
next to this file, or ~/.cache/spmrepro/pairloops if that is not writable), named by the set and a digest
of this file, the terms and the term functions' source, so a changed term never meets a stale cache, and
imports it. Its functions are compiled for one signature each (SIGNATURES, at the module's end) with
cache=True, in a child process when the set is new; every process then loads the machine code from
numba's cache (pair_loop says why). Writing and importing happen under an exclusive file lock per set, so
pipeline jobs that start together compile a set once: the first compiles and caches, the others wait and
load.

Determinism: the half-pair scatter writes into PAIR_BLOCKS fixed blocks of consecutive particles (not one
per thread), and block c only has rows for particles >= its first, since a pair is taken from its lower
index. Every sum is taken in the same order whatever the thread count.
"""
from __future__ import annotations

import fcntl
import hashlib
import importlib.util
import os
import re
import subprocess
import sys
import textwrap
from dataclasses import asdict, dataclass
from functools import lru_cache
from operator import attrgetter
from pathlib import Path

import numba
import numpy as np

from . import forces, numba_cache, riemann, sources, terms
from .terms.term import COUNT, F1, F2, I1, KID, N_REAL, NBR, START, TAB, Arg, Column, Function, LoopInputs, PairSum

__all__ = ["EffectSet", "LoopInputs", "acc_rows", "assemble", "new_outputs", "pair_loop", "source", "values"]

ROW_CHUNKS = 256  # blocks of consecutive particles sharing the gradients' scratch rows (static, any thread count)
CHUNK = 72  # pairs per scratch row (not a power of two: the rows fall in different L1 sets)
PAIR_BLOCKS = 2  # blocks of the half-pair scatter: up to 2 threads share the pair loop (memory: 1.5 N rows)


@dataclass(frozen=True)
class EffectSet:
    """What the pair loop computes; every field is a compile-time choice (one compiled loop per set)."""

    stress: str = "riemann"        # one of terms.STRESS_KINDS: central | artificial | riemann
    second_order: bool = True      # riemann only: reconstructed states (physics §6.3)
    magnetic: bool = True          # a field: induction, div B, magnetic stress
    xi: bool = True                # the xi correction (magnetic only; off at xi = 0)
    xi_own_h: bool = True          # its B_b part with grad W(h_b) ("symmetric") or grad W(h_a) ("paper")
    cleaning: bool = False         # Dedner psi (magnetic only)
    adiabatic: bool = True         # the energy equation
    viscosity_switch: bool = False # artificial only: each particle's own alpha (terms/viscosity_switch.py)

    def __post_init__(self):
        terms.check_stress(self.stress)
        if self.stress != "riemann" and self.second_order:
            raise ValueError("second_order needs the riemann stress")
        if not self.magnetic and (self.xi or self.cleaning):
            raise ValueError("xi and cleaning need a magnetic field")
        if self.viscosity_switch and self.stress != "artificial":
            raise ValueError("viscosity_switch needs the artificial stress")
        if not self.xi and not self.xi_own_h:
            raise ValueError("xi_own_h is meaningless without xi")

    @property
    def name(self) -> str:
        """Readable key: e.g. riemann2-mhd-xi-clean-adiabatic, central-hydro-isothermal."""
        parts = [self.stress + ("2" if self.second_order else "") + ("-switch" if self.viscosity_switch else ""),
                 "mhd" if self.magnetic else "hydro"]
        if self.xi:
            parts.append("xi" if self.xi_own_h else "xipaper")
        if self.cleaning:
            parts.append("clean")
        parts.append("adiabatic" if self.adiabatic else "isothermal")
        return "-".join(parts)

    def describe(self) -> dict:
        return dict(asdict(self), name=self.name)


def all_effect_sets() -> list[EffectSet]:
    """Every effect set EffectSet allows (70)."""
    out = []
    for stress in terms.STRESS_KINDS:
        for second_order in (False, True) if stress == "riemann" else (False,):
            for magnetic in (False, True):
                xi_forms = ((False, True), (True, True), (True, False)) if magnetic else ((False, True),)
                for (xi, xi_own_h) in xi_forms:
                    for cleaning in (False, True) if magnetic else (False,):
                        for adiabatic in (False, True):
                            for switch in (False, True) if stress == "artificial" else (False,):
                                out.append(EffectSet(stress, second_order, magnetic, xi, xi_own_h, cleaning,
                                                     adiabatic, switch))
    return out


# the loop's own scratch rows, besides the partner's values and the terms' rows: the pairs' geometry
# (e, r, r/h_b, then both sides' slopes) and each pair's force, div v terms, signal speed and skip mark
GEOMETRY_ROWS = ("EX", "EY", "R", "S_B", "FA", "FB")
FORCE_ROWS = ("PF_X", "PF_Y", "DIVV_A", "DIVV_B", "SIG", "SKIP")
# the pair force and div v, which every loop sums, and the signal speed, a maximum (so last)
SUMS = ("FX", "FY", "DIVV")
MAXIMUM = "VSIG"
# the loop's own arguments, around the terms'
PACK_TAIL = (Arg("cnorm", "float64", lambda c: c.cnorm), Arg("parent", I1, lambda c: c.ghosts.parent),
             Arg("flip", "int8[:, ::1]", lambda c: c.ghosts.flip), TAB)
PARTNER = Arg("partner", I1, lambda c: c.partner)
ACC = Arg("acc", F2, lambda c: c.acc)
VSIG = Arg("vsig", F1)


@dataclass(frozen=True)
class Assembly:
    """An effect set's loop as its terms declare it: the names and arguments the generated module has."""

    terms: tuple
    columns: tuple[Column, ...]
    partner: tuple[str, ...]
    scratch: tuple[str, ...]
    sums: tuple[PairSum, ...]
    accumulators: tuple[str, ...]
    pack_args: tuple[Arg, ...]
    rates_args: tuple[Arg, ...]
    block_args: tuple[Arg, ...]
    outputs: tuple[Arg, ...]
    functions: tuple[Function, ...]
    rates: tuple[tuple[str, str], ...]


def _unique(items, key=lambda item: item):
    """Items in order, each once (a column two terms read is packed once, where the first declares it)."""
    seen, out = {}, []
    for item in items:
        k = key(item)
        if k in seen:
            if seen[k] != item:
                raise ValueError(f"two terms declare {k} differently: {seen[k]} and {item}")
            continue
        seen[k] = item
        out.append(item)
    return tuple(out)


@lru_cache(maxsize=None)
def assemble(effects: EffectSet) -> Assembly:
    """The loop of this set: its terms (terms.selected) and everything derived from their declarations."""
    chosen = tuple(terms.selected(effects))

    def every(what):
        return [item for term in chosen for item in term.get(what, effects)]

    name = attrgetter("name")
    partner = _unique(every("partner"))
    sums = _unique(every("sums"), key=lambda s: s.acc)
    outputs = _unique(every("outputs"), key=name)
    parameters = _unique(every("parameters"), key=name)
    head = (N_REAL, TAB, *_unique(every("arrays"), key=name), PARTNER, START, COUNT, NBR, KID)
    rates = {}
    for target, expression in every("rates"):
        rates[target] = f"{rates[target]} {expression}" if target in rates else expression
    return Assembly(
        terms=chosen,
        columns=_unique(every("columns"), key=name),
        partner=partner,
        scratch=_unique((*GEOMETRY_ROWS, *(f"{column}_B" for column in partner), *FORCE_ROWS, *every("scratch"))),
        sums=sums,
        accumulators=(*SUMS, *(s.acc for s in sums), MAXIMUM),
        pack_args=(*_unique(every("inputs"), key=name), *PACK_TAIL),
        rates_args=(*head, *parameters, ACC, *outputs, VSIG),
        block_args=(*head, *(p for p in parameters if p.pairs), ACC),
        outputs=(*outputs, VSIG),
        functions=_unique(every("functions"), key=name),
        rates=tuple(rates.items()),
    )


def columns(effects: EffectSet) -> list[str]:
    return [column.name for column in assemble(effects).columns]


def accumulators(effects: EffectSet) -> list[str]:
    return list(assemble(effects).accumulators)


def scratch(effects: EffectSet) -> list[str]:
    return list(assemble(effects).scratch)


def acc_rows(n_real: int) -> int:
    """Rows of the half-pair accumulator: block c holds particles [first_c, n_real)."""
    return sum(n_real - c * n_real // PAIR_BLOCKS for c in range(PAIR_BLOCKS))


def values(args, inputs: LoopInputs) -> list:
    """The values of a generated function's arguments, in its order: each declared argument's `value`, or
    for an output its array in `inputs.out`."""
    return [inputs.out[arg.name] if arg.value is None else arg.value(inputs) for arg in args]


def new_outputs(effects: EffectSet, n: int) -> dict[str, np.ndarray]:
    """Empty arrays for the rates' outputs of this set, by name: (n, 2) for a vector, (n,) for a scalar."""
    return {arg.name: np.empty((n, 2) if arg.type == F2 else n) for arg in assemble(effects).outputs}


# The loop without any term. Each line that is only `{phase}` takes, in TERMS order, the selected terms'
# code for that phase, at its indentation; `table`, `gather` (first), `init`, `sum`, `scatter`, `own` and
# `rate` are derived from the terms' columns, partner values, pair sums and rates.
SKELETON = '''
@numba.njit(parallel=True, cache=True, error_model="numpy")
def pack({pack_args}):
    """Fill the pair-loop table tab (N_ext, N_COL) from the real particles' arrays.

    Rows past the N real ones are ghosts: the parent's row, with the ghost's position, and for a mirror
    wall the velocity's normal component, B's tangential component and psi reversed (a mirror image of the
    MHD state: B a pseudovector, div B and so psi odd; physics §9).
    """
    n = m.size
    for i in prange(x_ext.shape[0]):
        a = np.int64(i)
        sx = 1.0
        sy = 1.0
        if i >= n:
            a = np.int64(parent[i - n])
            if flip[i - n, 0]:
                sx = -1.0
            if flip[i - n, 1]:
                sy = -1.0
        {table}
{functions}


@numba.njit(**BLOCK_JIT)
def pair_block(c, {block_args}):
    """Block c of the pair loop: the pair terms of particles [c n_real / PAIR_BLOCKS, (c+1) n_real / PAIR_BLOCKS),
    summed into the block's rows of acc.

    Each physical pair is evaluated once and its terms are added to both particles: block c of PAIR_BLOCKS
    consecutive particles writes b's side into its own rows of acc (rows for particles >= its first,
    at acc[base_c + t - first_c]), and a last pass adds the blocks in order. partner[b], for an extended index
    b, is the real particle that receives b's side of the pair: b itself (real), the parent of a periodic
    image, or -1 for a mirror ghost (the wall's reaction belongs to no particle: the pair is one-sided,
    and the mirror partner computes its own). A pair is taken from the side with the smaller real index;
    periodic images of a particle itself contribute exactly zero and are skipped.

    A row's taken pairs are done in chunks of up to CHUNK, in structure-of-arrays form: one scratch row
    w[Q : Q + CHUNK] per quantity Q (SCRATCH), at offsets fixed at compile time so that LLVM can prove the
    rows apart and vectorise the arithmetic. Per chunk: the pairs taken and their separations (scalar);
    distances and both sides' kernel slopes (vectorised); the partners' table values gathered into rows
    (scalar); for the riemann stress the reconstruction and the second-order start of P* (vectorised), then the
    iteration for the few pairs that need it (scalar); the pair terms (vectorised); and the sums and the
    scatter, in row order (scalar), so every sum is taken in the same order whatever the thread count.
    """
    w = np.empty(N_SCRATCH * CHUNK)
    taken = np.empty(CHUNK, dtype=np.int64)
    first = c * n_real // PAIR_BLOCKS
    base = 0
    for c2 in range(c):
        base += n_real - c2 * n_real // PAIR_BLOCKS
    for row in range(base, base + n_real - first):
        for i in range(N_ACC):
            acc[row, i] = 0.0
    for a in range(first, (c + 1) * n_real // PAIR_BLOCKS):
        nrow = start[a]
        kfa = tab[a, KFAC]
        inv_ha = tab[a, INV_H]
        rhoa = tab[a, RHO]
        ioma = tab[a, INV_OMEGA]
        afa = tab[a, A_FAC]
        pa = tab[a, PRESS]
        ma = tab[a, MASS]
        vax = tab[a, VX]
        vay = tab[a, VY]
        xa = tab[a, X]
        ya = tab[a, Y]
        cfa = tab[a, CF]
        {load}
        fx = 0.0
        fy = 0.0
        div_va = 0.0
        {init}
        vmax = cfa
        end = count[a]
        k = 0
        while k < end:
            m = 0
            while k < end and m < CHUNK:
                b = nbr[nrow + k]
                k += 1
                t = partner[b]
                if 0 <= t <= a:
                    continue
                dx = xa - tab[b, X]
                dy = ya - tab[b, Y]
                taken[m] = b
                w[EX + m] = dx
                w[EY + m] = dy
                w[R + m] = dx * dx + dy * dy
                w[S_B + m] = tab[b, INV_H]
                m += 1
            for j in range(m):
                r = math.sqrt(w[R + j])
                inv_r = 1.0 / r
                w[R + j] = r
                w[EX + j] = w[EX + j] * inv_r
                w[EY + j] = w[EY + j] * inv_r
                w[S_B + j] = r * w[S_B + j]
            shape_d1_row(kid, w[R:R + CHUNK], inv_ha, m, w[FA:FA + CHUNK])
            shape_d1_row(kid, w[S_B:S_B + CHUNK], 1.0, m, w[FB:FB + CHUNK])
            for j in range(m):
                b = taken[j]
                w[FB + j] = tab[b, KFAC] * w[FB + j]
                {gather}
            {solve}
            for j in range(m):
                r = w[R + j]
                ex = w[EX + j]
                ey = w[EY + j]
                fa = kfa * w[FA + j]
                fb = w[FB + j]
                rhob = w[RHO_B + j]
                pb = w[PRESS_B + j]
                aa = fa * afa
                ab = fb * w[A_FAC_B + j]
                g = aa + ab
                vbx = w[VX_B + j]
                vby = w[VY_B + j]
                vabx = vax - vbx
                vaby = vay - vby
                vdote = vabx * ex + vaby * ey
                {force}
                w[PF_X + j] = pfx
                w[PF_Y + j] = pfy
                w[DIVV_A + j] = vdote * fa
                w[DIVV_B + j] = vdote * fb
                w[SIG + j] = 0.5 * (cfa + w[CF_B + j]) + abs(vdote)
                w[SKIP + j] = 1.0 if ((fa == 0.0) & (fb == 0.0)) | (r == 0.0) else 0.0
                {pair}
            for j in range(m):
                if w[SKIP + j] != 0.0:
                    continue
                mb = w[MASS_B + j]
                pfx = w[PF_X + j]
                pfy = w[PF_Y + j]
                s = w[SIG + j]
                fx += mb * pfx
                fy += mb * pfy
                div_va += mb * w[DIVV_A + j]
                {sum}
                if s > vmax:
                    vmax = s
                t = partner[taken[j]]
                if t >= 0:
                    row = base + t - first
                    acc[row, FX] -= ma * pfx
                    acc[row, FY] -= ma * pfy
                    acc[row, DIVV] += ma * w[DIVV_B + j]
                    {scatter}
                    if s > acc[row, VSIG]:
                        acc[row, VSIG] = s
        row = base + a - first
        acc[row, FX] += fx
        acc[row, FY] += fy
        acc[row, DIVV] += div_va
        {own}
        if vmax > acc[row, VSIG]:
            acc[row, VSIG] = vmax


@numba.njit(**PAIR_JIT)
def rates({rates_args}):
    """The effect set's rates of the real particles: dv/dt, div v and the timestep signal speed, and as the
    set names them d(B/rho)/dt and div B (a field), du/dt (the energy equation).

    The pair blocks (pair_block) in parallel, then their sums added in block order. pair_block is a
    function of its own, compiled once with the same flags: numba's parfor passes copy the IR of a prange
    body many times over, and a short body keeps the set's cold compile within bounds.
    """
    for c in prange(PAIR_BLOCKS):
        pair_block(np.int64(c), {block_args})  # (the gufunc's index is unsigned: one signature, one compile)
    for a in prange(n_real):
        tot = acc[a]  # the blocks' sums are reduced into block 0's row (no allocation per particle)
        base = n_real
        for c in range(1, PAIR_BLOCKS):
            first = c * n_real // PAIR_BLOCKS
            if a >= first:
                for i in range(N_ACC - 1):
                    tot[i] += acc[base + a - first, i]
                tot[VSIG] = max(tot[VSIG], acc[base + a - first, VSIG])
            base += n_real - first
        {rate}
        vsig[a] = tot[VSIG]
'''

HEADER = '''"""Pair loop for the effect set {name} (generated by spmrepro.sim.pairloop; do not edit).

{effects}
"""
import math

import numba
import numpy as np
from numba import prange

from spmrepro.kernels import shape_d1_row
from spmrepro.sim.forces import {forces_imports}
{riemann_imports}

BLOCK_JIT = dict(PAIR_JIT, parallel=False)

PAIR_BLOCKS = {blocks}
ROW_CHUNKS = {row_chunks}
CHUNK = {chunk}
XI_OWN_H = {xi_own_h}
{columns}
N_COL = {n_col}
{accumulators}
N_ACC = {n_acc}
{scratch}
N_SCRATCH = {n_scratch}
'''



def _lines(code: str) -> list[str]:
    return textwrap.dedent(code).strip("\n").split("\n") if code.strip() else []


def _phases(fx: EffectSet, loop: Assembly) -> dict[str, list[str]]:
    """The lines of each placeholder of SKELETON for this set (before indentation)."""
    def code(phase):
        return [line for term in loop.terms for line in _lines(term.phase(phase, fx))]

    functions = []
    for function in loop.functions:
        functions += ["", ""] + _lines(function.source)
    return {
        "table": [f"tab[i, {c.name}] = {c.pack}" for c in loop.columns],
        "functions": functions,
        "load": list(dict.fromkeys(code("load"))),  # a value two terms read of a is loaded once
        "init": [f"{s.local} = 0.0" for s in loop.sums],
        "gather": [f"w[{name}_B + j] = tab[b, {name}]" for name in loop.partner] + code("gather"),
        "solve": code("solve"),
        "force": code("force"),
        "pair": code("pair"),
        "sum": [f"{s.local} += mb * w[{s.a_row} + j]" for s in loop.sums],
        "scatter": [f"acc[row, {s.acc}] {s.sign}= ma * w[{s.b_row} + j]" for s in loop.sums],
        "own": [f"acc[row, {s.acc}] += {s.local}" for s in loop.sums],
        "rate": [f"{target} = {expression}" for target, expression in loop.rates],
    }


def _fill(skeleton: str, phases: dict[str, list[str]]) -> str:
    out = []
    for line in skeleton.splitlines():
        slot = re.fullmatch(r"(\s*)\{(\w+)\}", line)
        if slot is None:
            out.append(line)
        else:
            indent, phase = slot.groups()
            out += [indent + text if text else text for text in phases[phase]]
    return "\n".join(out) + "\n"


def _args(args) -> str:
    return ", ".join(arg.name for arg in args)


def _signature(args) -> str:
    return "void(" + ", ".join(arg.type for arg in args) + ")"


def _callees(body: str, module) -> list[str]:
    """The numba functions of `module` that the body calls, by name (the module imports only those)."""
    return [name for name, obj in sorted(vars(module).items())
            if hasattr(obj, "py_func") and obj.__module__ == module.__name__ and name != "row_distances"
            and re.search(rf"\b{name}\(", body)]


def source(effects: EffectSet) -> str:
    """The generated module's text for this set."""
    loop = assemble(effects)
    body = _fill(SKELETON, _phases(effects, loop))
    for key, args in (("pack_args", loop.pack_args), ("rates_args", loop.rates_args),
                      ("block_args", loop.block_args)):
        body = body.replace("{" + key + "}", _args(args))
    signatures = {"pack": _signature(loop.pack_args), "rates": _signature(loop.rates_args)}
    signatures.update({f.name: _signature(f.args) for f in loop.functions})
    called = {"forces": _callees(body, forces), "riemann": _callees(body, riemann)}
    cols, accs, rows = columns(effects), accumulators(effects), scratch(effects)
    header = HEADER.format(
        name=effects.name, effects="\n".join(f"{k}: {v}" for k, v in asdict(effects).items()),
        forces_imports=", ".join(["PAIR_JIT", "row_distances"] + called["forces"]),
        riemann_imports=f"from spmrepro.sim.riemann import {', '.join(called['riemann'])}" if called["riemann"] else "",
        blocks=PAIR_BLOCKS, row_chunks=ROW_CHUNKS, xi_own_h=effects.xi_own_h,
        columns="(" + ", ".join(cols) + ",) = range(%d)" % len(cols), n_col=len(cols),
        accumulators="(" + ", ".join(accs) + ",) = range(%d)" % len(accs), n_acc=len(accs), chunk=CHUNK,
        scratch="(" + ", ".join(rows) + ",) = range(0, %d, CHUNK)" % (len(rows) * CHUNK), n_scratch=len(rows))
    return header + body + f"\n\n# compiled by pairloop.pair_loop, each for this signature only\nSIGNATURES = {signatures!r}\n"


def source_digests() -> dict[str, str]:
    """sha256 of each effect set's generated module, by set name (tests/data/pairloop_sources.json)."""
    return {fx.name: hashlib.sha256(source(fx).encode()).hexdigest() for fx in all_effect_sets()}


def pairloop_dir() -> Path:
    if "SPMREPRO_PAIRLOOP_DIR" in os.environ:
        return Path(os.environ["SPMREPRO_PAIRLOOP_DIR"])
    here = Path(__file__).with_name("_pairloops")
    try:
        here.mkdir(exist_ok=True)
        if os.access(here, os.W_OK):
            return here
    except OSError:
        pass
    return Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / "spmrepro" / "pairloops"


def module_path(effects: EffectSet) -> Path:
    return pairloop_dir() / f"pairloop_{effects.name.replace('-', '_')}_{sources.digest(sources.PAIR_LOOP, length=12)}.py"


@lru_cache(maxsize=None)
def pair_loop(effects: EffectSet):
    """The compiled module of this set (pack, gradients if second order, rates), generated if needed.

    Under an exclusive lock on the set's lock file: write the module if it is missing (never rewrite
    it: numba's cache is keyed on its modification time), then import it, which compiles or loads
    the cache. A concurrent job for the same set waits at the lock and then only loads.

    A set that is not in numba's cache is compiled in a child process, and every process, the first
    too, then loads it from the cache. numba compiles a prange body twice, alone and again inside its
    caller; a process that compiles runs the first, the cache keeps the second, and with fastmath LLVM
    may fuse different multiply-adds in the two (docs/explanation/determinism.md). So whatever a
    loop's arithmetic, every process runs the same machine code and gives the same bits.
    """
    path = module_path(effects)
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path.with_suffix(".lock"), "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        try:
            if not path.exists():
                tmp = path.with_suffix(f".{os.getpid()}.tmp")
                tmp.write_text(source(effects))
                os.replace(tmp, path)
            module = _import(path)
            module.compiled_in_child = not _in_cache(module)  # (this process asked for the compile)
            if module.compiled_in_child:
                _compile_in_child(path)
            _compile(module)
        finally:
            fcntl.flock(lock, fcntl.LOCK_UN)
    return module


def _import(path: Path):
    """Execute the generated module: its functions are defined, not yet compiled."""
    name = f"spmrepro_pairloops.{path.stem}"
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module  # the cached code's environment is found by this name
    spec.loader.exec_module(module)
    return module


def _in_cache(module) -> bool:
    """Whether numba's disk cache has an entry for every function of the module and its signature."""
    return all(numba_cache.has_entry(getattr(module, name), sig) for name, sig in module.SIGNATURES.items())


def _compile(module) -> None:
    """Compile (or load from the cache) each function for its signature; then no other signature is accepted."""
    for name, sig in module.SIGNATURES.items():
        f = getattr(module, name)
        f.compile(sig)
        f.disable_compile()


def _compile_in_child(path: Path) -> None:
    """Compile the module in a child process, which fills numba's disk cache, so that this process loads it."""
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(p for p in sys.path if p))
    code = ("import sys; from pathlib import Path; from spmrepro.sim import pairloop; "
            "pairloop._compile(pairloop._import(Path(sys.argv[1])))")
    done = subprocess.run([sys.executable, "-c", code, str(path)], env=env, capture_output=True, text=True)
    if done.returncode != 0:
        last = (done.stderr.strip().splitlines() or ["no message"])[-1]
        raise RuntimeError(f"compiling the pair loop {path.name} failed: {last}")
