"""Load and validate the pipeline's YAML config; write output files atomically; fingerprint source files.

The one schema is `spmrepro/config.schema.yaml` (package data, so an installed package finds it):
snakemake's `validate()` checks the merged config against it when the pipeline loads, and this module
checks a config file (or a single job section handed to `spmrepro pipeline scan`) against the same
schema, so both report the same errors. The scene schema (spmrepro/sim/scene.schema.yaml) uses the same
machinery: `check_against` (messages in words, 'physics.xi: must be <= 1.0, got 1.5'), `with_defaults` and
`unknown_key` (the `--set` key check), each naming the nearest known key for a typo.
Every error is an `InputError` whose message names the key path and the bad value.
"""
from __future__ import annotations

import contextlib
import copy
import difflib
import importlib.resources
import json
import os
import re
import secrets
from pathlib import Path

import jsonschema
import yaml

from .errors import InputError

SCHEMA = importlib.resources.files(__package__) / "config.schema.yaml"
DEFAULT_CONFIG = Path("config/config.yaml")   # the checkout's config, relative to the working directory


def load_schema() -> dict:
    """The pipeline's JSON schema (YAML, shipped inside the package)."""
    return yaml.safe_load(SCHEMA.read_text())


class UniqueKeyLoader(yaml.SafeLoader):
    """SafeLoader that refuses a mapping naming one key twice (PyYAML silently keeps the last)."""

    def construct_mapping(self, node, deep=False):
        seen = set()
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=True)
            if key in seen:
                raise yaml.constructor.ConstructorError(None, None, f"duplicate key {key!r}", key_node.start_mark)
            seen.add(key)
        return super().construct_mapping(node, deep=deep)


class FloatLoader(UniqueKeyLoader):
    """SafeLoader that reads 1e-3 as a float (YAML 1.2), not the string YAML 1.1 makes of it without a dot."""


FloatLoader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"""^[-+]?(?:[0-9][0-9_]*\.[0-9_]*(?:[eE][-+]?[0-9]+)?|\.[0-9_]+(?:[eE][-+]?[0-9]+)?
                   |[0-9][0-9_]*[eE][-+]?[0-9]+|\.(?:inf|Inf|INF)|[-+]\.(?:inf|Inf|INF)|\.(?:nan|NaN|NAN))$""", re.X),
    list("-+0123456789."))


def read_yaml(path, what: str = "config", loader=UniqueKeyLoader) -> dict:
    """Parse one YAML file into a dict; a missing or malformed file is an InputError naming `what` and the file."""
    path = Path(path)
    if not path.is_file():
        raise InputError(f"{what}: file not found: {path}")
    try:
        with open(path) as fh:
            data = yaml.load(fh, Loader=loader)
    except yaml.YAMLError as err:
        mark = getattr(err, "problem_mark", None)
        where = f" (line {mark.line + 1}, column {mark.column + 1})" if mark else ""
        problem = getattr(err, "problem", None) or str(err).splitlines()[0]
        raise InputError(f"{what}: {path}: malformed YAML{where}: {problem}") from None
    if data is None:
        return {}
    if not isinstance(data, dict):
        raise InputError(f"{what}: {path}: top level must be a mapping, got {type(data).__name__}")
    return data


def merge(base: dict, overrides: dict) -> dict:
    """Recursive dict update, as snakemake merges `--configfile` overrides into the default config."""
    out = copy.deepcopy(base)
    for key, value in overrides.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = merge(out[key], value)
        else:
            out[key] = copy.deepcopy(value)
    return out


def _key(parts) -> str:
    return ".".join(str(p) for p in parts if p != "") or "(top level)"


def _guess(word, known, parent) -> str:
    """' (did you mean <parent>.<closest known>?)' for a mistyped key or value, or ''."""
    guess = difflib.get_close_matches(str(word), [str(k) for k in known], n=1)
    return f" (did you mean {_key([*parent, guess[0]])}?)" if guess else ""


def dereference(schema: dict, root: dict) -> dict:
    """`schema` with its local `$ref` ("#/$defs/name") merged in; its own keys win."""
    while "$ref" in schema:
        target = root
        for part in schema["$ref"].removeprefix("#/").split("/"):
            target = target[part]
        schema = {**target, **{k: v for k, v in schema.items() if k != "$ref"}}
    return schema


def subschema(root: dict, path) -> dict | None:
    """The schema of the value at key path `path` (keys and list indices), or None where no key of that name
    is declared (branches of `then`/`else` included)."""
    schema = dereference(root, root)
    for part in path:
        if isinstance(part, int):
            schema = schema.get("items")
        else:
            schema = next((branch["properties"][part] for branch in (schema, schema.get("then", {}), schema.get("else", {}))
                           if part in branch.get("properties", {})), None)
        if schema is None:
            return None
        schema = dereference(schema, root)
    return schema


def unknown_key(root: dict, path) -> str | None:
    """'<the first component of `path` the schema does not declare> is not a <title> key (did you mean ...?)',
    or None when every component is declared: the check of a `--set` key path."""
    for i, part in enumerate(path):
        parent = subschema(root, path[:i])
        known = (parent or {}).get("properties", {})
        if part not in known:
            what = root.get("title", "config").lower()
            return f"{_key(path[:i + 1])} is not a {what} key{_guess(part, known, path[:i])}"
    return None


def with_defaults(instance, root: dict):
    """A copy of `instance` with every absent key that the schema gives a `default` filled in, in every mapping
    the instance holds (a section given as null becomes its default mapping); `then`/`else` defaults apply as
    their `if` holds for the filled-in mapping."""
    def fill(node, schema):
        schema = dereference(schema, root)
        if not isinstance(node, dict):
            return node
        properties = schema.get("properties", {})
        out = {}
        for key, sub in properties.items():   # in the schema's order, then any keys it does not declare
            sub = dereference(sub, root)
            if key in node and not (node[key] is None and isinstance(sub.get("default"), dict)):
                out[key] = fill(node[key], sub)
            elif "default" in sub:
                out[key] = fill(copy.deepcopy(sub["default"]), sub)
        out.update({key: value for key, value in node.items() if key not in out})
        if "if" in schema:
            holds = jsonschema.Draft202012Validator(schema["if"]).is_valid(out)
            out = {**out, **fill(out, schema.get("then" if holds else "else", {}))}
        return out
    return fill(instance, root)


_NUMBER_WORDS = {"number": "numbers", "integer": "integers", "string": "strings"}
_TYPE_WORDS = {"number": "a number", "integer": "an integer", "boolean": "true or false", "string": "a string",
               "object": "a mapping", "array": "a list"}


def _expected(schema: dict) -> str:
    """What `schema` admits, in words: 'a number', 'a mapping or false', 'a list of two positive integers'."""
    kinds = schema.get("type", [])
    kinds = [kinds] if isinstance(kinds, str) else list(kinds)
    if "enum" in schema:
        return f"one of {', '.join(map(str, schema['enum']))}"
    if kinds[:1] == ["array"]:
        items, n = schema.get("items", {}), schema.get("minItems")
        count = {2: "two", 3: "three"}.get(n, str(n)) if n == schema.get("maxItems") else "any number of"
        if "enum" in items:
            return f"{count} of {', '.join(map(str, items['enum']))}"
        words = _NUMBER_WORDS.get(items.get("type"), "values")
        sign = {0: "non-negative ", 1: "positive "}.get(items.get("minimum"), "")
        return f"a list of {count} {sign}{words}"
    words = [_TYPE_WORDS[k] for k in kinds if k not in ("null", "boolean")] or [_TYPE_WORDS[k] for k in kinds[:1]]
    if "boolean" in kinds and len(kinds) > 1:
        words.append("false")
    elif "integer" in kinds and "null" in kinds:
        words.append("null")
    return " or ".join(words)


_BOUNDS = {"minimum": ">=", "exclusiveMinimum": ">", "maximum": "<=", "exclusiveMaximum": "<"}


def _message(error: jsonschema.ValidationError, prefix: str, words: bool = False, root=None, document=None) -> str:
    """'<key path>: <what is wrong>' for one schema violation, the key path starting at `prefix`. `words`: say
    what is wanted in words ('must be > 0, got 0') instead of jsonschema's sentence, and report a bad list
    element as the list (`root`: the whole schema, `document`: the whole instance, to find it)."""
    path = [prefix, *error.absolute_path]
    if error.validator == "required":
        missing = [k for k in error.validator_value if k not in error.instance]
        return f"{_key(path + missing[:1])}: missing required key"
    if error.validator == "additionalProperties":
        known = sorted(error.schema.get("properties", {}))
        extra = sorted(set(error.instance) - set(known))
        guess = _guess(extra[0], known, path) if extra else ""
        hint = guess or (f" (known: {', '.join(known)})" if len(known) <= 12 else "")
        return f"{_key(path + extra[:1])}: unknown key{hint}"
    if words and error.absolute_path and isinstance(error.absolute_path[-1], int):
        keys = list(error.absolute_path)
        while keys and isinstance(keys[-1], int):
            keys.pop()
        whole = document
        for key in keys:
            whole = whole[key]
        return f"{_key([prefix, *keys])}: must be {_expected(subschema(root, keys) or {})}, got {whole!r}"
    if error.validator == "enum":
        guess = _guess(error.instance, error.validator_value, []) if isinstance(error.instance, str) else ""
        return f"{_key(path)}: {error.instance!r} is not one of {', '.join(map(str, error.validator_value))}{guess}"
    if words and error.validator in _BOUNDS:
        return f"{_key(path)}: must be {_BOUNDS[error.validator]} {error.validator_value!r}, got {error.instance!r}"
    if words and error.validator in ("type", "not", "minItems", "maxItems"):
        return f"{_key(path)}: must be {_expected(error.schema)}, got {error.instance!r}"
    return f"{_key(path)}: {error.message}"


StrictValidator = jsonschema.validators.extend(
    jsonschema.Draft202012Validator,
    type_checker=jsonschema.Draft202012Validator.TYPE_CHECKER.redefine_many({
        "integer": lambda checker, value: isinstance(value, int) and not isinstance(value, bool),
        "array": lambda checker, value: isinstance(value, (list, tuple))}))
"""JSON Schema 2020-12 for a document built in Python as well as read from YAML: an integer is an int (2.0 is
a number, not an integer), a tuple is a list."""


def _validate(instance, schema: dict, where: str = "", prefix: str = "", words: bool = False,
              validator=jsonschema.Draft202012Validator):
    errors = sorted(validator(schema).iter_errors(instance),
                    key=lambda e: (len(e.absolute_path), list(map(str, e.absolute_path))))
    if errors:
        # The shallowest error first: a missing or unknown key is reported before what hangs below it.
        message = _message(errors[0], prefix, words, root=schema, document=instance)
        raise InputError(f"{where + ': ' if where else ''}{message}")


def check_against(instance, schema: dict, what: str = "") -> None:
    """Check `instance` against `schema` (strict integers), the first problem as one InputError in words
    ('physics.xi: must be <= 1.0, got 1.5'; 'physics.stres: unknown key (did you mean physics.stress?)')."""
    _validate(instance, schema, where=what, words=True, validator=StrictValidator)


def validate_config(config: dict, what: str = "config") -> dict:
    """Check a whole (merged) config against the schema, then what a schema cannot say; return it unchanged."""
    _validate(config, load_schema(), where=what)
    for name, job in config.get("linear", {}).items():
        _check_ranges(job, f"linear.{name}", what)
    return config


def _check_ranges(job: dict, prefix: str, what: str = "") -> None:
    """Relations between a job's keys: beta_min <= beta_max."""
    if "beta_min" in job and "beta_max" in job and job["beta_min"] > job["beta_max"]:
        raise InputError(f"{what + ': ' if what else ''}{prefix}.beta_min: {job['beta_min']!r} is greater than "
                         f"beta_max {job['beta_max']!r}")


def load_config(path=DEFAULT_CONFIG, overrides=()) -> dict:
    """Read `path`, merge each overriding YAML file in order, validate, return the config."""
    config = read_yaml(path)
    for extra in overrides:
        config = merge(config, read_yaml(extra))
    return validate_config(config, what=str(path))


def validate_job(spec: dict, name: str = "job") -> dict:
    """Check one linear job section (a dict with `kind`) against its schema definition."""
    if not isinstance(spec, dict):
        raise InputError(f"{name}: a job must be a mapping, got {type(spec).__name__}")
    schema = load_schema()
    kind = spec.get("kind")
    if kind not in ("angle", "map", "line", "beta", "stability"):
        raise InputError(f"{name}.kind: {kind!r} is not one of angle, map, line, beta, stability")
    sub = dict(schema["$defs"][kind])
    sub["$defs"] = schema["$defs"]
    _validate(spec, sub, prefix=name)
    _check_ranges(spec, name)
    return spec


def section_spec(text: str, section: str) -> dict:
    """A top-level config section passed as JSON (a rule's --spec), parsed and checked against its schema;
    InputError naming --spec or the section's key otherwise."""
    try:
        spec = json.loads(text)
    except json.JSONDecodeError as err:
        raise InputError(f"--spec: not valid JSON ({err.msg} at character {err.pos})") from None
    schema = load_schema()
    sub = dict(schema["properties"][section])
    sub["$defs"] = schema["$defs"]
    _validate(spec, sub, prefix=section)
    return spec


TEMP_TOKEN_BYTES = 4   # atomic_path's temporary name: .<stem>.<pid>.<2 x this many hex digits><suffix>
_TEMP_NAME = re.compile(rf"\.(?P<stem>.+)\.[0-9]+\.[0-9a-f]{{{2 * TEMP_TOKEN_BYTES}}}(?P<suffix>\.[^.]+)?")


def atomic_target(name: str) -> str | None:
    """The file name atomic_path was writing when it made the temporary file `name` (a writer killed before
    its rename leaves one behind), or None if `name` is not such a temporary name."""
    match = _TEMP_NAME.fullmatch(name)
    return None if match is None else match["stem"] + (match["suffix"] or "")


@contextlib.contextmanager
def atomic_path(path):
    """Yield a fresh temporary path next to `path`; rename it onto `path` only if the block succeeds.

    A failed job therefore never leaves a partial or corrupt output file behind. The temporary file is
    not created here: the writer creates it, so it gets the usual mode (0666 minus the umask).
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.parent / f".{path.stem}.{os.getpid()}.{secrets.token_hex(TEMP_TOKEN_BYTES)}{path.suffix}"
    try:
        yield tmp
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()
