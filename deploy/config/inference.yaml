# β-estimator and θ-learner parameters (docs/reference.md). Paths are relative to this file.
beta:
  variant: authors     # authors: K‖u*‖²/(2|‖u_H‖²−‖u*‖²|); paper: k/(2(‖u_H‖²−‖u*‖²)) (eq. 8)
  solver: newton       # u*_H solver: newton (projection SQP) or ipopt
  relative_constraint_tolerance: 1.0e-9   # |Φ_i(ξ(u*)) − Φ_i(ξ_H)| <= this · |ΔΦ_i|
  stationarity_tolerance: 1.0e-8          # ‖2u* + λ∇c‖ <= this · max(1, ‖u*‖)
  max_iterations: 50

# χ² fits of P(β̂ | r) per feature, made with the same β̂ variant as above.
relevance_model: relevance.yaml

# Which P(r = 1) drives the adaptive update (docs/relevance.md). per_push: the paper's
# P(r = 1 | β̂_t) of the push alone. sequential: a two-state HMM over the task's pushes,
# P(r = 1 | β̂_1..β̂_t), starting at `prior` and switching between pushes with
# `switch_probability`. The θ-learner runs the filter in both modes (THETA shows both numbers).
relevance:
  mode: per_push
  prior: 0.5
  switch_probability: 0.05

# The misspecification alarm (docs/misspecification.md): it names the candidate feature whose
# mean push efficiency ‖u*‖²/‖u_H‖² over the task's first evidence_pushes pushes (at least
# explain_min) is the most above its chance and above every known feature's, or "unexplained".
# It is raised once every known feature's relevance posterior has been below alarm_below for
# alarm_after pushes of a task, or below alarm_below_if_explained while a candidate is named.
# That second clause is off (0): the shipped relevance models weigh each push's rivals
# (rival_strength), so the posterior already holds the comparison with the candidates, and the
# clause would count it twice. Use 0.7 with a relevance model that has no rival fits.
misspecification:
  enabled: true
  alarm_below: 0.3
  alarm_below_if_explained: 0
  alarm_after: 1
  # An alarm that names no candidate ("unexplained") needs this many pushes in a row: one push
  # that nothing explains is most often an accidental bump.
  unexplained_after: 2
  evidence_pushes: 3
  explain_min: 0.3

learning:
  method: adaptive     # adaptive (eq. 13) or fixed (eq. 14); docs/reference.md
  # α: step size; cap: |θ| <= cap; λ: width of the r = 0 Gaussian on ΔΦ. The authors' values for
  # table, cup, human and laptop (their λ for the laptop is not published: we use the human's,
  # both being proximity features); origin is not in their study and takes the table's.
  gains:
    table:  {alpha: 2,   cap: 1,  lambda: 3.141592653589793}
    cup:    {alpha: 2,   cap: 1,  lambda: 3.141592653589793}
    laptop: {alpha: 100, cap: 10, lambda: 15}
    human:  {alpha: 20,  cap: 10, lambda: 15}
    origin: {alpha: 2,   cap: 1,  lambda: 3.141592653589793}
