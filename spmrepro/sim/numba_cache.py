"""What numba's disk cache holds, asked without loading or compiling anything.

numba has no public call for this; the dispatcher's own lookup starts by reading its cache's index, and
so do these (numba's private `_cache`, `_index_key` and `_cache_file._load_index`). They are used only
here: when a numba release moves them, `CacheAPIChanged` names the numba version, and
tests/test_sim_numba_cache.py fails saying so.
"""
from __future__ import annotations

import numba


class CacheAPIChanged(RuntimeError):
    """numba's private cache API is not what this module reads."""


def _index(dispatcher) -> dict:
    try:
        return dispatcher._cache._cache_file._load_index()
    except AttributeError as err:
        raise CacheAPIChanged(f"numba {numba.__version__}: its cache index is not where spmrepro.sim.numba_cache "
                              f"reads it ({err})") from err


def has_entry(dispatcher, signature: str) -> bool:
    """Whether the disk cache of a cache=True function has machine code for this signature and this CPU."""
    try:
        dispatcher.targetctx.refresh()
        key = dispatcher._cache._index_key(signature, dispatcher.targetctx.codegen())
    except AttributeError as err:
        raise CacheAPIChanged(f"numba {numba.__version__}: its cache key is not what spmrepro.sim.numba_cache "
                              f"computes ({err})") from err
    return key in _index(dispatcher)


def has_any_entry(dispatcher) -> bool:
    """Whether the disk cache of a cache=True function has machine code for some signature."""
    return bool(_index(dispatcher))
