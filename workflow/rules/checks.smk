# Checks: the paper-claims table from the data files, and the stored reference numbers recomputed.
# The reference file itself is written only by hand (`spmrepro reference update`), never by a rule,
# so a rebuild can never silently overwrite the numbers it is checked against.


rule claims:
    input:
        data=[data_file(job) for job in LINEAR_JOBS + EXPERIMENTS] + LATTICE_DATA,
        code=CLAIMS_CODE + EXPERIMENT_CODE,
    output:
        md=results_path("claims.md"),
        json=results_path("claims.json"),
    message:
        "claims table -> {output}"
    log:
        results_path("logs/claims/claims.log"),
    benchmark:
        results_path("benchmarks/claims/claims.tsv")
    conda:
        ENV
    shell:
        "spmrepro pipeline claims {input.data} --output {output.md} --output {output.json} 2> {log}"


rule reference_check:
    input:
        reference=REFERENCE_FILE,
        experiments=[data_file(e) for e in EXPERIMENTS_CHECKED],
        experiments_reference=[EXPERIMENTS_REFERENCE_FILE] * bool(EXPERIMENTS_CHECKED),
        code=REFERENCE_CODE + EXPERIMENT_REFERENCE_CODE,
    output:
        results_path("reference/check.json"),
    message:
        "reference check -> {output}"
    params:
        experiments=experiment_check_options,
    log:
        results_path("logs/reference_check/check.log"),
    benchmark:
        results_path("benchmarks/reference_check/check.tsv")
    conda:
        ENV
    shell:
        "spmrepro check --reference {input.reference} {params.experiments} --output {output} 2> {log}"
