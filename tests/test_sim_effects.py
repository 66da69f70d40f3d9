"""Effects as units: each scene's pair loop holds only the terms it names.

For every effect, a physics without it has no array for it (Rates, the particle table, the half-pair
accumulator) and its generated loop does not call the term; a hydrodynamic run equals the MHD loop at
B = 0 to round-off; the generated module is compiled once however many jobs ask for it at once.
"""
import ast
import builtins
import dis
import importlib
import json
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

from spmrepro.sim.effects import Adiabatic, Cleaning
from spmrepro.sim.engine import Engine, Physics
from spmrepro.sim.pairloop import all_effect_sets, accumulators, assemble, columns, scratch, source, source_digests
from spmrepro.sim.state import Box, uniform_state
from spmrepro.sim.terms import STRESS_KINDS

BOX = Box((0.0, 0.0), (1.0, 1.0))
FULL = Physics(stress="riemann", xi=1.0, eos=Adiabatic(1.4), cleaning=Cleaning())


def rates_source(effects):
    """The generated pair_block and rates (the pair loop's source past pack and gradients)."""
    text = source(effects)
    return text[text.index("def pair_block("):]


def disturbed(n=12, B=(1.0, 0.5)):
    rng = np.random.default_rng(7)
    s = uniform_state(BOX, (n, n), 1.0, 1.2, B_hl=B, u0=1.5)
    s.x += 0.1 / n * rng.standard_normal(s.x.shape)
    s.v += 0.1 * rng.standard_normal(s.v.shape)
    s.u *= 1.0 + 0.1 * rng.random(s.n)
    return s


ART = dict(stress="artificial", xi=1.0)
# effect: (physics with it, physics without it, Rates fields the latter must not have, its table columns,
# accumulator columns and pair terms, present with the effect and absent without it)
WITHOUT = {
    "field": (FULL, Physics(stress="riemann", xi=0.0, eos=Adiabatic(1.4), magnetic=False), ["db", "div_B", "dpsi"],
              ["BX", "BY", "SQRT_RHO", "PSI"], ["INDX", "DISX", "DIVB", "XI"],
              ["riemann_magnetic_stress", "riemann_resistivity", "xi_sums", "cleaning_flux"]),
    "energy equation": (Physics(eos=Adiabatic(1.4), **ART), Physics(**ART), ["du"], ["U"], ["HEAT"],
                        ["work_to_heat", "artificial_conduction"]),
    "cleaning": (FULL, Physics(stress="riemann", xi=1.0, eos=Adiabatic(1.4)), ["dpsi"], ["PSI"], [],
                 ["cleaning_flux"]),
    "xi": (FULL, Physics(stress="riemann", xi=0.0, eos=Adiabatic(1.4), cleaning=Cleaning()), [], [], ["XI"],
           ["xi_sums"]),
    "second order": (FULL, Physics(stress="riemann", second_order=False, eos=Adiabatic(1.4), cleaning=Cleaning()),
                     [], ["VOL", "CS2"], [], ["reconstruct", "is_shock", "gradients"]),
    "riemann and artificial": (FULL, Physics(stress="central", eos=Adiabatic(1.4), cleaning=Cleaning()), [],
                               ["SQRT_RHO", "CS2"], [],
                               ["compressive_states", "pressure_start", "iterate_pressure", "riemann_magnetic_stress"]),
    "artificial": (Physics(eos=Adiabatic(1.4), **ART), Physics(stress="central", eos=Adiabatic(1.4)), [],
                   ["CS2", "U"], [], ["artificial_viscosity", "artificial_resistivity", "artificial_conduction",
                                      "fast_speed_along"]),
}


@pytest.mark.parametrize("effect", WITHOUT)
def test_a_physics_without_an_effect_has_no_array_and_no_term_for_it(effect):
    with_it, physics, rates_fields, cols, accs, terms = WITHOUT[effect]
    fx = physics.effects
    assert set(cols) <= set(columns(with_it.effects)) and set(accs) <= set(accumulators(with_it.effects))
    assert not set(cols) & set(columns(fx)) and not set(accs) & set(accumulators(fx))
    text_with, text = source(with_it.effects), source(fx)
    for term in terms:
        assert f"{term}(" in text_with and f"{term}(" not in text, term
    engine = Engine(disturbed(B=(1.0, 0.5) if fx.magnetic else (0.0, 0.0)), BOX, physics)
    engine.step()
    for name in rates_fields:
        assert getattr(engine.rates, name) is None, name
    assert engine._loop.N_COL == len(columns(fx)) and engine._acc.shape[1] == len(accumulators(fx))


def test_isothermal_hydro_central_is_the_smallest_loop():
    fx = Physics(stress="central", magnetic=False).effects
    assert fx.name == "central-hydro-isothermal"
    assert accumulators(fx) == ["FX", "FY", "DIVV", "VSIG"]
    assert "acc[row, " in rates_source(fx) and "B" not in columns(fx)


@pytest.mark.parametrize("stress", STRESS_KINDS)
@pytest.mark.parametrize("adiabatic", [False, True])
def test_hydro_loop_equals_mhd_loop_at_zero_field(stress, adiabatic):
    eos = Adiabatic(1.4) if adiabatic else None
    kw = dict(stress=stress, xi=1.0, **({"eos": eos} if eos else {}))
    hydro = Engine(disturbed(B=(0.0, 0.0)), BOX, Physics(magnetic=False, **kw))
    mhd = Engine(disturbed(B=(0.0, 0.0)), BOX, Physics(magnetic=True, **kw))
    assert hydro.effects.name != mhd.effects.name
    for _ in range(4):
        hydro.step()
        mhd.step()
    # the magnetic terms add exact zeros at B = 0; only the grouping of a few sums differs (round-off)
    for q in ("x", "v", "u", "rho", "h"):
        a, b = getattr(hydro.state, q), getattr(mhd.state, q)
        assert np.abs(a - b).max() <= 1e-14 * np.abs(b).max(), q
    assert np.abs(mhd.rates.db).max() == 0.0


def test_engine_reports_its_effect_set_in_summary(tmp_path):
    from spmrepro.sim.run import run_scene
    from spmrepro.sim.scene import build_scene

    scene = build_scene({"particles": {"lattice": [8, 8]}, "physics": {"stress": "central", "xi": 0.0},
                         "initial": {"magnetic_field": {"B": [1.0, 0.0]}}, "run": {"t_end": 1.0, "max_steps": 2}})
    run_scene(scene, tmp_path)
    effects = json.loads((tmp_path / "summary.json").read_text())["effects"]
    assert effects == scene.physics.effects.describe()
    assert effects["name"] == "central-mhd-isothermal"


def test_parallel_jobs_compile_an_effect_set_once(tmp_path):
    """Two processes ask for the same new set at once: one has it compiled (in a child process), the other
    waits and loads; both then run the cache's copy (a hit, no miss)."""
    code = textwrap.dedent("""
        from spmrepro.sim.pairloop import EffectSet, pair_loop
        loop = pair_loop(EffectSet(stress="central", second_order=False, magnetic=False, xi=False,
                                   adiabatic=False))
        print(int(loop.compiled_in_child), sum(loop.rates.stats.cache_misses.values()),
              sum(loop.rates.stats.cache_hits.values()))
    """)
    env = dict(os.environ, SPMREPRO_PAIRLOOP_DIR=str(tmp_path), NUMBA_CACHE_DIR=str(tmp_path / "numba"))
    jobs = [subprocess.Popen([sys.executable, "-c", code], env=env, stdout=subprocess.PIPE, text=True)
            for _ in range(2)]
    counts = [tuple(map(int, job.communicate()[0].split())) for job in jobs]
    assert all(job.returncode == 0 for job in jobs)
    assert sorted(counts) == [(0, 0, 1), (1, 0, 1)], counts
    assert len(list(tmp_path.glob("pairloop_*.py"))) == 1


def _numba_callees(func):
    """The numba functions a numba function's Python source calls by a global name."""
    from numba.core.registry import CPUDispatcher

    code = func.py_func.__code__
    names = set(code.co_names)
    for const in code.co_consts:  # nested code (comprehensions) keeps its own names
        if hasattr(const, "co_names"):
            names |= set(const.co_names)
    for name in sorted(names):
        obj = func.py_func.__globals__.get(name)
        if isinstance(obj, CPUDispatcher):
            yield name, obj


@pytest.mark.parametrize("effects", [FULL.effects, Physics(stress="central", magnetic=False).effects,
                                     Physics(eos=Adiabatic(1.4), **ART).effects], ids=lambda fx: fx.name)
def test_the_fastmath_loops_call_only_inlined_functions(effects):
    """Every numba function a generated loop reaches is inline="always", so it is compiled into the loop
    with the loop's own flags. A callee compiled on its own would (a) take the fastmath flags of the first
    caller that compiled it, and numba caches that machine code for every later caller; and (b) be linked
    either from fresh IR, which LLVM may inline (and then it contracts the loop's own multiply-adds
    differently), or from the cache, which it cannot: results would depend on which process compiled what
    first, at 1e-15 (docs/explanation/determinism.md)."""
    seen, todo = set(), []
    for node in ast.walk(ast.parse(source(effects))):
        if isinstance(node, ast.ImportFrom) and node.module.startswith("spmrepro"):
            module = importlib.import_module(node.module)
            todo += [(alias.name, getattr(module, alias.name)) for alias in node.names]
    todo = [(name, obj) for name, obj in todo if hasattr(obj, "py_func")]
    assert todo, "the generated module imports no numba functions: the test looks at nothing"
    while todo:
        name, func = todo.pop()
        if name in seen:
            continue
        seen.add(name)
        assert func.targetoptions.get("inline") == "always", f"{name} is called from a fastmath loop but not inlined"
        todo += list(_numba_callees(func))
    assert "exp" in seen  # reached only through shape_d1_row: the walk follows callees, not just the imports


def test_every_effect_set_is_enumerated_once():
    sets = all_effect_sets()
    assert len(sets) == len({fx.name for fx in sets}) == 70


@pytest.mark.parametrize("effects", all_effect_sets(), ids=lambda fx: fx.name)
def test_a_generated_module_defines_every_name_it_reads_and_takes_its_declared_arguments(effects, tmp_path):
    """Without compiling: every global a generated function reads (a column, a scratch row, an accumulator,
    a term function) is defined by the module, and each function takes the arguments the terms declare, with
    one numba type each in SIGNATURES."""
    path = tmp_path / "loop.py"  # (numba's cache=True wants a source file)
    path.write_text(source(effects))
    namespace = {}
    exec(compile(path.read_text(), str(path), "exec"), namespace)  # defines the dispatchers, compiles nothing
    loop = assemble(effects)
    declared = {"pack": loop.pack_args, "rates": loop.rates_args, **{f.name: f.args for f in loop.functions}}
    assert list(namespace["SIGNATURES"]) == list(declared)
    for name, args in declared.items():
        py_func = namespace[name].py_func
        assert py_func.__code__.co_varnames[:py_func.__code__.co_argcount] == tuple(a.name for a in args)
        assert namespace["SIGNATURES"][name].count(",") + 1 == len(args) + sum(a.type.count(",") for a in args)
    for name in ("pack", "pair_block", "rates", *(f.name for f in loop.functions)):
        code = namespace[name].py_func.__code__
        names = {i.argval for i in dis.get_instructions(code) if i.opname == "LOAD_GLOBAL"} - set(vars(builtins))
        assert names <= set(namespace), (name, names - set(namespace))


def test_the_generated_sources_are_the_recorded_ones():
    """tests/data/pairloop_sources.json holds the sha256 of each effect set's generated module: the
    modules whose results the regression, thread and cache tests check. A change to the skeleton, the
    assembler or a term that changes any generated source fails here; it needs those tests' evidence
    (results bit for bit), and then new digests:
    python -c 'import json; from spmrepro.sim.pairloop import source_digests;
    print(json.dumps(source_digests(), indent=1, sort_keys=True))' > tests/data/pairloop_sources.json"""
    recorded = json.loads((Path(__file__).parent / "data" / "pairloop_sources.json").read_text())
    changed = [name for name, digest in source_digests().items() if recorded.get(name) != digest]
    assert not changed and len(recorded) == 70, changed


def test_a_term_declares_what_its_code_reads():
    """Each table column, partner row and accumulator a set's source names is declared by one of its
    terms (or is the loop's own), and each declared one is used."""
    for fx in all_effect_sets():
        text = source(fx)
        body = text[text.index("@numba.njit"):]
        for column in columns(fx):
            assert f"tab[i, {column}]" in body and (f", {column}]" in body.replace(f"tab[i, {column}]", "")), (fx.name, column)
        for row in scratch(fx):
            assert f"w[{row} + j]" in body or f"w[{row}:" in body, (fx.name, row)
        for acc in accumulators(fx):
            assert f"acc[row, {acc}]" in body, (fx.name, acc)
