"""The scene schema (spmrepro/sim/scene.schema.yaml): the one list of scene keys, their defaults and the
reference page docs/reference/scene.md; the resolved scene a run stores; the workflow reads it too."""
import glob
import json
from pathlib import Path

import numpy as np
import pytest
import yaml

from spmrepro.config import load_config
from spmrepro.errors import InputError
from spmrepro.kernels import KERNELS
from spmrepro.sim.engine import XI_FORMS
from spmrepro.sim.run import config_digest
from spmrepro.sim.scene import apply_overrides, build_scene, load_schema, read_scene_yaml, resolve_scene
from spmrepro.scenedoc import keys, scene_reference
from spmrepro.sim.state import BOUNDARY_KINDS
from spmrepro.sim.terms import STRESS_KINDS

ROOT = Path(__file__).resolve().parents[1]
SCENES = sorted(glob.glob(str(ROOT / "config" / "scenes" / "*.yaml")) + glob.glob(str(ROOT / "bench" / "scenes" / "*.yaml")))


def test_the_reference_page_is_generated_from_the_schema():
    """docs/reference/scene.md is `python -m spmrepro.scenedoc`'s output: regenerate it after a schema edit."""
    assert (ROOT / "docs" / "reference" / "scene.md").read_text() == scene_reference()


def test_every_key_has_a_description_and_the_choices_are_the_codes():
    schema = load_schema()
    paths = keys(schema)
    assert len(paths) == len(set(paths)) and {"run.snapshot_every", "physics.stress", "initial.pulse.width_h"} <= set(paths)
    text = scene_reference()
    for path in paths:
        assert f"| `{path}` |" in text
    physics = schema["properties"]["physics"]["properties"]
    assert physics["stress"]["enum"] == list(STRESS_KINDS)
    assert physics["xi_form"]["enum"] == list(XI_FORMS)
    assert schema["properties"]["kernel"]["enum"] == list(KERNELS)
    assert schema["properties"]["box"]["properties"]["boundary"]["items"]["enum"] == list(BOUNDARY_KINDS)


@pytest.mark.parametrize("path", SCENES, ids=lambda p: Path(p).name)
def test_shipped_scenes_resolve_and_the_resolved_scene_builds_the_same_run(path):
    cfg = read_scene_yaml(path)
    resolved = resolve_scene(cfg)
    assert resolve_scene(resolved) == resolved
    assert resolved["physics"]["eos"]["kind"] in ("isothermal", "adiabatic") and "t_end" in resolved["run"]
    if "settled" in cfg["particles"]:
        return   # building needs the settled positions (tests/test_sim_scene_initial.py builds them)
    given, again = build_scene(cfg), build_scene(resolved)
    assert given.physics == again.physics and given.run == again.run and given.box == again.box
    for name, array in given.state.arrays().items():
        np.testing.assert_array_equal(array, again.state.arrays()[name], err_msg=name)


def test_defaults_are_filled_in_once():
    resolved = resolve_scene({"particles": {"lattice": [4, 4]}, "run": {"t_end": 1.0},
                              "physics": {"eos": {"kind": "adiabatic"}, "cleaning": {}}})
    assert resolved["name"] == "scene" and resolved["kernel"] == "truncated-gaussian" and resolved["h_fact"] == 1.2
    assert resolved["physics"]["eos"] == {"kind": "adiabatic", "gamma": 5.0 / 3.0}
    assert resolved["physics"]["cleaning"] == {"sigma": 0.3} and resolved["physics"]["gravity"] is False
    assert resolved["initial"]["pressure"] == 1.0 and resolved["initial"]["velocity"] == [0.0, 0.0]
    assert resolved["run"]["courant"] == 0.3 and resolved["run"]["snapshot_every"] is None
    isothermal = resolve_scene({"particles": {"lattice": [4, 4]}, "run": {"t_end": 1.0}})
    assert isothermal["physics"]["eos"] == {"kind": "isothermal", "sound_speed": 1.0}
    assert "pressure" not in isothermal["initial"]   # P = c^2 rho: not a key of an isothermal gas


@pytest.mark.parametrize("cfg_change, message", [
    ({"physics": {"stres": "central"}}, "physics.stres: unknown key (did you mean physics.stress?)"),
    ({"run": {"t_end": 1.0, "chekpoint_every": 5}}, "run.chekpoint_every: unknown key (did you mean run.checkpoint_every?)"),
    ({"kernal": "cubic"}, "kernal: unknown key (did you mean kernel?)"),
    ({"physics": {"stress": "riemman"}}, "physics.stress: 'riemman' is not one of central, artificial, riemann "
                                         "(did you mean riemann?)"),
    ({"physics": {"alpha": [1, -1, 1]}}, "physics.alpha: must be a list of three non-negative numbers, got [1, -1, 1]"),
    ({"box": {"boundary": ["periodic", "walls"]}}, "box.boundary: must be two of periodic, wall, got ['periodic', 'walls']"),
    ({"physics": {"drag": 1.5}}, "physics.drag: must be < 1, got 1.5"),
    ({"physics": {"cleaning": True}}, "physics.cleaning: must be a mapping or false, got True"),
    ({"run": {"t_end": 1.0, "snapshot_every": 0}}, "run.snapshot_every: must be >= 1, got 0"),
    ({"run": {"t_end": 1.0, "max_steps": 10.0}}, "run.max_steps: must be an integer, got 10.0"),
    ({"physics": {"eos": {"kind": "isothermal", "gamma": 1.4}}}, "physics.eos.gamma: not used with kind: isothermal"),
    ({"physics": {"dissipation": "riemann"}}, "physics.dissipation: not a scene key; the stress treatment is "
                                              "physics.stress (central, artificial or riemann)"),
    ({"initial": {"velocity": [float("nan"), 0.0]}}, "initial.velocity: must be finite, got [nan, 0.0]"),
])
def test_one_line_per_bad_key_with_a_suggestion(cfg_change, message):
    cfg = {"particles": {"lattice": [4, 4]}, "run": {"t_end": 1.0}, **cfg_change}
    with pytest.raises(InputError) as err:
        resolve_scene(cfg)
    assert str(err.value) == message


def test_set_keys_get_suggestions():
    with pytest.raises(InputError, match=r"^--set physics\.xii: physics\.xii is not a scene key \(did you mean physics\.xi\?\)$"):
        apply_overrides({}, ["physics.xii=1"])
    with pytest.raises(InputError, match=r"^--set run\.stop_when\.v_max: .* \(did you mean run\.stop_when\.v_max_below\?\)$"):
        apply_overrides({}, ["run.stop_when.v_max=1e-3"])
    assert apply_overrides({}, ["physics.cleaning.sigma=0.1"]) == {"physics": {"cleaning": {"sigma": 0.1}}}


def test_the_pipeline_runs_keep_their_reference_digests():
    """Each run's config digest is taken from its scene as given (after --set), as results/reference/experiments.json
    keys its numbers: every stored key is the digest of a run of the pipeline's config, full or CI-sized."""
    stored = {key.split("/")[0] for key in json.loads((ROOT / "results" / "reference" / "experiments.json").read_text())["values"]}
    sweep_keys = {"xi": "physics.xi", "beta": "initial.magnetic_field.beta", "kernel": "kernel",
                  "variable_h": "variable_h"}  # workflow/rules/simulate.smk's SWEEP_KEYS
    digests = set()
    for overrides in ([], [ROOT / "config" / "quick.yaml"]):
        for spec in load_config(ROOT / "config" / "config.yaml", overrides).get("simulate", {}).values():
            runs = [{}]
            for key, path in sweep_keys.items():
                if key in spec.get("sweep", {}):
                    runs = [{**run, path: value} for run in runs for value in spec["sweep"][key]]
            for run in runs:
                sets = {**spec.get("set", {}), **run}
                cfg = apply_overrides(read_scene_yaml(ROOT / spec["scene"]),
                                      [f"{k}={json.dumps(v)}" for k, v in sorted(sets.items())])
                resolve_scene(cfg)
                digests.add(config_digest(cfg))
    assert stored and stored <= digests


def test_the_workflow_reads_no_scene_file_itself():
    rules = ROOT / "workflow" / "rules"
    for smk in rules.glob("*.smk"):
        text = smk.read_text()
        assert "yaml.safe_load" not in text and "truncated-gaussian" not in text, smk.name
        # declarative rule files: no function beside a rule (`snakemake --lint`)
        assert not ("\nrule " in text and "\ndef " in text), smk.name


def test_the_density_tolerance_is_a_scene_key_the_engine_gets():
    from spmrepro.sim.engine import Physics

    cfg = read_scene_yaml(str(ROOT / "config" / "scenes" / "isolated-wave.yaml"))
    assert build_scene(cfg).physics.density_tolerance == 1e-7                 # Fig 8's scene sets its own
    del cfg["physics"]["density_tolerance"]
    assert build_scene(cfg).physics.density_tolerance == Physics().density_tolerance == 1e-6
    tight = build_scene(apply_overrides(cfg, ["physics.density_tolerance=1e-8"]))
    assert tight.physics.density_tolerance == 1e-8
    with pytest.raises(InputError, match="physics.density_tolerance"):
        resolve_scene(apply_overrides(cfg, ["physics.density_tolerance=0"]))
