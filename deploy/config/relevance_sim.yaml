# P(β̂ | r) per feature: maximum-likelihood χ²(df, loc = 0, scale) fits, β̂ variant `authors` (inference.yaml's beta.variant).
# Source: the calibrated simulated people (human_sim.yaml person_model: calibrated, people.yaml), made with
#   phri experiment offline --participants 12 --trials 3 --seed 1 --out offline
#   phri fit-relevance --samples offline/samples.csv --efficiencies offline/efficiencies.csv --default table --out deploy/config/relevance_sim.yaml
# on the task study.yaml (docs/results.md, "Offline β̂ experiment"). `features`: pooled over the
# hypothesis-space sizes K; `by_k`: per K where both classes have at least 20 samples (the K
# column is samples.csv's known_count; fitted_on has the counts). Features not in the
# experiment use the table's pooled fits (default). chance_efficiency: per task feature, the mean
# push efficiency of the pushes about other features that changed it (docs/misspecification.md).
# rival_strength: per feature, normals of the push's rival strength (ln max over the other features g
# of max(ρ_g, 1e-3)/c_g) for the pushes about it (relevant) and all others, from the same efficiencies.csv;
# rival_outlier_share as chosen on the real pilot pushes (docs/relevance.md, "Rival evidence").
variant: authors
prior_relevant: 0.5
monotone_in_beta: true
features:
  cup:
    relevant: {df: 1.2054097234991097, scale: 1.6010067658237548}
    irrelevant: {df: 0.88903231717000464, scale: 0.097061303297504078}
  human:
    relevant: {df: 1.2508337413365744, scale: 4.2423407213214306}
    irrelevant: {df: 0.78843544155182321, scale: 1.5093468076210306}
  table:
    relevant: {df: 0.90198227361110039, scale: 7.9543965174180427}
    irrelevant: {df: 0.65161021677055331, scale: 1.5324298764448891}
default:
    relevant: {df: 0.90198227361110039, scale: 7.9543965174180427}
    irrelevant: {df: 0.65161021677055331, scale: 1.5324298764448891}
by_k:
  cup:
    1:
        relevant: {df: 1.2844701340095617, scale: 0.75123160586365589}
        irrelevant: {df: 0.92879465548402096, scale: 0.046453021057249876}
    2:
        relevant: {df: 1.2844701586623648, scale: 1.5024631828905741}
        irrelevant: {df: 0.92879463587360012, scale: 0.092906044076103173}
    3:
        relevant: {df: 1.2844701637121312, scale: 2.253694765475684}
        irrelevant: {df: 0.92879462460926354, scale: 0.13935906780428858}
  human:
    1:
        relevant: {df: 1.3368411579943047, scale: 1.9847021034407724}
        irrelevant: {df: 0.81884361883877721, scale: 0.72664822033364673}
    2:
        relevant: {df: 1.3368411574081702, scale: 3.9694042086219241}
        irrelevant: {df: 0.81884362727382731, scale: 1.4532964256966352}
    3:
        relevant: {df: 1.3368411586731195, scale: 5.9541063072989688}
        irrelevant: {df: 0.81884364852716751, scale: 2.1799445819638152}
  table:
    1:
        relevant: {df: 0.94305443314902515, scale: 3.8039822537217072}
        irrelevant: {df: 0.6715431381207615, scale: 0.74347194341844369}
    2:
        relevant: {df: 0.94305444288402263, scale: 7.6079644289076276}
        irrelevant: {df: 0.67154313974993951, scale: 1.4869438832295285}
    3:
        relevant: {df: 0.94305443316506421, scale: 11.411946760971029}
        irrelevant: {df: 0.67154313984062286, scale: 2.2304158245431061}
chance_efficiency:
  cup: 0.046570622333575944
  human: 0.27396363889516079
  laptop: 0.42327438082676583
  origin: 0.23027604971839311
  table: 0.15109412773415856
rival_outlier_share: 0.1
rival_strength:
  cup:
    relevant: {mean: 0.36399686298440392, sd: 0.90871049276653648}
    irrelevant: {mean: 1.1488546807895654, sd: 0.43308853499785582}
  human:
    relevant: {mean: -0.014197450066033299, sd: 0.87325308169495897}
    irrelevant: {mean: 1.4851651316777352, sd: 0.79888038663684446}
  table:
    relevant: {mean: 0.88057086873076695, sd: 0.34957861927467765}
    irrelevant: {mean: 1.3080902347972514, sd: 0.77610947438657729}
fitted_on: {"counts_irrelevant_relevant":{"cup":{"1":[242,71],"2":[484,142],"3":[242,71],"all":[968,284]},"human":{"1":[227,84],"2":[454,168],"3":[227,84],"all":[908,336]},"table":{"1":[221,92],"2":[442,184],"3":[221,92],"all":[884,368]}},"min_samples_per_k":20,"samples":"offline/samples.csv","variant":"authors"}
