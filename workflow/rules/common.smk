# Shared definitions: wildcard constraints, the study's derived lists, and
# the target lists of `rule all`.
from fiberdt.config import damping_masses, hertz_velocity, section
from fiberdt.schemes import SCHEMES


wildcard_constraints:
    scheme="|".join(SCHEMES),
    n=r"\d+",
    damping_mass="full|effective",
    method="eigen|liggghts",


EIGEN = config["eigen"]
LIGGGHTS = config["liggghts"]
DAMPING_MASSES = damping_masses(config)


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
    return outputs
