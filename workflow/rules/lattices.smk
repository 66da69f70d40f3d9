# Beyond the square lattice (docs/explanation/lattices.md): config `lattices`, spmrepro/linear/findings.py.
#
#   lattice_scan     <results>/data/lattices.npz            findings and the Fig 5, 6 analogues (one data file)
#   lattice_table    <results>/lattices.md, .csv, .json     the findings table
#   lattice_figure   <results>/figures/lattices.pdf, .png   the Fig 5, 6 analogues per lattice
# The claims table reads the data file too (checks.smk). Part of rule `all` (about a minute on one core).
LATTICE = config.get("lattices")
LATTICE_SOLVER_CODE = [*SOLVER_CODE, "linear/bravais.py", "linear/general.py", "linear/findings.py"]
LATTICE_CLI_CODE = [*RUN_CODE, "config.schema.yaml", "linear/findings_cli.py", "linear/scans.py"]
LATTICE_DATA = [data_file("lattices")] if LATTICE else []
LATTICE_TABLES = [results_path(f"lattices.{ext}") for ext in ("md", "csv", "json")] if LATTICE else []
LATTICE_FIGURES = [results_path(f"figures/lattices.{ext}") for ext in ("pdf", "png")] if LATTICE else []
BENCHMARK_FILES += [results_path(f"benchmarks/{rule}/lattices.tsv") for rule in ("lattice_scan", "lattice_table",
                                                                               "lattice_figure")] if LATTICE else []


rule lattice_scan:
    input:
        code=code(*LATTICE_CLI_CODE, *LATTICE_SOLVER_CODE),
    output:
        data_file("lattices"),
    params:
        spec=json.dumps(LATTICE, sort_keys=True) if LATTICE else "{}",
    priority: 10
    message:
        "lattices: xi thresholds, instabilities, optimal xi, maps on every lattice -> {output}"
    log:
        results_path("logs/lattice_scan/lattices.log"),
    benchmark:
        results_path("benchmarks/lattice_scan/lattices.tsv")
    conda:
        ENV
    shell:
        "spmrepro pipeline lattices scan --spec {params.spec:q} --output {output} 2> {log}"


rule lattice_table:
    input:
        data=data_file("lattices"),
        code=code(*LATTICE_CLI_CODE, "linear/findings_table.py"),
    output:
        md=results_path("lattices.md"),
        csv=results_path("lattices.csv"),
        json=results_path("lattices.json"),
    message:
        "lattices: the findings table -> {output}"
    log:
        results_path("logs/lattice_table/lattices.log"),
    benchmark:
        results_path("benchmarks/lattice_table/lattices.tsv")
    conda:
        ENV
    shell:
        "spmrepro pipeline lattices table {input.data} --output {output.md} --output {output.csv} --output {output.json} 2> {log}"


rule lattice_figure:
    input:
        data=data_file("lattices"),
        code=code(*LATTICE_CLI_CODE, "figures/lattices.py", "figures/style.py"),
    output:
        pdf=results_path("figures/lattices.pdf"),
        png=report(results_path("figures/lattices.png"), category="Figures", caption="../report/lattices.rst"),
    priority: 30
    message:
        "lattices: the Fig 5, 6 analogues per lattice -> {output}"
    log:
        results_path("logs/lattice_figure/lattices.log"),
    benchmark:
        results_path("benchmarks/lattice_figure/lattices.tsv")
    conda:
        ENV
    shell:
        "spmrepro pipeline lattices plot {input.data} --output {output.pdf} --output {output.png} 2> {log}"


rule lattices:
    message:
        "the lattice findings, their table and figure are up to date"
    input:
        LATTICE_TABLES,
        LATTICE_FIGURES,
