# Place for the verification rules (hsrdyna.verification: closed-form and convergence checks).
# They are not part of `rule all`; add a target rule here, e.g. `snakemake verification`,
# with outputs under results/verification/ and logs under logs/verification/.
