// The text form of a geodetic origin, `LAT,LON[,H]` (`apmap locate --origin`): the WGS84
// latitude and longitude in decimal degrees and the ellipsoidal height in metres of the local
// frame's origin (ap_geojson.h). Spaces and tabs around each field are allowed; each field is a
// strict decimal number (text_fields.h ParseDouble: no trailing characters, finite).
//   latitude   −90 … 90 deg
//   longitude −180 … 180 deg
//   height    −11 000 … 100 000 m (the deepest ocean to the Kármán line), 0 when omitted.
// A pure function: it returns the origin or a short message, and never throws.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "apmap/formats/aps/ap_geojson.h"

namespace apmap::formats {

struct GeodeticOriginParse {
  std::optional<GeodeticOrigin> origin;  // set when the text is valid
  std::string error;  // otherwise why not, e.g. "latitude 91 is not in [-90, 90]"
};

GeodeticOriginParse ParseGeodeticOrigin(std::string_view text);

}  // namespace apmap::formats
