# The software every rule runs: the spmrepro package and its dependencies (pyproject.toml).
# Used only with `snakemake --use-conda`; the README's venv route installs the same thing with pip.
channels:
  - conda-forge
dependencies:
  - python>=3.11
  - pip
  - pip:
      - -e ../..
