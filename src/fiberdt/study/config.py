"""Study configuration files: strict reading (:mod:`fiberdt.files`), schema
validation with defaults, and the checks a schema cannot express, the
generic ones and those that need the physics to answer (a material that
exists, a LIGGGHTS bond that can be built).

The schema (``workflow/schemas/config.schema.yaml``, JSON Schema draft
2020-12) is the single source of keys, defaults and bounds. The workflow
validates with ``snakemake.utils.validate``; stand-alone use (tests,
notebooks, the benchmarks) goes through :func:`validate_config`, which fills
the same defaults with jsonschema alone, so this module needs neither
Snakemake nor sympy. Every error is one line naming the key or the file
(:class:`ConfigError`). What the validated config means (levels, cases,
paths) is :mod:`fiberdt.study.plan`.
"""

from __future__ import annotations

import copy
import functools
import math
import re
from collections.abc import Iterator
from pathlib import Path

from ..files import MAX_CONFIG_BYTES, ConfigError, read_study_file
from ..physics.bonds import bond_parameters
from ..physics.fiber import Fiber
from ..physics.limits import LIMITS
from .design import LEVEL_RTOL, distinct_levels
from .identifiability import damping_range_problem
from .plan import Study, levels

__all__ = ["MAX_CONFIG_BYTES", "ConfigError", "read_study_file"]  # re-exported: the config's errors and reader

SCHEMA_PATH = Path(__file__).resolve().parents[3] / "workflow" / "schemas" / "config.schema.yaml"


# --------------------------------------------------------------- validation


def key_path(path) -> str:
    """``("eigen", "particles", 0)`` -> ``"eigen.particles[0]"``."""
    parts = []
    for part in path:
        if isinstance(part, int):
            parts.append(f"[{part}]")
        else:
            parts.append(("." if parts else "") + str(part))
    return "".join(parts) or "<top level>"


def _is_number_text(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def validation_error_line(error) -> str:
    """One line from a jsonschema ``ValidationError``: the key and what is wrong."""
    # For oneOf/anyOf the most specific sub-error names the real problem.
    best = error
    while best.context:
        best = min(best.context, key=lambda e: len(e.schema_path))
    message = best.message
    if best.validator == "additionalProperties":
        known = sorted(best.schema.get("properties", {}))
        unknown = sorted(set(best.instance) - set(known))
        path = key_path([*best.absolute_path, unknown[0]])
        return f"config key {path}: not a known key; known keys here: {', '.join(known)}"
    if best.validator == "type" and isinstance(best.instance, str) and _is_number_text(best.instance):
        message += " (a number given as text"
        if re.fullmatch(r"[-+]?[0-9.]+[eE][0-9]+", best.instance):
            # PyYAML follows YAML 1.1: 1.0e9, without exponent sign, is text
            message += "; YAML needs an exponent sign, e.g. 1.0e+9"
        message += ")"
    if best.validator in ("maximum", "maxItems") and "description" in best.schema:
        message += f" ({best.schema['description']})"
    return f"config key {key_path(best.absolute_path)}: {message}"


def config_error_line(error: Exception) -> str:
    """One line for a failed validation, whichever validator raised it:
    ours, jsonschema, or Snakemake's ``validate`` (a WorkflowError raised
    while handling jsonschema's error)."""
    import jsonschema

    if isinstance(error, ConfigError):
        return str(error)
    if isinstance(error, jsonschema.ValidationError):
        return validation_error_line(error)
    cause = error.__context__
    if isinstance(cause, jsonschema.ValidationError):
        return validation_error_line(cause)
    return f"config: {str(error).splitlines()[0]}"


def _defaults_validator(schema: dict):
    """A draft 2020-12 validator that fills ``default`` values, as
    ``snakemake.utils.validate`` does."""
    import jsonschema

    base = jsonschema.Draft202012Validator
    validate_properties = base.VALIDATORS["properties"]

    def set_defaults(validator, properties, instance, subschema):
        if isinstance(instance, dict):
            for name, property_schema in properties.items():
                if "default" in property_schema:
                    instance.setdefault(name, copy.deepcopy(property_schema["default"]))
        yield from validate_properties(validator, properties, instance, subschema)

    return jsonschema.validators.extend(base, {"properties": set_defaults})(schema)


def load_schema(schema_path: str | Path = SCHEMA_PATH) -> dict:
    """The study schema as a mapping (a copy the caller may change)."""
    path = Path(schema_path).resolve()
    stat = path.stat()
    return copy.deepcopy(_parsed_schema(path, stat.st_mtime_ns, stat.st_size))


@functools.lru_cache(maxsize=4)
def _parsed_schema(path: Path, mtime_ns: int, size: int) -> dict:
    """The schema read once per version of the file, as strictly as a config
    (libyaml's parser): PyYAML's pure-Python one took 75 ms a call, and every
    :func:`validate_config` asks for it."""
    return read_study_file(path, "schema")


def non_finite_numbers(data, path=()) -> Iterator[tuple[tuple, float]]:
    """Every NaN or infinite number in a nested structure, with its key path."""
    if isinstance(data, dict):
        for key, value in data.items():
            yield from non_finite_numbers(value, (*path, key))
    elif isinstance(data, list | tuple):
        for index, value in enumerate(data):
            yield from non_finite_numbers(value, (*path, index))
    elif isinstance(data, float) and not math.isfinite(data):
        yield path, data


def validate_config(config: dict, schema_path: str | Path = SCHEMA_PATH) -> dict:
    """Validate ``config`` in place against the schema, filling defaults, then
    run :func:`check_config`. Raises :class:`ConfigError`."""
    import jsonschema

    if not isinstance(config, dict):
        raise ConfigError("config: the study must be a mapping of keys to values")
    reject_non_finite(config)
    try:
        _defaults_validator(load_schema(schema_path)).validate(config)
    except jsonschema.ValidationError as error:
        raise ConfigError(validation_error_line(error)) from None
    check_config(config)
    return config


def load_config(path: str | Path, schema_path: str | Path = SCHEMA_PATH) -> dict:
    """Read a study file strictly (:func:`read_study_file`) and validate it."""
    return validate_config(read_study_file(path), schema_path)


def reject_non_finite(config: dict) -> None:
    """NaN and infinity pass every bound of a JSON schema (comparisons with
    NaN are false): refuse them first, naming the key."""
    for path, value in non_finite_numbers(config):
        raise ConfigError(f"config key {key_path(path)}: must be a finite number, got {value}")


#: Largest chain the dense solver takes: one evaluation is an eigen solve of
#: a 2N x 2N matrix, O(N^3); at N = 2000 one DOE point takes minutes.
DENSE_MAX_PARTICLES = 2000
#: Largest 3D fiber per scheme: vv is O(N) (the schema's limit applies);
#: Euler takes one eigen solve of a 4N x 4N system per beta (N = 1000: ~7 s);
#: vv_paper a dense bisection of an 8N x 8N map (N = 200: ~1 min per beta).
FIBER3D_MAX_PARTICLES = {"euler": 1000, "vv_paper": 200}


#: Most points of the DOE grid (E levels x beta levels). Every stage solves
#: each point once per case and every table and figure holds each, and the
#: plan hands every LIGGGHTS shard its points as a parameter: a 10000 x 10000
#: grid left ``snakemake -n`` planning for hours.
MAX_GRID_POINTS = 100_000
#: Most LIGGGHTS bisections a study may plan (points x velocities x
#: geometries x damping conventions x bonds; the default study has 5400).
MAX_LIGGGHTS_BISECTIONS = 100_000
#: CPU seconds per LIGGGHTS bisection, as the default study measured it here
#: (660.6 CPU-s of shards for 5400 bisections; docs/liggghts.md): for the
#: estimate the refusal gives.
LIGGGHTS_BISECTION_CPU_S = 0.12


def check_config(config: dict) -> None:
    """The checks of a schema-valid config that the schema cannot express:
    ordered and meaningful DOE ranges, solver-dependent size limits, a
    bisection that can end."""
    reject_non_finite(config)
    for name in ("youngs_modulus", "damping"):
        spec = config["doe"][name]
        key = f"doe.{name}"
        if spec["start"] > spec["stop"]:
            raise ConfigError(f"config key {key}: start {spec['start']} is greater than stop {spec['stop']}")
        if spec["levels"] == 1 and spec["start"] != spec["stop"]:
            raise ConfigError(f"config key {key}: one level needs start == stop")
        if spec["spacing"] == "log" and spec["start"] <= 0:
            raise ConfigError(f"config key {key}.spacing: log spacing needs start > 0")
        if spec["levels"] > 1 and not distinct_levels(levels(spec)):
            raise ConfigError(
                f"config key {key}: {spec['levels']} levels from {spec['start']:g} to {spec['stop']:g} are not distinct "
                f"(the result tables tell levels apart to {LEVEL_RTOL:g} relative); widen the range or give levels: 1"
            )
    grid = config["doe"]["youngs_modulus"]["levels"] * config["doe"]["damping"]["levels"]
    if grid > MAX_GRID_POINTS:
        raise ConfigError(
            f"config keys doe.youngs_modulus.levels, doe.damping.levels: {grid:,} grid points is more than the limit of "
            f"{MAX_GRID_POINTS:,} (each is solved once per case and held by every table and figure); use fewer levels"
        )
    if not distinct_levels(config["liggghts"]["velocities"]):
        raise ConfigError(
            f"config key liggghts.velocities: two velocities closer than {LEVEL_RTOL:g} relative are one level to the result tables"
        )
    # the schema bounds these from above; the lower ends come from the limits table
    for name, quantity in (("youngs_modulus", "youngs_modulus"), ("damping", "beta")):
        bound = LIMITS[quantity]
        for end in ("start", "stop"):
            if not bound.contains(config["doe"][name][end]):
                raise ConfigError(f"config key doe.{name}.{end}: must lie in {bound.interval} ({bound.what})")
    if config["doe"]["damping"]["stop"] == 0:
        raise ConfigError("config key doe.damping: every beta is 0, so no fit of alpha is possible; give stop > 0")
    if config["eigen"]["solver"] == "dense":
        for index, n in enumerate(config["eigen"]["particles"]):
            if n > DENSE_MAX_PARTICLES:
                raise ConfigError(
                    f"config key eigen.particles[{index}]: {n} is more than the dense solver's limit of "
                    f"{DENSE_MAX_PARTICLES} (O(N^3) per evaluation); use eigen.solver: modal"
                )
    fiber3d = config["fiber3d"]
    if fiber3d["enabled"]:
        for scheme in fiber3d["schemes"]:
            limit = FIBER3D_MAX_PARTICLES.get(scheme)
            if fiber3d["solver"] == "dense":
                limit = min(limit or FIBER3D_MAX_PARTICLES["vv_paper"], FIBER3D_MAX_PARTICLES["vv_paper"])
            for index, n in enumerate(fiber3d["particles"]):
                if limit is not None and n > limit:
                    raise ConfigError(
                        f"config key fiber3d.particles[{index}]: {n} is more than the limit of {limit} for scheme "
                        f"{scheme} ({fiber3d['solver']} solver: dense eigen solves, O(N^3)); drop the scheme or the count"
                    )
    if not (config["eigen"]["enabled"] or config["liggghts"]["enabled"] or config["fiber3d"]["enabled"]):
        raise ConfigError("config keys eigen.enabled, fiber3d.enabled, liggghts.enabled: enable at least one method")
    if config["liggghts"]["chunk_max"] < config["liggghts"]["chunk_steps"]:
        raise ConfigError(
            f"config key liggghts.chunk_max: {config['liggghts']['chunk_max']} steps is less than liggghts.chunk_steps "
            f"({config['liggghts']['chunk_steps']}); the longest chunk cannot be shorter than the first"
        )
    if config["liggghts"]["enabled"] and config["liggghts"]["shards"] > grid:
        raise ConfigError(
            f"config key liggghts.shards: {config['liggghts']['shards']} shards for {grid} fibers (E x beta levels); at most one "
            "shard per fiber (a shard runs every velocity and geometry of its fibers)"
        )


def check_study(config: dict, root: str | Path | None = None) -> Study:
    """Every check of a schema-valid config: :func:`check_config`, then the
    plan and the objects the rules will build. ``root`` is the directory the
    workflow runs in: the published values must be a readable file inside it.

    Returns
    -------
    Study
        The plan of the study.

    Raises
    ------
    ConfigError
        One line naming the key.
    """
    check_config(config)
    try:
        study = Study(config)
    except ValueError as error:
        raise ConfigError(f"config key {error}") from None
    # the extreme DOE points must give a finite bond: a valid E can still
    # overflow K_n A_b or the bond frequency for a tiny, light sphere
    for key, youngs_modulus in (("start", study.youngs_modulus_range.start), ("stop", study.youngs_modulus_range.stop)):
        try:
            Fiber(study.material, youngs_modulus, study.damping_range.stop, "full", 2)
        except (ValueError, ArithmeticError) as error:
            raise ConfigError(f"config key doe.youngs_modulus.{key}: {error}") from None
    problem = damping_range_problem(study.damping_range, study.fitted_schemes, study.damping_masses, study.fitted_counts)
    if problem is not None:
        raise ConfigError(f"config key doe.damping: {problem}")
    if study.liggghts.enabled:
        bisections = len(study.liggghts_points()) * len(study.damping_masses) * len(study.liggghts_bonds)
        if bisections > MAX_LIGGGHTS_BISECTIONS:
            hours = bisections * LIGGGHTS_BISECTION_CPU_S / 3600.0
            raise ConfigError(
                f"config key liggghts: {bisections:,} LIGGGHTS bisections (grid x velocities x geometries x damping masses x "
                f"bonds) is more than the limit of {MAX_LIGGGHTS_BISECTIONS:,}: about {hours:,.0f} CPU-hours at "
                f"{LIGGGHTS_BISECTION_CPU_S} s each; use fewer levels, velocities, geometries or bonds"
            )
        try:
            bond_parameters(Fiber(study.material, 1.0e9, 0.0, "full", study.liggghts.spheres), study.liggghts.setup.model)
        except ValueError as error:
            raise ConfigError(f"config key {error}") from None
    if root is not None:
        from .fork_examples import read_fork_examples  # pandas: only here, not for the CLI's config reading
        from .reconciliation import read_published

        def read_values(path):
            frame = read_published(path)
            if study.has_blind_sample and not (frame.method == "liggghts").any():
                raise ValueError(f"published values {path}: has no liggghts row, whose alpha the blind sample is compared with")
            return frame

        check_data_file("published_values", study.published_values, Path(root), read_values)
        if study.has_fork_model:
            check_data_file("fork_examples", study.fork_examples, Path(root), read_fork_examples)
    return study


def check_data_file(name: str, value: str, root: Path, read) -> None:
    """The data file of config key ``name`` (published values, the fork's
    examples): relative, inside ``root``, a readable file whose columns and
    values the rules can use (``read`` it as they do). Checked before any
    job: Snakemake deletes a job's old outputs when the job starts, so a file
    found bad mid-run would cost the earlier results."""
    path = Path(value)
    key = f"config key {name}"
    if any(ord(c) < 32 or ord(c) == 127 for c in value):
        raise ConfigError(f"{key}: {value!r} holds a control character (a newline, say); name a plain file")
    if path.is_absolute() or ".." in path.parts:
        raise ConfigError(f"{key}: {value!r} must be a path inside the repository, relative to it")
    target = (root / path).resolve()
    if not target.is_relative_to(root.resolve()):
        raise ConfigError(f"{key}: {value!r} leads outside the repository")
    try:
        with open(target, "rb") as handle:
            handle.read(1)
    except OSError as error:
        raise ConfigError(f"{key}: cannot read {value!r}: {error.strerror}") from None
    try:
        read(target)
    except ValueError as error:
        raise ConfigError(f"{key}: {str(error).replace(str(target), value)}") from None


def load_study(path: str | Path, root: str | Path | None = None) -> Study:
    """Read and validate a study file, then :func:`check_study` it: its plan."""
    return check_study(load_config(path), root)
