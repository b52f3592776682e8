# Conda environment of the paper rule (users without Debian's texlive).
channels:
  - conda-forge
  - nodefaults
dependencies:
  - texlive-core
  - latexmk
