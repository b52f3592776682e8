# The paper: generated macros and tables from the results, then latexmk.
rule paper_inputs:
    input:
        **liggghts_inputs(
            liggghts="results/liggghts/doe.csv",
            velocity_effect="results/liggghts/velocity_effect.csv",
        ),
        **(
            {"validation": "results/liggghts/chain_validation.csv"}
            if LIGGGHTS["enabled"] and LIGGGHTS["validation"]["enabled"]
            else {}
        ),
        alpha=alpha_table_files(),
        eigen=largest_eigen_files(
            "results/eigen/{damping_mass}/{scheme}_n{n}.csv", DAMPING_MASSES[0]
        ),
        published=config["published_values"],
        provenance="results/provenance.yaml",
        code=library("paper", "comparison", "tables"),
    output:
        numbers=f"{PAPER_BUILD}/numbers.tex",
        derivations=f"{PAPER_BUILD}/derivations.tex",
        published=f"{PAPER_BUILD}/published.tex",
        validation=f"{PAPER_BUILD}/validation.tex",
    log:
        "results/logs/paper_inputs.log",
    benchmark:
        "results/benchmarks/paper_inputs.tsv"
    conda:
        "../../envs/fiberdt.yaml"
    params:
        config=config,
        eigen_schemes=[s for s, _ in largest_eigen_cases()],
    script:
        "../scripts/paper_inputs.py"


rule paper:
    input:
        **paper_figures(),
        tex="paper/paper.tex",
        bib="paper/references.bib",
        numbers=f"{PAPER_BUILD}/numbers.tex",
        derivations=f"{PAPER_BUILD}/derivations.tex",
        published=f"{PAPER_BUILD}/published.tex",
        validation=f"{PAPER_BUILD}/validation.tex",
        tables=[f.replace(".csv", ".tex") for f in alpha_table_files()],
        derivation=expand(
            "results/derivation/{scheme}.tex",
            scheme=EIGEN["schemes"] if EIGEN["enabled"] else [],
        ),
    output:
        report(
            "results/paper/paper.pdf",
            caption="../report/paper.rst",
            category="Paper",
        ),
    log:
        "results/logs/paper.log",
    benchmark:
        "results/benchmarks/paper.tsv"
    conda:
        "../../envs/paper.yaml"
    params:
        build=lambda wc, input: Path(input.numbers).parent,
        figures=lambda wc, input: " ".join(
            f"&& cp {input[k]} {PAPER_BUILD}/{k}.pdf" for k in paper_figures()
        ),
        derivation=lambda wc, input: " ".join(
            f"&& cp {f} {PAPER_BUILD}/derivation_{Path(f).stem}.tex"
            for f in input.derivation
        ),
    shell:
        "(cp {input.tex} {input.bib} {input.tables} {params.build}/ {params.figures} {params.derivation} "
        "&& cd {params.build} && SOURCE_DATE_EPOCH=0 FORCE_SOURCE_DATE=1 "
        "latexmk -pdf -interaction=nonstopmode -halt-on-error paper.tex "
        "&& cp paper.pdf paper.pdf.tmp && mv paper.pdf.tmp ../paper.pdf) > {log} 2>&1"
