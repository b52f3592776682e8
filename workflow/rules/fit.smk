# Regression dt = dt_ref / (1 + alpha beta), both fits against both reference
# steps, one job per method and system (every damping convention: a fit costs
# less than a job's start-up); the alpha tables.


rule fit:
    input:
        does=lambda wc: STUDY.fit_input_files(wc.method, wc.system),
        code=script_code("fit"),
    output:
        alpha=[paths.fit("{method}", "{system}", dm) for dm in STUDY.damping_masses],
        residuals=[
            paths.residuals("{method}", "{system}", dm) for dm in STUDY.damping_masses
        ],
    log:
        "results/logs/fit/{method}/{system}.log",
    benchmark:
        "results/benchmarks/fit/{method}/{system}.tsv"
    wildcard_constraints:
        system="[a-z_]+",
    conda:
        "../../envs/fiberdt.yaml"
    params:
        **STUDY.params("fit"),
        does=lambda wc: STUDY.fit_inputs(wc.method, wc.system),
        grid=lambda wc: STUDY.doe_grid(wc.method),
        fitted_as=lambda wc: STUDY.method(wc.method).fitted_as,
        per_geometry=lambda wc: STUDY.is_liggghts(wc.method),
        resolution=lambda wc: STUDY.dt_resolution(wc.method),
    script:
        "../scripts/fit.py"


rule alpha_table:
    input:
        fits=lambda wc: STUDY.method(wc.method).fit_files,
        code=script_code("alpha_table"),
    output:
        csv=report(
            paths.alpha_table("{method}"),
            caption="../report/alpha_table.rst",
            category="Tables",
        ),
        tex=paths.alpha_table("{method}", "tex"),
        md=paths.alpha_table("{method}", "md"),
    log:
        "results/logs/alpha_table/{method}.log",
    benchmark:
        "results/benchmarks/alpha_table/{method}.tsv"
    conda:
        "../../envs/fiberdt.yaml"
    script:
        "../scripts/alpha_table.py"
