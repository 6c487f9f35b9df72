# Opt-in target `corner_search`: the best corner of the 2^k per criterion, found with the simulator.
#   snakemake -c2 corner_search    -> results/corners/corner_search.csv (+ corner_check.csv with alias_check)
# A local search from each criterion's predicted best corner (its confirmation run), one factor flipped
# at a time: round n is a checkpoint that reads the runs of round n-1 and names the next batch of corners,
# which run as parallel solver jobs (railtrack.study.corner_search).
CORNER_CODE = package_files("study/corner_search.py", "study/confirmation.py")


use rule simulate as simulate_corner with:
    output:
        nc="results/corners/runs/{run}.nc",
        model="results/corners/runs/{run}.yaml",
    log:
        "logs/corners/{run}.log",
    benchmark:
        "logs/benchmarks/corners/{run}.tsv"
    wildcard_constraints:
        run="[mp]+",
    params:
        model=lambda w: study_models.model_at(config, confirmation_study.corner_levels(w.run, CORNER_LETTERS)),


checkpoint corner_round:
    """One round of the corner search: the last batch's maxima in, the next batch's corners out."""
    input:
        unpack(corner_round_input),
        code=CORNER_CODE,
    output:
        "results/corners/rounds/{round}.json",
    log:
        "logs/corners/round_{round}.log",
    wildcard_constraints:
        round=r"\d+",
    conda:
        RAILTRACK_ENV
    params:
        criteria=CRITERIA,
        max_rounds=config["corner_search"]["max_rounds"],
    script:
        "../scripts/corner_round.py"


rule corner_search_table:
    input:
        last=corner_last_round,
        full=lambda w: ["results/full/responses.csv"] if Path("results/full/responses.csv").exists() else [],
        code=CORNER_CODE,
    output:
        report("results/corners/corner_search.csv", category="Beyond the paper", caption="../report/corner_search.rst"),
    log:
        "logs/corners/corner_search.log",
    conda:
        RAILTRACK_ENV
    params:
        full_corners=lambda w: {
            run: confirmation_study.corner_id(row.to_dict(), CORNER_LETTERS)
            for run, row in FULL_DESIGN.coded.loc[FULL_DESIGN.factorial_runs].iterrows()
        },
    script:
        "../scripts/corner_search.py"


rule corner_search:
    """Target: each criterion's best corner found by the local search (checked against the full 2^k when
    `snakemake -c2 alias_check` has run)."""
    input:
        "results/corners/corner_search.csv",
