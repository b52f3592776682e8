# LIGGGHTS bisection DOE (SPEC.md section 7): shards of the E x beta x
# velocity factorial run as separate jobs, each through one long-lived
# LIGGGHTS worker; then the merged DOE, the velocity effect, and the chain
# validation against the eigen theory.

LIGGGHTS_CODE = library(
    "liggghts/bisection",
    "liggghts/deck",
    "liggghts/doe",
    "liggghts/library",
    "liggghts/model",
    "liggghts/worker",
    "chain",
    "stability",
)


rule liggghts_shard:
    input:
        maps="results/derivation/vv.json",
        code=LIGGGHTS_CODE,
    output:
        "results/liggghts/shards/{damping_mass}/shard{shard}of{shards}.csv",
    log:
        "results/logs/liggghts_shard/{damping_mass}/shard{shard}of{shards}.log",
    benchmark:
        "results/benchmarks/liggghts_shard/{damping_mass}/shard{shard}of{shards}.tsv"
    conda:
        "../../envs/fiberdt.yaml"
    params:
        config=liggghts_doe_config,
    script:
        "../scripts/liggghts_shard.py"


rule liggghts_doe:
    input:
        shards=liggghts_shard_files,
    output:
        doe="results/liggghts/doe.csv",
        velocity_effect=report(
            "results/liggghts/velocity_effect.csv",
            caption="../report/velocity_effect_table.rst",
            category="Tables",
        ),
    log:
        "results/logs/liggghts_doe.log",
    benchmark:
        "results/benchmarks/liggghts_doe.tsv"
    conda:
        "../../envs/fiberdt.yaml"
    script:
        "../scripts/liggghts_doe.py"


rule liggghts_validation:
    input:
        maps="results/derivation/vv.json",
        code=LIGGGHTS_CODE,
    output:
        report(
            "results/liggghts/chain_validation.csv",
            caption="../report/chain_validation.rst",
            category="Tables",
        ),
    log:
        "results/logs/liggghts_validation.log",
    benchmark:
        "results/benchmarks/liggghts_validation.tsv"
    conda:
        "../../envs/fiberdt.yaml"
    params:
        config=liggghts_validation_config,
        damping_masses=DAMPING_MASSES,
    script:
        "../scripts/liggghts_validation.py"
