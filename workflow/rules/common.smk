# Shared definitions: wildcard constraints, the study's derived lists, and
# the target lists of `rule all`.
from fiberdt.config import damping_masses, hertz_velocity
from fiberdt.schemes import SCHEMES


wildcard_constraints:
    scheme="|".join(SCHEMES),
    n=r"\d+",
    damping_mass="full|effective",
    method="eigen|liggghts",


EIGEN = config["eigen"]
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


def fit_files(method):
    """Per-case alpha fits that make up the table of one method."""
    if method == "eigen":
        return eigen_files("results/fits/eigen/{damping_mass}/{scheme}_n{n}.csv")
    raise ValueError(f"no alpha table for method {method!r}")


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
    return outputs
