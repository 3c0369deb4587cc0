# Figures 3-6 as PNG (in the report) and PDF, one rule per figure generated in the loop below,
# for the paper's study only (no study.axes: common.smk, PAPER_STUDY).
# Figures 3 and 4 draw the base case, 5 and 6 the study table (hsrdyna.plot.paper.FIGURE_SOURCES);
# each is drawn by hsrdyna.plot.paper.draw_figure with the options of figure_options.
FIGURE_MESSAGES = {
    3: f"Figure 3: rail displacement at wheel 1 and its spectrum, {BASE.label()}",
    4: f"Figure 4: contact force of wheel 1 and the deformed rail, {BASE.label()}",
    5: "Figure 5: DAF vs speed for each wavelength at a = "
    f"{figure_options(5, CFG)['amplitude_mm']} mm",
    6: "Figure 6: DAF vs speed for each amplitude at λ = "
    f"{figure_options(6, CFG)['wavelength_m']} m",
}


if PAPER_STUDY:

    for _n in FIGURE_NAMES:

        rule:
            name:
                f"figure_{_n}"
            input:
                source=figure_source(_n),
            output:
                png=report(
                    str(LAYOUT.figure(_n)[0]),
                    caption=f"../report/fig{_n}.rst",
                    category="Figures",
                    labels={"figure": str(_n)},
                ),
                pdf=str(LAYOUT.figure(_n)[1]),
            log:
                f"{LOGS}/figure_{_n}/figure_{_n}.log",
            # after the solves (priority 0): with the study table built from the solver jobs'
            # records, the figures fill the core the table leaves idle, and the solves end
            # about 1.3 s sooner (docs/performance.md)
            priority: 0
            localrule: True
            resources:
                mem_mb=1000,
                runtime=5,
            params:
                figure=_n,
                options=figure_options(_n, CFG),
                # for the report caption of Figures 3 and 4
                case=BASE.label() if FIGURE_SOURCES[_n] == "case" else "",
            message:
                FIGURE_MESSAGES[_n]
            script:
                "../scripts/figure.py"


# receiver_vdb against distance and speed, with the criterion (a study with receivers).
RECEIVER_FIGURES = (
    [
        str(LAYOUT.results / "figures" / "receivers.png"),
        str(LAYOUT.results / "figures" / "receivers.pdf"),
    ]
    if RECEIVER_STUDY
    else []
)

if RECEIVER_STUDY:

    rule receiver_figure:
        input:
            table=RECEIVER_TABLE[0],
        output:
            png=RECEIVER_FIGURES[0],
            pdf=RECEIVER_FIGURES[1],
        log:
            f"{LOGS}/receiver_figure/receiver_figure.log",
        localrule: True
        message:
            "Figure: receiver_vdb against distance and speed"
        script:
            "../scripts/receiver_figure.py"
