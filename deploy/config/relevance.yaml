# P(β̂ | r) per feature: maximum-likelihood χ²(df, loc = 0, scale) fits, the authors' β̂ variant.
# Source: the 554 real pushes of the authors' pilot study (shared/data/authors-pilot, not shipped),
# re-scored by phri's own estimator with converged u*_H (813 rows with β̂ > 0), fitted with
#   phri score-recorded --data pushes.json --out scored --suggest
#   phri fit-relevance --samples scored/samples_authors.csv --efficiencies scored/efficiencies.csv --default table --out deploy/config/relevance.yaml
# `features`: pooled over hypothesis-space sizes K = 1, 2, 3; `by_k`: per K where both classes
# have at least 20 samples (fitted_on has the counts); other K use the pooled fit.
# See docs/results.md "Real people". The laptop and origin features were not in that study and
# use the table's fits (default); every feature has its own chance_efficiency (the mean push
# efficiency of the pushes about other features that changed it: docs/misspecification.md).
# rival_strength: per feature, normals of the push's rival strength (ln max over the other features g
# of max(ρ_g, 1e-3)/c_g) for the pushes about it (relevant) and all others, from the same efficiencies.csv
# and rival_outlier_share, chosen on these pushes (docs/relevance.md, "Rival evidence").
# The authors' own fits (to their unconverged β̂) were:
#   table r=0 (1.837, 0.1506) r=1 (2.8, 0.4213); cup r=0 (1.6745, 0.05) r=1 (2.817, 0.3);
#   human r=0 (2.147, 0.2277) r=1 (5.046, 0.25).
variant: authors
prior_relevant: 0.5
monotone_in_beta: true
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
by_k:
  cup:
    1:
        relevant: {df: 1.1769050521803599, scale: 1.6343880129103086}
        irrelevant: {df: 0.70539481700649409, scale: 0.17174324674126487}
    2:
        relevant: {df: 0.8549260278188191, scale: 4.5354849964030555}
        irrelevant: {df: 1.4437081751117009, scale: 0.044586752161033937}
  human:
    2:
        relevant: {df: 4.9562382666684881, scale: 0.57095071521132823}
        irrelevant: {df: 0.77707164088383796, scale: 2.134778386665932}
  table:
    1:
        relevant: {df: 0.98499571290096533, scale: 2.3547174705609666}
        irrelevant: {df: 0.59656437648216321, scale: 0.76517137236063704}
    2:
        relevant: {df: 1.369185446722776, scale: 2.7410045438335793}
        irrelevant: {df: 0.42286899297980152, scale: 7.5811778723477845}
chance_efficiency:
  cup: 0.047365820749566134
  human: 0.27126274738945283
  laptop: 0.27162153835048847
  origin: 0.2432249640669247
  table: 0.13825751467918973
rival_outlier_share: 0.1
rival_strength:
  cup:
    relevant: {mean: 0.23655618443457502, sd: 0.83458525619097002}
    irrelevant: {mean: 1.2002524242849557, sd: 0.51043498063371773}
  human:
    relevant: {mean: -0.70710140474169014, sd: 0.92728413550293842}
    irrelevant: {mean: 1.5834343052235589, sd: 0.9359911257879252}
  table:
    relevant: {mean: 0.91412237603134827, sd: 0.31727476591562842}
    irrelevant: {mean: 1.4319579232400996, sd: 0.8067774864656696}
fitted_on: {"counts_irrelevant_relevant":{"cup":{"1":[82,45],"2":[85,34],"3":[37,12],"all":[204,91]},"human":{"1":[39,12],"2":[70,24],"3":[36,12],"all":[145,48]},"table":{"1":[108,46],"2":[90,32],"3":[37,12],"all":[235,90]}},"min_samples_per_k":20,"samples":"scored14/samples_authors.csv","variant":"authors"}
