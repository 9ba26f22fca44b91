# P(β̂ | r) per feature: maximum-likelihood χ²(df, loc = 0, scale) fits, the authors' β̂ variant.
# Source: the 554 real pushes of the authors' pilot study (shared/data/authors-pilot, not shipped),
# re-scored by phri's own estimator with converged u*_H (813 rows with β̂ > 0), fitted with
#   phri score-recorded --data pushes.json --out DIR
#   phri fit-relevance --samples DIR/samples_authors.csv --default table --out deploy/config/relevance.yaml
# See docs/results.md "Real people". The laptop and origin features were not in that study and
# use the table's fits (default). The authors' own fits (to their unconverged β̂) were:
#   table r=0 (1.837, 0.1506) r=1 (2.8, 0.4213); cup r=0 (1.6745, 0.05) r=1 (2.817, 0.3);
#   human r=0 (2.147, 0.2277) r=1 (5.046, 0.25).
variant: authors
prior_relevant: 0.5
monotone_in_beta: true   # see RelevanceModel::monotone_in_beta
features:
  cup:
    relevant: {df: 1.0432368817400215, scale: 2.5289692494883496}
    irrelevant: {df: 0.98381615668899824, scale: 0.09388939242491047}
  human:
    relevant: {df: 4.0191425153009259, scale: 0.69146594428113883}
    irrelevant: {df: 0.66055941853139388, scale: 3.5939824550925028}
  table:
    relevant: {df: 1.0687810887650733, scale: 3.2305472399415947}
    irrelevant: {df: 0.42432281634637536, scale: 5.2863522616965515}
default:
    relevant: {df: 1.0687810887650733, scale: 3.2305472399415947}
    irrelevant: {df: 0.42432281634637536, scale: 5.2863522616965515}
