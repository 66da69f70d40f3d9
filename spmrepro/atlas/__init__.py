"""The accuracy-cost atlas: what each gain in accuracy costs in time.

Modules, one concept each:
  linear    phase-velocity errors of the linear analysis (eq 19) per kernel, h, xi, beta
  treatment the stress treatments compared, by label: their scene settings, and a run's label from its scene
  probe     the engine's measured cost per (kernel, h, stress): neighbours, seconds per particle-step
  pulse     the fixed-width pulse: scene overrides, the L1 error against d'Alembert, convergence order
  pareto    the Pareto front of (cost, error) points
  table     the atlas table (accuracy_cost.csv): rows from the measures above
  report    the accuracy-cost page generated from the table: sentences and the recommendation table
  figure    accuracy_cost.png: error against cost, log-log, Pareto front; convergence panel
"""
