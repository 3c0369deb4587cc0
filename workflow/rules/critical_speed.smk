# A study that varies the soil (a numeric study axis under soil., e.g.
# soil.layers[0].shear_wave_speed): the critical speed of each of its soils, computed once
# (hsrdyna.study.critical), and drawn against each such axis (hsrdyna.plot.critical_speed).
SOIL_FIGURE_KEYS = hs.soil_axis_figure_keys(CFG)
CRITICAL_SPEED_OUTPUTS = (
    [str(LAYOUT.critical_speeds)]
    + [str(p) for key in SOIL_FIGURE_KEYS for p in LAYOUT.critical_speed_figure(key)]
    if SOIL_FIGURE_KEYS
    else []
)

# The paper's summary reads the critical speed from the same file (rule summary): the job has
# no input, so it runs beside the first solver jobs rather than after the table.
if SOIL_FIGURE_KEYS or PAPER_STUDY:

    rule critical_speeds:
        output:
            json=str(LAYOUT.critical_speeds),
        log:
            f"{LOGS}/critical_speeds/critical_speeds.log",
        priority: 1000
        localrule: True
        resources:
            mem_mb=1000,
            runtime=10,
        params:
            config=hs.critical_speed_config(CFG),
        message:
            "Critical speed of each soil of the study"
        script:
            "../scripts/critical_speeds.py"

    for _key in SOIL_FIGURE_KEYS:

        rule:
            name:
                f"critical_speed_figure_{re.sub(r'[^A-Za-z0-9]', '_', _key)}"
            input:
                json=rules.critical_speeds.output.json,
            output:
                png=str(LAYOUT.critical_speed_figure(_key)[0]),
                pdf=str(LAYOUT.critical_speed_figure(_key)[1]),
            log:
                f"{LOGS}/critical_speed_figure/{_key}.log",
            localrule: True
            resources:
                mem_mb=1000,
                runtime=5,
            params:
                key=_key,
            message:
                f"Critical speed against {_key}"
            script:
                "../scripts/critical_speed_figure.py"
