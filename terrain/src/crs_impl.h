// Crs's OGR state, shared by the terrain sources (never in a public header:
// the public API names no GDAL type).
#pragma once

#include <ogr_spatialref.h>

#include <string>

#include "beeview/terrain/crs.h"

namespace beeview::terrain {

struct Crs::Impl {
  OGRSpatialReference srs;
};

// A Crs holding a copy of srs (traditional GIS axis order).
Crs crs_from_ogr(const OGRSpatialReference& srs);

// GDAL's last error message ("no reason given" if none), and reset it.
std::string gdal_last_error();

}  // namespace beeview::terrain
