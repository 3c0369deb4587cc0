# The workflow's default profile: Snakemake uses it for every run of this Snakefile unless
# --workflow-profile names another one (or `none`). See docs/workflow.md, "When something
# goes wrong".
#
# A failed solver batch keeps the case files it finished: each is written atomically
# (complete or absent), so keeping them is safe, and the next run batches only the cases
# that are still missing. Without this, Snakemake would delete every output of the failed
# batch, good cases included.
keep-incomplete: true
