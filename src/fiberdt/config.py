"""Study configuration: schema validation (with defaults), semantic checks,
and the derived quantities rules need.

The schema (``workflow/schemas/config.schema.yaml``) is the single source of
keys and defaults. Validation goes through ``snakemake.utils.validate`` so the
workflow and stand-alone use (tests, notebooks) fill the same defaults; errors
are turned into one line naming the key.
"""

from __future__ import annotations

import copy
import hashlib
import json
import re
from pathlib import Path

import numpy as np
import yaml

from .material import Material

SCHEMA_PATH = Path(__file__).resolve().parents[2] / "workflow" / "schemas" / "config.schema.yaml"


class ConfigError(ValueError):
    """A bad study configuration; the message is one line naming the key."""


def _key_path(path) -> str:
    parts = []
    for part in path:
        if isinstance(part, int):
            parts.append(f"[{part}]")
        else:
            parts.append(("." if parts else "") + str(part))
    return "".join(parts) or "<top level>"


def _validation_error_line(error) -> str:
    """One line from a jsonschema ValidationError: the key and what is wrong."""
    # For oneOf/anyOf the most specific sub-error names the real problem.
    best = error
    while best.context:
        best = min(best.context, key=lambda e: len(e.schema_path))
    message = best.message
    if best.validator == "additionalProperties":
        known = sorted(best.schema.get("properties", {}))
        unknown = sorted(set(best.instance) - set(known))
        path = _key_path([*best.absolute_path, unknown[0]])
        return f"config key {path}: not a known key; known keys here: {', '.join(known)}"
    if best.validator == "type" and isinstance(best.instance, str) and _is_number(best.instance):
        message += " (a number given as text"
        if re.fullmatch(r"[-+]?[0-9.]+[eE][0-9]+", best.instance):
            # PyYAML follows YAML 1.1: 1.0e9, without exponent sign, is text
            message += "; YAML needs an exponent sign, e.g. 1.0e+9"
        message += ")"
    return f"config key {_key_path(best.absolute_path)}: {message}"


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def config_error_line(error: Exception) -> str:
    """One line for a failed validation: schema errors (which snakemake's
    ``validate`` wraps in a WorkflowError) and semantic ones alike."""
    import jsonschema

    if isinstance(error, ConfigError):
        return str(error)
    # snakemake raises its WorkflowError while handling jsonschema's error
    cause = error.__context__
    if isinstance(cause, jsonschema.ValidationError):
        return _validation_error_line(cause)
    return f"config: {str(error).splitlines()[0]}"


def validate_config(config: dict, schema_path: str | Path = SCHEMA_PATH) -> dict:
    """Validate ``config`` in place against the schema, filling defaults, then
    run the semantic checks: what the workflow does, for stand-alone use
    (tests, notebooks). Raises :class:`ConfigError`."""
    from snakemake.exceptions import WorkflowError
    from snakemake.utils import validate

    if not isinstance(config, dict):
        raise ConfigError("config: the study file must be a mapping of keys to values")
    try:
        validate(config, str(schema_path))
        check_config(config)
    except (WorkflowError, ConfigError) as error:
        raise ConfigError(config_error_line(error)) from None
    return config


def load_config(path: str | Path, schema_path: str | Path = SCHEMA_PATH) -> dict:
    path = Path(path)
    try:
        config = yaml.safe_load(path.read_text()) or {}
    except (OSError, yaml.YAMLError) as error:
        raise ConfigError(f"config file {path}: {error}".splitlines()[0]) from None
    return validate_config(config, schema_path)


def check_config(config: dict) -> None:
    """Checks the schema cannot express."""
    for name in ("youngs_modulus", "damping"):
        spec = config["doe"][name]
        key = f"doe.{name}"
        if spec["start"] > spec["stop"]:
            raise ConfigError(f"config key {key}: start {spec['start']} is greater than stop {spec['stop']}")
        if spec["levels"] == 1 and spec["start"] != spec["stop"]:
            raise ConfigError(f"config key {key}: one level needs start == stop")
    if config["doe"]["youngs_modulus"]["start"] <= 0:
        raise ConfigError("config key doe.youngs_modulus.start: must be > 0")
    if config["doe"]["damping"]["start"] < 0:
        raise ConfigError("config key doe.damping.start: beta must be >= 0")
    for name in ("youngs_modulus", "damping"):
        spec = config["doe"][name]
        if spec["spacing"] == "log" and spec["start"] <= 0:
            raise ConfigError(f"config key doe.{name}.spacing: log spacing needs start > 0")
    try:
        material(config)
    except ValueError as error:
        raise ConfigError(f"config key {error}") from None
    if not (config["eigen"]["enabled"] or config["liggghts"]["enabled"]):
        raise ConfigError("config keys eigen.enabled, liggghts.enabled: enable at least one method")
    if config["liggghts"]["enabled"]:
        from .liggghts.model import GluedBondModel, bond_parameters

        try:
            bond_parameters(material(config), 1.0e9, 0.0, "full", GluedBondModel(**config["liggghts"]["model"]))
        except ValueError as error:
            raise ConfigError(f"config key {error}") from None


def material(config: dict) -> Material:
    m = config["material"]
    return Material(
        radius=m["radius"],
        density=m["density"],
        poisson=m["poisson"],
        bond_radius_ratio=m["bond_radius_ratio"],
        shear_form=m["shear_form"],
    )


def levels(spec: dict) -> np.ndarray:
    """The DOE levels of one factor."""
    if spec["spacing"] == "log":
        return np.geomspace(spec["start"], spec["stop"], spec["levels"])
    return np.linspace(spec["start"], spec["stop"], spec["levels"])


def damping_masses(config: dict) -> list[str]:
    value = config["damping_mass"]
    return [value] if isinstance(value, str) else list(value)


def hertz_velocity(config: dict) -> float:
    """Velocity for the Hertz reference step of the eigen tables: the largest
    impact velocity of the study (the smallest, most conservative Hertz step)."""
    return float(max(config["liggghts"]["velocities"]))


def canonical_hash(data) -> str:
    """sha256 of a JSON-serialisable structure, independent of key order."""
    text = json.dumps(data, sort_keys=True, separators=(",", ":"), default=str)
    return hashlib.sha256(text.encode()).hexdigest()


def section(config: dict, *keys: str) -> dict:
    """A deep copy of the named top-level sections: the params a rule depends
    on, so that changing another section does not rerun it."""
    return {key: copy.deepcopy(config[key]) for key in keys}
