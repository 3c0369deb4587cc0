# Verification: `snakemake --cores 2 verification` regenerates docs/verification.md, its figures
# docs/figures/verification_*.png and the tables docs/data/*.csv. It is not part of `rule all`
# (the studies take minutes). The solver studies run one job per case (convergence ladder,
# window vs fixed mesh, window parameters) and one per discretisation setting (time domain
# vs frequency domain) into results/verification/; verification_tables joins them into
# docs/data/*.csv and verification_report renders the report. What runs: config/verification.yaml
# (hsrdyna.verification.settings); the physics: the workflow's config. In a clone whose docs/
# already hold the outputs, `snakemake --cores 2 verification --forceall` reruns everything.
from pathlib import Path

from hsrdyna.verification import settings as vs
from hsrdyna.verification import tables as vt
from hsrdyna.verification.time_domain import td_fd_discretisations, td_fd_label

# next to the Snakefile (not in the working directory `-d`, which may be elsewhere)
VERIFICATION = vs.read_settings(Path(workflow.basedir) / "config" / "verification.yaml")
VER_RESULTS = f"{RESULTS}/verification"
VER_LOGS = "logs/verification"
DOCS = "docs"
VER_CASES = [c.file_label for c in VERIFICATION.cases]
VER_TD = {
    td_fd_label(h, f): (h, f) for h, f in td_fd_discretisations(CFG, VERIFICATION)
}
# the solver runs depend on the physics, mesh and solver, not on the study grid
VER_RUN_CONFIG = {k: v for k, v in CFG.to_dict().items() if k != "study"}
VER_TD_SETTINGS = {
    k: v for k, v in VERIFICATION.to_dict().items() if k.startswith(("td_fd_", "fd_"))
}


rule verification_convergence:
    output:
        comparison=f"{VER_RESULTS}/convergence_daf/{{case}}.csv",
        ladder=f"{VER_RESULTS}/convergence_ladder/{{case}}.csv",
    log:
        f"{VER_LOGS}/convergence/{{case}}.log",
    resources:
        mem_mb=SOLVE_MEM_MB,
        runtime=15,
    params:
        config=VER_RUN_CONFIG,
        case=lambda wc: VERIFICATION.case(wc.case).kwargs,
    message:
        "DAF convergence in dt and mesh: {wildcards.case}"
    script:
        "../scripts/verification_convergence.py"


rule verification_window_vs_fixed:
    output:
        table=f"{VER_RESULTS}/window_vs_fixed/{{case}}.csv",
    log:
        f"{VER_LOGS}/window_vs_fixed/{{case}}.log",
    resources:
        mem_mb=SOLVE_MEM_MB,
        runtime=10,
    params:
        config=VER_RUN_CONFIG,
        case=lambda wc: VERIFICATION.case(wc.case).kwargs,
    message:
        "Moving window vs fixed mesh: {wildcards.case}"
    script:
        "../scripts/verification_window_vs_fixed.py"


rule verification_window_parameters:
    output:
        table=f"{VER_RESULTS}/window_parameters/{{case}}.csv",
    log:
        f"{VER_LOGS}/window_parameters/{{case}}.log",
    resources:
        mem_mb=SOLVE_MEM_MB,
        runtime=15,
    params:
        config=VER_RUN_CONFIG,
        case=lambda wc: VERIFICATION.case(wc.case).kwargs,
    message:
        "Window parameters varied: {wildcards.case}"
    script:
        "../scripts/verification_window_parameters.py"


rule verification_td_fd:
    output:
        table=f"{VER_RESULTS}/td_vs_fd/{{setting}}.csv",
    log:
        f"{VER_LOGS}/td_vs_fd/{{setting}}.log",
    resources:
        mem_mb=SOLVE_MEM_MB,
        runtime=30,
    params:
        config=VER_RUN_CONFIG,
        settings=VER_TD_SETTINGS,
        fine_element_size=lambda wc: VER_TD[wc.setting][0],
        time_step_factor=lambda wc: VER_TD[wc.setting][1],
    message:
        "Time domain vs frequency domain: {wildcards.setting}"
    script:
        "../scripts/verification_td_fd.py"


rule verification_tracks:
    output:
        convergence=f"{DOCS}/data/{vt.TRACKS_CONVERGENCE}",
        dipped_joint=f"{DOCS}/data/{vt.TRACKS_DIPPED_JOINT}",
        wheel_flat=f"{DOCS}/data/{vt.TRACKS_WHEEL_FLAT}",
    log:
        f"{VER_LOGS}/tracks.log",
    resources:
        mem_mb=SOLVE_MEM_MB,
        runtime=15,
    params:
        config=VER_RUN_CONFIG,
    message:
        "Real-track kinds: convergence, dipped joint vs P2, wheel flat vs speed"
    script:
        "../scripts/verification_tracks.py"


rule verification_tables:
    input:
        convergence_daf=expand(
            f"{VER_RESULTS}/convergence_daf/{{case}}.csv", case=VER_CASES
        ),
        convergence_ladder=expand(
            f"{VER_RESULTS}/convergence_ladder/{{case}}.csv", case=VER_CASES
        ),
        window_vs_fixed=expand(
            f"{VER_RESULTS}/window_vs_fixed/{{case}}.csv", case=VER_CASES
        ),
        window_parameters=expand(
            f"{VER_RESULTS}/window_parameters/{{case}}.csv", case=VER_CASES
        ),
        td_vs_fd=expand(f"{VER_RESULTS}/td_vs_fd/{{setting}}.csv", setting=list(VER_TD)),
    output:
        convergence_daf=f"{DOCS}/data/{vt.CONVERGENCE_DAF}",
        convergence_ladder=f"{DOCS}/data/{vt.CONVERGENCE_LADDER}",
        window_vs_fixed=f"{DOCS}/data/{vt.WINDOW_VS_FIXED}",
        window_parameters=f"{DOCS}/data/{vt.WINDOW_PARAMETERS}",
        td_vs_fd=f"{DOCS}/data/{vt.TD_VS_FD}",
    log:
        f"{VER_LOGS}/tables.log",
    localrule: True
    resources:
        mem_mb=1000,
        runtime=5,
    message:
        "Joining the verification tables into {DOCS}/data/"
    script:
        "../scripts/verification_tables.py"


rule verification_discrete_window_vs_fixed:
    output:
        table=f"{VER_RESULTS}/discrete_window_vs_fixed/{{case}}.csv",
    log:
        f"{VER_LOGS}/discrete_window_vs_fixed/{{case}}.log",
    resources:
        mem_mb=SOLVE_MEM_MB,
        runtime=10,
    params:
        config=VER_RUN_CONFIG,
        case=lambda wc: VERIFICATION.case(wc.case).kwargs,
    message:
        "Moving window vs fixed mesh on discrete track: {wildcards.case}"
    script:
        "../scripts/verification_discrete_window_vs_fixed.py"


rule verification_discrete_tables:
    input:
        window=expand(
            f"{VER_RESULTS}/discrete_window_vs_fixed/{{case}}.csv", case=VER_CASES
        ),
    output:
        discrete_window=f"{DOCS}/data/discrete_window_vs_fixed.csv",
        discrete_sleeper_passing=f"{DOCS}/data/discrete_sleeper_passing.csv",
    log:
        f"{VER_LOGS}/discrete_tables.log",
    resources:
        mem_mb=SOLVE_MEM_MB,
        runtime=10,
    params:
        config=VER_RUN_CONFIG,
    message:
        "Discrete track: joining the window table, smooth rail at V/s"
    script:
        "../scripts/verification_discrete_tables.py"


rule verification_report:
    input:
        **rules.verification_tables.output,
        **rules.verification_discrete_tables.output,
        tracks_convergence=rules.verification_tracks.output.convergence,
        tracks_dipped_joint=rules.verification_tracks.output.dipped_joint,
        tracks_wheel_flat=rules.verification_tracks.output.wheel_flat,
    output:
        report=f"{DOCS}/{vt.REPORT_NAME}",
        figures=[f"{DOCS}/figures/{name}" for name in vt.FIGURE_FILES.values()],
    log:
        f"{VER_LOGS}/report.log",
    localrule: True
    resources:
        mem_mb=2000,
        runtime=10,
    params:
        config=CFG.to_dict(),
        settings=VER_TD_SETTINGS,
    message:
        "Rendering {output.report}"
    script:
        "../scripts/verification_report.py"


rule verification:
    input:
        rules.verification_report.output.report,
    localrule: True
    message:
        "Verification report written"
