# Linear jobs: one config section under `linear:` -> <results>/data/<job>.npz (carries its parameters).


rule linear_scan:
    input:
        SCAN_CODE,
    output:
        data_file("{job}"),
    # seconds each: before the particle runs (priority 0), so the linear figures come first
    priority: 10
    params:
        spec=job_spec,
    message:
        "linear scan {wildcards.job} -> {output}"
    log:
        results_path("logs/linear_scan/{job}.log"),
    benchmark:
        results_path("benchmarks/linear_scan/{job}.tsv")
    wildcard_constraints:
        job="|".join(LINEAR_JOBS),
    conda:
        ENV
    shell:
        "spmrepro pipeline scan {wildcards.job} --spec {params.spec:q} --output {output} 2> {log}"
