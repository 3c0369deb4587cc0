# Figures 3-6 (MODEL.md section 6) as PNG (in the report) and PDF. Figures 3 and 4 draw the
# base case, 5 and 6 the study table.


rule figure_3:
    input:
        case=BASE_FILE,
    output:
        png=report(
            f"{RESULTS}/figures/{FIGURE_NAMES[3]}.png",
            caption="../report/fig3.rst",
            category="Figures",
            labels={"figure": "3"},
        ),
        pdf=f"{RESULTS}/figures/{FIGURE_NAMES[3]}.pdf",
    log:
        "logs/figure_3/figure_3.log",
    localrule: True
    conda:
        "../envs/hsrdyna.yaml"
    resources:
        mem_mb=1000,
        runtime=5,
    params:
        figure=3,
        case=BASE.label(),
    message:
        "Figure 3: rail displacement at wheel 1 and its spectrum, {params.case}"
    script:
        "../scripts/figure.py"


rule figure_4:
    input:
        case=BASE_FILE,
    output:
        png=report(
            f"{RESULTS}/figures/{FIGURE_NAMES[4]}.png",
            caption="../report/fig4.rst",
            category="Figures",
            labels={"figure": "4"},
        ),
        pdf=f"{RESULTS}/figures/{FIGURE_NAMES[4]}.pdf",
    log:
        "logs/figure_4/figure_4.log",
    localrule: True
    conda:
        "../envs/hsrdyna.yaml"
    resources:
        mem_mb=1000,
        runtime=5,
    params:
        figure=4,
        case=BASE.label(),
        snapshot_time=SNAPSHOT_TIME,
    message:
        "Figure 4: contact force of wheel 1 and the deformed rail, {params.case}"
    script:
        "../scripts/figure.py"


rule figure_5:
    input:
        table=rules.daf_table.output.parquet,
    output:
        png=report(
            f"{RESULTS}/figures/{FIGURE_NAMES[5]}.png",
            caption="../report/fig5.rst",
            category="Figures",
            labels={"figure": "5"},
        ),
        pdf=f"{RESULTS}/figures/{FIGURE_NAMES[5]}.pdf",
    log:
        "logs/figure_5/figure_5.log",
    localrule: True
    conda:
        "../envs/hsrdyna.yaml"
    resources:
        mem_mb=1000,
        runtime=5,
    params:
        figure=5,
        amplitude_mm=hs.nearest(CFG.study.amplitudes_mm, 0.5),
    message:
        "Figure 5: DAF vs speed for each wavelength at a = {params.amplitude_mm} mm"
    script:
        "../scripts/figure.py"


rule figure_6:
    input:
        table=rules.daf_table.output.parquet,
    output:
        png=report(
            f"{RESULTS}/figures/{FIGURE_NAMES[6]}.png",
            caption="../report/fig6.rst",
            category="Figures",
            labels={"figure": "6"},
        ),
        pdf=f"{RESULTS}/figures/{FIGURE_NAMES[6]}.pdf",
    log:
        "logs/figure_6/figure_6.log",
    localrule: True
    conda:
        "../envs/hsrdyna.yaml"
    resources:
        mem_mb=1000,
        runtime=5,
    params:
        figure=6,
        wavelength_m=hs.nearest(CFG.study.wavelengths_m, 1.0),
    message:
        "Figure 6: DAF vs speed for each amplitude at λ = {params.wavelength_m} m"
    script:
        "../scripts/figure.py"
