// kit.h: the KIT Motion-Language files as the TEMOS release's loader reads them.
//
// Used by the motion importer (`--motion 00001_fke.csv`), training (the dataset loader) and eval.
//   {id}_fke.csv          header line, then one row per 100 Hz frame: an index column followed by
//                         63 columns {joint}_tx,{joint}_ty,{joint}_tz in MMM joint order; Y up, MMM
//                         units (mm of the normalised body), already in the TEMOS frame.
//   {id}_annotations.json a JSON list of strings (possibly empty).
// The reader returns the motion at its native 100 fps (Motion::fps = 100); callers decimate
// (tv::decimate, factor 8, as the release) or resample to 12.5 fps themselves.
#pragma once

#include <string>
#include <vector>

#include "motion/motion.h"

namespace tv {

// Parses the CSV text; `name` (the path) and 1-based line numbers appear in InputError messages:
// wrong column count, non-numeric or non-finite values, unexpected header names, no frames.
// The header is optional (a first line that is all numbers is read as data); when present, its
// columns must be an index column then {code}_tx/_ty/_tz for the 21 MMM joints in order.
Motion parse_kit_fke_csv(const std::string& text, const std::string& name = "<memory>");
Motion read_kit_fke_csv(const std::string& path);

// The annotation list; InputError when it is not a JSON array of strings.
std::vector<std::string> parse_kit_annotations(const std::string& text, const std::string& name = "<memory>");
std::vector<std::string> read_kit_annotations(const std::string& path);

// "<dir>/00001_fke.csv" -> "<dir>/00001_annotations.json" (same folder, same id); "" when the
// name does not end in "_fke.csv".
std::string kit_annotations_path_for(const std::string& fke_csv_path);

}  // namespace tv
