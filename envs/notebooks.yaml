# Conda environment of the notebook rules: the compute stack plus papermill
# and nbconvert.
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
  - papermill =2.7
  - ipykernel
  - nbconvert
  - jinja2
