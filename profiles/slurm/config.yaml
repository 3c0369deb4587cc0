# Snakemake workflow profile for running the study on a SLURM cluster with
# snakemake-executor-plugin-slurm (pip install -e ".[cluster]").  Use it with
#
#   snakemake --workflow-profile profiles/slurm
#
# On a real cluster change only the values marked CHANGE (see docs/cluster.md).  The values
# here fit the single-node test cluster of scripts/slurm_local.sh (2 CPUs, partition debug).
executor: slurm

# At most this many sbatch submissions queued or running at once.
jobs: 20

# Per-submission cap, not a total: with a remote executor Snakemake uses --cores only to size
# group jobs, stacking a group's jobs into serial layers until the group fits.
# cores is 1 on purpose: the plugin (2.8, its issue #469) runs the jobs of a group one after
# another inside the allocation, so a group of N solver batches needs N x their runtime, one
# CPU and the memory of its largest job.  With cores: 1 Snakemake asks for exactly that; with
# more it would ask for more CPUs and proportionally *less* time than the group uses (a
# TIMEOUT).  Snakemake also caps each rule's threads at it: raise it to the largest `threads`
# of a grouped rule, never above the CPUs of a node.  No `resources: mem_mb=` cap here: unlike --cores, Snakemake's scheduler also
# applies it to the sum over all running submissions, which would throttle the whole study.
cores: 1

# Local rules (aggregation, tables, figures; declared with `localrules:` in the Snakefile)
# run on the submitting host with at most this many cores.
local-cores: 1

default-resources:
  slurm_partition: debug   # CHANGE: your partition
  # slurm_account: myproj  # CHANGE: your account, if the cluster has accounting
  runtime: 30              # minutes, for rules that declare none
  mem_mb: 1000

# Several solver batches per sbatch submission: a submission costs scheduler round trips and
# a Snakemake start-up inside the job, a solver batch only seconds to minutes.  Every solver
# rule (solve_0, solve_1, ...; workflow/rules/solve.smk) declares `group: "solve"`; here the
# group is cut into submissions of this many batches.  The group's jobs run in series (see
# cores above).  CHANGE the batch count so that one submission runs for about what your
# queue likes (the runtime request is the sum).
group-components:
  - solve=2

# No slurmdbd is needed: squeue sees jobs for MinJobAge seconds after they end (the test
# cluster keeps them 30 min).  On a cluster with accounting you may set sacct instead.
slurm-status-command: squeue
slurm-init-seconds-before-status-checks: 20
# Keep the SLURM log of every job, not only of failed ones: it names the node and job id.
slurm-keep-successful-logs: true

# Shared file systems can be late to show a job's outputs on the submitting host.
latency-wait: 60
# A failed job is a bug or a too-small resource request: look at it, do not hide it.
retries: 0
# After a killed snakemake, rerun the jobs whose outputs were left incomplete.
rerun-incomplete: true
# A failed solver batch keeps the case files it finished (each written atomically), as the
# workflow's default profile does (profiles/default; docs/workflow.md).
keep-incomplete: true
printshellcmds: true
show-failed-logs: true
