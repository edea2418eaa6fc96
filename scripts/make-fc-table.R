# Writes the independent reference table for the Fritsch-Carlson border test
# (tests/data/seidl1981_monoH_FC_R.csv): R's splinefun(method = "monoH.FC")
# through Seidl & Kaiser's border points, at 1201 evenly spaced elevations of
# each border's range, printed to 17 significant digits.
#   Rscript scripts/make-fc-table.R data/borders/seidl1981_honeybee.csv tests/data/seidl1981_monoH_FC_R.csv
# (Debian 12's r-base-core; beeview's own code plays no part in it.)
args <- commandArgs(trailingOnly = TRUE)
if (length(args) != 2) stop("usage: Rscript make-fc-table.R BORDER.csv OUT.csv")
d <- read.csv(args[1])
table_of <- function(e, a) {
  keep <- !is.na(e) & !is.na(a)
  list(e = e[keep], a = a[keep])
}
borders <- list("1_2" = table_of(d$elevation_1_2, d$azimuth_max_1_2),
                "3_4" = table_of(d$elevation_3_4, d$azimuth_max_3_4))
out <- c(sprintf("# R %s.%s, splinefun(method = \"monoH.FC\") on %s", R.version$major, R.version$minor,
                 basename(args[1])),
         "border,elevation_deg,azimuth_deg")
for (name in names(borders)) {
  b <- borders[[name]]
  f <- splinefun(b$e, b$a, method = "monoH.FC")
  e <- seq(min(b$e), max(b$e), length.out = 1201)
  out <- c(out, sprintf("%s,%.17g,%.17g", name, e, f(e)))
}
writeLines(out, args[2])
