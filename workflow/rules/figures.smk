# Figures (PNG and PDF) from the result tables; one rule per figure, so
# `snakemake -j2 results/figures/<name>.pdf` builds just that one.

FIGURE_CODE = library("figures", "io", "regression")


rule fig_dt_vs_beta:
    input:
        **liggghts_inputs(liggghts="results/liggghts/doe.csv"),
        eigen=lambda wc: largest_eigen_files(
            "results/eigen/{damping_mass}/{scheme}_n{n}.csv", wc.damping_mass
        ),
        alpha=alpha_table_files(),
        code=FIGURE_CODE,
    output:
        png=report(
            "results/figures/dt_vs_beta_{damping_mass}.png",
            caption="../report/dt_vs_beta.rst",
            category="Figures",
            subcategory="{damping_mass} damping mass",
        ),
        pdf="results/figures/dt_vs_beta_{damping_mass}.pdf",
    log:
        "results/logs/figures/dt_vs_beta_{damping_mass}.log",
    benchmark:
        "results/benchmarks/figures/dt_vs_beta_{damping_mass}.tsv"
    conda:
        "../../envs/fiberdt.yaml"
    params:
        eigen_cases=largest_eigen_cases(),
        youngs_modulus=REFERENCE_E,
        liggghts_particles=LIGGGHTS["spheres_per_fiber"],
        damping_mass=lambda wc: wc.damping_mass,
    script:
        "../scripts/figure.py"


rule fig_dt_vs_youngs_modulus:
    input:
        **liggghts_inputs(liggghts="results/liggghts/doe.csv"),
        eigen=lambda wc: largest_eigen_files(
            "results/eigen/{damping_mass}/{scheme}_n{n}.csv", wc.damping_mass
        ),
        code=FIGURE_CODE,
    output:
        png=report(
            "results/figures/dt_vs_youngs_modulus_{damping_mass}.png",
            caption="../report/dt_vs_youngs_modulus.rst",
            category="Figures",
            subcategory="{damping_mass} damping mass",
        ),
        pdf="results/figures/dt_vs_youngs_modulus_{damping_mass}.pdf",
    log:
        "results/logs/figures/dt_vs_youngs_modulus_{damping_mass}.log",
    benchmark:
        "results/benchmarks/figures/dt_vs_youngs_modulus_{damping_mass}.tsv"
    conda:
        "../../envs/fiberdt.yaml"
    params:
        eigen_cases=largest_eigen_cases(),
        beta=REFERENCE_BETA,
        damping_mass=lambda wc: wc.damping_mass,
    script:
        "../scripts/figure.py"


rule fig_alpha_vs_particles:
    input:
        alpha=alpha_table_files(),
        published=config["published_values"],
        code=FIGURE_CODE,
    output:
        png=report(
            "results/figures/alpha_vs_particles_{damping_mass}.png",
            caption="../report/alpha_vs_particles.rst",
            category="Figures",
            subcategory="{damping_mass} damping mass",
        ),
        pdf="results/figures/alpha_vs_particles_{damping_mass}.pdf",
    log:
        "results/logs/figures/alpha_vs_particles_{damping_mass}.log",
    benchmark:
        "results/benchmarks/figures/alpha_vs_particles_{damping_mass}.tsv"
    conda:
        "../../envs/fiberdt.yaml"
    params:
        damping_mass=lambda wc: wc.damping_mass,
    script:
        "../scripts/figure.py"


rule fig_residuals:
    input:
        residuals=lambda wc: residual_files(wc.damping_mass),
        code=FIGURE_CODE,
    output:
        png=report(
            "results/figures/residuals_{damping_mass}.png",
            caption="../report/residuals.rst",
            category="Figures",
            subcategory="{damping_mass} damping mass",
        ),
        pdf="results/figures/residuals_{damping_mass}.pdf",
    log:
        "results/logs/figures/residuals_{damping_mass}.log",
    benchmark:
        "results/benchmarks/figures/residuals_{damping_mass}.tsv"
    conda:
        "../../envs/fiberdt.yaml"
    params:
        fit_keys=residual_keys(),
    script:
        "../scripts/figure.py"


rule fig_velocity_effect:
    input:
        effect="results/liggghts/velocity_effect.csv",
        code=FIGURE_CODE,
    output:
        png=report(
            "results/figures/velocity_effect.png",
            caption="../report/velocity_effect.rst",
            category="Figures",
            subcategory="LIGGGHTS",
        ),
        pdf="results/figures/velocity_effect.pdf",
    log:
        "results/logs/figures/velocity_effect.log",
    benchmark:
        "results/benchmarks/figures/velocity_effect.tsv"
    conda:
        "../../envs/fiberdt.yaml"
    script:
        "../scripts/figure.py"


rule fig_bisection_history:
    input:
        doe="results/liggghts/doe.csv",
        code=FIGURE_CODE,
    output:
        png=report(
            "results/figures/bisection_history.png",
            caption="../report/bisection_history.rst",
            category="Figures",
            subcategory="LIGGGHTS",
        ),
        pdf="results/figures/bisection_history.pdf",
    log:
        "results/logs/figures/bisection_history.log",
    benchmark:
        "results/benchmarks/figures/bisection_history.tsv"
    conda:
        "../../envs/fiberdt.yaml"
    params:
        damping_mass=DAMPING_MASSES[0],
    script:
        "../scripts/figure.py"


rule liggghts_snapshot:
    input:
        maps="results/derivation/vv.json",
        code=LIGGGHTS_CODE,
    output:
        dump="results/liggghts/snapshot/dump.fibers",
        meta="results/liggghts/snapshot/case.yaml",
        deck="results/liggghts/snapshot/in.fibers",
    log:
        "results/logs/liggghts_snapshot.log",
    benchmark:
        "results/benchmarks/liggghts_snapshot.tsv"
    conda:
        "../../envs/fiberdt.yaml"
    params:
        config=liggghts_doe_config,
        damping_mass=DAMPING_MASSES[0],
    script:
        "../scripts/liggghts_snapshot.py"


rule fig_fibers:
    input:
        dump="results/liggghts/snapshot/dump.fibers",
        meta="results/liggghts/snapshot/case.yaml",
        code=FIGURE_CODE,
    output:
        png=report(
            "results/figures/fibers.png",
            caption="../report/fibers.rst",
            category="Figures",
            subcategory="LIGGGHTS",
        ),
        pdf="results/figures/fibers.pdf",
    log:
        "results/logs/figures/fibers.log",
    benchmark:
        "results/benchmarks/figures/fibers.tsv"
    conda:
        "../../envs/fiberdt.yaml"
    script:
        "../scripts/figure.py"
