# P(β̂ | r) per feature: χ²(df, loc = 0, scale) fits of the authors' β̂ variant.
# Source: the authors' published fits (their code, corl-2018 branch; DESIGN.md section 5).
# Features they did not fit (laptop, origin) use the table's fits as the default.
variant: authors
prior_relevant: 0.5
features:
  table:
    relevant: {df: 2.8, scale: 0.4213}
    irrelevant: {df: 1.837, scale: 0.1506}
  cup:
    relevant: {df: 2.817, scale: 0.3}
    irrelevant: {df: 1.6745, scale: 0.05}
  human:
    relevant: {df: 5.046, scale: 0.25}
    irrelevant: {df: 2.147, scale: 0.2277}
default:
  relevant: {df: 2.8, scale: 0.4213}
  irrelevant: {df: 1.837, scale: 0.1506}
