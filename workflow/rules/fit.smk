# Regression dt = dt_Guo / (1 + alpha beta), both fits, and the alpha tables.


rule fit_eigen:
    input:
        doe="results/eigen/{damping_mass}/{scheme}_n{n}.csv",
        code=library("regression"),
    output:
        alpha="results/fits/eigen/{damping_mass}/{scheme}_n{n}.csv",
        residuals="results/fits/eigen/{damping_mass}/{scheme}_n{n}_residuals.csv",
    log:
        "results/logs/fit_eigen/{damping_mass}/{scheme}_n{n}.log",
    benchmark:
        "results/benchmarks/fit_eigen/{damping_mass}/{scheme}_n{n}.tsv"
    conda:
        "../../envs/fiberdt.yaml"
    params:
        confidence=config["fit"]["confidence"],
    script:
        "../scripts/fit_eigen.py"


rule alpha_table:
    input:
        fits=lambda wc: fit_files(wc.method),
        code=library("tables"),
    output:
        csv="results/tables/alpha_{method}.csv",
        tex="results/tables/alpha_{method}.tex",
        md="results/tables/alpha_{method}.md",
    log:
        "results/logs/alpha_table/{method}.log",
    benchmark:
        "results/benchmarks/alpha_table/{method}.tsv"
    conda:
        "../../envs/fiberdt.yaml"
    script:
        "../scripts/alpha_table.py"
