# P(β̂ | r) per feature: maximum-likelihood χ²(df, loc = 0, scale) fits, β̂ variant `authors` (inference.yaml's beta.variant).
# Source: simulated people, made with
#   phri experiment offline --participants 12 --trials 3 --seed 1 --out DIR
# on the task study.yaml (docs/results.md, "Offline β̂ experiment"). Features not in the
# experiment use the table's fits (default).
variant: authors
prior_relevant: 0.5
monotone_in_beta: true
features:
  cup:
    relevant: {df: 0.70278971517630262, scale: 4.6443826654536036}
    irrelevant: {df: 0.94954029110585159, scale: 0.14383935174932413}
  human:
    relevant: {df: 1.4163517040898053, scale: 4.831586404110241}
    irrelevant: {df: 0.7041961210030474, scale: 0.61258080145629934}
  table:
    relevant: {df: 1.3153834582104567, scale: 12.821555136406394}
    irrelevant: {df: 0.78138805515958787, scale: 1.0069190914316719}
default:
    relevant: {df: 1.3153834582104567, scale: 12.821555136406394}
    irrelevant: {df: 0.78138805515958787, scale: 1.0069190914316719}
