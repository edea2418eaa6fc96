# Plots of `beeview eye validate` (written by the validation work of issue 5).
