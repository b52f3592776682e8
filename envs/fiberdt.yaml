# Conda environment of the compute rules (the README's `make setup` builds the
# same stack from requirements.lock with pip; the library is put on
# PYTHONPATH by the workflow).
channels:
  - conda-forge
  - nodefaults
dependencies:
  - python =3.11
  - numpy >=1.26
  - scipy >=1.11
  - sympy =1.14
  - pandas >=2.1
  - statsmodels =0.15
  - matplotlib-base >=3.8
  - pyyaml >=6
  - jsonschema >=4.20
  - snakemake-minimal =9.27
