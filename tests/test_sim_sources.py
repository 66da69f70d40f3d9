"""The engine's file lists (spmrepro.sim.sources) and their digest."""
import sys
from pathlib import Path

from spmrepro.sim import engine, pairloop, run, sources  # noqa: F401 (the modules of a run, imported)


def test_the_pair_loop_files_are_engine_files():
    assert set(sources.files(sources.PAIR_LOOP)) <= set(sources.files(sources.ENGINE))


def test_every_engine_module_a_run_imports_is_listed():
    engine_modules = ("spmrepro.sim", "spmrepro.kernels", "spmrepro.tabulated_exp")
    imported = {Path(m.__file__).resolve().relative_to(sources.PACKAGE).as_posix()
                for name, m in list(sys.modules.items()) if name.startswith(engine_modules) and m.__file__}
    listed = set(sources.files(sources.ENGINE))
    assert imported <= listed
    assert "sim/scene.schema.yaml" in listed


def test_the_digest_follows_the_files(tmp_path, monkeypatch):
    monkeypatch.setattr(sources, "PACKAGE", tmp_path)
    (tmp_path / "a.py").write_text("x = 1\n")
    before = sources.digest.__wrapped__(("*.py",))
    (tmp_path / "a.py").write_text("x = 2\n")
    assert sources.digest.__wrapped__(("*.py",)) != before
