# Shared definitions: wildcard constraints, the study's derived lists, the
# input functions of the rules, and the target lists of `rule all`.
import sys
from pathlib import Path

import yaml

from fiberdt.config import damping_masses, hertz_velocity, levels, section
from fiberdt.figures import reference_level
from fiberdt.schemes import SCHEMES


wildcard_constraints:
    scheme="|".join(SCHEMES),
    n=r"\d+",
    damping_mass="full|effective",
    method="eigen|liggghts",


EIGEN = config["eigen"]
LIGGGHTS = config["liggghts"]
DAMPING_MASSES = damping_masses(config)


#: The level at which figures fix E (for dt against beta) and beta (for dt against E).
REFERENCE_E = reference_level(levels(config["doe"]["youngs_modulus"]))
REFERENCE_BETA = reference_level(levels(config["doe"]["damping"]))


def library(*modules):
    """Library sources a rule's results depend on: editing one reruns it."""
    return [f"src/fiberdt/{m}.py" for m in modules]


def eigen_cases():
    """(damping_mass, scheme, n) of every eigen DOE the study asks for."""
    if not EIGEN["enabled"]:
        return []
    return [
        (dm, scheme, n)
        for dm in DAMPING_MASSES
        for scheme in EIGEN["schemes"]
        for n in EIGEN["particles"]
    ]


def eigen_files(pattern):
    return [
        pattern.format(damping_mass=dm, scheme=s, n=n) for dm, s, n in eigen_cases()
    ]


def liggghts_doe_config(wildcards):
    """What a LIGGGHTS shard depends on: not the validation, not other methods."""
    study = section(config, "material", "doe")
    study["liggghts"] = {k: v for k, v in LIGGGHTS.items() if k != "validation"}
    return study


def liggghts_validation_config(wildcards):
    study = section(config, "material")
    study["liggghts"] = {k: v for k, v in LIGGGHTS.items() if k not in ("shards",)}
    return study


def liggghts_shard_files(wildcards):
    shards = LIGGGHTS["shards"]
    return [
        f"results/liggghts/shards/{dm}/shard{k}of{shards}.csv"
        for dm in DAMPING_MASSES
        for k in range(shards)
    ]


def fit_files(method):
    """Per-case alpha fits that make up the table of one method."""
    if method == "eigen":
        return eigen_files("results/fits/eigen/{damping_mass}/{scheme}_n{n}.csv")
    n = LIGGGHTS["spheres_per_fiber"]
    return [f"results/fits/liggghts/{dm}/vv_n{n}.csv" for dm in DAMPING_MASSES]


def fit_input(wildcards):
    """The DOE a fit reads: one eigen case, or the LIGGGHTS DOE (all conventions)."""
    if wildcards.method == "eigen":
        return "results/eigen/{damping_mass}/{scheme}_n{n}.csv".format(**wildcards)
    return "results/liggghts/doe.csv"


def largest_eigen_cases():
    """(scheme, N) of the figures: every scheme at the largest particle count."""
    if not EIGEN["enabled"]:
        return []
    return [(scheme, max(EIGEN["particles"])) for scheme in EIGEN["schemes"]]


def largest_eigen_files(pattern, damping_mass):
    return [
        pattern.format(damping_mass=damping_mass, scheme=s, n=n)
        for s, n in largest_eigen_cases()
    ]


def alpha_table_files():
    methods = [
        m
        for m, on in (("eigen", EIGEN["enabled"]), ("liggghts", LIGGGHTS["enabled"]))
        if on
    ]
    return [f"results/tables/alpha_{m}.csv" for m in methods]


def liggghts_inputs(**files):
    """Named inputs that exist only when the study runs LIGGGHTS."""
    return files if LIGGGHTS["enabled"] else {}


def residual_keys():
    keys = [("eigen", s, n) for s, n in largest_eigen_cases()]
    if LIGGGHTS["enabled"]:
        keys.append(("liggghts", "vv", LIGGGHTS["spheres_per_fiber"]))
    return keys


def residual_files(damping_mass):
    return [
        f"results/fits/{method}/{damping_mass}/{scheme}_n{n}_residuals.csv"
        for method, scheme, n in residual_keys()
    ]


def figure_files():
    names = []
    if EIGEN["enabled"] or LIGGGHTS["enabled"]:
        for dm in DAMPING_MASSES:
            names += [
                f"dt_vs_beta_{dm}",
                f"dt_vs_youngs_modulus_{dm}",
                f"alpha_vs_particles_{dm}",
                f"residuals_{dm}",
            ]
    if LIGGGHTS["enabled"]:
        names += ["velocity_effect", "bisection_history", "fibers"]
    return [f"results/figures/{name}.{ext}" for name in names for ext in ("png", "pdf")]


def notebook_files():
    counts = EIGEN["particles"] if EIGEN["enabled"] else [LIGGGHTS["spheres_per_fiber"]]
    if not (EIGEN["enabled"] or LIGGGHTS["enabled"]):
        return []
    return [
        f"results/notebooks/compare_{dm}_n{n}.{ext}"
        for dm in DAMPING_MASSES
        for n in counts
        for ext in ("ipynb", "html")
    ]


def all_outputs():
    outputs = ["results/provenance.yaml"]
    if EIGEN["enabled"]:
        outputs += expand(
            "results/derivation/{scheme}.{ext}",
            scheme=EIGEN["schemes"],
            ext=["json", "tex"],
        )
        outputs += eigen_files("results/eigen/{damping_mass}/{scheme}_n{n}.csv")
        outputs += expand("results/tables/alpha_eigen.{ext}", ext=["csv", "tex", "md"])
    if LIGGGHTS["enabled"]:
        outputs += ["results/liggghts/doe.csv", "results/liggghts/velocity_effect.csv"]
        outputs += expand(
            "results/tables/alpha_liggghts.{ext}", ext=["csv", "tex", "md"]
        )
        if LIGGGHTS["validation"]["enabled"]:
            outputs.append("results/liggghts/chain_validation.csv")
    outputs += figure_files()
    outputs += notebook_files()
    outputs.append("results/paper/paper.pdf")
    return outputs


def notebook_eigen_does(wildcards):
    """The eigen DOE of each scheme a notebook compares, by scheme."""
    schemes = EIGEN["schemes"] if EIGEN["enabled"] else []
    return {
        s: f"results/eigen/{wildcards.damping_mass}/{s}_n{wildcards.n}.csv"
        for s in schemes
    }


def notebook_parameters(wildcards):
    """Notebook parameters as a YAML mapping for papermill's -y."""
    values = {
        "alpha_tables": alpha_table_files(),
        "eigen_does": notebook_eigen_does(wildcards),
        "liggghts_doe": "results/liggghts/doe.csv" if LIGGGHTS["enabled"] else "",
        "published": config["published_values"],
    }
    return yaml.safe_dump(values, default_flow_style=True, width=10**6).strip()


PAPER_BUILD = "results/paper/build"
PAPER_FIGURES = [
    "dt_vs_beta",
    "dt_vs_youngs_modulus",
    "alpha_vs_particles",
    "residuals",
]
PAPER_LIGGGHTS_FIGURES = ["velocity_effect", "bisection_history", "fibers"]


def paper_figures():
    """Figure PDFs the paper includes, staged under fixed names."""
    dm = DAMPING_MASSES[0]
    figures = {f"fig_{n}": f"results/figures/{n}_{dm}.pdf" for n in PAPER_FIGURES}
    if LIGGGHTS["enabled"]:
        figures.update(
            {f"fig_{n}": f"results/figures/{n}.pdf" for n in PAPER_LIGGGHTS_FIGURES}
        )
    return figures
