# One injury measure of a crash run with the thresholds it is judged against (Choi & Wereley 2005).
# Forces in newtons (segment mass x peak |deceleration|); HIC15 is dimensionless.

uint8 LEVEL_BELOW_MODERATE = 0
uint8 LEVEL_MODERATE = 1
uint8 LEVEL_SEVERE = 2

# The measured value [N] (or [1] for HIC15), >= 0.
float64 value
# Moderate-injury threshold, same unit as value.
float64 moderate
# Severe-injury threshold, same unit as value.
float64 severe
# LEVEL_SEVERE if value >= severe, else LEVEL_MODERATE if value >= moderate, else LEVEL_BELOW_MODERATE.
uint8 level
