"""Study configuration: schema defaults, and bad input named by its key."""

from __future__ import annotations

import copy

import pytest
import yaml

from fiberdt.study.config import ConfigError, check_study, load_study, validate_config
from fiberdt.study.plan import Study


def test_study_and_smoke_configs_validate(repo):
    study = load_study(repo / "config" / "config.yaml")
    assert study.eigen.particles == (10, 11, 100, 500)
    assert study.liggghts.geometries == ("head_on", "crosswise", "oblique")
    assert len(study.youngs_moduli) == 15
    assert study.fiber3d.models == ("guo", "composite", "fork")
    smoke = load_study(repo / "config" / "smoke.yaml")
    assert smoke.damping_masses == ("full", "effective")


def test_defaults_come_from_the_schema():
    config = validate_config({})
    assert config["material"] == {
        "radius": 1e-3,
        "density": 2500.0,
        "poisson": 0.3,
        "bond_radius_ratio": 1.0,
        "shear_form": "one_plus_nu",
    }
    assert config["damping_mass"] == ["full", "effective"]
    assert list(Study(config).betas) == pytest.approx([200.0 * i / 14 for i in range(15)])
    assert config["eigen"]["schemes"] == ["euler", "vv_paper", "vv"]


def test_the_schema_offers_every_bond_model_and_runs_them_by_default():
    from fiberdt.physics.bonds import BOND_MODELS

    assert validate_config({})["fiber3d"]["models"] == list(BOND_MODELS)
    with pytest.raises(ConfigError, match=r"fiber3d\.models"):
        check_study(validate_config({"fiber3d": {"models": ["fork", "axial"]}}))


def test_the_schema_offers_every_liggghts_bond_and_runs_composite_and_fork_by_default():
    from fiberdt.liggghts.deck import BONDS
    from fiberdt.study.plan import LIGGGHTS_BONDS

    assert validate_config({})["liggghts"]["bond"] == ["composite", "fork"]
    assert Study(validate_config({"liggghts": {"bond": "guo"}})).liggghts.bonds == ("guo",)
    assert tuple(BONDS) == LIGGGHTS_BONDS
    for bad in ("gran", ["fork", "fork"], [], ["composite", "axial"]):
        with pytest.raises(ConfigError, match=r"config key liggghts\.bond"):
            validate_config({"liggghts": {"bond": bad}})


BAD = [
    ({"eigen": {"particles": [1]}}, "config key eigen.particles[0]: 1 is less than the minimum of 2"),
    ({"eigen": {"schemes": ["rk4"]}}, "config key eigen.schemes[0]: 'rk4' is not one of ['euler', 'vv_paper', 'vv']"),
    ({"doe": {"damping": {"start": 0.0, "stop": 1.0, "levels": 0}}}, "config key doe.damping.levels"),
    ({"doe": {"damping": {"start": 5.0, "stop": 1.0}}}, "config key doe.damping: start 5.0 is greater than stop 1.0"),
    ({"material": {"density": -1.0}}, "config key material.density"),
    ({"material": {"poisson": 0.7}}, "config key material.poisson"),
    ({"damping_mass": "half"}, "config key damping_mass: 'half' is not one of ['full', 'effective']"),
    ({"liggghts": {"energy": "kinetic"}}, "config key liggghts.energy: 'kinetic' is not one of ['vibration', 'total']"),
    ({"matrial": {}}, "config key matrial: not a known key"),
    ({"doe": {"youngs_modulus": {"start": "1.0e9", "stop": 2.0e9}}}, "YAML needs an exponent sign"),
    ({"doe": {"youngs_modulus": {"start": 0.0, "stop": 2.0e9}}}, "config key doe.youngs_modulus.start: must lie in (0, 1e+13]"),
    # issue 24: a DOE infeasible here is refused with its reason, not planned for hours
    (
        {
            "doe": {
                "youngs_modulus": {"start": 1e9, "stop": 1e10, "levels": 10000},
                "damping": {"start": 0.0, "stop": 200.0, "levels": 10000},
            }
        },
        "config keys doe.youngs_modulus.levels, doe.damping.levels: 100,000,000 grid points is more than the limit of 100,000",
    ),
    (
        {"doe": {"youngs_modulus": {"start": 1e9, "stop": 1e10, "levels": 300}, "damping": {"start": 0.0, "stop": 200.0, "levels": 300}}},
        "config key liggghts: 2,160,000 LIGGGHTS bisections (grid x velocities x geometries x damping masses x bonds) is more "
        "than the limit of 100,000: about 72 CPU-hours",
    ),
]


@pytest.mark.parametrize(("config", "message"), BAD)
def test_bad_config_names_the_key(config, message):
    with pytest.raises(ConfigError) as error:
        check_study(validate_config(copy.deepcopy(config)))
    text = str(error.value)
    assert message in text
    assert "\n" not in text


def test_unreadable_config_file_names_the_file(tmp_path):
    path = tmp_path / "study.yaml"
    path.write_text("doe: [unclosed\n")
    with pytest.raises(ConfigError, match=r"study\.yaml"):
        load_study(path)
    with pytest.raises(ConfigError, match=r"missing\.yaml"):
        load_study(tmp_path / "missing.yaml")


def test_yaml_round_trip_of_defaults_is_stable(tmp_path):
    config = validate_config({})
    path = tmp_path / "c.yaml"
    path.write_text(yaml.safe_dump(config))
    assert load_study(path).config == config
