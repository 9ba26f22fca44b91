# P(β̂ | r) per feature: maximum-likelihood χ²(df, loc = 0, scale) fits, β̂ variant `authors` (inference.yaml's beta.variant).
# Source: simulated people (today's, before the person calibration: refit after it), made with
#   phri experiment offline --participants 12 --trials 3 --seed 1 --out offline14
#   phri fit-relevance --samples offline14/samples.csv --default table --out deploy/config/relevance_sim.yaml
# on the task study.yaml (docs/results.md, "Offline β̂ experiment"). `features`: pooled over the
# hypothesis-space sizes K; `by_k`: per K where both classes have at least 20 samples (the K
# column is samples.csv's known_count; fitted_on has the counts). Features not in the
# experiment use the table's pooled fits (default).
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
by_k:
  cup:
    1:
        relevant: {df: 0.72634652809786437, scale: 2.2468782078243223}
        irrelevant: {df: 0.995634180983475, scale: 0.068590081849950593}
    2:
        relevant: {df: 0.72634654007848531, scale: 4.4937563415270105}
        irrelevant: {df: 0.99563418099577217, scale: 0.13718016369820688}
    3:
        relevant: {df: 0.72634652514497555, scale: 6.7406346508763368}
        irrelevant: {df: 0.99563419119592089, scale: 0.20577024343921965}
  human:
    1:
        relevant: {df: 1.530616733101873, scale: 2.235447153073562}
        irrelevant: {df: 0.72785742169453305, scale: 0.29633346540739458}
    2:
        relevant: {df: 1.5306167122143446, scale: 4.4708943671590875}
        irrelevant: {df: 0.72785741665945014, scale: 0.59266693491466782}
    3:
        relevant: {df: 1.5306167297776883, scale: 6.7063414737854821}
        irrelevant: {df: 0.72785741665945014, scale: 0.88900040237200151}
  table:
    1:
        relevant: {df: 1.4118547626034355, scale: 5.9727324586358446}
        irrelevant: {df: 0.81119448142333395, scale: 0.48496049256667306}
    2:
        relevant: {df: 1.4118548225464755, scale: 11.94546441010376}
        irrelevant: {df: 0.81119446126843586, scale: 0.96992100923195557}
    3:
        relevant: {df: 1.4118548306860321, scale: 17.918196511854536}
        irrelevant: {df: 0.8111944612492088, scale: 1.4548815138824174}
fitted_on: {"counts_irrelevant_relevant":{"cup":{"1":[71,36],"2":[142,72],"3":[71,36],"all":[284,144]},"human":{"1":[71,35],"2":[142,70],"3":[71,35],"all":[284,140]},"table":{"1":[71,36],"2":[142,72],"3":[71,36],"all":[284,144]}},"min_samples_per_k":20,"samples":"offline14/samples.csv","variant":"authors"}
