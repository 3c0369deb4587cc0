# Studies with extra axes (study.axes). A seed axis (irregularity.random.seed, random
# profiles only: refused otherwise when the workflow plans, naming the key) adds the DAF
# statistics over the seeds per combination of the other axes and wheel (daf_stats.parquet
# and .csv: hsrdyna.study.make_stats), their figure against speed beside Eisenmann's factor
# (hsrdyna.plot.daf_speed) and the summary (hsrdyna.study.write_stats_summary). Every other
# numeric axis gets a figure of the DAF against it (figures/daf_vs_KEY.png).
AXIS_FIGURE_KEYS = hs.axis_figure_keys(CFG)
STATS_OUTPUTS = (
    [
        str(LAYOUT.stats_parquet),
        str(LAYOUT.summary),
        *[str(p) for p in LAYOUT.stats_figure()],
    ]
    if SEED_STUDY
    else []
)
AXIS_FIGURES = [str(p) for key in AXIS_FIGURE_KEYS for p in LAYOUT.axis_figure(key)]
# neither the paper's study nor a seed study: the DAF against speed, one panel per wheel
SPEED_STUDY = not PAPER_STUDY and not SEED_STUDY
if SPEED_STUDY:
    AXIS_FIGURES += [str(p) for p in LAYOUT.speed_figure()]
# every study has its summary.md: the paper's (aggregate.smk), a seed study's (below), and
# any other study's over its axes (hsrdyna.study.write_axis_summary)
AXIS_SUMMARY = [str(LAYOUT.summary)] if SPEED_STUDY else []


if SPEED_STUDY:

    rule speed_figure:
        input:
            table=rules.daf_table.output.parquet,
        output:
            png=report(
                str(LAYOUT.speed_figure()[0]),
                caption="../report/speed_figure.rst",
                category="Figures",
            ),
            pdf=str(LAYOUT.speed_figure()[1]),
        log:
            f"{LOGS}/speed_figure/speed_figure.log",
        localrule: True
        resources:
            mem_mb=1000,
            runtime=5,
        message:
            "DAF against speed, one panel per wheel"
        script:
            "../scripts/speed_figure.py"

    rule axis_summary:
        input:
            table=rules.daf_table.output.parquet,
        output:
            summary=str(LAYOUT.summary),
        log:
            f"{LOGS}/summary/summary.log",
        localrule: True
        resources:
            mem_mb=1000,
            runtime=5,
        params:
            config=CFG.to_dict(),
        message:
            "Writing the largest DAF of each combination of the axes to {output.summary}"
        script:
            "../scripts/axis_summary.py"


if SEED_STUDY:

    rule daf_stats:
        input:
            table=rules.daf_table.output.parquet,
        output:
            parquet=str(LAYOUT.stats_parquet),
            csv=report(
                str(LAYOUT.stats_csv),
                caption="../report/daf_stats.rst",
                category="Tables",
            ),
        log:
            f"{LOGS}/daf_stats/daf_stats.log",
        localrule: True
        resources:
            mem_mb=1000,
            runtime=5,
        params:
            config=CFG.to_dict(),
        message:
            "DAF statistics over the seeds into {output.parquet}"
        script:
            "../scripts/daf_stats.py"

    rule stats_figure:
        input:
            stats=rules.daf_stats.output.parquet,
        output:
            png=report(
                str(LAYOUT.stats_figure()[0]),
                caption="../report/stats_figure.rst",
                category="Figures",
            ),
            pdf=str(LAYOUT.stats_figure()[1]),
        log:
            f"{LOGS}/stats_figure/stats_figure.log",
        localrule: True
        resources:
            mem_mb=1000,
            runtime=5,
        message:
            "DAF over the seeds against speed, beside Eisenmann's factor"
        script:
            "../scripts/stats_figure.py"

    rule stats_summary:
        input:
            stats=rules.daf_stats.output.parquet,
        output:
            summary=str(LAYOUT.summary),
        log:
            f"{LOGS}/summary/summary.log",
        localrule: True
        resources:
            mem_mb=1000,
            runtime=5,
        params:
            config=CFG.to_dict(),
        message:
            "Writing the seed statistics beside Eisenmann's factor to {output.summary}"
        script:
            "../scripts/stats_summary.py"


for _key in AXIS_FIGURE_KEYS:

    rule:
        name:
            f"axis_figure_{re.sub(r'[^A-Za-z0-9]', '_', _key)}"
        input:
            table=rules.daf_table.output.parquet,
        output:
            png=report(
                str(LAYOUT.axis_figure(_key)[0]),
                caption="../report/axis_figure.rst",
                category="Figures",
            ),
            pdf=str(LAYOUT.axis_figure(_key)[1]),
        log:
            f"{LOGS}/axis_figure/{_key}.log",
        localrule: True
        resources:
            mem_mb=1000,
            runtime=5,
        params:
            key=_key,
        message:
            f"DAF against {_key}"
        script:
            "../scripts/axis_figure.py"
