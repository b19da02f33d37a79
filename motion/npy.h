// npy.h: NumPy .npy arrays: reader and writer, plus conversions to motions and features.
//
// Used by the importer (`--motion x.npy`: official sampling outputs [T,21,3] float64 at 100 fps,
// HumanML3D-style SMPL joints, feature arrays [T,64]), the NPY exporter, the model tools and the
// tests. Supported: format versions 1.0, 2.0 and 3.0 headers, little-endian float32 '<f4' and
// float64 '<f8' (the byte-order mark is required; '=f4' and 'f4' are not accepted), C order. Rejected with an InputError naming the file and the field ('magic', 'version',
// 'header', 'descr', 'fortran_order', 'shape', 'data'): fortran_order True, big-endian or any other
// dtype, malformed header dictionaries, shape/size mismatches, truncated or trailing data.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "motion/features.h"
#include "motion/motion.h"

namespace tv {

enum class NpyDtype { kFloat32, kFloat64 };

// A C-order array of any rank, values widened to double.
struct NpyArray {
    std::vector<size_t> shape;   // empty = scalar (one value)
    std::vector<double> data;    // product(shape) values
    NpyDtype dtype = NpyDtype::kFloat64;  // what the file held / what to write

    size_t size() const;  // product of shape (1 for a scalar)
};

// Parses the bytes of a .npy file; `name` is used in error messages (the path, or "<memory>").
NpyArray parse_npy(const std::string& bytes, const std::string& name = "<memory>");
NpyArray read_npy_file(const std::string& path);

// Serialises to .npy bytes (version 1.0 header when it fits, else 2.0; header padded to 64 bytes
// as numpy does). Throws std::invalid_argument when data.size() != product(shape).
std::string serialise_npy(const NpyArray& array, NpyDtype dtype);
// Same, written through tv::write_file_atomically.
void write_npy_file(const std::string& path, const NpyArray& array, NpyDtype dtype);

// Motion <-> [T, 21, 3] array (TEMOS frame, MMM units, no conversion).
NpyArray motion_to_npy(const Motion& motion);
// Accepts [T, 21, 3] or [T, 63]; non-finite values and other shapes throw InputError naming `name`.
Motion motion_from_npy(const NpyArray& array, float fps, const std::string& name);

// Features <-> [T, 64].
NpyArray features_to_npy(const Features& features);
Features features_from_npy(const NpyArray& array, const std::string& name);

}  // namespace tv
