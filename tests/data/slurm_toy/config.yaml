n_cases: 4
n_steps: 2000
