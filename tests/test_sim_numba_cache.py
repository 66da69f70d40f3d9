"""spmrepro.sim.numba_cache reads numba's private cache API (there is no public one): here it is checked
against the installed numba, so a numba release that moves it fails this test, naming its version,
instead of the pair loop's compile-once protocol (sim/pairloop.py) or the compile notice going wrong.
"""
import importlib.util

import numba
import pytest

from spmrepro.sim import numba_cache

SOURCE = """
import numba


@numba.njit(cache=True)
def twice(x):
    return 2.0 * x
"""


def _fresh(tmp_path):
    """A cache=True function whose source (and so its disk cache, __pycache__ beside it) is tmp_path's own."""
    path = tmp_path / "cached_twice.py"
    path.write_text(SOURCE)
    spec = importlib.util.spec_from_file_location("cached_twice", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.twice


def test_the_cache_queries_see_numbas_disk_cache(tmp_path):
    twice = _fresh(tmp_path)
    try:
        before = numba_cache.has_entry(twice, "float64(float64)"), numba_cache.has_any_entry(twice)
        twice.compile("float64(float64)")
        after = numba_cache.has_entry(twice, "float64(float64)"), numba_cache.has_any_entry(twice)
        other = numba_cache.has_entry(twice, "int64(int64)")
    except numba_cache.CacheAPIChanged as err:
        pytest.fail(f"numba {numba.__version__} changed the private cache API spmrepro.sim.numba_cache reads: {err}")
    assert before == (False, False), f"numba {numba.__version__}: an empty cache reads as filled"
    assert after == (True, True), f"numba {numba.__version__}: a compiled function's cache entry is not seen"
    assert not other, f"numba {numba.__version__}: a signature never compiled reads as cached"
