// safetensors.h: reader and writer of the .safetensors tensor file format (no torch).
//
// Used by model bundles (model/bundle.h: weights.safetensors), by the network loader that copies
// the tensors into LibTorch modules, and by tools/convert_temos_checkpoint.py's output. There is no
// Debian package for the format, so this is our own implementation of its published layout:
//
//   [8 bytes: N, unsigned little-endian] [N bytes: UTF-8 JSON header] [data section: raw bytes]
//   header = { "<name>": {"dtype": "F32", "shape": [d0, d1, ...], "data_offsets": [begin, end]},
//              ..., "__metadata__": {"<key>": "<string value>", ...} }            (metadata optional)
//   offsets are relative to the start of the data section; tensors are little-endian, row-major.
//
// Everything is validated on load and each failure is an InputError that names the origin (file)
// and the tensor and field at fault: header length beyond the file, malformed JSON, duplicate names,
// unknown dtype, bad shape, offsets reversed / out of range / overlapping / leaving holes or
// trailing bytes, size != product(shape) * dtype size, and (by default) NaN or Inf in float tensors.
//
// Basic usage:
//   tv::SafeTensors st = tv::SafeTensors::load("bundle/weights.safetensors");
//   const tv::TensorInfo& t = st.at("motiondecoder.final_layer.weight");   // dtype, shape
//   std::vector<float> w = st.to_float32(t);                                 // F32/F16/BF16 -> float
//
//   tv::SafeTensorsWriter w;
//   w.add_f32("x", {2, 3}, values.data());
//   w.set_metadata("format", "pt");
//   w.write("out.safetensors");          // through tv::write_file_atomically
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace tv {

// Element types. The names are the format's dtype strings ("F32", "BF16", ...).
enum class DType { kBool, kU8, kI8, kI16, kI32, kI64, kF16, kBF16, kF32, kF64 };

const char* dtype_name(DType dtype);                           // "F32"
std::size_t dtype_size(DType dtype);                           // bytes per element
std::optional<DType> dtype_from_name(const std::string& name); // nullopt for unknown names
bool dtype_is_float(DType dtype);                              // F16, BF16, F32, F64

// Conversions used by the reader/writer and by bf16 weight storage (round to nearest even).
float float_from_f16(std::uint16_t bits);
float float_from_bf16(std::uint16_t bits);
std::uint16_t bf16_from_float(float value);
std::uint16_t f16_from_float(float value);

// One tensor of a file: name, type, shape and where its bytes are in the data section.
struct TensorInfo {
    std::string name;
    DType dtype = DType::kF32;
    std::vector<std::int64_t> shape;
    std::size_t begin = 0; // byte offsets relative to the data section
    std::size_t end = 0;

    std::int64_t numel() const;            // product of shape (1 for a scalar, shape {})
    std::size_t nbytes() const { return end - begin; }
};

// "[2, 3]" for messages.
std::string shape_to_string(const std::vector<std::int64_t>& shape);

struct SafeTensorsLoadOptions {
    // Scan every float tensor for NaN/Inf (about 30 ms per 100 M values); the error names the
    // tensor and the flat index of the first bad value.
    bool check_finite = true;
};

// A validated, read-only safetensors file. Files are memory-mapped (not copied); the object owns
// the mapping and is cheap to move. Data pointers are valid as long as the object lives.
class SafeTensors {
public:
    // An empty set (no tensors, origin ""), e.g. a member assigned later.
    SafeTensors() = default;
    // Maps and validates a file. Throws InputError naming the path.
    static SafeTensors load(const std::string& path, const SafeTensorsLoadOptions& options = {});
    // Validates bytes already in memory (the fuzz tests' entry point); `origin` names them in errors.
    static SafeTensors parse(std::string bytes, const std::string& origin,
                             const SafeTensorsLoadOptions& options = {});

    const std::string& origin() const { return origin_; }
    // All tensors, in the order of their data offsets.
    const std::vector<TensorInfo>& tensors() const { return tensors_; }
    // nullptr when absent.
    const TensorInfo* find(const std::string& name) const;
    // Throws InputError "<origin>: tensor 'name' not found".
    const TensorInfo& at(const std::string& name) const;
    // The "__metadata__" table (string -> string); empty when the file has none.
    const std::map<std::string, std::string>& metadata() const { return metadata_; }

    // Raw little-endian bytes of a tensor (nbytes() of them). NOT necessarily aligned for its type:
    // copy (memcpy) rather than reinterpret unless you check the address.
    const std::uint8_t* data(const TensorInfo& tensor) const;

    // Values converted to float32 (F32 copied; F16/BF16/F64 converted). Throws InputError for
    // integer/bool tensors.
    std::vector<float> to_float32(const TensorInfo& tensor) const;
    // Values of an integer tensor (I64/I32/I16/I8/U8/BOOL) widened to int64; InputError otherwise.
    std::vector<std::int64_t> to_int64(const TensorInfo& tensor) const;

private:
    struct Storage;
    void validate(const SafeTensorsLoadOptions& options);

    std::shared_ptr<const Storage> storage_;
    const std::uint8_t* bytes_ = nullptr; // whole file
    std::size_t size_ = 0;
    std::size_t data_start_ = 0;          // 8 + header length
    std::string origin_;
    std::vector<TensorInfo> tensors_;
    std::map<std::string, std::size_t> index_; // name -> position in tensors_
    std::map<std::string, std::string> metadata_;
};

// Builds a safetensors file in memory. Tensors are laid out 8-byte dtypes first, then 4-, 2-,
// 1-byte ones, and the header is padded with spaces to a multiple of 8, so every tensor's data is
// aligned to its element size when the file is mapped (the format allows this padding).
class SafeTensorsWriter {
public:
    // Copies `nbytes` bytes of little-endian data. Throws std::invalid_argument for a duplicate or
    // empty name, the reserved name "__metadata__", or nbytes != product(shape) * dtype_size.
    void add(const std::string& name, DType dtype, const std::vector<std::int64_t>& shape,
             const void* data, std::size_t nbytes);
    void add_f32(const std::string& name, const std::vector<std::int64_t>& shape, const float* data);
    void add_i64(const std::string& name, const std::vector<std::int64_t>& shape,
                 const std::int64_t* data);
    void set_metadata(const std::string& key, const std::string& value);

    std::string serialize() const;
    // serialize() through tv::write_file_atomically (InputError when the path is not writable).
    void write(const std::string& path) const;

private:
    struct Pending {
        std::string name;
        DType dtype;
        std::vector<std::int64_t> shape;
        std::string bytes;
    };
    std::vector<Pending> tensors_;
    std::map<std::string, std::string> metadata_;
};

}  // namespace tv
