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
    relevant: {df: 1.2166010695529417, scale: 1.5607912046921606}
    irrelevant: {df: 0.87989077001291449, scale: 0.097463109209192114}
  human:
    relevant: {df: 1.2330911073446142, scale: 4.3416624116959763}
    irrelevant: {df: 0.79028429244789922, scale: 1.5179947695048583}
  table:
    relevant: {df: 0.90036060400641338, scale: 7.9728738034469551}
    irrelevant: {df: 0.64954026507800577, scale: 1.5402879584428986}
default:
    relevant: {df: 0.90036060400641338, scale: 7.9728738034469551}
    irrelevant: {df: 0.64954026507800577, scale: 1.5402879584428986}
by_k:
  cup:
    1:
        relevant: {df: 1.2973414624111448, scale: 0.7318274733346698}
        irrelevant: {df: 0.91874323941516134, scale: 0.046670759865682747}
    2:
        relevant: {df: 1.2973414516863147, scale: 1.4636549587690453}
        irrelevant: {df: 0.9187432063813521, scale: 0.093341523087500267}
    3:
        relevant: {df: 1.2973414693003071, scale: 2.1954824083455251}
        irrelevant: {df: 0.91874320681994026, scale: 0.14001228456441148}
  human:
    1:
        relevant: {df: 1.3163444160841808, scale: 2.0335351620515061}
        irrelevant: {df: 0.82085150808423579, scale: 0.73073351912185869}
    2:
        relevant: {df: 1.3163444129069595, scale: 4.0670703339195837}
        irrelevant: {df: 0.82085152650407334, scale: 1.4614670054485226}
    3:
        relevant: {df: 1.3163444399465072, scale: 6.1006053755644389}
        irrelevant: {df: 0.82085153965649316, scale: 2.1922004730473819}
  table:
    1:
        relevant: {df: 0.94126739848519059, scale: 3.8131892621007157}
        irrelevant: {df: 0.66933386709125342, scale: 0.74736921140063939}
    2:
        relevant: {df: 0.94126738814525979, scale: 7.6263786079780713}
        irrelevant: {df: 0.6693338447756938, scale: 1.4947384726357891}
    3:
        relevant: {df: 0.94126737266698612, scale: 11.439568100080255}
        irrelevant: {df: 0.669333860156614, scale: 2.2421076574312941}
fitted_on: {"counts_irrelevant_relevant":{"cup":{"1":[242,71],"2":[484,142],"3":[242,71],"all":[968,284]},"human":{"1":[227,84],"2":[454,168],"3":[227,84],"all":[908,336]},"table":{"1":[221,92],"2":[442,184],"3":[221,92],"all":[884,368]}},"min_samples_per_k":20,"samples":"offline/samples.csv","variant":"authors"}
