# Notebooks comparing the methods, executed by papermill (the template is an
# input, the executed notebook an output), once per particle count and
# damping convention, and rendered to HTML.
rule notebook:
    input:
        **liggghts_inputs(liggghts="results/liggghts/doe.csv"),
        template="notebooks/compare_methods.ipynb",
        alpha=alpha_table_files(),
        eigen=lambda wc: list(notebook_eigen_does(wc).values()),
        published=config["published_values"],
        code=library("comparison", "figures", "regression"),
    output:
        "results/notebooks/compare_{damping_mass}_n{n}.ipynb",
    log:
        "results/logs/notebook/compare_{damping_mass}_n{n}.log",
    benchmark:
        "results/benchmarks/notebook/compare_{damping_mass}_n{n}.tsv"
    conda:
        "../../envs/notebooks.yaml"
    params:
        python=sys.executable,
        parameters=notebook_parameters,
        tmp=lambda wc, output: output[0] + ".tmp.ipynb",
    shell:
        "{params.python} -m papermill {input.template} {params.tmp} -k python3 --cwd . "
        "-p n_particles {wildcards.n} -r damping_mass {wildcards.damping_mass} "
        "-y '{params.parameters}' > {log} 2>&1 && mv {params.tmp} {output}"


rule notebook_html:
    input:
        "results/notebooks/compare_{damping_mass}_n{n}.ipynb",
    output:
        report(
            "results/notebooks/compare_{damping_mass}_n{n}.html",
            caption="../report/notebook.rst",
            category="Notebooks",
        ),
    log:
        "results/logs/notebook_html/compare_{damping_mass}_n{n}.log",
    benchmark:
        "results/benchmarks/notebook_html/compare_{damping_mass}_n{n}.tsv"
    conda:
        "../../envs/notebooks.yaml"
    params:
        python=sys.executable,
    shell:
        "{params.python} -m jupyter nbconvert --to html --no-input --output compare_{wildcards.damping_mass}_n{wildcards.n}.tmp "
        "--output-dir results/notebooks {input} > {log} 2>&1 "
        "&& mv results/notebooks/compare_{wildcards.damping_mass}_n{wildcards.n}.tmp.html {output}"
