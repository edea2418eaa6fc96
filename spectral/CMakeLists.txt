# Spectral: spectra on the 300-700 nm grid, photoreceptor templates
# (Govardovskii et al. 2000), illuminants, quantum catches, von Kries
# adaptation and the colour hexagon (docs/receptors.md). Depends on core only.
beeview_embed_text(SPECTRAL_EMBEDDED beeview::spectral kD65Csv ${PROJECT_SOURCE_DIR}/data/spectra/cie_d65.csv)
add_library(beeview_spectral STATIC src/spectrum.cpp src/receptors.cpp src/illuminant.cpp ${SPECTRAL_EMBEDDED})
add_library(beeview::spectral ALIAS beeview_spectral)
target_include_directories(beeview_spectral PUBLIC include)
target_link_libraries(beeview_spectral PUBLIC beeview::core)
