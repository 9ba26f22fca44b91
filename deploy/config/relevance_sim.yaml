# P(β̂ | r) per feature: maximum-likelihood χ²(df, loc = 0, scale) fits, β̂ variant `authors` (inference.yaml's beta.variant).
# Source: the calibrated simulated people (human_sim.yaml person_model: calibrated, people.yaml), made with
#   phri experiment offline --participants 12 --trials 3 --seed 1 --out offline
#   phri fit-relevance --samples offline/samples.csv --default table --out deploy/config/relevance_sim.yaml
# on the task study.yaml (docs/results.md, "Offline β̂ experiment"). `features`: pooled over the
# hypothesis-space sizes K; `by_k`: per K where both classes have at least 20 samples (the K
# column is samples.csv's known_count; fitted_on has the counts). Features not in the
# experiment use the table's pooled fits (default).
variant: authors
prior_relevant: 0.5
monotone_in_beta: true
features:
  cup:
    relevant: {df: 1.0145429021670065, scale: 2.1703950505211509}
    irrelevant: {df: 0.83190999943117527, scale: 0.10480256744591361}
  human:
    relevant: {df: 0.80012461250550615, scale: 14.408050783972129}
    irrelevant: {df: 0.76912967916284292, scale: 1.6746432197257468}
  table:
    relevant: {df: 0.86127127161113659, scale: 9.5207527114240076}
    irrelevant: {df: 0.64648838223290395, scale: 1.5765569656002483}
default:
    relevant: {df: 0.86127127161113659, scale: 9.5207527114240076}
    irrelevant: {df: 0.64648838223290395, scale: 1.5765569656002483}
by_k:
  cup:
    1:
        relevant: {df: 1.0680475409488199, scale: 1.0308337452134781}
        irrelevant: {df: 0.86618411986441557, scale: 0.050327812427433491}
    2:
        relevant: {df: 1.0680475221373713, scale: 2.0616675267389661}
        irrelevant: {df: 0.86618412967792979, scale: 0.10065562371447966}
    3:
        relevant: {df: 1.068047526456273, scale: 3.0925012776031915}
        irrelevant: {df: 0.86618413539654371, scale: 0.15098343457491528}
  human:
    1:
        relevant: {df: 0.83154616047296026, scale: 6.9318076364686778}
        irrelevant: {df: 0.79790577927705908, scale: 0.80712399618592912}
    2:
        relevant: {df: 0.83154619514092254, scale: 13.863614694949872}
        irrelevant: {df: 0.79790578406091583, scale: 1.6142479826936085}
    3:
        relevant: {df: 0.83154618129718949, scale: 20.795422388630804}
        irrelevant: {df: 0.79790578406091583, scale: 2.4213719740404134}
  table:
    1:
        relevant: {df: 0.89830780181776115, scale: 4.5641097505055628}
        irrelevant: {df: 0.66607754270660158, scale: 0.76509542571222555}
    2:
        relevant: {df: 0.89830777004648632, scale: 9.1282198238572541}
        irrelevant: {df: 0.66607753679327708, scale: 1.5301908650092275}
    3:
        relevant: {df: 0.89830779922451531, scale: 13.692329291043881}
        irrelevant: {df: 0.66607754812359499, scale: 2.2952862584698548}
fitted_on: {"counts_irrelevant_relevant":{"cup":{"1":[237,71],"2":[474,142],"3":[237,71],"all":[948,284]},"human":{"1":[226,80],"2":[452,160],"3":[226,80],"all":[904,320]},"table":{"1":[217,91],"2":[434,182],"3":[217,91],"all":[868,364]}},"min_samples_per_k":20,"samples":"offline/samples.csv","variant":"authors"}
